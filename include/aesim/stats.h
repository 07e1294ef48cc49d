/* aesim — statistics of a sampled record: per channel mean, standard deviation, skewness,
 * kurtosis, extremes, a Welch power spectral density and up-crossing counts of chosen levels,
 * each estimate with its statistical uncertainty (docs/models.md "Statistics of a run").
 *
 * Streaming: samples are added one row at a time (all channels of one time), after a burn-in
 * time; memory is one PSD segment per channel (a ring buffer) plus the accumulated spectrum,
 * independent of the record length. Nothing of the record is kept.
 *
 *   moments     the one-pass central-moment updates of Pébay (Sandia report SAND2008-6212,
 *               eqs. 1.1–1.4; Welford 1962 for the variance): exact, no cancellation
 *   PSD         Welch (IEEE Trans. Audio Electroacoust. 15, 1967): segments of N samples,
 *               50 % overlap, Hann window, running mean removed, one-sided
 *               G(f_k) = 2 |X_k|² / (f_s Σ w_n²) at every bin k = 0..N/2 (the one-sided
 *               density sampled), (units)²/Hz, ∫₀^{f_s/2} G df = variance (trapezoid rule)
 *   uncertainty Bendat & Piersol, "Random Data", 4th ed. (2010), §8.2 (Gaussian data,
 *               T ≫ correlation time):
 *                 Var[μ̂]  = 2 σ² T_I / T,     T_I = ∫₀^∞ ρ(τ) dτ        (eq. 8.11 ff.)
 *                 Var[σ̂²] = 4 σ⁴ T_2 / T,     T_2 = ∫₀^∞ ρ²(τ) dτ       (eq. 8.46 ff.)
 *               hence se(σ̂) = σ √(T_2/T). T_I from the scatter of non-overlapping batch
 *               means of one segment each (Var[batch mean] = 2σ²T_I/T_b), T_2 from the PSD
 *               by Parseval (∫_{−∞}^{∞} R² dτ = ½ ∫₀^∞ G² df, so T_2 = ∫G² df / (4σ⁴)).
 *               Skewness and kurtosis: the Gaussian large-sample errors √(6/N_e), √(24/N_e)
 *               with N_e = T/(2 T_2) the number of independent samples that gives the same
 *               Var[σ̂²] (2σ⁴/N_e) — an approximation for correlated data.
 *               PSD: relative standard error √((1 + 2c²)/K) for K Hann segments at 50 %
 *               overlap, c = 0.167 the window's overlap correlation (Welch 1967; Harris,
 *               Proc. IEEE 66, 1978, table 1); B&P eq. 8.158 with K averages.
 *               Up-crossing rate ν = n/T with se √n/T (crossings of a level counted as a
 *               Poisson process: exact for high levels, B&P §5.5; approximate otherwise).
 *
 * A sample's spacing must be the configured interval: a sample off the grid (a run's final
 * partial interval) is left out and counted. No global state; one object per record. */
#ifndef AESIM_STATS_H
#define AESIM_STATS_H

#include <stddef.h>
#include "aesim/api.h"
#include "aesim/channel.h"
#include "aesim/error.h"

/* Levels per channel in one [statistics] levels key. */
#define AE_STATS_MAX_LEVELS 8
#define AE_STATS_MAX_LEVEL_CHANNELS 8

/* The levels whose up-crossings are counted on one channel (absolute values in the
 * channel's units). */
typedef struct ae_stats_levels {
  char channel[32];
  size_t n;
  double level[AE_STATS_MAX_LEVELS];
} ae_stats_levels;

/* Parse "NAME: a, b, ...; NAME: ..." (the [statistics] levels key) into out[0..*n-1].
 * An empty text gives *n = 0. On a syntax error returns AE_ERR_INPUT and writes what was
 * expected to msg. */
AE_API int ae_stats_parse_levels(const char *text, ae_stats_levels *out, size_t *n, char *msg,
                                 size_t msg_size);

typedef struct ae_stats_config {
  double dt;          /* sample interval, s (> 0) */
  double burn_in;     /* samples with t < burn_in are left out, s */
  size_t segment;     /* Welch segment length in samples: a power of two >= 16 */
  size_t n_level_sets;
  ae_stats_levels levels[AE_STATS_MAX_LEVEL_CHANNELS];
} ae_stats_config;

/* One level of one channel. */
typedef struct ae_stats_crossing {
  size_t channel; /* index in the record's channels */
  double level;
  long count;     /* up-crossings: x_{k−1} < level <= x_k */
  double rate, rate_se; /* 1/s */
} ae_stats_crossing;

/* The statistics of one channel (NaN where undefined: too few samples or segments, or a
 * constant channel for the normalised moments). */
typedef struct ae_stats_summary {
  size_t n;                         /* samples used */
  double mean, mean_se;
  double std, std_se;               /* sample standard deviation (divisor n) */
  double skewness, skewness_se;     /* m3 / m2^1.5 */
  double kurtosis, kurtosis_se;     /* m4 / m2² (3 for Gaussian data, not the excess) */
  double min, max, t_min, t_max;    /* extremes and when they occurred, s */
  double integral_time;             /* T_I, s */
  double correlation_time;          /* T_2 = ∫ρ² dτ, s */
  double independent_samples;       /* N_e = T/(2 T_2) */
  double psd_variance;              /* ∫ G df over the Welch bins (≈ std²) */
} ae_stats_summary;

typedef struct ae_stats ae_stats;

/* A record of nch channels (names and units copied). Levels name channels of ch: an unknown
 * name is AE_ERR_INPUT naming it (and the key statistics.levels). */
AE_API int ae_stats_create(const ae_stats_config *c, const ae_channel *ch, size_t nch,
                           ae_stats **out, ae_error *err);
AE_API void ae_stats_free(ae_stats *s); /* NULL is fine */

/* One sample of every channel at time t. Samples before burn_in are ignored; a sample not
 * one interval after the previous one ends the record (it and every later one are counted
 * as dropped). */
AE_API int ae_stats_add(ae_stats *s, double t, const double *row, ae_error *err);

/* Finish: the moments, uncertainties and spectra (call once, after the last sample). */
AE_API int ae_stats_finish(ae_stats *s, ae_error *err);

AE_API const ae_stats_config *ae_stats_get_config(const ae_stats *s);
AE_API size_t ae_stats_nchannels(const ae_stats *s);
AE_API const ae_channel *ae_stats_channel(const ae_stats *s, size_t i);
AE_API const ae_stats_summary *ae_stats_result(const ae_stats *s, size_t i);
AE_API size_t ae_stats_samples(const ae_stats *s);   /* used */
AE_API size_t ae_stats_dropped(const ae_stats *s);   /* off-grid samples left out */
AE_API double ae_stats_record_length(const ae_stats *s); /* T = n·dt, s */
AE_API size_t ae_stats_segments(const ae_stats *s);  /* Welch segments averaged (K) */
AE_API size_t ae_stats_batches(const ae_stats *s);   /* non-overlapping batches */
AE_API double ae_stats_psd_relative_se(const ae_stats *s); /* √((1 + 2c²)/K) */
/* PSD bins: N/2 + 1, frequencies k/(N dt), Hz; the PSD of channel i, (units)²/Hz. */
AE_API size_t ae_stats_nbins(const ae_stats *s);
AE_API double ae_stats_frequency(const ae_stats *s, size_t k);
AE_API const double *ae_stats_psd(const ae_stats *s, size_t i);
AE_API size_t ae_stats_ncrossings(const ae_stats *s);
AE_API const ae_stats_crossing *ae_stats_crossing_at(const ae_stats *s, size_t i);
/* Index of the channel of that name, or −1. */
AE_API int ae_stats_channel_index(const ae_stats *s, const char *name);

#endif
