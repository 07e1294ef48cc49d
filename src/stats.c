/* aesim — statistics of a sampled record (stats.h; docs/models.md "Statistics of a run").
 *
 * Sources: P. Pébay, "Formulas for robust, one-pass parallel computation of covariances and
 * arbitrary-order statistical moments", Sandia SAND2008-6212 (2008), eqs. 1.1–1.4 (moment
 * updates); P.D. Welch, IEEE Trans. Audio Electroacoust. 15 (1967) 70–73 (averaged modified
 * periodograms); F.J. Harris, Proc. IEEE 66 (1978) 51–83, table 1 (Hann overlap
 * correlation); J.S. Bendat & A.G. Piersol, "Random Data", 4th ed. (2010), §8.2 (random
 * errors of mean and mean-square estimates), §5.5 (level crossings), eq. 8.158 (PSD). */
#include "aesim/stats.h"

#include <complex.h>
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Overlap correlation of the Hann window at 50 % overlap (Harris 1978, table 1). */
#define HANN_OVERLAP_CORRELATION 0.167

typedef struct chan_acc {
  /* moments (Pébay): n, mean, M2, M3, M4 */
  double mean, M2, M3, M4;
  double min, max, t_min, t_max;
  /* batch means of one segment each: running sum of the current batch, Welford over the
   * batch means */
  double batch_sum, bmean, bM2;
  double *ring;  /* the last `segment` samples */
  double *acc;   /* Σ |X_k|² over the segments, k = 0..N/2 */
  double *psd;   /* finished G(f_k) */
  ae_stats_summary res;
} chan_acc;

typedef struct level_acc {
  ae_stats_crossing c;
  double prev;
} level_acc;

struct ae_stats {
  ae_stats_config cfg;
  size_t nch;
  ae_channel *ch;
  char *names; /* storage of the channel names and units */
  chan_acc *a;
  size_t n, dropped, segments, batches;
  int closed, started, finished;
  double t_prev;
  size_t nlev;
  level_acc *lev;
  /* FFT workspace */
  double *window;
  double wsum2;
  double complex *buf, *twiddle;
};

/* ---------------------------------------------------------------- levels */

static const char *skip_ws(const char *p) {
  while (*p && isspace((unsigned char)*p)) p++;
  return p;
}

int ae_stats_parse_levels(const char *text, ae_stats_levels *out, size_t *n, char *msg,
                          size_t msg_size) {
  *n = 0;
  const char *p = skip_ws(text ? text : "");
  while (*p) {
    if (*n == AE_STATS_MAX_LEVEL_CHANNELS) {
      snprintf(msg, msg_size, "at most %d channels with levels", AE_STATS_MAX_LEVEL_CHANNELS);
      return AE_ERR_INPUT;
    }
    ae_stats_levels *l = &out[*n];
    memset(l, 0, sizeof *l);
    size_t k = 0;
    while (*p && (isalnum((unsigned char)*p) || *p == '_')) {
      if (k + 1 >= sizeof l->channel) {
        snprintf(msg, msg_size, "channel name too long (at most %zu characters)",
                 sizeof l->channel - 1);
        return AE_ERR_INPUT;
      }
      l->channel[k++] = *p++;
    }
    p = skip_ws(p);
    if (!k || *p != ':') {
      snprintf(msg, msg_size, "expected 'CHANNEL: level, level, ...; CHANNEL: ...' (a channel "
               "name, then a colon) near '%.20s'", p);
      return AE_ERR_INPUT;
    }
    p = skip_ws(p + 1);
    for (;;) {
      char *end;
      double v = strtod(p, &end);
      if (end == p || !isfinite(v)) {
        snprintf(msg, msg_size, "channel %s: expected a finite number near '%.20s'", l->channel, p);
        return AE_ERR_INPUT;
      }
      if (l->n == AE_STATS_MAX_LEVELS) {
        snprintf(msg, msg_size, "channel %s: at most %d levels", l->channel, AE_STATS_MAX_LEVELS);
        return AE_ERR_INPUT;
      }
      l->level[l->n++] = v;
      p = skip_ws(end);
      if (*p == ',') {
        p = skip_ws(p + 1);
        continue;
      }
      break;
    }
    (*n)++;
    if (*p == ';') {
      p = skip_ws(p + 1);
      continue;
    }
    if (*p) {
      snprintf(msg, msg_size, "expected ',' or ';' near '%.20s'", p);
      return AE_ERR_INPUT;
    }
  }
  return AE_OK;
}

/* ---------------------------------------------------------------- FFT */

/* In-place iterative radix-2 FFT of length n (a power of two), X_k = Σ x_j e^{−2πijk/n};
 * twiddle[j] = e^{−2πij/n}, j < n/2. */
static void fft(double complex *x, size_t n, const double complex *twiddle) {
  for (size_t i = 1, j = 0; i < n; i++) { /* bit reversal */
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j |= bit;
    if (i < j) {
      double complex t = x[i];
      x[i] = x[j];
      x[j] = t;
    }
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    size_t step = n / len;
    for (size_t i = 0; i < n; i += len)
      for (size_t k = 0; k < len / 2; k++) {
        double complex w = twiddle[k * step];
        double complex u = x[i + k], v = x[i + k + len / 2] * w;
        x[i + k] = u + v;
        x[i + k + len / 2] = u - v;
      }
  }
}

/* ---------------------------------------------------------------- create */

static int nomem(ae_error *err) {
  return ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory (statistics)");
}

int ae_stats_channel_index(const ae_stats *s, const char *name) {
  for (size_t i = 0; i < s->nch; i++)
    if (!strcmp(s->ch[i].name, name)) return (int)i;
  return -1;
}

int ae_stats_create(const ae_stats_config *c, const ae_channel *ch, size_t nch, ae_stats **out,
                    ae_error *err) {
  *out = NULL;
  size_t N = c->segment;
  if (!(c->dt > 0) || !isfinite(c->dt))
    return ae_error_set(err, AE_ERR_INPUT, NULL, 0, "run.output_interval",
                        "statistics need a sample interval > 0 (got %g s)", c->dt);
  if (N < 16 || (N & (N - 1)))
    return ae_error_set(err, AE_ERR_INPUT, NULL, 0, "statistics.psd_segment",
                        "psd_segment = %zu: expected a power of two >= 16", N);
  if (!(c->burn_in >= 0))
    return ae_error_set(err, AE_ERR_INPUT, NULL, 0, "statistics.burn_in",
                        "burn_in = %g s: expected >= 0", c->burn_in);
  ae_stats *s = calloc(1, sizeof *s);
  if (!s) return nomem(err);
  s->cfg = *c;
  s->nch = nch;
  size_t text = 0;
  for (size_t i = 0; i < nch; i++) text += strlen(ch[i].name) + strlen(ch[i].units) + 2;
  s->ch = calloc(nch + 1, sizeof *s->ch);
  s->names = malloc(text + 1);
  s->a = calloc(nch + 1, sizeof *s->a);
  s->window = malloc(N * sizeof *s->window);
  s->buf = malloc(N * sizeof *s->buf);
  s->twiddle = malloc(N / 2 * sizeof *s->twiddle);
  if (!s->ch || !s->names || !s->a || !s->window || !s->buf || !s->twiddle) {
    ae_stats_free(s);
    return nomem(err);
  }
  char *q = s->names;
  for (size_t i = 0; i < nch; i++) {
    s->ch[i].name = strcpy(q, ch[i].name);
    q += strlen(q) + 1;
    s->ch[i].units = strcpy(q, ch[i].units);
    q += strlen(q) + 1;
    s->ch[i].description = "";
    chan_acc *a = &s->a[i];
    a->ring = malloc(N * sizeof *a->ring);
    a->acc = calloc(N / 2 + 1, sizeof *a->acc);
    a->psd = calloc(N / 2 + 1, sizeof *a->psd);
    if (!a->ring || !a->acc || !a->psd) {
      ae_stats_free(s);
      return nomem(err);
    }
    a->min = INFINITY;
    a->max = -INFINITY;
    a->t_min = a->t_max = NAN;
  }
  /* The periodic Hann window w_n = ½(1 − cos 2πn/N) (Harris 1978 eq. 27a). */
  s->wsum2 = 0;
  for (size_t k = 0; k < N; k++) {
    s->window[k] = 0.5 * (1.0 - cos(2.0 * M_PI * (double)k / (double)N));
    s->wsum2 += s->window[k] * s->window[k];
  }
  for (size_t k = 0; k < N / 2; k++) s->twiddle[k] = cexp(-2.0 * M_PI * I * (double)k / (double)N);
  for (size_t i = 0; i < c->n_level_sets; i++) s->nlev += c->levels[i].n;
  s->lev = calloc(s->nlev + 1, sizeof *s->lev);
  if (!s->lev) {
    ae_stats_free(s);
    return nomem(err);
  }
  size_t m = 0;
  for (size_t i = 0; i < c->n_level_sets; i++) {
    int idx = ae_stats_channel_index(s, c->levels[i].channel);
    if (idx < 0) {
      ae_stats_free(s);
      return ae_error_set(err, AE_ERR_INPUT, NULL, 0, "statistics.levels",
                          "no channel '%s' in the record (levels name trajectory channels, "
                          "e.g. x, theta, alpha, F_x, M)", c->levels[i].channel);
    }
    for (size_t k = 0; k < c->levels[i].n; k++, m++) {
      s->lev[m].c.channel = (size_t)idx;
      s->lev[m].c.level = c->levels[i].level[k];
    }
  }
  *out = s;
  return AE_OK;
}

void ae_stats_free(ae_stats *s) {
  if (!s) return;
  if (s->a)
    for (size_t i = 0; i < s->nch; i++) {
      free(s->a[i].ring);
      free(s->a[i].acc);
      free(s->a[i].psd);
    }
  free(s->a);
  free(s->ch);
  free(s->names);
  free(s->lev);
  free(s->window);
  free(s->buf);
  free(s->twiddle);
  free(s);
}

/* ---------------------------------------------------------------- streaming */

/* The last N samples of channels i and j (j may be i: one channel), less the running mean of
 * the whole record so far (not the segment's own mean, which would remove the power near
 * f = 0 that the correlation time T_2 needs), windowed, as the real and imaginary parts of
 * one complex FFT; their periodograms are separated by the symmetry X_k = A_k + i B_k,
 * A_k = (X_k + conj X_{N−k})/2, B_k = (X_k − conj X_{N−k})/2i. */
static void segment_pair(ae_stats *s, size_t i, size_t j) {
  size_t N = s->cfg.segment, start = s->n % N; /* oldest sample in the ring */
  const double *ri = s->a[i].ring, *rj = s->a[j].ring;
  double mi = s->a[i].mean, mj = s->a[j].mean;
  for (size_t k = 0; k < N; k++) {
    size_t r = (start + k) % N;
    double b = j != i ? rj[r] - mj : 0.0;
    s->buf[k] = s->window[k] * ((ri[r] - mi) + I * b);
  }
  fft(s->buf, N, s->twiddle);
  for (size_t k = 0; k <= N / 2; k++) {
    double complex X = s->buf[k], Xc = conj(s->buf[(N - k) % N]);
    double complex A = 0.5 * (X + Xc), B = -0.5 * I * (X - Xc);
    s->a[i].acc[k] += creal(A * conj(A));
    if (j != i) s->a[j].acc[k] += creal(B * conj(B));
  }
}

int ae_stats_add(ae_stats *s, double t, const double *row, ae_error *err) {
  (void)err;
  const ae_stats_config *c = &s->cfg;
  if (s->finished || t < c->burn_in - 1e-9 * c->dt) return AE_OK;
  if (s->closed || (s->started && fabs(t - s->t_prev - c->dt) > 1e-6 * c->dt)) {
    s->closed = 1;
    s->dropped++;
    return AE_OK;
  }
  s->started = 1;
  s->t_prev = t;
  size_t N = c->segment;
  double n1 = (double)(s->n + 1);
  for (size_t i = 0; i < s->nch; i++) {
    chan_acc *a = &s->a[i];
    double x = row[i];
    /* Pébay (2008) eqs. 1.1–1.4 for one new sample. */
    double delta = x - a->mean, dn = delta / n1, dn2 = dn * dn, term1 = delta * dn * (n1 - 1);
    a->mean += dn;
    a->M4 += term1 * dn2 * (n1 * n1 - 3 * n1 + 3) + 6 * dn2 * a->M2 - 4 * dn * a->M3;
    a->M3 += term1 * dn * (n1 - 2) - 3 * dn * a->M2;
    a->M2 += term1;
    if (x < a->min) a->min = x, a->t_min = t;
    if (x > a->max) a->max = x, a->t_max = t;
    a->ring[s->n % N] = x;
    a->batch_sum += x;
  }
  for (size_t k = 0; k < s->nlev; k++) {
    level_acc *l = &s->lev[k];
    double x = row[l->c.channel];
    if (s->n > 0 && l->prev < l->c.level && x >= l->c.level) l->c.count++;
    l->prev = x;
  }
  s->n++;
  if (s->n % N == 0) { /* a full batch: its mean into the batch-mean statistics */
    s->batches++;
    double nb = (double)s->batches;
    for (size_t i = 0; i < s->nch; i++) {
      chan_acc *a = &s->a[i];
      double bm = a->batch_sum / (double)N, d = bm - a->bmean;
      a->bmean += d / nb;
      a->bM2 += d * (bm - a->bmean);
      a->batch_sum = 0;
    }
  }
  if (s->n >= N && (s->n - N) % (N / 2) == 0) { /* a Welch segment (50 % overlap) */
    s->segments++;
    for (size_t i = 0; i < s->nch; i += 2) segment_pair(s, i, i + 1 < s->nch ? i + 1 : i);
  }
  return AE_OK;
}

int ae_stats_finish(ae_stats *s, ae_error *err) {
  (void)err;
  if (s->finished) return AE_OK;
  s->finished = 1;
  const ae_stats_config *c = &s->cfg;
  size_t N = c->segment, nb = N / 2 + 1;
  double n = (double)s->n, T = n * c->dt, fs = 1.0 / c->dt, df = fs / (double)N;
  for (size_t i = 0; i < s->nch; i++) {
    chan_acc *a = &s->a[i];
    ae_stats_summary *r = &a->res;
    r->n = s->n;
    r->min = s->n ? a->min : NAN;
    r->max = s->n ? a->max : NAN;
    r->t_min = a->t_min;
    r->t_max = a->t_max;
    r->mean = s->n ? a->mean : NAN;
    double var = s->n ? a->M2 / n : NAN;
    r->std = sqrt(var);
    r->skewness = var > 0 ? sqrt(n) * a->M3 / pow(a->M2, 1.5) : NAN;
    r->kurtosis = var > 0 ? n * a->M4 / (a->M2 * a->M2) : NAN;
    /* Welch: G_k = 2 Σ|X_k|² / (K f_s Σw²) = 2 S(f_k), the one-sided density sampled at
     * every bin (DC and Nyquist too); ∫ by the trapezoid rule (half weight at the ends) is
     * then the two-sided sum Σ S_k Δf, and ∫G² df = 2 Σ S_k² Δf. */
    double G2 = 0, Gsum = 0;
    for (size_t k = 0; k < nb; k++) {
      a->psd[k] = s->segments ? 2.0 * a->acc[k] / ((double)s->segments * fs * s->wsum2) : NAN;
      double wk = (k == 0 || k == N / 2) ? 0.5 : 1.0; /* trapezoid */
      Gsum += wk * a->psd[k] * df;
      G2 += wk * a->psd[k] * a->psd[k] * df;
    }
    r->psd_variance = Gsum;
    /* B&P §8.2: T_2 = ∫ρ² dτ = ∫G² df/(4σ⁴); se(σ̂) = σ √(T_2/T). */
    r->correlation_time = s->segments && var > 0 ? G2 / (4.0 * var * var) : NAN;
    r->std_se = r->std * sqrt(r->correlation_time / T);
    r->independent_samples = T / (2.0 * r->correlation_time);
    r->skewness_se = sqrt(6.0 / r->independent_samples);
    r->kurtosis_se = sqrt(24.0 / r->independent_samples);
    /* Batch means of T_b = N dt: Var = 2σ² T_I / T_b (B&P eq. 8.11 ff. for T_b ≫ T_I). */
    double Tb = (double)N * c->dt;
    double vb = s->batches > 1 ? a->bM2 / (double)(s->batches - 1) : NAN;
    r->integral_time = var > 0 ? Tb * vb / (2.0 * var) : NAN;
    r->mean_se = sqrt(2.0 * var * r->integral_time / T);
  }
  for (size_t k = 0; k < s->nlev; k++) {
    ae_stats_crossing *x = &s->lev[k].c;
    x->rate = T > 0 ? (double)x->count / T : NAN;
    x->rate_se = T > 0 ? sqrt((double)x->count) / T : NAN;
  }
  return AE_OK;
}

/* ---------------------------------------------------------------- accessors */

const ae_stats_config *ae_stats_get_config(const ae_stats *s) { return &s->cfg; }
size_t ae_stats_nchannels(const ae_stats *s) { return s->nch; }
const ae_channel *ae_stats_channel(const ae_stats *s, size_t i) { return &s->ch[i]; }
const ae_stats_summary *ae_stats_result(const ae_stats *s, size_t i) { return &s->a[i].res; }
size_t ae_stats_samples(const ae_stats *s) { return s->n; }
size_t ae_stats_dropped(const ae_stats *s) { return s->dropped; }
double ae_stats_record_length(const ae_stats *s) { return (double)s->n * s->cfg.dt; }
size_t ae_stats_segments(const ae_stats *s) { return s->segments; }
size_t ae_stats_batches(const ae_stats *s) { return s->batches; }
double ae_stats_psd_relative_se(const ae_stats *s) {
  double c = HANN_OVERLAP_CORRELATION;
  return s->segments ? sqrt((1.0 + 2.0 * c * c) / (double)s->segments) : NAN;
}
size_t ae_stats_nbins(const ae_stats *s) { return s->cfg.segment / 2 + 1; }
double ae_stats_frequency(const ae_stats *s, size_t k) {
  return (double)k / ((double)s->cfg.segment * s->cfg.dt);
}
const double *ae_stats_psd(const ae_stats *s, size_t i) { return s->a[i].psd; }
size_t ae_stats_ncrossings(const ae_stats *s) { return s->nlev; }
const ae_stats_crossing *ae_stats_crossing_at(const ae_stats *s, size_t i) { return &s->lev[i].c; }
