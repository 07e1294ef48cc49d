/* The linear random response (src/random.c) against closed forms and against nonlinear runs.
 *
 * Convention (random.h): unit-intensity white noise, E[n(t)n(t+τ)] = δ(τ). A force with
 * two-sided spectral density S₀ per rad/s, E[f(t)f(t+τ)] = 2πS₀ δ(τ), is f = √(2πS₀) n.
 *  - a single-dof oscillator m ẍ + c ẋ + k x = f under white noise: σ_x² = π S₀ /(k c)
 *    = π S₀/(2 ζ ω³ m²) and σ_ẋ² = π S₀/(m c) (Crandall & Mark, "Random Vibration in
 *    Mechanical Systems", 1963, eq. 2.72; Newland 3rd ed. §7.4), Lyapunov within 1e-10, the
 *    frequency-domain integral within 1e-6, a 2000 s seeded Euler–Maruyama run within its
 *    own 3-sigma interval; a non-symmetric 6-state system against the
 *    residual of the Lyapunov equation and the frequency integral;
 *  - the Dryden filters: output PSD |H|²/π = Φ(ω/U)/U (gust.h's spectrum) within 1e-10 at 20
 *    frequencies, the filter's Lyapunov variance = σ² within 1e-12; the von Kármán
 *    approximations' largest PSD deviation over LΩ in [0.01, 100] and variance (stated);
 *  - a wing section (quasi-steady, thin airfoil) in small vertical Dryden turbulence: the
 *    frequency integral and Lyapunov within 1e-6 for every output; the rms of x and θ of a
 *    nonlinear run within 3 % or 3 standard errors (the stated interval) of the prediction;
 *    up-crossings of μ + σ and μ + 2σ within 3 standard errors of Rice's rates. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "aesim/gust.h"
#include "aesim/random.h"
#include "aesim/run.h"
#include "aesim/stats.h"
#include "check.h"
#include "fixture.h"

static void sdof(void) {
  double m = 2.0, k = 800.0, zeta = 0.02, S0 = 3.5;
  double w = sqrt(k / m), c = 2 * zeta * w * m;
  double A[4] = {0, 1, -k / m, -c / m}, B[2] = {0, sqrt(2 * M_PI * S0) / m};
  double Q[4] = {B[0] * B[0], B[0] * B[1], B[1] * B[0], B[1] * B[1]}, X[4];
  ae_error err;
  CHECK(ae_lyapunov(A, Q, 2, X, &err) == 0, "SDOF: Lyapunov solved");
  double want = M_PI * S0 / (2 * zeta * pow(w, 3) * m * m);
  CHECK_CLOSE(X[0], want, 1e-10, 0, "SDOF: var x = pi S0/(2 zeta w^3 m^2)");
  CHECK_CLOSE(X[3], M_PI * S0 / (m * c), 1e-10, 0, "SDOF: var xdot = pi S0/(m c)");
  CHECK_CLOSE(X[1], 0, 0, 1e-12 * sqrt(X[0] * X[3]), "SDOF: cov(x, xdot) = 0");
  double C[4] = {1, 0, 0, 1}, var[2];
  CHECK(ae_random_frequency_variances(A, B, 1, C, 2, 2, var, &err) == 0, "SDOF: frequency integral");
  CHECK_CLOSE(var[0], X[0], 1e-6, 0, "SDOF: frequency-domain var x = Lyapunov");
  CHECK_CLOSE(var[1], X[3], 1e-6, 0, "SDOF: frequency-domain var xdot = Lyapunov");

  /* A long seeded time-domain run of the same oscillator, independent of the Lyapunov solve:
   * semi-implicit Euler–Maruyama (v += dt (−k x − c v)/m + √(2πS₀ dt)/m ξ, x += dt v) with
   * dt = 2e-4 s (ω dt = 0.004: the scheme's bias of the variances is O(ω dt), well inside
   * the statistical interval), 2000 s sampled every 5 steps into the run statistics; the
   * variances within their own 3-sigma intervals (var se = 2 σ se(σ), about ±9 % here). */
  {
    double dt = 2e-4, xs = 0, vs = 0, amp = sqrt(2 * M_PI * S0 * dt) / m;
    ae_stats_config sc = {.dt = 5 * dt, .burn_in = 5.0, .segment = 8192};
    static const ae_channel ch2[2] = {{"x", "m", ""}, {"xdot", "m/s", ""}};
    ae_stats *st;
    ae_stats_create(&sc, ch2, 2, &st, &err);
    uint64_t state = 2024;
    long nsteps = (long)(2005.0 / dt);
    for (long step = 0; step <= nsteps; step++) {
      if (step % 5 == 0) {
        double row[2] = {xs, vs};
        ae_stats_add(st, (double)(step / 5) * sc.dt, row, &err);
      }
      /* standard normal from splitmix64 + Box–Muller */
      uint64_t z1 = (state += 0x9e3779b97f4a7c15ULL), z2 = (state += 0x9e3779b97f4a7c15ULL);
      z1 = (z1 ^ (z1 >> 30)) * 0xbf58476d1ce4e5b9ULL; z1 = (z1 ^ (z1 >> 27)) * 0x94d049bb133111ebULL; z1 ^= z1 >> 31;
      z2 = (z2 ^ (z2 >> 30)) * 0xbf58476d1ce4e5b9ULL; z2 = (z2 ^ (z2 >> 27)) * 0x94d049bb133111ebULL; z2 ^= z2 >> 31;
      double u1 = ((double)(z1 >> 11) + 0.5) * 0x1.0p-53, u2 = (double)(z2 >> 11) * 0x1.0p-53;
      double xi = sqrt(-2 * log(u1)) * cos(2 * M_PI * u2);
      vs += dt * (-k * xs - c * vs) / m + amp * xi;
      xs += dt * vs;
    }
    ae_stats_finish(st, &err);
    const ae_stats_summary *rx = ae_stats_result(st, 0), *rv = ae_stats_result(st, 1);
    printf("info SDOF time domain: var x %.6g +- %.2g (se), var xdot %.6g +- %.2g\n",
           rx->std * rx->std, 2 * rx->std * rx->std_se, rv->std * rv->std, 2 * rv->std * rv->std_se);
    CHECK_CLOSE(rx->std * rx->std, X[0], 0, 3 * 2 * rx->std * rx->std_se,
                "SDOF: time-domain var x of a 2000 s seeded run = Lyapunov (3 se)");
    CHECK_CLOSE(rv->std * rv->std, X[3], 0, 3 * 2 * rv->std * rv->std_se,
                "SDOF: time-domain var xdot = Lyapunov (3 se)");
    ae_stats_free(st);
  }

  /* A stable non-normal 6×6 with two inputs: the residual ‖AX + XAᵀ + Q‖ and the integral. */
  enum { N = 6 };
  double A6[N * N], B6[N * 2], Q6[N * N], X6[N * N];
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++)
      A6[i * N + j] = i == j ? -0.2 - 0.3 * i : (j == i + 1 ? 2.0 + i : (j == i - 1 ? -1.0 - i : 0.1 * (i - j)));
  /* a negative definite symmetric part (the diagonal) and a skew rest: stable, not normal */
  for (int i = 0; i < N * 2; i++) B6[i] = 0.2 + 0.1 * i * (i % 3 ? 1 : -1);
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) Q6[i * N + j] = B6[i * 2] * B6[j * 2] + B6[i * 2 + 1] * B6[j * 2 + 1];
  CHECK(ae_lyapunov(A6, Q6, N, X6, &err) == 0, "6x6: Lyapunov solved");
  double res = 0, scale = 0;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double s = Q6[i * N + j];
      for (int k2 = 0; k2 < N; k2++) s += A6[i * N + k2] * X6[k2 * N + j] + X6[i * N + k2] * A6[j * N + k2];
      res = fmax(res, fabs(s));
      scale = fmax(scale, fabs(Q6[i * N + j]));
    }
  CHECK_CLOSE(res, 0, 0, 1e-13 * scale, "6x6: residual of A X + X A^T + Q");
  double C6[N * N], var6[N];
  for (int i = 0; i < N * N; i++) C6[i] = i % (N + 1) == 0;
  ae_random_frequency_variances(A6, B6, 2, C6, N, N, var6, &err);
  double worst = 0;
  for (int i = 0; i < N; i++) worst = fmax(worst, fabs(var6[i] - X6[i * N + i]) / X6[i * N + i]);
  CHECK_CLOSE(worst, 0, 0, 1e-6, "6x6: frequency-domain variances = Lyapunov diagonal (max rel.)");
  double Au[4] = {0.3, 1, -1, 0.1};
  CHECK(ae_lyapunov(Au, Q, 2, X, &err) == AE_ERR_NUMERIC && strstr(err.msg, "not stable"),
        "unstable A refused");
}

static void filters(void) {
  double U = 12.0, sigma = 1.7;
  for (int vertical = 0; vertical <= 1; vertical++) {
    double L = vertical ? 25.0 : 60.0;
    ae_shaping_filter f;
    ae_error err;
    ae_shaping_filter_make(AE_SPECTRUM_DRYDEN, vertical, sigma, L, U, &f, &err);
    double worst = 0;
    for (int k = 0; k < 20; k++) {
      double om = U / L * pow(10.0, -2.0 + 4.0 * k / 19.0); /* LΩ from 0.01 to 100 */
      double want = ae_gust_spectrum_density(AE_SPECTRUM_DRYDEN, vertical, sigma, L, om / U) / U;
      worst = fmax(worst, fabs(ae_shaping_filter_psd(&f, om) - want) / want);
    }
    CHECK_CLOSE(worst, 0, 0, 1e-10, vertical ? "Dryden w filter PSD = Phi_w(omega/U)/U, 20 frequencies (max rel.)"
                                             : "Dryden u filter PSD = Phi_u(omega/U)/U, 20 frequencies (max rel.)");
    double Q[9] = {0}, X[9];
    for (size_t i = 0; i < f.n; i++)
      for (size_t j = 0; j < f.n; j++) Q[i * f.n + j] = f.B[i] * f.B[j];
    ae_lyapunov(f.A, Q, f.n, X, &err);
    double v = 0;
    for (size_t i = 0; i < f.n; i++)
      for (size_t j = 0; j < f.n; j++) v += f.C[i] * X[i * f.n + j] * f.C[j];
    CHECK_CLOSE(v, sigma * sigma, 1e-12, 0, vertical ? "Dryden w filter variance = sigma^2"
                                                      : "Dryden u filter variance = sigma^2");
    /* von Kármán: the rational approximation's deviation (reported, bounded). */
    ae_shaping_filter_make(AE_SPECTRUM_VON_KARMAN, vertical, sigma, L, U, &f, &err);
    worst = 0;
    double dev30 = 0, dev100 = 0;
    for (int k = 0; k <= 400; k++) { /* LΩ from 0.01 to 100 */
      double om = U / L * pow(10.0, -2.0 + 4.0 * k / 400.0);
      double want = ae_gust_spectrum_density(AE_SPECTRUM_VON_KARMAN, vertical, sigma, L, om / U) / U;
      double dev = fabs(ae_shaping_filter_psd(&f, om) - want) / want;
      if (k <= 300) worst = fmax(worst, dev); /* LΩ <= 10 */
      if (k == 370) dev30 = dev;
      if (k == 400) dev100 = dev;
    }
    for (size_t i = 0; i < f.n; i++)
      for (size_t j = 0; j < f.n; j++) Q[i * f.n + j] = f.B[i] * f.B[j];
    ae_lyapunov(f.A, Q, f.n, X, &err);
    v = 0;
    for (size_t i = 0; i < f.n; i++)
      for (size_t j = 0; j < f.n; j++) v += f.C[i] * X[i * f.n + j] * f.C[j];
    printf("info von Karman %s approximation: largest PSD deviation %.4f for L*Omega in "
           "[0.01, 10], %.3f at 30, %.3f at 100 (Omega^-2 against Omega^-5/3); variance %.6f "
           "sigma^2\n", vertical ? "w" : "u", worst, dev30, dev100, v / (sigma * sigma));
    CHECK(worst < (vertical ? 0.046 : 0.034) && fabs(v / (sigma * sigma) - 1) < 0.04,
          vertical ? "von Karman w approximation within its stated bounds (4.6 % PSD for "
                     "L*Omega <= 10, 4 % variance)"
                   : "von Karman u approximation within its stated bounds (3.4 % PSD for "
                     "L*Omega <= 10, 4 % variance)");
  }
}

/* A thin-airfoil section (quasi-steady) below flutter in small vertical Dryden turbulence. */
static const char *WING =
    "[structure]\nm = 6\nJ = 0.06\nx_cg = 0.03\nk_x = 947.482\nk_theta = 59.2176\n"
    "zeta_x = 0.02\nzeta_theta = 0.03\n[geometry]\nchord = 0.3\nelastic_axis = 0.35\n"
    "[flow]\nU = 10\n[polar]\nmodel = linear\n"
    "[gust]\ntype = turbulence\nsigma_w = 0.05\nlength_scale_w = 5\nf_max = 15\n"
    "harmonics = 2000\nseed = 7\n"
    "[solver]\nrtol = 1e-6\natol = 1e-10\n"
    "[run]\nt_end = 610\noutput_interval = 0.01\n"
    "[statistics]\nburn_in = 10\npsd_segment = 2048\n";

static void wing(void) {
  built b = build(WING, NULL, 0);
  ae_random_result *r;
  ae_error err;
  int rc = ae_random_predict(b.s, &r, &err);
  if (rc) {
    char buf[2048];
    ae_error_format(&err, buf, sizeof buf);
    printf("FAIL random predict: %s\n", buf);
    check_failures++;
    unbuild(&b);
    return;
  }
  printf("info wing: %zu model states + %zu filter states\n", r->n_model, r->n_filter);
  double worst = 0;
  for (size_t i = 0; i < r->n_out; i++) {
    const ae_random_output *o = &r->out[i];
    if (o->std > 0) worst = fmax(worst, fabs(o->std_freq * o->std_freq - o->std * o->std) / (o->std * o->std));
    printf("info %-10s mean %12.5g std %12.5g (freq %12.5g) std_rate %10.4g nu0 %8.4g Hz peak factor %.3f\n",
           o->name, o->mean, o->std, o->std_freq, o->std_rate, o->nu0, o->peak_factor);
  }
  CHECK_CLOSE(worst, 0, 0, 1e-6, "wing: frequency-domain variance = Lyapunov, every output (max rel.)");
  int iw = ae_random_output_index(r, "w_g");
  CHECK(iw >= 0, "w_g is an output");
  if (iw >= 0) CHECK_CLOSE(r->out[iw].std, 0.05, 1e-10, 0, "wing: predicted w_g std = sigma_w");
  int ix = ae_random_output_index(r, "x"), it = ae_random_output_index(r, "theta");
  const ae_random_output *ox = &r->out[ix], *ot = &r->out[it];
  /* Levels for the run's crossing counts: mean + 1σ and + 2σ of the prediction. */
  char lv[256];
  snprintf(lv, sizeof lv, "statistics.levels=x: %.10g, %.10g; theta: %.10g, %.10g", ox->mean + ox->std,
           ox->mean + 2 * ox->std, ot->mean + ot->std, ot->mean + 2 * ot->std);
  const char *sets[1] = {lv};
  built b2 = build(WING, sets, 1);
  ae_run_result *res = malloc(sizeof *res);
  char out[] = "/tmp/aesim_test_random_XXXXXX";
  int fd = mkstemp(out);
  if (fd >= 0) close(fd);
  rc = ae_run(b2.s, out, res, &err);
  CHECK(rc == 0 && res->have_stats, "wing: nonlinear run with statistics");
  if (!rc) {
    const ae_stats_summary *sx = &res->statistics[0], *st = &res->statistics[1];
    double tol_x = fmax(0.03 * ox->std, 3 * sx->std_se), tol_t = fmax(0.03 * ot->std, 3 * st->std_se);
    printf("info run: T = %g s, std x %.6g +- %.2g (se), std theta %.6g +- %.2g (se)\n",
           res->stats_record_length, sx->std, sx->std_se, st->std, st->std_se);
    CHECK_CLOSE(sx->std, ox->std, 0, tol_x, "wing: rms x of the run = Lyapunov (3 % or 3 se)");
    CHECK_CLOSE(st->std, ot->std, 0, tol_t, "wing: rms theta of the run = Lyapunov (3 % or 3 se)");
    CHECK_CLOSE(sx->mean, ox->mean, 0, 3 * sx->mean_se + 1e-12, "wing: mean x = equilibrium (3 se)");
    /* The generated turbulence: its rms against the realisation's band-limited target
     * sqrt(sum a_k^2/2) (ae_gust_band) and against sigma_w, within 3 standard errors. */
    int jw = -1;
    for (size_t k = 0; k < res->n_stats; k++)
      if (!strcmp(res->stats_name[k], "w_g")) jw = (int)k;
    ae_gust *g = NULL;
    double lo, hi, var_w, var_u;
    if (jw >= 0 && !ae_gust_create(ae_scenario_params(b2.s), &g, &err)) {
      ae_gust_band(g, &lo, &hi, &var_w, &var_u);
      const ae_stats_summary *sw = &res->statistics[jw];
      printf("info w_g: rms %.6g +- %.2g (se), band-limited target %.6g, sigma_w 0.05\n", sw->std,
             sw->std_se, sqrt(var_w));
      CHECK_CLOSE(sw->std, sqrt(var_w), 0, 3 * sw->std_se, "turbulence: rms w_g = band-limited target (3 se)");
      CHECK_CLOSE(sw->std, 0.05, 0, 3 * sw->std_se, "turbulence: rms w_g = sigma_w (3 se)");
    }
    CHECK(g != NULL, "gust built for its band");
    ae_gust_free(g);
    for (size_t k = 0; k < res->n_crossings; k++) {
      const ae_stats_crossing *c = &res->crossings[k];
      const ae_random_output *o = c->channel == 0 ? ox : ot;
      double want = ae_random_rice_rate(o, c->level), T = res->stats_record_length;
      double se = sqrt(want * T) / T; /* Poisson count at the predicted rate */
      char what[160];
      snprintf(what, sizeof what, "wing: up-crossings of %s = mean + %.0f sigma at Rice's rate (3 se)",
               c->channel == 0 ? "x" : "theta", (c->level - o->mean) / o->std);
      CHECK_CLOSE(c->rate, want, 0, 3 * se, what);
    }
  }
  unlink(out);
  free(res);
  unbuild(&b2);
  ae_random_free(r);
  unbuild(&b);
}

/* N seeded realisations at two intensities with a hardening cubic pitch spring: at the
 * scenario's intensity x and θ follow the prediction; at 60 times it θ departs (the spring
 * stiffens: a smaller rms than linear), and the result does not depend on the thread count. */
static void compare_seeds(void) {
  const char *sets[] = {"run.t_end=40", "gust.harmonics=300", "nonlinear.k3_theta=50000"};
  built b = build(WING, sets, 3);
  ae_random_compare_options o = {.seeds = 3, .jobs = 1, .n_scales = 2, .scales = {1, 60}};
  ae_random_compare_result *r1 = NULL, *r2 = NULL;
  ae_error err;
  int rc = ae_random_compare_run(b.s, &o, &r1, &err);
  o.jobs = 2;
  if (!rc) rc = ae_random_compare_run(b.s, &o, &r2, &err);
  CHECK(rc == 0 && r1->status == 0 && r2->status == 0, "compare: 2 x 3 realisations ran");
  if (!rc) {
    int same = r1->n_rows == r2->n_rows;
    for (size_t i = 0; same && i < r1->n_rows; i++)
      same = !memcmp(&r1->rows[i], &r2->rows[i], sizeof r1->rows[i]); /* NaN rates too */
    CHECK(same, "compare: results bit-identical for 1 and 2 threads");
    for (size_t i = 0; i < r1->n_rows; i++) {
      const ae_random_compare_row *w = &r1->rows[i];
      if (strcmp(w->name, "x") && strcmp(w->name, "theta")) continue;
      printf("info scale %g %s: predicted %.6g measured %.6g +- %.2g (3 se), ratio %.4f%s\n", w->scale,
             w->name, w->predicted_std, w->measured_std, 3 * w->measured_std_se, w->ratio,
             w->departs ? " departs" : "");
      if (w->scale == 1) {
        char what[120];
        snprintf(what, sizeof what, "compare: scale 1, %s follows the prediction (3 se or 3 %%)", w->name);
        CHECK(!w->departs, what);
      }
      if (w->scale == 60 && !strcmp(w->name, "theta"))
        CHECK(w->departs && w->ratio < 0.9, "compare: scale 60, theta departs below the linear rms (hardening)");
    }
    CHECK(r1->departure_scale == 60, "compare: departure reported at scale 60");
  }
  ae_random_compare_free(r1);
  ae_random_compare_free(r2);
  unbuild(&b);
}

/* The unsteady model (Wagner and Küssner states in the linear system) on the buffeting
 * section in vertical Dryden turbulence: 4 seeds × 80 s, the rms of x and θ within 3
 * seed-to-seed standard errors (or 3 %) of the prediction. */
static void unsteady_seeds(void) {
  char path[700];
  const char *root = getenv("AESIM_SOURCE_ROOT");
  snprintf(path, sizeof path, "%s/scenarios/turbulence_buffeting.ini", root ? root : ".");
  const char *sets[] = {"gust.sigma_u=0", "gust.sigma_w=0.1", "run.t_end=85", "gust.harmonics=1000"};
  ae_scenario *s = NULL;
  ae_error err;
  if (ae_scenario_load(path, sets, 4, &s, &err)) {
    printf("FAIL load %s: %s\n", path, err.msg);
    check_failures++;
    return;
  }
  ae_random_compare_options o = {.seeds = 4, .jobs = 0};
  ae_random_compare_result *r = NULL;
  int rc = ae_random_compare_run(s, &o, &r, &err);
  CHECK(rc == 0 && r->status == 0, "unsteady: 4 realisations ran");
  if (!rc) {
    CHECK(r->prediction->n_model == 8, "unsteady: 4 structural + 2 Wagner + 2 Kussner states");
    for (size_t i = 0; i < r->n_rows; i++) {
      const ae_random_compare_row *w = &r->rows[i];
      if (strcmp(w->name, "x") && strcmp(w->name, "theta")) continue;
      char what[160];
      snprintf(what, sizeof what, "unsteady: mean rms of %s over 4 seeds = Lyapunov (3 se or 3 %%)",
               w->name);
      CHECK_CLOSE(w->measured_std, w->predicted_std, 0,
                  fmax(3 * w->measured_std_se, 0.03 * w->predicted_std), what);
    }
  }
  ae_random_compare_free(r);
  ae_scenario_free(s);
}

int main(void) {
  sdof();
  unsteady_seeds();
  filters();
  wing();
  compare_seeds();
  return check_done();
}
