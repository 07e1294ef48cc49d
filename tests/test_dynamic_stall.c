/* The Øye dynamic-stall model ([aero] model = oye): in steady flow it is the static polar at
 * every table angle, and in attached flow it is the Wagner model (its extra state only adds
 * the separation lag's own eigenvalue). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aesim/linear.h"
#include "aesim/model.h"
#include "aesim/polar.h"
#include "aesim/scenario.h"
#include "check.h"
#include "fixture.h"

#define DEG (M_PI / 180.0)

static size_t channel(const ae_model *m, const char *name) {
  for (size_t k = 0; k < ae_model_noutputs(m); k++)
    if (!strcmp(ae_model_output_channel(m, k)->name, name)) return k;
  printf("FAIL no channel %s\n", name);
  exit(1);
}

/* Steady flow at each table angle of the NACA 0012 table within ±25°: the dynamic C_L, C_D,
 * C_M equal the static polar's (the separation point at rest is the static one). */
static void test_steady_is_static(void) {
  const char *text = "[structure]\nm = 1\ndofs = none\n[geometry]\nchord = 0.3\n[flow]\nU = 10\n"
                     "[aero]\nmodel = oye\n[polar]\nfile = polars/naca0012_sheldahl_re360k.csv\n"
                     "[run]\nt_end = 1\n";
  built b0 = build(text, NULL, 0);
  double worst = 0;
  size_t count = 0;
  for (size_t i = 0; i < ae_polar_rows(b0.polar); i++) {
    double a = ae_polar_node_alpha(b0.polar, i);
    if (fabs(a) > 25 * DEG) continue;
    char set[64];
    snprintf(set, sizeof set, "flow.alpha0_deg=%.17g", a / DEG);
    built b = build(text, (const char *const[]){set}, 1);
    size_t n = ae_model_nstates(b.m);
    double *y = calloc(n, sizeof *y), *out = calloc(ae_model_noutputs(b.m), sizeof *out);
    ae_error err;
    ae_model_initial_state(b.m, y, &err);
    ae_model_outputs(b.m, 0.0, y, out, &err);
    ae_coeffs c;
    ae_polar_eval(b.polar, a, &c, &err);
    /* C_M: the polar's about its reference = the elastic axis here (both at c/4). */
    double d = fmax(fabs(out[channel(b.m, "cl")] - c.cl),
                    fmax(fabs(out[channel(b.m, "cd")] - c.cd), fabs(out[channel(b.m, "cm")] - c.cm)));
    worst = fmax(worst, d);
    count++;
    free(y);
    free(out);
    unbuild(&b);
  }
  char what[160];
  snprintf(what, sizeof what, "steady flow: dynamic C_L, C_D, C_M = static polar at all %zu table angles within 25 deg", count);
  CHECK_CLOSE(worst, 0, 0, 1e-6, what);
  unbuild(&b0);
}

/* Lee, Gong & Wong's airfoil below flutter with the thin-airfoil polar (attached
 * everywhere, f = 1): the eigenvalues with model = oye are those with model = unsteady plus
 * one real eigenvalue −V/(b·tf) of the separation lag (the system is block triangular: the
 * lag feeds the lift, but f_st ≡ 1 does not depend on the motion). */
static void test_attached_is_wagner(void) {
  const char *u_set[] = {"typical_section.U_star=5"};
  char path[700];
  snprintf(path, sizeof path, "%s/scenarios/lee1997_airfoil.ini", getenv("AESIM_SOURCE_ROOT"));
  ae_scenario *s1 = NULL, *s2 = NULL;
  ae_polar *p1 = NULL, *p2 = NULL;
  ae_model *m1 = NULL, *m2 = NULL;
  ae_error err;
  const char *o_set[] = {"typical_section.U_star=5", "aero.model=oye"};
  int rc = ae_scenario_load(path, u_set, 1, &s1, &err) || ae_scenario_make_polar(s1, &p1, &err) ||
           ae_model_create(ae_scenario_params(s1), p1, &m1, &err) ||
           ae_scenario_load(path, o_set, 2, &s2, &err) || ae_scenario_make_polar(s2, &p2, &err) ||
           ae_model_create(ae_scenario_params(s2), p2, &m2, &err);
  CHECK(rc == 0, "Lee airfoil with the unsteady and the Oye model");
  if (rc) return;
  ae_linear_point *a = malloc(sizeof *a), *b = malloc(sizeof *b);
  double U = ae_model_params(m1)->U;
  CHECK(ae_linear_at_speed(m1, U, NULL, a, &err) == 0 && ae_linear_at_speed(m2, U, NULL, b, &err) == 0,
        "linear analyses at U* = 5");
  CHECK(b->n == a->n + 1, "one more linearised state (the separation point)");
  double worst = 0;
  for (size_t k = 0; k < a->n; k++) {
    double best = INFINITY;
    for (size_t j = 0; j < b->n; j++) best = fmin(best, cabs(b->lambda[j] - a->lambda[k]) / cabs(a->lambda[k]));
    worst = fmax(worst, best);
  }
  CHECK_CLOSE(worst, 0, 0, 1e-6, "every Wagner-model eigenvalue is an Oye-model eigenvalue (relative)");
  double lag = -U / (0.5 * ae_model_params(m2)->chord * 3.0), near = INFINITY;
  for (size_t j = 0; j < b->n; j++) near = fmin(near, cabs(b->lambda[j] - lag));
  CHECK_CLOSE(near, 0, 0, 1e-6 * fabs(lag), "the extra eigenvalue is the lag's -V/(b tf)");
  free(a);
  free(b);
  ae_model_free(m1);
  ae_model_free(m2);
  ae_polar_free(p1);
  ae_polar_free(p2);
  ae_scenario_free(s1);
  ae_scenario_free(s2);
}

/* Stall flutter (scenarios/naca0012_stall_flutter.ini): with the separation lag the pitch
 * loses its damping near stall (a torsional crossing between 6 and 20 m/s); with the
 * attached-flow Wagner model the same section has none. */
static int torsional_crossings(const char *model, double *U) {
  char path[700], set[64];
  snprintf(path, sizeof path, "%s/scenarios/naca0012_stall_flutter.ini", getenv("AESIM_SOURCE_ROOT"));
  snprintf(set, sizeof set, "aero.model=%s", model);
  ae_scenario *s = NULL;
  ae_polar *p = NULL;
  ae_model *m = NULL;
  ae_error err;
  const char *sets[] = {set};
  int n = -1;
  if (!ae_scenario_load(path, sets, 1, &s, &err) && !ae_scenario_make_polar(s, &p, &err) &&
      !ae_model_create(ae_scenario_params(s), p, &m, &err)) {
    double speeds[15];
    for (int i = 0; i < 15; i++) speeds[i] = 6 + i;
    ae_linear_sweep *sw = NULL;
    if (!ae_linear_sweep_run(m, speeds, 15, &sw, &err)) {
      n = 0;
      for (size_t k = 0; k < ae_linear_sweep_ncritical(sw); k++) {
        const ae_critical *c = ae_linear_sweep_critical(sw, k);
        if (c->type == AE_CRIT_TORSIONAL_GALLOPING && c->direction > 0) n++, *U = c->U;
      }
      ae_linear_sweep_free(sw);
    }
  }
  ae_model_free(m);
  ae_polar_free(p);
  ae_scenario_free(s);
  return n;
}

static void test_stall_flutter_needs_the_lag(void) {
  double U = NAN, Uw = NAN;
  CHECK(torsional_crossings("oye", &U) == 1 && U > 12 && U < 16,
        "model = oye: one torsional instability (stall flutter) between 12 and 16 m/s");
  printf("info stall flutter onset with the Oye model: %.6g m/s\n", U);
  CHECK(torsional_crossings("unsteady", &Uw) == 0, "model = unsteady: no torsional instability (no separation lag)");
}

/* oye_lift_line = file takes an OpenFAST file's own alpha0 and C_nalpha: f(α) changes, the
 * steady lift stays the table's (the model is written as a correction to it). */
static void test_file_lift_line(void) {
  const char *text = "[structure]\nm = 1\ndofs = none\n[geometry]\nchord = 0.3\n[flow]\nU = 10\n"
                     "alpha0_deg = 5\n[aero]\nmodel = oye\n[polar]\nfile = polars/nrel5mw_du40_a17.dat\n"
                     "[run]\nt_end = 1\n";
  double f[2], cl[2];
  for (int k = 0; k < 2; k++) {
    const char *set[] = {k ? "aero.oye_lift_line=file" : "aero.oye_lift_line=table"};
    built b = build(text, set, 1);
    size_t n = ae_model_nstates(b.m);
    double *y = calloc(n, sizeof *y), *out = calloc(ae_model_noutputs(b.m), sizeof *out);
    ae_error err;
    ae_model_initial_state(b.m, y, &err);
    ae_model_outputs(b.m, 0.0, y, out, &err);
    f[k] = out[channel(b.m, "f_static")];
    cl[k] = out[channel(b.m, "cl")];
    free(y);
    free(out);
    unbuild(&b);
  }
  /* the file's line: C_L = 7.4888 (α + 3.2°) ((1 + √f)/2)² at C_L(5°) = 0.841 */
  double q = 0.841 / (7.4888 * (5 + 3.2) * DEG), want = pow(2 * sqrt(q) - 1, 2);
  CHECK_CLOSE(f[1], want, 1e-9, 0, "oye_lift_line = file: f(5 deg) from the file's alpha0 and C_nalpha");
  CHECK(fabs(f[0] - f[1]) > 0.01, "the table's own lift line gives another f(5 deg)");
  CHECK_CLOSE(cl[1], 0.841, 0, 1e-12, "either way the steady C_L is the table's 0.841");
  CHECK_CLOSE(cl[0], 0.841, 0, 1e-12, "(table lift line)");
  ae_scenario *s = NULL;
  ae_error err;
  ae_polar *p = NULL;
  ae_model *m = NULL;
  int rc = ae_scenario_parse("x.ini", "[structure]\nm = 1\ndofs = none\n[geometry]\nchord = 0.3\n"
                             "[flow]\nU = 10\n[aero]\nmodel = oye\noye_lift_line = file\n"
                             "[polar]\nmodel = linear\n[run]\nt_end = 1\n", ".", NULL, 0, &s, &err);
  if (!rc) rc = ae_scenario_make_polar(s, &p, &err);
  if (!rc) rc = ae_model_create(ae_scenario_params(s), p, &m, &err);
  CHECK(rc == AE_ERR_INPUT && strstr(err.key, "oye_lift_line") && strstr(err.msg, "OpenFAST"),
        "oye_lift_line = file without an OpenFAST unsteady block is refused, naming the key");
  ae_model_free(m);
  ae_polar_free(p);
  ae_scenario_free(s);
}

int main(void) {
  test_steady_is_static();
  test_file_lift_line();
  test_attached_is_wagner();
  test_stall_flutter_needs_the_lag();
  return check_done();
}
