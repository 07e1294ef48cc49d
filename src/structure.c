/* aesim — the structure of a section: dof table, matrices, springs, accelerations. */
#include "structure.h"

#include <math.h>
#include <string.h>

/* What each dof kind is. Order: ae_dof_kind. The load names are the aerodynamic load
 * channels (model.c). */
static const ae_dof DOF_KINDS[AE_MAX_DOFS] = {
    {.kind = AE_DOF_HEAVE, .name = "x", .long_name = "heave", .rate_name = "xdot",
     .accel_name = "xddot", .units = "m", .rate_units = "m/s", .accel_units = "m/s^2",
     .load_name = "F_x", .load_units = "N/m",
     .load_description = "aerodynamic heave force along +x (including apparent mass)"},
    {.kind = AE_DOF_PITCH, .name = "theta", .long_name = "pitch", .rate_name = "thetadot",
     .accel_name = "thetaddot", .units = "rad", .rate_units = "rad/s",
     .accel_units = "rad/s^2", .load_name = "M", .load_units = "N*m/m",
     .load_description = "aerodynamic pitching moment about the elastic axis, nose-up"},
    {.kind = AE_DOF_SWAY, .name = "y", .long_name = "sway", .rate_name = "ydot",
     .accel_name = "yddot", .units = "m", .rate_units = "m/s", .accel_units = "m/s^2",
     .load_name = "F_y", .load_units = "N/m",
     .load_description = "aerodynamic along-wind (sway) force, downstream"},
};

void ae_structure_init(ae_structure *s, const ae_params *p) {
  memset(s, 0, sizeof *s);
  int kinds[AE_MAX_DOFS], n = 0;
  for (int k = 0; k < AE_MAX_DOFS; k++) {
    s->index[k] = -1;
    /* Heave and pitch are always in the table (the classical 2-dof layout, whichever
     * moves); sway only when it moves. */
    if (k != AE_DOF_SWAY || ae_params_dof_moving(p, (ae_dof_kind)k)) kinds[n++] = k;
  }
  s->n = (size_t)n;
  for (int i = 0; i < n; i++) {
    int k = kinds[i];
    ae_dof *d = &s->dof[i];
    *d = DOF_KINDS[k];
    d->q = (size_t)i;
    d->qdot = (size_t)(n + i);
    d->moving = ae_params_dof_moving(p, (ae_dof_kind)k);
    d->scale = k == AE_DOF_PITCH ? 1.0 : 0.5 * p->chord;
    s->index[k] = i;
    if (d->moving) s->moving[s->n_moving++] = (size_t)i;
    s->k3[i] = p->k3[k];
    s->freeplay[i] = p->freeplay[k];
    for (int j = 0; j < n; j++) {
      s->M[i][j] = p->mass[k][kinds[j]];
      s->C[i][j] = p->damping[k][kinds[j]];
      s->K[i][j] = p->stiffness[k][kinds[j]];
    }
  }
}

/* The deflection a linear spring with a dead band of half-width d sees: none while
 * |q| < d, q ∓ d outside (freeplay). */
static double dead_band(double d, double q) {
  if (d > 0) return q > d ? q - d : (q < -d ? q + d : 0.0);
  return q;
}

void ae_structure_forces(const ae_structure *s, const double *q, const double *qdot,
                         double *damping, double *spring) {
  double g[AE_MAX_DOFS];
  for (size_t j = 0; j < s->n; j++) g[j] = dead_band(s->freeplay[j], q[j]);
  for (size_t i = 0; i < s->n; i++) {
    double c = 0, k = 0;
    /* Zero entries skipped: the diagonal (per-dof) case is then the scalar formula to the
     * last bit, whatever the other dofs do. */
    for (size_t j = 0; j < s->n; j++) {
      if (s->C[i][j] != 0) c += s->C[i][j] * qdot[j];
      if (s->K[i][j] != 0) k += s->K[i][j] * g[j];
    }
    damping[i] = c;
    spring[i] = k + s->k3[i] * q[i] * q[i] * q[i];
  }
}

double ae_structure_energy(const ae_structure *s, const double *q, const double *qdot) {
  double g[AE_MAX_DOFS], kinetic = 0, potential = 0;
  for (size_t j = 0; j < s->n; j++) g[j] = dead_band(s->freeplay[j], q[j]);
  for (size_t i = 0; i < s->n; i++) {
    for (size_t j = 0; j < s->n; j++) {
      kinetic += s->M[i][j] * qdot[i] * qdot[j];
      potential += s->K[i][j] * g[i] * g[j];
    }
    potential += 0.5 * s->k3[i] * q[i] * q[i] * q[i] * q[i];
  }
  return 0.5 * (kinetic + potential);
}

double ae_structure_dissipation(const ae_structure *s, const double *qdot) {
  double p = 0;
  for (size_t i = 0; i < s->n; i++)
    for (size_t j = 0; j < s->n; j++)
      if (s->C[i][j] != 0) p += s->C[i][j] * qdot[i] * qdot[j];
  return p;
}

int ae_structure_solve(const ae_structure *s, const double Mt[AE_MAX_DOFS][AE_MAX_DOFS],
                       const double *f, double *qdd) {
  for (size_t i = 0; i < s->n; i++) qdd[i] = 0.0;
  size_t n = s->n_moving;
  const size_t *mv = s->moving;
  if (n == 0) return 0;
  if (n == 1) {
    double m = Mt[mv[0]][mv[0]];
    if (!(fabs(m) > 0)) return -1;
    qdd[mv[0]] = f[mv[0]] / m;
    return 0;
  }
  if (n == 2) { /* Cramer's rule: exact and cheapest for the classical 2-dof section */
    size_t a = mv[0], b = mv[1];
    double det = Mt[a][a] * Mt[b][b] - Mt[a][b] * Mt[b][a];
    if (!(fabs(det) > 0)) return -1;
    qdd[a] = (Mt[b][b] * f[a] - Mt[a][b] * f[b]) / det;
    qdd[b] = (Mt[a][a] * f[b] - Mt[b][a] * f[a]) / det;
    return 0;
  }
  /* Gaussian elimination with partial pivoting on the moving block. */
  double A[AE_MAX_DOFS][AE_MAX_DOFS + 1];
  for (size_t i = 0; i < n; i++) {
    for (size_t j = 0; j < n; j++) A[i][j] = Mt[mv[i]][mv[j]];
    A[i][n] = f[mv[i]];
  }
  for (size_t c = 0; c < n; c++) {
    size_t piv = c;
    for (size_t r = c + 1; r < n; r++)
      if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
    if (!(fabs(A[piv][c]) > 0)) return -1;
    if (piv != c)
      for (size_t j = 0; j <= n; j++) {
        double t = A[c][j];
        A[c][j] = A[piv][j];
        A[piv][j] = t;
      }
    for (size_t r = c + 1; r < n; r++) {
      double l = A[r][c] / A[c][c];
      for (size_t j = c; j <= n; j++) A[r][j] -= l * A[c][j];
    }
  }
  for (size_t i = n; i-- > 0;) {
    double v = A[i][n];
    for (size_t j = i + 1; j < n; j++) v -= A[i][j] * qdd[mv[j]];
    qdd[mv[i]] = v / A[i][i];
  }
  return 0;
}
