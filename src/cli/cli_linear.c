/* aesim (program) — `aesim linear`: equilibrium, eigenvalues and critical speeds over a
 * speed range, the Theodorsen p-k prediction beside them, the dimensionless numbers of
 * seed 002, a table on stdout, an HDF5 file and a --json summary. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aesim/h5out.h"
#include "aesim/linear.h"
#include "aesim/model.h"
#include "aesim/scenario.h"
#include "aesim/theodorsen.h"
#include "cli.h"
#include "json.h"

static const char LINEAR_USAGE[] =
    "usage: aesim linear SCENARIO --speeds U0:U1:N [--set section.key=value ...]\n"
    "                    [-o OUT.h5] [--json] [--strouhal St]\n"
    "\n"
    "At N speeds from U0 to U1 (m/s; U* = U/(b omega_alpha) for a [typical_section]\n"
    "scenario): static equilibrium of the nonlinear model, the Jacobian of its RHS there,\n"
    "eigenvalues (LAPACKE dgeev), modes tracked by continuity, and every stability crossing\n"
    "(flutter, divergence, galloping, torsional galloping) located by Brent's method.\n"
    "For an analytic (thin-airfoil) polar the exact Theodorsen p-k flutter speed is printed\n"
    "beside the state-space result.\n"
    "\n"
    "  --speeds U0:U1:N   speed grid (required)\n"
    "  --set S.K=V        override a scenario key (repeatable)\n"
    "  -o, --output PATH  HDF5 file (default NAME_linear.h5)\n"
    "  --json             JSON summary on stdout instead of the table\n"
    "  --strouhal St      Strouhal number: report the vortex lock-in speeds f*D/St\n"
    "\n"
    "exit codes: 0 ok, 1 usage, 2 bad input, 3 numerical failure, 4 I/O failure\n";

typedef struct linear_args {
  cli_common c;
  double U0, U1, strouhal;
  long n;
  int have_speeds;
} linear_args;

static int linear_option(void *ctx, const char *opt, const char *val) {
  linear_args *a = ctx;
  int speeds = !strcmp(opt, "--speeds"), strouhal = !strcmp(opt, "--strouhal");
  if (!speeds && !strouhal) return CLI_OPT_UNKNOWN;
  if (!val) return cli_option_error("linear", "option '%s' needs a value", opt);
  if (speeds) {
    if (cli_parse_range(val, &a->U0, &a->U1, &a->n) || a->U0 < 0 || a->U1 < a->U0 ||
        (a->n > 1 && a->U1 == a->U0))
      return cli_option_error("linear", "--speeds '%s': expected U0:U1:N with 0 <= U0 < U1, N >= 2", val);
    a->have_speeds = 1;
  } else {
    char *end;
    a->strouhal = strtod(val, &end);
    if (*end || !(a->strouhal > 0))
      return cli_option_error("linear", "--strouhal '%s': expected a positive number", val);
  }
  return CLI_OPT_VALUE;
}

static int parse_args(int argc, char **argv, linear_args *a) {
  cli_spec spec = {.cmd = "linear", .usage = LINEAR_USAGE, .option = linear_option, .ctx = a};
  int rc = cli_parse_args(argc, argv, &spec, &a->c);
  if (!rc && !a->have_speeds) return cli_usage_error("linear", "--speeds U0:U1:N is required");
  return rc;
}

/* Seed 002's dimensionless numbers, with B the chord and f the uncoupled natural frequencies. */
typedef struct dimensionless {
  double f_x, f_theta;         /* Hz */
  double mass_parameter;       /* Mρ = ρB²/(2m), seed 002 eq. 9 */
  double mass_parameter_theta; /* Mρ_ε = ρB⁴/(2J), seed 002 eq. 24 */
  double scruton_x, scruton_theta; /* Sc = 2mδ/(ρB²), δ = 2πζ the log decrement (eq. 78ff) */
  double lockin_x, lockin_theta;   /* f B / St, m/s (0 when no St) */
  double K_L0, K_M0, C_D0;         /* polar slopes at the mean incidence, C_M about the EA */
  double U_divergence_formula;     /* sqrt(k_θ/(a c K_M0)), seed 000 slide 31; inf if K_M0 <= 0 */
} dimensionless;

static void compute_dimensionless(const ae_params *p, const ae_polar *polar, double St,
                                  dimensionless *d) {
  double B = p->chord;
  d->f_x = sqrt(p->k_x / p->m) / (2 * M_PI);
  d->f_theta = sqrt(p->k_theta / p->J) / (2 * M_PI);
  d->mass_parameter = p->rho * B * B / (2 * p->m);
  d->mass_parameter_theta = p->rho * pow(B, 4) / (2 * p->J);
  double zx = p->k_x > 0 ? p->c_x / (2 * sqrt(p->k_x * p->m)) : 0;
  double zt = p->k_theta > 0 ? p->c_theta / (2 * sqrt(p->k_theta * p->J)) : 0;
  d->scruton_x = 2 * p->m * (2 * M_PI * zx) / (p->rho * B * B);
  d->scruton_theta = 2 * p->J * (2 * M_PI * zt) / (p->rho * pow(B, 4));
  d->lockin_x = St > 0 ? d->f_x * B / St : 0;
  d->lockin_theta = St > 0 ? d->f_theta * B / St : 0;
  ae_coeffs c;
  ae_error e;
  d->K_L0 = d->K_M0 = d->C_D0 = NAN;
  d->U_divergence_formula = INFINITY;
  if (ae_polar_eval(polar, p->alpha0, &c, &e) == 0) {
    double e_c = p->elastic_axis - p->moment_reference;
    d->K_L0 = c.dcl;
    d->C_D0 = c.cd;
    d->K_M0 = c.dcm + e_c * (c.dcl + c.cd); /* DESIGN.md: the slope moved to the EA at α = 0 */
    double a = 0.5 * p->rho * p->area;
    if (d->K_M0 > 0) d->U_divergence_formula = sqrt(p->k_theta / (a * p->chord * d->K_M0));
  }
}

/* The exact-Theodorsen p-k flutter speed for a section with an analytic polar (the theory
 * is thin-airfoil: only meaningful for C_L = 2πα-like polars). */
static int pk_prediction(const ae_params *p, double U0, double U1, double *U_pk, double *w_ratio,
                         ae_error *err) {
  double b = 0.5 * p->chord, wa = sqrt(p->k_theta / p->J);
  ae_typical_section ts = {
      .mu = p->m / (M_PI * p->rho * b * b),
      .a_h = 2 * p->elastic_axis - 1,
      .x_alpha = p->x_cg / b,
      .r_alpha = sqrt(p->J / (p->m * b * b)),
      .omega_bar = sqrt(p->k_x / p->m) / wa,
      .zeta_h = p->k_x > 0 ? p->c_x / (2 * sqrt(p->k_x * p->m)) : 0,
      .zeta_alpha = p->c_theta / (2 * sqrt(p->k_theta * p->J)),
  };
  double Us;
  int rc = ae_pk_flutter(&ts, fmax(U0 / (b * wa), 1e-6), U1 / (b * wa), &Us, w_ratio, err);
  if (!rc) *U_pk = Us * b * wa;
  return rc;
}

static int write_h5(const char *path, const ae_scenario *s, const ae_linear_sweep *sw,
                    const dimensionless *d, double U_pk, ae_error *err) {
  const ae_params *p = ae_scenario_params(s);
  size_t N = ae_linear_sweep_nspeeds(sw), n = ae_linear_sweep_nmodes(sw), K = ae_linear_sweep_ncritical(sw);
  ae_h5 *h = NULL;
  int rc = ae_h5_create(path, &h, err);
  if (rc) return rc;
  double *buf = calloc(6 * N * n + 8 * N + 8 * K + 8, sizeof *buf);
  int64_t *ibuf = calloc(N + K + 1, sizeof *ibuf);
  const char **names = calloc(n + K + 1, sizeof *names);
  if (!buf || !ibuf || !names) {
    rc = ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
    goto done;
  }
  double *re = buf, *im = re + N * n, *fhz = im + N * n, *zeta = fhz + N * n;
  double *amp = zeta + N * n, *ph = amp + N * n, *spd = ph + N * n, *spd_m = spd + N, *th = spd_m + N;
  for (size_t i = 0; i < N; i++) {
    spd_m[i] = ae_linear_sweep_speed(sw, i);
    spd[i] = spd_m[i] / p->speed_unit;
    th[i] = ae_linear_sweep_equilibrium_theta(sw, i);
    ibuf[i] = ae_linear_sweep_equilibrium_found(sw, i);
    for (size_t k = 0; k < n; k++) {
      double complex l = ae_linear_sweep_eigenvalue(sw, i, k), x, t;
      ae_linear_sweep_shape(sw, i, k, &x, &t);
      re[i * n + k] = creal(l);
      im[i * n + k] = cimag(l);
      fhz[i * n + k] = fabs(cimag(l)) / (2 * M_PI);
      zeta[i * n + k] = cabs(l) > 0 ? -creal(l) / cabs(l) : NAN;
      amp[i * n + k] = cabs(t) > 0 ? cabs(x) / (cabs(t) * 0.5 * p->chord) : NAN;
      ph[i * n + k] = cabs(t) > 0 && cabs(x) > 0 ? carg(x / t) * 180 / M_PI : NAN;
    }
  }
  const char *su = ae_params_speed_units(p);
  size_t dims[2] = {N, n};
  rc = ae_h5_attr_string(h, "/", "kind", "linear", err);
  if (!rc) rc = ae_h5_attr_string(h, "/", "scenario_name", ae_scenario_name(s), err);
  if (!rc) rc = ae_h5_attr_string(h, "/", "scenario_path", ae_scenario_path(s), err);
  if (!rc) rc = ae_h5_attr_string(h, "/", "scenario", ae_scenario_text(s), err);
  if (!rc) rc = ae_h5_attr_string(h, "/", "speed_units", su, err);
  if (!rc) rc = ae_h5_attr_int(h, "/", "nondimensional", p->nondimensional, err);
  if (!rc) rc = ae_h5_group(h, "/linear", err);
  if (!rc) rc = ae_h5_write_doubles(h, "/linear/speed", 1, dims, spd, su, "wind speed in the scenario's units", err);
  if (!rc) rc = ae_h5_write_doubles(h, "/linear/speed_mps", 1, dims, spd_m, "m/s", "wind speed", err);
  if (!rc) rc = ae_h5_write_ints(h, "/linear/equilibrium_found", N, ibuf, "1 where a static equilibrium was found", err);
  if (!rc) rc = ae_h5_write_doubles(h, "/linear/equilibrium_theta", 1, dims, th, "rad", "pitch at the equilibrium", err);
  if (!rc) rc = ae_h5_write_doubles(h, "/linear/eigenvalue_re", 2, dims, re, "rad/s", "Re lambda of tracked mode k (column)", err);
  if (!rc) rc = ae_h5_write_doubles(h, "/linear/eigenvalue_im", 2, dims, im, "rad/s", "Im lambda of tracked mode k", err);
  if (!rc) rc = ae_h5_write_doubles(h, "/linear/frequency_hz", 2, dims, fhz, "Hz", "|Im lambda|/(2 pi)", err);
  if (!rc) rc = ae_h5_write_doubles(h, "/linear/damping_ratio", 2, dims, zeta, "-", "-Re lambda/|lambda|", err);
  if (!rc) rc = ae_h5_write_doubles(h, "/linear/amplitude_ratio", 2, dims, amp, "-", "|x|/(b|theta|) of the mode shape", err);
  if (!rc) rc = ae_h5_write_doubles(h, "/linear/phase_deg", 2, dims, ph, "deg", "phase of x relative to theta", err);
  for (size_t k = 0; k < n; k++) names[k] = ae_linear_sweep_mode_label(sw, k);
  if (!rc) rc = ae_h5_write_strings(h, "/linear/mode_label", n, names, "label of each tracked mode at the first speed", err);
  if (!rc) rc = ae_h5_group(h, "/linear/critical", err);
  if (!rc && K > 0) {
    double *cs = buf, *cm = cs + K, *cf = cm + K, *cp = cf + K, *ca = cp + K, *chf = ca + K;
    for (size_t k = 0; k < K; k++) {
      const ae_critical *c = ae_linear_sweep_critical(sw, k);
      names[k] = ae_critical_type_name(c->type);
      cm[k] = c->U;
      cs[k] = c->U / p->speed_unit;
      cf[k] = c->frequency_hz;
      cp[k] = c->phase_deg;
      ca[k] = c->amplitude_ratio;
      chf[k] = c->heave_fraction;
      ibuf[k] = (int64_t)c->mode;
    }
    size_t dk[1] = {K};
    rc = ae_h5_write_strings(h, "/linear/critical/type", K, names, "flutter, divergence, galloping, torsional_galloping, polar_range_limit", err);
    if (!rc) rc = ae_h5_write_doubles(h, "/linear/critical/speed", 1, dk, cs, su, "critical speed", err);
    if (!rc) rc = ae_h5_write_doubles(h, "/linear/critical/speed_mps", 1, dk, cm, "m/s", "critical speed", err);
    if (!rc) rc = ae_h5_write_doubles(h, "/linear/critical/frequency_hz", 1, dk, cf, "Hz", "frequency of the critical mode", err);
    if (!rc) rc = ae_h5_write_doubles(h, "/linear/critical/phase_deg", 1, dk, cp, "deg", "phase of x relative to theta", err);
    if (!rc) rc = ae_h5_write_doubles(h, "/linear/critical/amplitude_ratio", 1, dk, ca, "-", "|x|/(b|theta|)", err);
    if (!rc) rc = ae_h5_write_doubles(h, "/linear/critical/heave_fraction", 1, dk, chf, "-", "m|x|^2/(m|x|^2 + J|theta|^2)", err);
    if (!rc) rc = ae_h5_write_ints(h, "/linear/critical/mode", K, ibuf, "tracked mode index", err);
    for (size_t k = 0; k < K; k++) {
      const ae_critical *c = ae_linear_sweep_critical(sw, k);
      ibuf[k] = c->fold;
      cs[k] = c->uncertainty / p->speed_unit;
    }
    if (!rc) rc = ae_h5_write_ints(h, "/linear/critical/fold", K, ibuf,
                                   "1: end of the equilibrium branch (imperfect divergence)", err);
    if (!rc) rc = ae_h5_write_doubles(h, "/linear/critical/uncertainty", 1, dk, cs, su,
                                      "half width of the final bracket in speed", err);
  }
  if (!rc) rc = ae_h5_attr_double(h, "/linear", "pk_flutter_speed_mps", U_pk, err);
  if (!rc) rc = ae_h5_attr_double(h, "/linear", "mass_parameter", d->mass_parameter, err);
  if (!rc) rc = ae_h5_attr_double(h, "/linear", "scruton_x", d->scruton_x, err);
  if (!rc) rc = ae_h5_attr_double(h, "/linear", "scruton_theta", d->scruton_theta, err);
  if (!rc) rc = ae_h5_attr_double(h, "/linear", "f_x_hz", d->f_x, err);
  if (!rc) rc = ae_h5_attr_double(h, "/linear", "f_theta_hz", d->f_theta, err);
  if (!rc) rc = ae_h5_attr_double(h, "/linear", "divergence_formula_mps", d->U_divergence_formula, err);
done:
  free(buf);
  free(ibuf);
  free(names);
  if (rc) {
    ae_h5_abandon(h);
    return rc;
  }
  return ae_h5_close(h, AE_H5_COMPLETE, NULL, err);
}

static void print_table(const ae_scenario *s, const ae_linear_sweep *sw) {
  const ae_params *p = ae_scenario_params(s);
  size_t N = ae_linear_sweep_nspeeds(sw), n = ae_linear_sweep_nmodes(sw);
  printf("%s: %zu tracked modes (frequency Hz / damping ratio), speeds in %s\n", ae_scenario_name(s),
         n, p->nondimensional ? "U* = U/(b omega_alpha)" : "m/s");
  printf("%10s", "U");
  for (size_t k = 0; k < n; k++) {
    if (cimag(ae_linear_sweep_eigenvalue(sw, 0, k)) < 0) continue;
    printf("  %-20.20s", ae_linear_sweep_mode_label(sw, k));
  }
  printf("\n");
  for (size_t i = 0; i < N; i++) {
    printf("%10.5g", ae_linear_sweep_speed(sw, i) / p->speed_unit);
    if (!ae_linear_sweep_equilibrium_found(sw, i)) {
      printf("  no static equilibrium (past divergence?)\n");
      continue;
    }
    for (size_t k = 0; k < n; k++) {
      if (cimag(ae_linear_sweep_eigenvalue(sw, 0, k)) < 0) continue;
      double complex l = ae_linear_sweep_eigenvalue(sw, i, k);
      printf("  %9.4f %+9.5f ", fabs(cimag(l)) / (2 * M_PI), cabs(l) > 0 ? -creal(l) / cabs(l) : 0);
    }
    printf("\n");
  }
}

static void print_critical(const ae_scenario *s, const ae_linear_sweep *sw, const dimensionless *d,
                           double U_pk, double w_pk, int have_pk) {
  const ae_params *p = ae_scenario_params(s);
  size_t K = ae_linear_sweep_ncritical(sw);
  printf("\ncritical speeds (root-found):\n");
  if (!K) printf("  none in the speed range\n");
  for (size_t k = 0; k < K; k++) {
    const ae_critical *c = ae_linear_sweep_critical(sw, k);
    printf("  %-20s U = %.10g %s", ae_critical_type_name(c->type), c->U / p->speed_unit,
           p->nondimensional ? "(U*)" : "m/s");
    if (p->nondimensional) printf(" = %.6g m/s", c->U);
    if (c->type != AE_CRIT_DIVERGENCE && c->type != AE_CRIT_POLAR_LIMIT)
      printf(", f = %.6g Hz, |x|/(b|theta|) = %.4g, phase(x - theta) = %.2f deg, heave fraction %.3f",
             c->frequency_hz, c->amplitude_ratio, c->phase_deg, c->heave_fraction);
    if (c->type == AE_CRIT_POLAR_LIMIT)
      printf(" (the equilibrium's angle of attack reaches the end of the polar table: the model "
             "is undefined beyond; +- %.2g)", c->uncertainty / p->speed_unit);
    else if (c->fold)
      printf(" (end of the equilibrium branch: the equilibrium jumps or disappears beyond; +- %.2g)",
             c->uncertainty / p->speed_unit);
    printf("%s\n", c->direction < 0 ? " (restabilises)" : "");
  }
  if (isfinite(d->U_divergence_formula))
    printf("  pitch divergence formula sqrt(k_theta/(a c K_M0)) = %.6g m/s (K_M0 = %.5g /rad)\n",
           d->U_divergence_formula, d->K_M0);
  if (have_pk)
    printf("  Theodorsen p-k (exact C(k), thin airfoil): flutter U = %.8g %s, omega/omega_theta = %.6f\n",
           U_pk / p->speed_unit, p->nondimensional ? "(U*)" : "m/s", w_pk);
  int heave = ae_params_dof_moving(p, AE_DOF_HEAVE), pitch = ae_params_dof_moving(p, AE_DOF_PITCH);
  printf("\ndimensionless numbers (B = chord = %g m):", p->chord);
  if (heave)
    printf(" f_x = %.5g Hz, M_rho = rho B^2/(2m) = %.5g, Scruton Sc_x = %.5g;", d->f_x,
           d->mass_parameter, d->scruton_x);
  if (pitch)
    printf(" f_theta = %.5g Hz, M_rho_theta = rho B^4/(2J) = %.5g, Sc_theta = %.5g", d->f_theta,
           d->mass_parameter_theta, d->scruton_theta);
  printf("\n");
  for (size_t k = 0; k < K; k++) {
    const ae_critical *c = ae_linear_sweep_critical(sw, k);
    if (c->frequency_hz > 0)
      printf("  reduced velocity at %s: U/(f B) = %.5g\n", ae_critical_type_name(c->type),
             c->U / (c->frequency_hz * p->chord));
  }
  if (d->lockin_x > 0 || d->lockin_theta > 0) {
    printf("  vortex lock-in speeds f B/St:");
    if (heave) printf(" heave %.5g m/s", d->lockin_x);
    if (pitch) printf(" pitch %.5g m/s", d->lockin_theta);
    printf("\n");
  }
}

static void print_json(const ae_scenario *s, const ae_linear_sweep *sw, const dimensionless *d,
                       double U_pk, double w_pk, int have_pk, const char *out) {
  const ae_params *p = ae_scenario_params(s);
  json_writer w = {.f = stdout};
  json_begin_object(&w, NULL);
  json_string(&w, "scenario", ae_scenario_name(s));
  json_string(&w, "speed_units", ae_params_speed_units(p));
  json_begin_array(&w, "critical");
  for (size_t k = 0; k < ae_linear_sweep_ncritical(sw); k++) {
    const ae_critical *c = ae_linear_sweep_critical(sw, k);
    json_begin_object(&w, NULL);
    json_string(&w, "type", ae_critical_type_name(c->type));
    json_number(&w, "speed", c->U);
    if (p->nondimensional) json_number(&w, "speed_reduced", c->U / p->speed_unit);
    json_number(&w, "frequency_hz", c->frequency_hz);
    if (p->nondimensional)
      json_number(&w, "omega_ratio", 2 * M_PI * c->frequency_hz / sqrt(p->k_theta / p->J));
    json_number(&w, "phase_deg", c->phase_deg);
    json_number(&w, "amplitude_ratio", c->amplitude_ratio);
    json_number(&w, "heave_fraction", c->heave_fraction);
    json_int(&w, "mode", (long)c->mode);
    json_bool(&w, "destabilising", c->direction > 0);
    json_bool(&w, "fold", c->fold);
    json_number(&w, "uncertainty", c->uncertainty / p->speed_unit);
    json_end_object(&w);
  }
  json_end_array(&w);
  if (have_pk) {
    json_begin_object(&w, "theodorsen_pk");
    json_number(&w, "flutter_speed", U_pk);
    if (p->nondimensional) json_number(&w, "flutter_speed_reduced", U_pk / p->speed_unit);
    json_number(&w, "omega_ratio", w_pk);
    json_end_object(&w);
  }
  json_begin_object(&w, "dimensionless");
  json_number(&w, "f_x_hz", d->f_x);
  json_number(&w, "f_theta_hz", d->f_theta);
  json_number(&w, "mass_parameter", d->mass_parameter);
  json_number(&w, "mass_parameter_theta", d->mass_parameter_theta);
  json_number(&w, "scruton_x", d->scruton_x);
  json_number(&w, "scruton_theta", d->scruton_theta);
  json_number(&w, "divergence_formula_speed", d->U_divergence_formula);
  if (d->lockin_x > 0) {
    json_number(&w, "lockin_speed_x", d->lockin_x);
    json_number(&w, "lockin_speed_theta", d->lockin_theta);
  }
  json_end_object(&w);
  json_int(&w, "speeds", (long)ae_linear_sweep_nspeeds(sw));
  json_string(&w, "output", out);
  json_end_object(&w);
}

int cli_linear(int argc, char **argv) {
  linear_args a = {0};
  int rc = parse_args(argc, argv, &a);
  if (rc) {
    free(a.c.sets);
    return rc < 0 ? EXIT_OK : rc;
  }
  ae_error err;
  ae_error_clear(&err);
  ae_scenario *s = NULL;
  ae_polar *polar = NULL;
  ae_model *m = NULL;
  ae_linear_sweep *sw = NULL;
  double *speeds = NULL;
  int status = ae_scenario_load(a.c.scenario, a.c.sets, a.c.n_sets, &s, &err);
  if (!status) status = ae_scenario_make_polar(s, &polar, &err);
  if (!status) status = ae_model_create(ae_scenario_params(s), polar, &m, &err);
  if (status) goto done;
  const ae_params *p = ae_scenario_params(s);
  speeds = malloc((size_t)a.n * sizeof *speeds);
  if (!speeds) {
    status = ae_error_set(&err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
    goto done;
  }
  for (long i = 0; i < a.n; i++)
    speeds[i] = p->speed_unit * cli_range_value(a.U0, a.U1, a.n, i);
  status = ae_linear_sweep_run(m, speeds, (size_t)a.n, &sw, &err);
  if (status) goto done;
  dimensionless d;
  compute_dimensionless(p, polar, a.strouhal, &d);
  double U_pk = NAN, w_pk = NAN;
  int have_pk = 0;
  if (p->polar_model == AE_POLAR_LINEAR &&
      p->moving_dofs == (AE_DOF_BIT(AE_DOF_HEAVE) | AE_DOF_BIT(AE_DOF_PITCH)) && p->k_x > 0) {
    ae_error pe;
    have_pk = pk_prediction(p, speeds[0], speeds[a.n - 1], &U_pk, &w_pk, &pe) == 0;
  }
  char out[1100];
  if (a.c.output) snprintf(out, sizeof out, "%s", a.c.output);
  else cli_default_output(a.c.scenario, "linear", out, sizeof out);
  status = write_h5(out, s, sw, &d, U_pk, &err);
  if (status) goto done;
  if (a.c.json) print_json(s, sw, &d, U_pk, w_pk, have_pk, out);
  else {
    print_table(s, sw);
    print_critical(s, sw, &d, U_pk, w_pk, have_pk);
    printf("-> %s\n", out);
  }
done:
  if (status) cli_report("linear", &err);
  ae_linear_sweep_free(sw);
  ae_model_free(m);
  ae_polar_free(polar);
  ae_scenario_free(s);
  free(speeds);
  free(a.c.sets);
  return cli_exit_code(status);
}
