/* The n-dof structure: along-wind sway against drag-only quasi-steady theory, the 3-dof
 * deck, full matrices against the per-dof keys and against the undamped eigenproblem, and
 * the refusals of bad matrices.
 *
 * Sway (Simiu & Scanlan, "Wind Effects on Structures", 3rd ed. 1996, §6.2; Blevins,
 * "Flow-Induced Vibration", 2nd ed. 1990, §4.3): with heave and pitch locked the relative
 * wind is U − ẏ, so F_y = ½ρS C_D (U − ẏ)² and the linearised aerodynamic damping is
 * c_a = ρ U S C_D per unit span. A free sway oscillation then decays at
 * σ = −(c_y + ρ U S C_D)/(2m), and the eigenvalue is λ = σ ± i sqrt(k_y/m − σ²). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "aesim/linear.h"
#include "aesim/model.h"
#include "aesim/run.h"
#include "aesim/scenario.h"
#include "check.h"
#include "fixture.h"

static char tmpdir[] = "/tmp/aesim_test_structure_XXXXXX";

/* A sway-only section: m = 2 kg/m, k_y = 800 N/m/m (f = 3.18 Hz), c_y = 0.4 N s/m/m, in a
 * 10 m/s wind; polar text chosen by the caller. */
static const char *SWAY =
    "[structure]\ndofs = sway\nm = 2\nk_y = 800\nc_y = 0.4\n"
    "[geometry]\nchord = 0.3\n[flow]\nU = 10\nrho = 1.225\n"
    "[solver]\nrtol = 1e-10\natol = 1e-12\n[run]\nt_end = 12\noutput_interval = 0.005\n";

static void sway_case(const char *label, const char *polar_text, double alpha0_deg) {
  char text[2048], set_a[64], set_y[64], out[600];
  snprintf(text, sizeof text, "%s%s", SWAY, polar_text);
  snprintf(set_a, sizeof set_a, "flow.alpha0_deg=%.17g", alpha0_deg);
  built b = build(text, (const char *const[]){set_a}, 1);
  const ae_params *p = ae_model_params(b.m);
  ae_coeffs c;
  ae_error err;
  CHECK(ae_polar_eval(b.polar, p->alpha0, &c, &err) == 0, "polar at alpha0");
  double ca = p->rho * p->U * p->area * c.cd;
  double sigma = -(p->c_y + ca) / (2 * p->m);
  double wd = sqrt(p->k_y / p->m - sigma * sigma);
  printf("info %s: C_D(alpha0) = %.6g, rho U S C_D = %.6g N s/m/m, sigma = %.6g 1/s\n", label,
         c.cd, ca, sigma);
  /* The dof table: heave and pitch locked, sway moving at state 2 (q) and 5 (q̇). */
  int iy = ae_model_dof_index(b.m, AE_DOF_SWAY);
  CHECK(ae_model_ndofs(b.m) == 3 && iy == 2 && ae_model_dof(b.m, 2)->moving &&
            !ae_model_dof(b.m, 0)->moving && !ae_model_dof(b.m, 1)->moving,
        "dof table: x, theta locked, y moving");
  CHECK(!strcmp(ae_model_state_name(b.m, ae_model_dof(b.m, 2)->qdot), "ydot"),
        "state table: ydot where the dof table says");
  /* Linear: the eigenvalue of the sway mode. */
  ae_linear_point *pt = malloc(sizeof *pt);
  CHECK(ae_linear_at_speed(b.m, p->U, NULL, pt, &err) == 0 && pt->n == 2,
        "linear analysis: 2 active states");
  double complex lam = cimag(pt->lambda[0]) > 0 ? pt->lambda[0] : pt->lambda[1];
  char what[256];
  snprintf(what, sizeof what, "%s: linear Re(lambda) = -(c_y + rho U S C_D)/(2m)", label);
  CHECK_CLOSE(creal(lam), sigma, 0.005, 0, what);
  snprintf(what, sizeof what, "%s: linear Im(lambda) = damped sway frequency", label);
  CHECK_CLOSE(cimag(lam), wd, 1e-6, 0, what);
  double y_eq = pt->y_eq[ae_model_dof(b.m, 2)->q];
  snprintf(what, sizeof what, "%s: static along-wind deflection = mean drag / k_y", label);
  CHECK_CLOSE(y_eq, 0.5 * p->rho * p->U * p->U * p->area * c.cd / p->k_y, 1e-8, 0, what);
  free(pt);
  /* Nonlinear: a 1 mm free oscillation about the deflected equilibrium decays at σ. */
  snprintf(set_y, sizeof set_y, "initial.y=%.17g", y_eq + 1e-3);
  ae_scenario *s = NULL;
  const char *root = getenv("AESIM_SOURCE_ROOT");
  char dir[600];
  snprintf(dir, sizeof dir, "%s/scenarios", root ? root : ".");
  snprintf(out, sizeof out, "%s/sway.h5", tmpdir);
  ae_run_result res;
  int rc = ae_scenario_parse("sway.ini", text, dir, (const char *const[]){set_a, set_y}, 2, &s, &err);
  if (!rc) rc = ae_run(s, out, &res, &err);
  CHECK(rc == 0, "sway run");
  if (!rc) {
    snprintf(what, sizeof what, "%s: measured decay rate of the free sway oscillation", label);
    CHECK_CLOSE(res.growth_rate, sigma, 0.005, 0, what);
    CHECK(res.verdict == AE_VERDICT_DECAYING, "verdict decaying");
    CHECK(!strcmp(res.state_names[2], "y"), "run result names the sway state y");
  }
  ae_scenario_free(s);
  unbuild(&b);
}

static void test_sway_drag_damping(void) {
  sway_case("constant C_D = 1.2", "[polar]\nmodel = linear\ncl_alpha = 0\ncd0 = 1.2\n", 0);
  /* The Langenuen deck's measured table at its own C_D(2 deg). */
  sway_case("Langenuen deck table at 2 deg",
            "[polar]\nfile = polars/langenuen_ln22_h4000_deck_static_u10.csv\nmoment_reference = 0.5\n"
            "[geometry]\nelastic_axis = 0.5\n",
            2.0);
}

/* The 3-dof deck: the linear analysis tracks three structural modes whose frequencies at a
 * low speed are the uncoupled ones (the quasi-steady coupling vanishes like U). */
static void test_deck_three_dofs(void) {
  const char *root = getenv("AESIM_SOURCE_ROOT");
  char path[700];
  snprintf(path, sizeof path, "%s/scenarios/langenuen_deck_3dof.ini", root ? root : ".");
  ae_scenario *s = NULL;
  ae_polar *polar = NULL;
  ae_model *m = NULL;
  ae_error err;
  int rc = ae_scenario_load(path, (const char *const[]){"flow.U=0.5"}, 1, &s, &err);
  if (!rc) rc = ae_scenario_make_polar(s, &polar, &err);
  if (!rc) rc = ae_model_create(ae_scenario_params(s), polar, &m, &err);
  CHECK(rc == 0, "3-dof deck scenario builds");
  if (rc) return;
  const ae_params *p = ae_model_params(m);
  CHECK(ae_model_ndofs(m) == 3 && ae_model_dof(m, 2)->kind == AE_DOF_SWAY, "three dofs: x, theta, y");
  double speeds[3] = {0.5, 1.0, 1.5};
  ae_linear_sweep *sw = NULL;
  CHECK(ae_linear_sweep_run(m, speeds, 3, &sw, &err) == 0 && sw, "linear sweep of the 3-dof deck");
  if (!sw) goto done;
  CHECK(ae_linear_sweep_nmodes(sw) == 6, "six eigenvalues: three structural pairs");
  double f_ref[3] = {sqrt(p->k_x / p->m), sqrt(p->k_theta / p->J), sqrt(p->k_y / p->m)};
  const char *names[3] = {"heave", "pitch", "sway"};
  for (int d = 0; d < 3; d++) {
    double best = INFINITY;
    const char *label = "";
    for (size_t k = 0; k < 6; k++) {
      double complex l = ae_linear_sweep_eigenvalue(sw, 0, k);
      if (cimag(l) > 0 && fabs(cimag(l) - f_ref[d]) < fabs(best - f_ref[d]))
        best = cimag(l), label = ae_linear_sweep_mode_label(sw, k);
    }
    char what[160];
    snprintf(what, sizeof what, "U = 0.5 m/s: %s frequency = uncoupled sqrt(k/m) (1e-3)", names[d]);
    CHECK_CLOSE(best, f_ref[d], 1e-3, 0, what);
    snprintf(what, sizeof what, "that mode is labelled %s (label '%s')", names[d], label);
    CHECK(!strcmp(label, names[d]), what);
  }
  ae_linear_sweep_free(sw);
done:
  ae_model_free(m);
  ae_polar_free(polar);
  ae_scenario_free(s);
}

/* Full matrices give the same model as the per-dof keys, to round-off. */
static void test_full_matrices_match(void) {
  const char *common =
      "[geometry]\nchord = 0.3\nelastic_axis = 0.35\nb1 = 0.05\n[flow]\nU = 12\n"
      "[polar]\nmodel = linear\ncd0 = 0.05\ncm_alpha = 0.3\n[run]\nt_end = 1\n";
  char per_dof[1024], full[1024];
  snprintf(per_dof, sizeof per_dof,
           "[structure]\ndofs = heave, pitch, sway\nm = 6\nJ = 0.06\nx_cg = 0.03\nk_x = 947.482\n"
           "k_theta = 59.2176\nk_y = 600\nc_x = 0.75\nc_theta = 0.019\nc_y = 0.3\n%s", common);
  /* M = [[m, −m x_cg, 0], [−m x_cg, J, 0], [0, 0, m]] with m x_cg = 0.18. */
  snprintf(full, sizeof full,
           "[structure]\ndofs = heave, pitch, sway\nm = 6\n"
           "mass_matrix = 6, -0.18, 0, -0.18, 0.06, 0, 0, 0, 6\n"
           "damping_matrix = 0.75, 0, 0, 0, 0.019, 0, 0, 0, 0.3\n"
           "stiffness_matrix = 947.482, 0, 0, 0, 59.2176, 0, 0, 0, 600\n%s", common);
  /* m comes from the matrix: giving it as well would be refused; drop the line. */
  char *mline = strstr(full, "m = 6\n");
  memmove(mline, mline + 6, strlen(mline + 6) + 1);
  built a = build(per_dof, NULL, 0), b = build(full, NULL, 0);
  size_t n = ae_model_nstates(a.m);
  CHECK(n == ae_model_nstates(b.m) && n == 8, "same layout (6 structural + 2 diagnostic states)");
  double worst = 0;
  srand(7);
  for (int trial = 0; trial < 50; trial++) {
    double y[8], fa[8], fb[8];
    for (size_t i = 0; i < n; i++) y[i] = 0.1 * ((double)rand() / RAND_MAX - 0.5);
    ae_error err;
    ae_model_rhs(a.m, 0.3, y, fa, &err);
    ae_model_rhs(b.m, 0.3, y, fb, &err);
    for (size_t i = 0; i < n; i++)
      worst = fmax(worst, fabs(fa[i] - fb[i]) / fmax(fabs(fa[i]), 1e-300));
  }
  CHECK_CLOSE(worst, 0, 0, 1e-14, "full matrices vs per-dof keys: max relative RHS difference");
  CHECK_CLOSE(ae_model_params(b.m)->x_cg, 0.03, 1e-15, 0, "x_cg read off the mass matrix");
  unbuild(&a);
  unbuild(&b);
}

/* A coupled stiffness matrix (off-diagonal terms the per-dof keys cannot give) at U = 0:
 * the undamped frequencies solve det(K − ω² M) = 0, a quadratic in ω² for two dofs. */
static void test_coupled_stiffness_eigen(void) {
  const double m = 3, J = 0.2, Sxt = -0.1, kx = 1200, kt = 90, kxt = 60;
  char text[1024];
  snprintf(text, sizeof text,
           "[structure]\nmass_matrix = %g, %g, %g, %g\nstiffness_matrix = %g, %g, %g, %g\n"
           "[geometry]\nchord = 0.3\n[flow]\nU = 0\n[polar]\nmodel = linear\n[run]\nt_end = 1\n",
           m, Sxt, Sxt, J, kx, kxt, kxt, kt);
  built b = build(text, NULL, 0);
  ae_linear_point *pt = malloc(sizeof *pt);
  ae_error err;
  CHECK(ae_linear_at_speed(b.m, 0, NULL, pt, &err) == 0, "linear analysis at U = 0");
  /* (mJ − S²) ω⁴ − (m kt + J kx − 2 S kxt) ω² + (kx kt − kxt²) = 0 */
  double A = m * J - Sxt * Sxt, B = -(m * kt + J * kx - 2 * Sxt * kxt), C = kx * kt - kxt * kxt;
  double disc = sqrt(B * B - 4 * A * C);
  double w2[2] = {(-B - disc) / (2 * A), (-B + disc) / (2 * A)};
  for (int i = 0; i < 2; i++) {
    double best = INFINITY;
    for (size_t k = 0; k < pt->n; k++)
      if (fabs(cimag(pt->lambda[k]) - sqrt(w2[i])) < fabs(best - sqrt(w2[i])))
        best = cimag(pt->lambda[k]);
    char what[128];
    snprintf(what, sizeof what, "coupled K: frequency %d from det(K - w^2 M) = 0", i + 1);
    CHECK_CLOSE(best, sqrt(w2[i]), 1e-7, 0, what);
  }
  free(pt);
  unbuild(&b);
}

/* Bad input: parse must fail naming the key and saying what is wrong. */
static void refused(const char *structure, const char *key, const char *words) {
  /* A missing key has no line of its own: the message names it and its section. */
  int missing = strstr(words, "missing") != NULL;
  char text[1024];
  snprintf(text, sizeof text,
           "[structure]\n%s\n[geometry]\nchord = 0.3\n[flow]\nU = 1\n[polar]\nmodel = linear\n"
           "[run]\nt_end = 1\n", structure);
  ae_scenario *s = NULL;
  ae_error err;
  ae_error_clear(&err);
  int rc = ae_scenario_parse("bad.ini", text, ".", NULL, 0, &s, &err);
  char what[2048];
  snprintf(what, sizeof what, "refused, key %s, '%s' (got: %s: %s)", key, words, err.key, err.msg);
  const char *dot = strchr(key, '.');
  int key_ok = missing ? !strcmp(err.key, dot + 1) && strstr(err.msg, "[structure]")
                       : !strcmp(err.key, key) && err.line > 0;
  CHECK(rc == AE_ERR_INPUT && key_ok && strstr(err.msg, words), what);
  ae_scenario_free(s);
}

static void test_refusals(void) {
  refused("mass_matrix = 3, 0.1, 0.2, 0.2\nk_x = 1\nk_theta = 1", "structure.mass_matrix",
          "not symmetric");
  refused("mass_matrix = 1, 2, 2, 1\nk_x = 1\nk_theta = 1", "structure.mass_matrix",
          "not positive definite");
  refused("mass_matrix = 1, 0, 0\nk_x = 1\nk_theta = 1", "structure.mass_matrix",
          "expected 4");
  refused("m = 2\nJ = 0.1\nk_x = 1\nk_theta = 1\nstiffness_matrix = 1, 2, 3, 1", "structure.stiffness_matrix",
          "not symmetric");
  refused("m = 2\nmass_matrix = 2, 0, 0, 0.1\nk_x = 1\nk_theta = 1", "structure.m",
          "mass_matrix gives this part");
  refused("m = 2\nJ = 0.1\nk_x = 1\nk_theta = 1\nk_y = 5", "structure.k_y", "sway does not move");
  refused("dofs = heave, sway\nm = 2\nk_x = 1", "structure.k_y", "missing required key");
  refused("dofs = heave, roll\nm = 2\nk_x = 1", "structure.dofs", "not a degree of freedom");
  refused("dofs = heave, heave\nm = 2\nk_x = 1", "structure.dofs", "listed twice");
  refused("mass_matrix = 2, 0, 0, nan\nk_x = 1\nk_theta = 1", "structure.mass_matrix",
          "not a finite number");
  refused("mass_matrix = 1, 0, 0, 1, 0, 0, 0, 0, 1, 5\nk_x = 1\nk_theta = 1",
          "structure.mass_matrix", "more than 9 values");
  /* The typical section has no sway stiffness to give. */
  ae_scenario *s = NULL;
  ae_error err;
  int rc = ae_scenario_parse("ts.ini", "[typical_section]\nmu = 100\na_h = -0.5\nr_alpha = 0.5\n"
                             "omega_bar = 0.2\nU_star = 1\n[structure]\ndofs = heave, pitch, sway\n"
                             "[run]\nt_end = 1\n", ".", NULL, 0, &s, &err);
  CHECK(rc == AE_ERR_INPUT && !strcmp(err.key, "structure.dofs") && strstr(err.msg, "sway"),
        "a typical section with sway is refused, naming structure.dofs");
  ae_scenario_free(s);
}

int main(void) {
  if (!mkdtemp(tmpdir)) return 1;
  test_sway_drag_damping();
  test_deck_three_dofs();
  test_full_matrices_match();
  test_coupled_stiffness_eigen();
  test_refusals();
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
  if (system(cmd)) printf("info could not remove %s\n", tmpdir);
  return check_done();
}
