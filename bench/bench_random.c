/* Benchmark (not a test): the random-response building blocks.
 *  - the Lyapunov solve (Bartels–Stewart, dgees + dtrsyl) for n = 6, 20 and 60 states of a
 *    stable non-normal matrix, and the frequency-domain integral of the same system;
 *  - the statistics of a 10⁶-sample record of 24 channels (ae_stats_add + ae_stats_finish,
 *    Welch segment 1024) and the memory they hold (one segment per channel: independent of
 *    the record length).
 * Usage: bench_random */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "aesim/random.h"
#include "aesim/stats.h"
#include "../src/clock.h"

static void lyapunov_case(size_t n) {
  double *A = malloc(n * n * sizeof *A), *Q = malloc(n * n * sizeof *Q), *X = malloc(n * n * sizeof *X);
  double *B = malloc(n * sizeof *B), *C = malloc(n * sizeof *C), var;
  for (size_t i = 0; i < n; i++) {
    B[i] = 1.0 / (1.0 + (double)i);
    C[i] = (i % 3) ? 0.5 : 1.0;
    for (size_t j = 0; j < n; j++)
      A[i * n + j] = i == j ? -0.2 - 0.05 * (double)i
                            : (j == i + 1 ? 3.0 + (double)i : (j + 1 == i ? -3.0 - (double)j : 0.01 * ((double)i - (double)j)));
  }
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) Q[i * n + j] = B[i] * B[j];
  ae_error err;
  int reps = n <= 20 ? 2000 : 100;
  double t0 = ae_clock_seconds();
  for (int r = 0; r < reps; r++) ae_lyapunov(A, Q, n, X, &err);
  double t1 = ae_clock_seconds();
  ae_random_frequency_variances(A, B, 1, C, 1, n, &var, &err);
  double t2 = ae_clock_seconds();
  double v = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) v += C[i] * X[i * n + j] * C[j];
  printf("lyapunov n = %2zu: %9.1f us per solve (%d solves); frequency integral %8.2f ms, "
         "relative difference %.1e\n", n, (t1 - t0) / reps * 1e6, reps, (t2 - t1) * 1e3,
         fabs(var - v) / v);
  free(A), free(Q), free(X), free(B), free(C);
}

static void stats_case(void) {
  enum { NCH = 24 };
  ae_channel ch[NCH];
  char names[NCH][8];
  for (int i = 0; i < NCH; i++) {
    snprintf(names[i], sizeof names[i], "c%d", i);
    ch[i] = (ae_channel){names[i], "-", ""};
  }
  ae_stats_config c = {.dt = 0.005, .segment = 1024, .n_level_sets = 1};
  c.levels[0] = (ae_stats_levels){.channel = "c0", .n = 2, .level = {0.5, 1.0}};
  ae_stats *s;
  ae_error err;
  ae_stats_create(&c, ch, NCH, &s, &err);
  double row[NCH];
  size_t n = 1000000;
  double t0 = ae_clock_seconds();
  for (size_t k = 0; k < n; k++) {
    double t = (double)k * c.dt;
    for (int i = 0; i < NCH; i++) row[i] = sin(2.1 * t * (1 + i)) + 0.3 * cos(7.3 * t);
    ae_stats_add(s, t, row, &err);
  }
  ae_stats_finish(s, &err);
  double t1 = ae_clock_seconds();
  double held = (double)NCH * (c.segment + 2 * (c.segment / 2 + 1)) * sizeof(double);
  printf("statistics of %zu samples x %d channels: %.3f s (%.0f ns per sample and channel, "
         "including generating the signal); memory held %.2f MB (the record would be %.1f MB)\n",
         n, NCH, t1 - t0, (t1 - t0) / (double)n / NCH * 1e9, held / 1e6,
         (double)n * NCH * sizeof(double) / 1e6);
  ae_stats_free(s);
}

int main(void) {
  lyapunov_case(6);
  lyapunov_case(20);
  lyapunov_case(60);
  stats_case();
  return 0;
}
