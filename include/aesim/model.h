/* aesim — the model: one state vector, one right-hand side f(t, y).
 *
 * State layout (ae_model_state_name gives names and units):
 *   y[0] x        heave, m (positive along positive lift)
 *   y[1] theta    pitch, rad (nose-up)
 *   y[2] xdot     m/s
 *   y[3] thetadot rad/s
 *   y[4 ...]      the aerodynamic model's augmented states (none for quasi-steady)
 *   last two      diagnostic integrals: work done by the aerodynamic forces and energy
 *                 dissipated by structural damping (J/m); they do not feed back and are left
 *                 out of the linearisation (ae_model_ndynamic() excludes them).
 *
 * Equations (DESIGN.md, seed 000 slides 16–20, in aesim's frame):
 *   M_s q̈ + C_s q̇ + K_s q + f_nl(q) = F_aero(t, q, q̇, z) − M_a q̈
 * with M_s = [[m, −m x_cg], [−m x_cg, J]], C_s, K_s diagonal, f_nl cubic + freeplay, and
 * M_a the aerodynamic model's apparent mass (zero for quasi-steady).
 *
 * The RHS is the single source of truth: the integrator steps it, the linear analysis
 * differentiates it. A model is immutable after creation (ae_model_set_speed aside), so one
 * model may be evaluated from one thread at a time and several models in parallel. */
#ifndef AESIM_MODEL_H
#define AESIM_MODEL_H

#include <stddef.h>
#include "aesim/api.h"
#include "aesim/error.h"
#include "aesim/channel.h"
#include "aesim/polar.h"
#include "aesim/scenario.h"

typedef struct ae_model ae_model;

/* Build from resolved parameters and a polar the caller keeps alive (may be shared
 * between models: polars are immutable). */
AE_API int ae_model_create(const ae_params *p, const ae_polar *polar, ae_model **out,
                           ae_error *err);
AE_API void ae_model_free(ae_model *m);

AE_API const ae_params *ae_model_params(const ae_model *m);
/* The polar the model was built with (owned by the caller of ae_model_create). */
AE_API const ae_polar *ae_model_polar(const ae_model *m);
/* Change the mean wind speed (for speed sweeps of one model). */
AE_API void ae_model_set_speed(ae_model *m, double U);

AE_API size_t ae_model_nstates(const ae_model *m);
AE_API size_t ae_model_ndynamic(const ae_model *m);
AE_API const char *ae_model_state_name(const ae_model *m, size_t i);
AE_API const char *ae_model_state_units(const ae_model *m, size_t i);
AE_API const char *ae_model_aero_name(const ae_model *m);
/* 1 if state i moves (0 for the states of a locked dof, for the diagnostic integrals and
 * for aerodynamic states driven by the gust alone, e.g. the Küssner states): the
 * equilibrium search and the linearisation work on the active states only. */
AE_API int ae_model_state_active(const ae_model *m, size_t i);

/* Initial state from the scenario's [initial] section (augmented states at their
 * steady values for that state). */
AE_API int ae_model_initial_state(const ae_model *m, double *y0, ae_error *err);

/* dy/dt. Returns 0, or a negative code with err filled (e.g. α outside a refusing polar). */
AE_API int ae_model_rhs(const ae_model *m, double t, const double *y, double *ydot,
                        ae_error *err);

/* Derived output channels (α, ψ, Vr, forces, coefficients, mechanical energy, ...). */
AE_API size_t ae_model_noutputs(const ae_model *m);
AE_API const ae_channel *ae_model_output_channel(const ae_model *m, size_t i);
AE_API int ae_model_outputs(const ae_model *m, double t, const double *y, double *out,
                            ae_error *err);

/* Mechanical energy: kinetic ½ q̇ᵀM_s q̇ plus the potential of every spring (J/m). */
AE_API double ae_model_mechanical_energy(const ae_model *m, const double *y);

#endif
