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
 *  - the levels key's parser and its refusals. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aesim/stats.h"
#include "check.h"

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

int main(void) {
  sines();
  single_sine_crossings();
  white();
  ar1();
  refusals();
  return check_done();
}
