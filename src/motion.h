/* aesim (internal) — prescribed motion: one dof (heave, pitch, sway) or the incidence driven
 * as a step, a harmonic or a recorded time series, the others free or locked
 * ([motion] keys, docs/models.md "Prescribed motion").
 *
 * A prescribed dof is not integrated: the model takes q(t), q̇(t), q̈(t) from here for the
 * aerodynamic input and the structural coupling, and reports them as output channels. The
 * functions are exact (a step is a step), so the aerodynamic states see exactly the
 * prescribed history. Immutable after creation: thread-safe to evaluate. */
#ifndef AESIM_MOTION_H
#define AESIM_MOTION_H

#include "aesim/error.h"
#include "aesim/scenario.h"

typedef struct ae_motion ae_motion;

/* NULL *out (and AE_OK) when the scenario prescribes nothing. */
int ae_motion_create(const ae_params *p, ae_motion **out, ae_error *err);
void ae_motion_free(ae_motion *m);

/* The prescribed value, rate and acceleration at t (m, rad and their rates). Before the
 * start time the motion holds its starting value at rest. */
void ae_motion_eval(const ae_motion *m, double t, double *q, double *qdot, double *qddot);
/* The value the motion holds before it starts (for the aerodynamic states' initial rest). */
double ae_motion_initial(const ae_motion *m);

#endif
