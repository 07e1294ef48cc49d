/* aesim — bifurcation sweeps of one scenario key (sweep.h). */
#include "aesim/sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aesim/model.h"
#include "parallel.h"
#include "aesim/scenario.h"
#include "clock.h"
#include "output_stream.h"

/* One value of the parameter, resolved and checked. */
typedef struct sweep_value {
  double value;
  ae_params p;
  ae_polar *own_polar; /* only when the parameter is a [polar] key */
  const ae_polar *polar;
} sweep_value;

/* A run's trajectory in memory: rows of (t, y[0..n_states)). */
typedef struct traj {
  size_t n, cap, width;
  double *data;
} traj;

/* One run (a row). Written by its job only; read by the calling thread after done(). */
typedef struct sweep_job {
  const sweep_value *v;
  ae_sweep_row *row;
  double *y0;          /* continuation: the start state (NULL: the scenario's) */
  double *y_final;
  size_t n_states;
  traj tr;
  ae_events *ev;       /* kept for the peaks table when trajectories are written */
  int resumed;         /* taken from the --resume file: not run again */
} sweep_job;

typedef struct sweep_ctx {
  const ae_sweep_options *o;
  sweep_job *jobs;
  size_t n_jobs;
  ae_output *out;      /* may be NULL: no file */
  int io_failed;
  ae_error io_err;
  const ae_model *names; /* a model of the first value: state names and units */
} sweep_ctx;

/* ---------------------------------------------------------------- one run */

static int traj_sample(void *user, double t, const double *y, ae_error *err) {
  traj *tr = user;
  if (tr->n == tr->cap) {
    size_t cap = tr->cap ? 2 * tr->cap : 1024;
    double *d = realloc(tr->data, cap * tr->width * sizeof *d);
    if (!d) return ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory (trajectory)");
    tr->data = d;
    tr->cap = cap;
  }
  double *row = tr->data + tr->n * tr->width;
  row[0] = t;
  memcpy(row + 1, y, (tr->width - 1) * sizeof *y);
  tr->n++;
  return 0;
}

static void fill_row(ae_sweep_row *r, const ae_events *ev, const ae_sim_stats *st) {
  const ae_events_summary *e = ae_events_result(ev);
  r->verdict = e->verdict;
  r->settled = e->settled;
  r->amplitude_x = e->amplitude_x;
  r->amplitude_theta = e->amplitude_theta;
  r->mean_x = e->mean_x;
  r->mean_theta = e->mean_theta;
  r->amplitude_y = e->amplitude_y;
  r->mean_y = e->mean_y;
  r->frequency_hz = e->frequency_hz;
  r->growth_rate = e->growth_rate;
  r->growth_rate_se = e->growth_rate_se;
  r->t_reached = st->t_reached;
  r->steps = st->steps;
  r->shedding_hz = e->shedding_hz;
  r->structure_hz = e->structure_hz;
}

/* The heave's Scruton number Sc = 2 m δ_s/(ρ D²), δ_s = 2π ζ_x the logarithmic decrement of
 * the structural damping, ζ_x = C_xx/(2 sqrt(K_xx M_xx)), D = geometry.area (the reference
 * dimension of the vortex models; EN 1991-1-4 Annex E's Sc with m the mass per unit span).
 * NaN when heave does not move. */
static double scruton_x(const ae_params *p) {
  double M = p->mass[AE_DOF_HEAVE][AE_DOF_HEAVE], K = p->stiffness[AE_DOF_HEAVE][AE_DOF_HEAVE];
  double C = p->damping[AE_DOF_HEAVE][AE_DOF_HEAVE];
  if (!(p->moving_dofs & AE_DOF_BIT(AE_DOF_HEAVE)) || !(M > 0) || !(K > 0) || !(p->area > 0))
    return NAN;
  double zeta = C / (2 * sqrt(K * M));
  return 2 * M * (2 * M_PI * zeta) / (p->rho * p->area * p->area);
}

/* Model, start state, event layer, integration: all local to this call. */
static int cancelled(const sweep_ctx *c) { return c->o->cancel && *c->o->cancel; }

static void run_job(const sweep_ctx *c, sweep_job *j) {
  ae_sweep_row *r = j->row;
  if (j->resumed) return;
  if (cancelled(c)) { /* interrupted before it started */
    r->status = AE_ERR_INTERRUPTED;
    snprintf(r->error, sizeof r->error, "not run: the sweep was interrupted");
    r->amplitude_x = r->amplitude_theta = r->amplitude_y = r->mean_x = r->mean_theta =
        r->mean_y = r->frequency_hz = r->growth_rate = r->growth_rate_se = NAN;
    return;
  }
  r->amplitude_x = r->amplitude_theta = r->amplitude_y = r->mean_x = r->mean_theta =
      r->mean_y = r->frequency_hz =
      r->growth_rate = r->growth_rate_se = r->shedding_hz = r->structure_hz = r->scruton_x = NAN;
  ae_error err;
  ae_model *m = NULL;
  double *y0 = NULL;
  int rc = ae_model_create(&j->v->p, j->v->polar, &m, &err);
  if (!rc && ae_model_nstates(m) != j->n_states)
    rc = ae_error_set(&err, AE_ERR_INPUT, NULL, 0, c->o->param,
                      "the value %g changes the number of states (%zu, not %zu): a sweep "
                      "cannot continue across it", j->v->value, ae_model_nstates(m), j->n_states);
  if (!rc) {
    y0 = malloc(j->n_states * sizeof *y0);
    if (!y0) rc = ae_error_set(&err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  }
  if (!rc && j->y0) memcpy(y0, j->y0, j->n_states * sizeof *y0);
  else if (!rc) rc = ae_model_initial_state(m, y0, &err);
  ae_events_config cfg;
  if (!rc) rc = ae_events_config_from_params(&j->v->p, j->v->polar, AE_STOP_STEADY, &cfg, &err);
  ae_sim_options so;
  ae_sim_options_from_params(&j->v->p, &so);
  so.cancel = c->o->cancel;
  ae_sim_stats st = {0};
  j->tr.width = 1 + j->n_states;
  ae_sim_observer inner = {.user = &j->tr, .sample = traj_sample};
  if (!rc) {
    memcpy(j->y_final, y0, j->n_states * sizeof *y0);
    rc = ae_events_simulate(m, y0, &so, &cfg, c->o->trajectories ? &inner : NULL, &j->ev,
                            j->y_final, &st, &err);
  }
  if (j->ev) fill_row(r, j->ev, &st);
  r->scruton_x = scruton_x(&j->v->p);
  r->status = rc;
  if (rc) ae_error_format(&err, r->error, sizeof r->error);
  if (!c->o->trajectories) {
    ae_events_free(j->ev);
    j->ev = NULL;
  }
  ae_model_free(m);
  free(y0);
}

static void sweep_job_fn(void *ctx, size_t i) {
  sweep_ctx *c = ctx;
  run_job(c, &c->jobs[i]);
}

/* ---------------------------------------------------------------- file */

/* On the calling thread: write what the run left, free it, report progress. */
static void sweep_done(void *ctx, size_t i, size_t n_done) {
  sweep_ctx *c = ctx;
  sweep_job *j = &c->jobs[i];
  if (c->out && c->o->trajectories && !c->io_failed && j->row->status != AE_ERR_INTERRUPTED &&
      ae_output_sweep_run(c->out, i, j->row, c->names, j->tr.data, j->tr.n, j->ev, &c->io_err))
    c->io_failed = 1;
  /* Each finished row reaches the disk now, not at the end (a sweep left overnight and
   * interrupted or killed keeps its rows; --resume continues from them). */
  if (c->out && !c->io_failed && j->row->status != AE_ERR_INTERRUPTED &&
      ae_output_sweep_row(c->out, i, j->row, c->names, j->y_final, &c->io_err))
    c->io_failed = 1;
  free(j->tr.data);
  j->tr = (traj){0};
  ae_events_free(j->ev);
  j->ev = NULL;
  if (c->o->progress) c->o->progress(c->o->progress_user, n_done, c->n_jobs);
}

/* ---------------------------------------------------------------- values */

/* The key's units from the key table; AE_ERR_INPUT for a malformed name. */
static int param_units(const char *param, char *units, size_t size, ae_error *err) {
  const char *dot = strchr(param, '.');
  if (!dot || dot == param || !dot[1] || strchr(param, '='))
    return ae_error_set(err, AE_ERR_INPUT, "--param", 0, param,
                        "'%s': expected section.key (e.g. flow.U)", param);
  snprintf(units, size, "?");
  for (size_t i = 0; i < ae_scenario_key_count(); i++) {
    ae_key_doc d;
    ae_scenario_key(i, &d);
    if (strlen(d.section) == (size_t)(dot - param) && !strncmp(d.section, param, (size_t)(dot - param)) &&
        !strcmp(d.key, dot + 1)) {
      snprintf(units, size, "%s", d.units);
      return AE_OK;
    }
  }
  return AE_OK; /* unknown: ae_scenario_load names it */
}

static double value_at(const ae_sweep_options *o, size_t k) {
  return o->n > 1 ? o->from + (o->to - o->from) * (double)k / (double)(o->n - 1) : o->from;
}

/* Resolve and check every value before any run: a bad value is an input error naming the
 * key, and nothing has been written. */
static int resolve_values(const char *path, const ae_sweep_options *o, const ae_polar *base,
                          sweep_value *v, ae_error *err) {
  const char **ov = malloc((o->n_sets + 1) * sizeof *ov);
  if (!ov) return ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  for (size_t i = 0; i < o->n_sets; i++) ov[i] = o->sets[i];
  int polar_key = !strncmp(o->param, "polar.", 6);
  int rc = AE_OK;
  char text[256];
  for (size_t k = 0; !rc && k < o->n; k++) {
    v[k].value = value_at(o, k);
    snprintf(text, sizeof text, "%s=%.17g", o->param, v[k].value);
    ov[o->n_sets] = text;
    ae_scenario *s = NULL;
    rc = ae_scenario_load(path, ov, o->n_sets + 1, &s, err);
    if (rc) break;
    v[k].p = *ae_scenario_params(s);
    if (polar_key) rc = ae_scenario_make_polar(s, &v[k].own_polar, err);
    v[k].polar = polar_key ? v[k].own_polar : base;
    ae_scenario_free(s);
  }
  free(ov);
  return rc;
}

/* ---------------------------------------------------------------- hysteresis */

/* Size of a row's settled motion: max(|x|/b, |θ|, |y|/b), 0 for a run that decayed to rest; NaN
 * when the row has no settled motion to compare. */
static double motion_size(const ae_sweep_row *r, double b) {
  if (r->status) return NAN;
  if (r->verdict == AE_VERDICT_DECAYING) return 0;
  /* lock_in is a vortex model's limit cycle (events.h) */
  if (r->verdict != AE_VERDICT_LIMIT_CYCLE && r->verdict != AE_VERDICT_LOCK_IN) return NAN;
  double ax = isfinite(r->amplitude_x) ? r->amplitude_x / b : 0;
  double at = isfinite(r->amplitude_theta) ? r->amplitude_theta : 0;
  double ay = isfinite(r->amplitude_y) ? r->amplitude_y / b : 0;
  return fmax(fmax(ax, at), ay);
}

static void find_hysteresis(ae_sweep_result *r, const sweep_value *v) {
  r->hysteresis_from = r->hysteresis_to = r->hysteresis_undetermined_at = NAN;
  r->hysteresis_undetermined = 0;
  if (!r->both_directions) return;
  size_t n = r->n;
  for (size_t k = 0; k < n; k++) {
    double b = 0.5 * v[k].p.chord;
    double up = motion_size(&r->rows[k], b), dn = motion_size(&r->rows[2 * n - 1 - k], b);
    if (isnan(up) || isnan(dn)) { /* a direction without a settled motion: cannot tell */
      if (!r->hysteresis_undetermined++) r->hysteresis_undetermined_at = v[k].value;
      continue;
    }
    if (!(fabs(up - dn) > 0.1 * fmax(up, dn))) continue;
    r->hysteresis_from = fmin(r->hysteresis_from, v[k].value);
    r->hysteresis_to = fmax(r->hysteresis_to, v[k].value); /* fmin/fmax skip the NaN */
  }
}

/* The range of values of the lock_in runs, per direction. */
static void find_lock_in(ae_sweep_result *r) {
  for (int d = 0; d < 2; d++) r->lock_in_from[d] = r->lock_in_to[d] = NAN;
  for (size_t k = 0; k < r->n_rows; k++) {
    const ae_sweep_row *w = &r->rows[k];
    if (w->status || w->verdict != AE_VERDICT_LOCK_IN) continue;
    int d = w->direction > 0 ? 0 : 1;
    r->lock_in_from[d] = fmin(r->lock_in_from[d], w->value);
    r->lock_in_to[d] = fmax(r->lock_in_to[d], w->value); /* fmin/fmax skip the NaN */
  }
}

/* ---------------------------------------------------------------- public */

static void run_chain(sweep_ctx *c) {
  for (size_t i = 0; i < c->n_jobs; i++) {
    sweep_job *j = &c->jobs[i];
    /* Start where the previous run ended; after a failure, from the scenario's state. */
    if (j->resumed) {
      /* its row and final state come from the --resume file */
    } else if (i > 0 && c->jobs[i - 1].row->status == AE_OK) {
      const sweep_job *prev = &c->jobs[i - 1];
      memcpy(j->y0, prev->y_final, j->n_states * sizeof *j->y0);
      for (size_t k = 0; k < j->n_states; k++) /* the work integrals restart */
        if (ae_model_state(c->names, k)->owner == AE_STATE_DIAGNOSTIC) j->y0[k] = 0;
    } else {
      j->y0 = NULL;
    }
    run_job(c, j);
    sweep_done(c, i, i + 1);
  }
}

/* --resume: the earlier file's finished rows fill their slots and are not run again. */
static int resume_rows(sweep_ctx *c, ae_sweep_result *r, const ae_scenario *base, double *buf,
                       size_t n_states, ae_error *err) {
  unsigned char *done = calloc(r->n_rows + 1, 1);
  if (!done) return ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  size_t n_done = 0;
  int rc = ae_output_sweep_resume(c->o->resume, base, r, c->names, r->rows, buf, 2 * n_states,
                                  done, &n_done, err);
  for (size_t i = 0; !rc && i < c->n_jobs; i++) c->jobs[i].resumed = done[i];
  r->n_resumed = rc ? 0 : n_done;
  free(done);
  return rc;
}

static int setup_jobs(sweep_ctx *c, ae_sweep_result *r, sweep_value *v, size_t n_states,
                      double *buf, ae_error *err) {
  (void)err;
  for (size_t i = 0; i < c->n_jobs; i++) {
    size_t k = i < r->n ? i : 2 * r->n - 1 - i;
    sweep_job *j = &c->jobs[i];
    j->v = &v[k];
    j->row = &r->rows[i];
    j->row->value = v[k].value;
    j->row->direction = i < r->n ? 1 : -1;
    j->n_states = n_states;
    j->y_final = buf + 2 * i * n_states;
    j->y0 = r->continuation ? buf + (2 * i + 1) * n_states : NULL;
  }
  return AE_OK;
}

int ae_sweep_run(const char *path, const ae_sweep_options *o, const char *output_path,
                 ae_sweep_result **out, ae_error *err) {
  *out = NULL;
  double t0 = ae_clock_seconds();
  if (o->n < 1 || o->n > 1000000 || !isfinite(o->from) || !isfinite(o->to))
    return ae_error_set(err, AE_ERR_INPUT, "--param", 0, o->param, "need 1 to 1e6 finite values");
  ae_sweep_result *r = calloc(1, sizeof *r);
  if (!r) return ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  snprintf(r->param, sizeof r->param, "%s", o->param);
  r->from = o->from;
  r->to = o->to;
  r->n = o->n;
  r->both_directions = o->both_directions;
  r->continuation = o->continuation || o->both_directions;
  r->n_rows = r->both_directions ? 2 * o->n : o->n;
  int rc = param_units(o->param, r->units, sizeof r->units, err);
  ae_scenario *base = NULL;
  ae_polar *polar = NULL;
  ae_model *names = NULL;
  sweep_value *v = NULL;
  double *buf = NULL;
  sweep_ctx c = {.o = o, .n_jobs = r->n_rows};
  if (!rc) rc = ae_scenario_load(path, o->sets, o->n_sets, &base, err);
  if (!rc) rc = ae_scenario_make_polar(base, &polar, err);
  if (!rc) {
    v = calloc(o->n, sizeof *v);
    r->rows = calloc(r->n_rows, sizeof *r->rows);
    c.jobs = calloc(r->n_rows, sizeof *c.jobs);
    if (!v || !r->rows || !c.jobs) rc = ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  }
  if (!rc) rc = resolve_values(path, o, polar, v, err);
  if (!rc) rc = ae_model_create(&v[0].p, v[0].polar, &names, err);
  size_t N = names ? ae_model_nstates(names) : 0;
  if (!rc) {
    snprintf(r->aero_model, sizeof r->aero_model, "%s", ae_model_aero_name(names));
    snprintf(r->polar, sizeof r->polar, "%s", ae_polar_name(v[0].polar));
    buf = calloc(2 * r->n_rows * N, sizeof *buf);
    if (!buf) rc = ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  }
  if (!rc) rc = setup_jobs(&c, r, v, N, buf, err);
  c.names = names;
  if (!rc && o->resume && o->trajectories)
    rc = ae_error_set(err, AE_ERR_INPUT, "--resume", 0, NULL,
                      "--resume cannot add trajectories to the rows it takes from the earlier "
                      "file: run without --trajectories");
  if (!rc && o->resume) rc = resume_rows(&c, r, base, buf, N, err);
  if (!rc && output_path) rc = ae_output_sweep_open(output_path, base, r, &c.out, err);
  if (!rc) {
    if (r->continuation) run_chain(&c);
    else rc = ae_parallel_run(c.n_jobs, o->jobs > 0 ? o->jobs : ae_parallel_cpus(), sweep_job_fn, sweep_done, &c, err);
  }
  if (!rc && c.io_failed) {
    rc = c.io_err.code ? c.io_err.code : AE_ERR_IO;
    if (err) *err = c.io_err;
  }
  if (!rc) {
    for (size_t i = 0; i < r->n_rows; i++) {
      if (r->rows[i].status == AE_ERR_INTERRUPTED) r->interrupted = 1;
      else r->n_finished++;
    }
    find_hysteresis(r, v);
    find_lock_in(r);
    r->wall_seconds = ae_clock_seconds() - t0;
  }
  if (c.out) {
    if (!rc) rc = ae_output_sweep_close(c.out, r, err);
    else ae_output_abandon(c.out);
  }
  int interrupted = !rc && r->interrupted;
  for (size_t i = 0; c.jobs && i < c.n_jobs; i++) {
    free(c.jobs[i].tr.data);
    ae_events_free(c.jobs[i].ev);
  }
  for (size_t k = 0; v && k < o->n; k++) ae_polar_free(v[k].own_polar);
  free(c.jobs);
  free(v);
  free(buf);
  ae_model_free(names);
  ae_polar_free(polar);
  ae_scenario_free(base);
  if (rc) {
    ae_sweep_free(r);
    return rc;
  }
  *out = r;
  if (interrupted)
    return ae_error_set(err, AE_ERR_INTERRUPTED, NULL, 0, NULL,
                        "interrupted with %zu of %zu rows finished", r->n_finished, r->n_rows);
  return AE_OK;
}

void ae_sweep_free(ae_sweep_result *r) {
  if (!r) return;
  free(r->rows);
  free(r);
}
