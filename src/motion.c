/* aesim — prescribed motion (motion.h). */
#include "motion.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"

struct ae_motion {
  ae_motion_type type;
  double mean, amplitude, omega, phase, start;
  /* type = file: samples (t, q[, q̇]), linearly interpolated; the rate is the file's, or the
   * segment's slope when the file has none; the acceleration is the rate's slope. */
  size_t n;
  double *t, *q, *qd;
  int has_rate;
};

static const char *const MOTION_COLS[3] = {"time_s", "value", "rate"};

static int load_file(ae_motion *m, const char *path, ae_error *err) {
  const ae_csv_format fmt = {.what = "motion file", .columns = MOTION_COLS, .n_required = 2,
                             .n_columns = 3, .header_note = "SI: m, rad, m/s, rad/s",
                             .min_rows = 2, .max_rows = 10000000, .max_bytes = 1u << 30};
  ae_csv_table t;
  int rc = ae_csv_read(path, &fmt, &t, err);
  for (size_t i = 1; !rc && i < t.n_rows; i++)
    if (!(t.col[0][i] > t.col[0][i - 1]))
      rc = ae_error_set(err, AE_ERR_INPUT, path, t.line[i], "time_s",
                        "time_s = %.10g is not greater than the previous row's %.10g",
                        t.col[0][i], t.col[0][i - 1]);
  if (!rc) {
    m->n = t.n_rows;
    m->t = t.col[0], m->q = t.col[1], m->qd = t.n_cols == 3 ? t.col[2] : NULL;
    m->has_rate = t.n_cols == 3;
    t.col[0] = t.col[1] = t.col[2] = NULL; /* now the motion's */
  }
  ae_csv_free(&t);
  return rc;
}

int ae_motion_create(const ae_params *p, ae_motion **out, ae_error *err) {
  *out = NULL;
  if (p->motion_target == AE_MOTION_NONE) return AE_OK;
  ae_motion *m = calloc(1, sizeof *m);
  if (!m) return ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  m->type = p->motion_type;
  m->mean = p->motion_mean;
  m->amplitude = p->motion_amplitude;
  m->phase = p->motion_phase;
  m->start = p->motion_start_time;
  /* ω from the frequency in Hz, or from the reduced frequency k = ω b / U (b the semichord). */
  m->omega = p->motion_frequency_hz > 0 ? 2 * M_PI * p->motion_frequency_hz
                                        : p->motion_reduced_frequency * p->U / (0.5 * p->chord);
  int rc = m->type == AE_MOTION_FILE ? load_file(m, p->motion_file, err) : AE_OK;
  if (rc) {
    ae_motion_free(m);
    return rc;
  }
  *out = m;
  return AE_OK;
}

void ae_motion_free(ae_motion *m) {
  if (!m) return;
  free(m->t);
  free(m->q);
  free(m->qd);
  free(m);
}

double ae_motion_initial(const ae_motion *m) {
  double q, qd, qdd;
  ae_motion_eval(m, m->type == AE_MOTION_FILE ? m->t[0] : m->start - 1.0, &q, &qd, &qdd);
  return q;
}

static size_t segment(const ae_motion *m, double t) {
  size_t lo = 0, hi = m->n - 1;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (m->t[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

void ae_motion_eval(const ae_motion *m, double t, double *q, double *qdot, double *qddot) {
  *qdot = *qddot = 0;
  switch (m->type) {
  case AE_MOTION_STEP:
    *q = m->mean + (t >= m->start ? m->amplitude : 0.0);
    return;
  case AE_MOTION_HARMONIC: {
    double s = t >= m->start ? m->omega * (t - m->start) : 0.0;
    *q = m->mean + m->amplitude * sin(s + m->phase);
    if (t >= m->start) {
      *qdot = m->amplitude * m->omega * cos(s + m->phase);
      *qddot = -m->amplitude * m->omega * m->omega * sin(s + m->phase);
    }
    return;
  }
  case AE_MOTION_FILE: {
    if (t <= m->t[0] || t >= m->t[m->n - 1]) { /* held at the end values, at rest */
      *q = t <= m->t[0] ? m->q[0] : m->q[m->n - 1];
      return;
    }
    size_t i = segment(m, t);
    double h = m->t[i + 1] - m->t[i], w = (t - m->t[i]) / h;
    *q = m->q[i] + w * (m->q[i + 1] - m->q[i]);
    if (m->has_rate) {
      *qdot = m->qd[i] + w * (m->qd[i + 1] - m->qd[i]);
      *qddot = (m->qd[i + 1] - m->qd[i]) / h;
    } else {
      *qdot = (m->q[i + 1] - m->q[i]) / h;
    }
    return;
  }
  }
  *q = 0;
}
