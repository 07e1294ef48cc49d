/* aesim — pieces shared by the aerodynamic models: inflow at point A, lift/drag loads,
 * moment transfer. */
#include <math.h>

#include "aero.h"

/* Point A lies on the chord line a distance b1 upstream of the elastic axis; its velocity,
 * in the (X downstream, Z = +x up) frame, is (ẏ + b1 θ̇ sin θ, ẋ + b1 θ̇ cos θ) for the exact
 * rotating arm, and (ẏ, ẋ + b1 θ̇) in the small-angle kinematics of the classical
 * quasi-steady section model (Blevins, "Flow-Induced Vibration", 2nd ed. 1990, §4.3, with
 * the arm of the point where the inflow is taken). The air's velocity relative to A is the
 * wind (U + u_g, w_g) minus that, so the along-wind sway ẏ reduces the relative wind exactly
 * (Simiu & Scanlan, "Wind Effects on Structures", 3rd ed. 1996, §6.2, for the along-wind
 * buffeting of a deck). ψ > 0 when the air comes from above. No small-angle shortcut: Vr²
 * and ψ = atan2 are exact in both. */
void ae_inflow_at_A(const ae_params *p, const ae_aero_in *in, ae_inflow *f) {
  if (p->kinematics == AE_KIN_EXACT) {
    f->VX = in->U + in->u_g - in->ydot - p->b1 * in->thetadot * sin(in->theta);
    f->VZ = -(in->xdot + p->b1 * in->thetadot * cos(in->theta) - in->w_g);
  } else {
    f->VX = in->U + in->u_g - in->ydot;
    f->VZ = -(in->xdot + p->b1 * in->thetadot - in->w_g);
  }
  f->Vr2 = f->VX * f->VX + f->VZ * f->VZ;
  f->psi = atan2(-f->VZ, f->VX);
}

double ae_moment_to_elastic_axis(const ae_params *p, double alpha, const ae_coeffs *c) {
  /* e/c: reference point upstream of the elastic axis, in chords. */
  double e_c = p->elastic_axis - p->moment_reference;
  double cn = c->cl * cos(alpha) + c->cd * sin(alpha);
  return c->cm + e_c * cn;
}
