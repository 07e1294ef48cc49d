/* Statistics of a record (src/stats.c) against closed forms:
 *  - a sum of two sines with whole numbers of periods in the record and a constant offset:
 *    mean, variance, skewness 0, kurtosis (3/8 (A1⁴ + A2⁴) + 3/2 A1²A2²)/σ⁴, extremes, the
 *    Welch PSD's power in the three Hann bins of each sine = A²/2 (Parseval; the sines sit
 *    on bins), one up-crossing of a level per period, burn-in samples left out;
 *  - a seeded Gaussian white sequence: mean, σ, skewness and kurtosis within three of their
 *    own standard errors, those errors equal to the iid ones (1/√n, 1/√(2n), √(6/n), √(24/n))
 *    within 5 %, the flat PSD 2σ²Δt, the scatter of the PSD bins equal to the stated relative
 *    error √((1+2c²)/K) within 10 %, up-crossings of 1σ at the rate Φ(1)(1−Φ(1)) per sample;
 *  - an AR(1) sequence x_k = φ x_{k−1} + e_k: T_I = Δt/2 (1+φ)/(1−φ) and
 *    T_2 = Δt/2 (1+φ²)/(1−φ²) (ρ_k = φ^k in the discrete sums Σρ_k and Σρ_k²);
 *  - the levels key's parser and its refusals;
 *  - a run in turbulence: the /statistics of its file and of its result equal the statistics
 *    recomputed here by brute force from the file's /trajectory (two-pass mean and moments,
 *    extremes, crossings) to round-off; the [statistics] keys' refusals name file, line, key. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>
#include <unistd.h>

#include "aesim/run.h"
#include "aesim/scenario.h"
#include "aesim/stats.h"
#include "check.h"
#include "fixture.h"

/* splitmix64 + Box–Muller: a seeded standard normal sequence for the tests. */
static uint64_t sm_state;
static double uniform01(void) {
  uint64_t z = (sm_state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return ((double)(z >> 11) + 0.5) * 0x1.0p-53;
}
static double gauss(void) {
  double u1 = uniform01(), u2 = uniform01();
  return sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}

static const ae_channel CH[2] = {{"a", "m", ""}, {"b", "rad", ""}};

static void sines(void) {
  /* dt = 0.01 s, N = 256 (df = 0.390625 Hz), sines on bins 20 and 52; the record after a
   * 3 s burn-in is 256·40 samples = 102.4 s: 800 and 2080 whole periods. */
  ae_stats_config c = {.dt = 0.01, .burn_in = 3.0, .segment = 256, .n_level_sets = 1};
  ae_stats_levels lv[AE_STATS_MAX_LEVEL_CHANNELS];
  size_t nl;
  char msg[200];
  CHECK(ae_stats_parse_levels("a: 0.5, 1.2", lv, &nl, msg, sizeof msg) == 0 && nl == 1,
        "levels 'a: 0.5, 1.2' parsed");
  c.levels[0] = lv[0];
  ae_stats *s;
  ae_error err;
  CHECK(ae_stats_create(&c, CH, 2, &s, &err) == 0, "create");
  double A1 = 1.0, A2 = 0.6, off = 0.25, f1 = 20 * 0.390625, f2 = 52 * 0.390625;
  size_t nburn = 300, nrec = 256 * 40;
  for (size_t k = 0; k < nburn + nrec; k++) {
    double t = (double)k * c.dt, tr = t - c.burn_in;
    /* burn-in samples are huge: they must not enter anything */
    double x = k < nburn ? 1e6 : off + A1 * sin(2 * M_PI * f1 * tr + 0.3) +
                                     A2 * sin(2 * M_PI * f2 * tr + 1.1);
    double row[2] = {x, k < nburn ? -1e6 : 0.1 * x};
    ae_stats_add(s, t, row, &err);
  }
  ae_stats_add(s, (double)(nburn + nrec) * c.dt - 0.003, (double[]){0, 0}, &err); /* off grid */
  ae_stats_finish(s, &err);
  const ae_stats_summary *r = ae_stats_result(s, 0);
  double var = (A1 * A1 + A2 * A2) / 2;
  double m4 = 3.0 / 8 * (pow(A1, 4) + pow(A2, 4)) + 1.5 * A1 * A1 * A2 * A2;
  CHECK(ae_stats_samples(s) == nrec && ae_stats_dropped(s) == 1,
        "burn-in left out, the off-grid sample dropped");
  CHECK_CLOSE(r->mean, off, 0, 1e-12, "sines: mean = offset");
  CHECK_CLOSE(r->std, sqrt(var), 1e-12, 0, "sines: std = sqrt((A1^2 + A2^2)/2)");
  CHECK_CLOSE(r->skewness, 0, 0, 1e-10, "sines: skewness = 0");
  CHECK_CLOSE(r->kurtosis, m4 / (var * var), 1e-10, 0, "sines: kurtosis = m4/sigma^4 closed form");
  CHECK(r->max <= off + A1 + A2 && r->max > off + 1.5 && r->min >= off - A1 - A2,
        "sines: extremes inside the envelope");
  CHECK_CLOSE(ae_stats_result(s, 1)->std, 0.1 * sqrt(var), 1e-12, 0,
              "second channel (paired in the same FFT): std");
  const double *G = ae_stats_psd(s, 0);
  double df = ae_stats_frequency(s, 1);
  double p1 = (G[19] + G[20] + G[21]) * df, p2 = (G[51] + G[52] + G[53]) * df;
  CHECK_CLOSE(p1, A1 * A1 / 2, 1e-10, 0, "Welch PSD: power of sine 1 in its 3 Hann bins = A1^2/2");
  CHECK_CLOSE(p2, A2 * A2 / 2, 1e-10, 0, "Welch PSD: power of sine 2 = A2^2/2");
  const double *G1 = ae_stats_psd(s, 1);
  CHECK_CLOSE((G1[19] + G1[20] + G1[21]) * df, 0.01 * A1 * A1 / 2, 1e-10, 0,
              "paired channel's PSD separated from the first");
  CHECK_CLOSE(r->psd_variance, var, 1e-10, 0, "integral of the PSD (trapezoid) = variance");
  CHECK(ae_stats_segments(s) == 79, "K = 2*40 - 1 segments at 50 % overlap");
  CHECK(ae_stats_ncrossings(s) == 2, "two levels");
  /* Levels 0.5 and 1.2 above the mean 0.25: the 1.2 level (0.95 above the mean) is crossed
   * once per period of the slow sine only where the sum reaches it; 0.5 (0.25 above the
   * mean) is crossed once per period of the fast sine or of the slow one: count by brute
   * force as the reference. */
  long want[2] = {0, 0};
  double prev = 0;
  for (size_t k = 0; k < nrec; k++) {
    double tr = (double)k * c.dt;
    double x = off + A1 * sin(2 * M_PI * f1 * tr + 0.3) + A2 * sin(2 * M_PI * f2 * tr + 1.1);
    if (k) {
      if (prev < 0.5 && x >= 0.5) want[0]++;
      if (prev < 1.2 && x >= 1.2) want[1]++;
    }
    prev = x;
  }
  CHECK(ae_stats_crossing_at(s, 0)->count == want[0] && ae_stats_crossing_at(s, 1)->count == want[1],
        "up-crossing counts = brute-force count");
  printf("info up-crossings of 0.5: %ld, of 1.2: %ld\n", want[0], want[1]);
  CHECK_CLOSE(ae_stats_crossing_at(s, 0)->rate, (double)want[0] / 102.4, 1e-12, 0, "rate = n/T");
  ae_stats_free(s);
}

static void single_sine_crossings(void) {
  /* One sine of 1 Hz, 50 whole periods: a level inside (−A, A) is up-crossed exactly once a
   * period. */
  ae_stats_config c = {.dt = 1.0 / 64, .segment = 64, .n_level_sets = 1};
  c.levels[0] = (ae_stats_levels){.channel = "a", .n = 3, .level = {-0.7, 0.2, 0.9}};
  ae_stats *s;
  ae_error err;
  ae_stats_create(&c, CH, 1, &s, &err);
  for (size_t k = 0; k < 64 * 50; k++) {
    double t = (double)k * c.dt, x = sin(2 * M_PI * t + 0.01);
    ae_stats_add(s, t, &x, &err);
  }
  ae_stats_finish(s, &err);
  for (size_t i = 0; i < 3; i++) {
    const ae_stats_crossing *x = ae_stats_crossing_at(s, i);
    char what[100];
    snprintf(what, sizeof what, "sine: up-crossings of %g = 50 periods (first period 49 or 50)",
             x->level);
    CHECK(x->count == 50 || (x->level < 0.1 && x->count == 49), what);
  }
  CHECK_CLOSE(ae_stats_result(s, 0)->kurtosis, 1.5, 1e-10, 0, "sine: kurtosis 3/2");
  ae_stats_free(s);
}

static void white(void) {
  ae_stats_config c = {.dt = 0.01, .segment = 512, .n_level_sets = 1};
  c.levels[0] = (ae_stats_levels){.channel = "a", .n = 1, .level = {1.0}};
  ae_stats *s;
  ae_error err;
  ae_stats_create(&c, CH, 1, &s, &err);
  sm_state = 12345;
  size_t n = 1u << 20;
  for (size_t k = 0; k < n; k++) {
    double x = gauss();
    ae_stats_add(s, (double)k * c.dt, &x, &err);
  }
  ae_stats_finish(s, &err);
  const ae_stats_summary *r = ae_stats_result(s, 0);
  double dn = (double)n;
  CHECK_CLOSE(r->mean, 0, 0, 3 * r->mean_se, "white: mean 0 within 3 se");
  CHECK_CLOSE(r->std, 1, 0, 3 * r->std_se, "white: std 1 within 3 se");
  CHECK_CLOSE(r->skewness, 0, 0, 3 * r->skewness_se, "white: skewness 0 within 3 se");
  CHECK_CLOSE(r->kurtosis, 3, 0, 3 * r->kurtosis_se, "white: kurtosis 3 within 3 se");
  CHECK_CLOSE(r->mean_se, 1 / sqrt(dn), 0.15, 0,
              "white: se(mean) = sigma/sqrt(n) (batch means: 2048 batches, 3 sigma = 9 %)");
  CHECK_CLOSE(r->std_se, 1 / sqrt(2 * dn), 0.05, 0, "white: se(std) = sigma/sqrt(2n)");
  CHECK_CLOSE(r->skewness_se, sqrt(6 / dn), 0.05, 0, "white: se(skewness) = sqrt(6/n)");
  CHECK_CLOSE(r->kurtosis_se, sqrt(24 / dn), 0.05, 0, "white: se(kurtosis) = sqrt(24/n)");
  /* PSD: flat at 2σ²Δt; the scatter of the bins away from DC and Nyquist. */
  const double *G = ae_stats_psd(s, 0);
  size_t nb = ae_stats_nbins(s);
  double sum = 0, sum2 = 0;
  size_t m = 0;
  for (size_t k = 4; k + 4 < nb; k++, m++) sum += G[k], sum2 += G[k] * G[k];
  double gm = sum / (double)m, gsd = sqrt(sum2 / (double)m - gm * gm);
  CHECK_CLOSE(gm, 2 * c.dt, 0.01, 0, "white: mean PSD = 2 sigma^2 dt");
  CHECK_CLOSE(gsd / gm, ae_stats_psd_relative_se(s), 0.10, 0,
              "white: scatter of the PSD bins = sqrt((1+2c^2)/K), c = 0.167 (Hann, 50 %)");
  double Phi1 = 0.5 * erfc(-1 / sqrt(2.0)), p = Phi1 * (1 - Phi1);
  const ae_stats_crossing *x = ae_stats_crossing_at(s, 0);
  CHECK_CLOSE(x->rate * c.dt, p, 0, 3 * x->rate_se * c.dt,
              "white: up-crossings of 1 sigma per sample = Phi(1)(1-Phi(1)) within 3 se");
  ae_stats_free(s);
}

static void ar1(void) {
  double phi = 0.9, dt = 0.02;
  ae_stats_config c = {.dt = dt, .segment = 1024};
  ae_stats *s;
  ae_error err;
  ae_stats_create(&c, CH, 1, &s, &err);
  sm_state = 777;
  double x = 0;
  for (size_t k = 0; k < 2000; k++) x = phi * x + gauss(); /* reach the stationary state */
  size_t n = 1u << 21;
  for (size_t k = 0; k < n; k++) {
    x = phi * x + gauss();
    ae_stats_add(s, (double)k * dt, &x, &err);
  }
  ae_stats_finish(s, &err);
  const ae_stats_summary *r = ae_stats_result(s, 0);
  double TI = dt / 2 * (1 + phi) / (1 - phi), T2 = dt / 2 * (1 + phi * phi) / (1 - phi * phi);
  CHECK_CLOSE(r->std, 1 / sqrt(1 - phi * phi), 0, 3 * r->std_se,
              "AR(1): std = 1/sqrt(1-phi^2) within 3 se");
  CHECK_CLOSE(r->integral_time, TI, 0.10, 0,
              "AR(1): integral time dt/2 (1+phi)/(1-phi) (2048 batches: 3 sigma = 9 %)");
  CHECK_CLOSE(r->correlation_time, T2, 0.03, 0, "AR(1): T_2 = dt/2 (1+phi^2)/(1-phi^2)");
  CHECK_CLOSE(r->mean, 0, 0, 3 * r->mean_se, "AR(1): mean 0 within 3 se");
  ae_stats_free(s);
}

static void refusals(void) {
  ae_stats_levels lv[AE_STATS_MAX_LEVEL_CHANNELS];
  size_t n;
  char msg[200];
  CHECK(ae_stats_parse_levels("theta: 0.01, -0.02; x: 0.5", lv, &n, msg, sizeof msg) == 0 &&
            n == 2 && lv[0].n == 2 && lv[0].level[1] == -0.02 && !strcmp(lv[1].channel, "x"),
        "levels: two channels");
  CHECK(ae_stats_parse_levels("", lv, &n, msg, sizeof msg) == 0 && n == 0, "levels: empty");
  CHECK(ae_stats_parse_levels("theta 0.01", lv, &n, msg, sizeof msg) == AE_ERR_INPUT &&
            strstr(msg, "colon"), "levels: missing colon refused");
  printf("info %s\n", msg);
  CHECK(ae_stats_parse_levels("theta: 0.01, abc", lv, &n, msg, sizeof msg) == AE_ERR_INPUT &&
            strstr(msg, "finite number"), "levels: a non-number refused");
  CHECK(ae_stats_parse_levels("theta: 1,2,3,4,5,6,7,8,9", lv, &n, msg, sizeof msg) == AE_ERR_INPUT,
        "levels: more than 8 refused");
  ae_stats_config c = {.dt = 0.01, .segment = 100};
  ae_stats *s;
  ae_error err;
  CHECK(ae_stats_create(&c, CH, 1, &s, &err) == AE_ERR_INPUT && !strcmp(err.key, "statistics.psd_segment"),
        "psd_segment not a power of two refused, naming the key");
  c.segment = 64;
  c.n_level_sets = 1;
  c.levels[0] = (ae_stats_levels){.channel = "nope", .n = 1, .level = {1}};
  CHECK(ae_stats_create(&c, CH, 1, &s, &err) == AE_ERR_INPUT && strstr(err.msg, "nope"),
        "levels of an unknown channel refused, naming it");
}

static double *read_doubles(hid_t f, const char *path, size_t *n) {
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  if (d < 0) return NULL;
  hid_t sp = H5Dget_space(d);
  hsize_t dims[2] = {0, 1};
  int rank = H5Sget_simple_extent_dims(sp, dims, NULL);
  *n = (size_t)dims[0] * (rank == 2 ? (size_t)dims[1] : 1);
  double *v = malloc((*n + 1) * sizeof *v);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
  H5Sclose(sp);
  H5Dclose(d);
  return v;
}

static const char *TURB =
    "[structure]\nm = 6\nJ = 0.06\nx_cg = 0.03\nk_x = 947.482\nk_theta = 59.2176\n"
    "zeta_x = 0.01\nzeta_theta = 0.01\n[geometry]\nchord = 0.3\nelastic_axis = 0.35\n"
    "[flow]\nU = 10\n[polar]\nmodel = linear\ncl_alpha = 6.0\n"
    "[gust]\ntype = turbulence\nsigma_w = 0.3\nlength_scale_w = 20\nf_max = 20\n"
    "harmonics = 200\n[run]\nt_end = 30\noutput_interval = 0.01\n"
    "[statistics]\nburn_in = 2.5\npsd_segment = 256\nlevels = theta: 0.001, -0.002; x: 0.003\n";

static void run_record(void) {
  char dir[] = "/tmp/aesim_test_stats_XXXXXX", out[600];
  if (!mkdtemp(dir)) return;
  snprintf(out, sizeof out, "%s/turb.h5", dir);
  built b = build(TURB, NULL, 0);
  ae_run_result *res = malloc(sizeof *res);
  ae_error err;
  CHECK(ae_run(b.s, out, res, &err) == 0 && res->have_stats, "run in turbulence with statistics");
  hid_t f = H5Fopen(out, H5F_ACC_RDONLY, H5P_DEFAULT);
  size_t nt, nth, nx, nstd, nmean, ncount;
  double *t = read_doubles(f, "/trajectory/time", &nt);
  double *th = read_doubles(f, "/trajectory/theta", &nth);
  double *x = read_doubles(f, "/trajectory/x", &nx);
  double *std = read_doubles(f, "/statistics/summary/std", &nstd);
  double *mean = read_doubles(f, "/statistics/summary/mean", &nmean);
  double *count = read_doubles(f, "/statistics/crossings/count", &ncount);
  CHECK(t && th && x && std && mean && count && ncount == 3, "file has /statistics");
  if (t && th && x && std && mean && count && ncount == 3) {
    /* two-pass reference over t >= burn_in */
    double s1 = 0, s2 = 0, s3 = 0, s4 = 0, mx = -1e300, n = 0;
    long c1 = 0, c2 = 0, c3 = 0;
    size_t k0 = 0;
    while (t[k0] < 2.5 - 1e-9) k0++;
    for (size_t k = k0; k < nt; k++) s1 += th[k], n++;
    double m = s1 / n;
    for (size_t k = k0; k < nt; k++) {
      double d = th[k] - m;
      s2 += d * d, s3 += d * d * d, s4 += d * d * d * d;
      mx = fmax(mx, th[k]);
      if (k > k0) {
        if (th[k - 1] < 0.001 && th[k] >= 0.001) c1++;
        if (th[k - 1] < -0.002 && th[k] >= -0.002) c2++;
        if (x[k - 1] < 0.003 && x[k] >= 0.003) c3++;
      }
    }
    double sd = sqrt(s2 / n);
    const ae_stats_summary *r = &res->statistics[1];
    CHECK(!strcmp(res->stats_name[1], "theta") && r->n == (size_t)n, "theta: samples after burn-in");
    printf("info theta: %zu samples, std %.6g rad, %ld and %ld up-crossings\n", r->n, sd, c1, c2);
    CHECK_CLOSE(r->mean, m, 1e-9, 1e-15, "theta mean = two-pass mean of the file's trajectory");
    CHECK_CLOSE(r->std, sd, 1e-9, 0, "theta std = two-pass std");
    CHECK_CLOSE(std[1], sd, 1e-9, 0, "file /statistics/summary/std[theta] = two-pass std");
    CHECK_CLOSE(mean[0], res->statistics[0].mean, 1e-15, 0, "file mean[x] = result's");
    CHECK_CLOSE(r->skewness, sqrt(n) * s3 / pow(s2, 1.5), 1e-8, 1e-12, "theta skewness = two-pass");
    CHECK_CLOSE(r->kurtosis, n * s4 / (s2 * s2), 1e-8, 0, "theta kurtosis = two-pass");
    CHECK_CLOSE(r->max, mx, 0, 0, "theta max");
    CHECK(count[0] == (double)c1 && count[1] == (double)c2 && count[2] == (double)c3 &&
              c1 > 10 && c3 > 5,
          "up-crossing counts in the file = brute-force counts from the trajectory");
    CHECK(res->n_crossings == 3 && res->crossings[2].count == c3, "result's crossings");
  }
  free(t), free(th), free(x), free(std), free(mean), free(count);
  if (f >= 0) H5Fclose(f);
  unlink(out);
  rmdir(dir);
  free(res);
  unbuild(&b);
}

static void scenario_refusals(void) {
  static const struct {
    const char *set, *key, *what;
  } bad[] = {
      {"statistics.psd_segment=100", "statistics.psd_segment", "power of two"},
      {"statistics.burn_in=30", "statistics.burn_in", "burn_in < t_end"},
      {"statistics.levels=theta 0.1", "statistics.levels", "colon"},
      {"statistics.enabled=maybe", "statistics.enabled", "not one of"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    ae_scenario *s = NULL;
    ae_error err;
    int rc = ae_scenario_parse("t.ini", TURB, ".", &bad[i].set, 1, &s, &err);
    char what[1400];
    snprintf(what, sizeof what, "refused: %s (%s: %s)", bad[i].set, err.key, err.msg);
    CHECK(rc == AE_ERR_INPUT && !strcmp(err.key, bad[i].key) && strstr(err.msg, bad[i].what), what);
    ae_scenario_free(s);
  }
  /* A level on a channel the model does not have: refused when the run starts, before any
   * file is written. */
  const char *set = "statistics.levels=nosuch: 1";
  built b = build(TURB, &set, 1);
  ae_run_result *res = malloc(sizeof *res);
  ae_error err;
  int rc = ae_run(b.s, "/tmp/aesim_test_stats_never.h5", res, &err);
  CHECK(rc == AE_ERR_INPUT && !strcmp(err.key, "statistics.levels") && strstr(err.msg, "nosuch") &&
            access("/tmp/aesim_test_stats_never.h5", F_OK) != 0,
        "levels of an unknown channel: refused naming the key, nothing written");
  free(res);
  unbuild(&b);
}

int main(void) {
  sines();
  single_sine_crossings();
  white();
  ar1();
  refusals();
  run_record();
  scenario_refusals();
  return check_done();
}
