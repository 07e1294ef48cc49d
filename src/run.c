/* aesim — one run: scenario → model → CVODE → HDF5. */
#include "aesim/run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aesim/events.h"
#include "aesim/h5out.h"
#include "aesim/model.h"
#include "clock.h"

/* The sample observer: one trajectory row per sample (time, states, derived outputs). */
typedef struct sampler {
  const ae_model *model;
  ae_h5_table *table;
  double *row;
  size_t n_states, n_out;
  ae_run_result *res;
} sampler;

static int sample(void *user, double t, const double *y, ae_error *err) {
  sampler *s = user;
  s->row[0] = t;
  memcpy(s->row + 1, y, s->n_states * sizeof *y);
  int rc = ae_model_outputs(s->model, t, y, s->row + 1 + s->n_states, err);
  if (rc) return rc;
  for (size_t i = 0; i < ae_model_ndofs(s->model); i++) {
    const ae_dof *d = ae_model_dof(s->model, i);
    s->res->peak_abs[d->kind] = fmax(s->res->peak_abs[d->kind], fabs(y[d->q]));
  }
  s->res->peak_abs_x = s->res->peak_abs[AE_DOF_HEAVE];
  s->res->peak_abs_theta = s->res->peak_abs[AE_DOF_PITCH];
  s->res->n_samples++;
  s->res->t_reached = t;
  return ae_h5_table_append(s->table, s->row, err);
}

static int write_header(ae_h5 *h, const ae_scenario *s, const ae_model *m, const ae_polar *polar,
                        ae_error *err) {
  int rc = 0;
  const ae_params *p = ae_scenario_params(s);
  if (!rc) rc = ae_h5_attr_string(h, "/", "kind", "run", err);
  if (!rc) rc = ae_h5_attr_string(h, "/", "scenario_name", ae_scenario_name(s), err);
  if (!rc) rc = ae_h5_attr_string(h, "/", "scenario_path", ae_scenario_path(s), err);
  if (!rc) rc = ae_h5_attr_string(h, "/", "scenario", ae_scenario_text(s), err);
  if (!rc) rc = ae_h5_attr_string(h, "/", "aero_model", ae_model_aero_name(m), err);
  if (!rc) rc = ae_h5_attr_string(h, "/", "polar", ae_polar_name(polar), err);
  if (!rc) rc = ae_h5_attr_double(h, "/", "U", p->U, err);
  if (!rc) rc = ae_h5_attr_double(h, "/", "chord", p->chord, err);
  if (!rc) rc = ae_h5_attr_double(h, "/", "t_end", p->t_end, err);
  return rc;
}

static int write_footer(ae_h5 *h, const ae_run_result *res, const ae_model *m,
                        const ae_events *ev, ae_error *err) {
  int rc = ae_h5_group(h, "/run", err);
  const ae_sim_stats *st = &res->stats;
  if (!rc) rc = ae_h5_attr_double(h, "/run", "t_reached", res->t_reached, err);
  if (!rc) rc = ae_h5_attr_double(h, "/run", "wall_seconds", res->wall_seconds, err);
  if (!rc) rc = ae_h5_attr_int(h, "/run", "steps", st->steps, err);
  if (!rc) rc = ae_h5_attr_int(h, "/run", "rhs_evals", st->rhs_evals + st->lin_rhs_evals, err);
  if (!rc) rc = ae_h5_attr_int(h, "/run", "jac_evals", st->jac_evals, err);
  if (!rc) rc = ae_h5_attr_int(h, "/run", "newton_iters", st->newton_iters, err);
  if (!rc) rc = ae_h5_attr_int(h, "/run", "newton_conv_fails", st->newton_conv_fails, err);
  if (!rc) rc = ae_h5_attr_int(h, "/run", "err_test_fails", st->err_test_fails, err);
  if (!rc) rc = ae_h5_attr_double(h, "/run", "last_step", st->h_last, err);
  if (!rc) rc = ae_h5_attr_double(h, "/run", "peak_abs_x", res->peak_abs_x, err);
  if (!rc) rc = ae_h5_attr_double(h, "/run", "peak_abs_theta", res->peak_abs_theta, err);
  size_t n = ae_model_nstates(m);
  if (!rc) rc = ae_h5_write_doubles(h, "/run/final_state", 1, &n, res->y_final, "",
                                    "state at t_reached, in the order of /run/state_names", err);
  const char *names[AE_MAX_STATES];
  for (size_t i = 0; i < n; i++) names[i] = res->state_names[i];
  if (!rc) rc = ae_h5_write_strings(h, "/run/state_names", n, names, "state names", err);
  if (!rc && ev) rc = ae_events_write(ev, h, "/events", err);
  return rc;
}

static void copy_events(ae_run_result *res, const ae_events *ev) {
  const ae_events_summary *e = ae_events_result(ev);
  res->events = *e;
  res->verdict = e->verdict;
  res->growth_rate = e->growth_rate;
  res->frequency_hz = e->frequency_hz;
  res->amplitude_x = e->amplitude_x;
  res->amplitude_theta = e->amplitude_theta;
}

int ae_run(const ae_scenario *s, const char *output_path, ae_run_result *res, ae_error *err) {
  memset(res, 0, sizeof *res);
  double t0 = ae_clock_seconds();
  const ae_params *p = ae_scenario_params(s);
  res->t_end = p->t_end;
  ae_polar *polar = NULL;
  ae_model *m = NULL;
  ae_h5 *h = NULL;
  double *buf = NULL;
  int rc = ae_scenario_make_polar(s, &polar, err);
  if (!rc) rc = ae_model_create(p, polar, &m, err);
  size_t n = m ? ae_model_nstates(m) : 0, n_out = m ? ae_model_noutputs(m) : 0;
  if (!rc && n > AE_MAX_STATES)
    rc = ae_error_set(err, AE_ERR_INPUT, NULL, 0, NULL, "%zu states: at most %d", n, AE_MAX_STATES);
  if (!rc) {
    buf = calloc(2 * n + 2 * (1 + n + n_out), sizeof *buf);
    if (!buf) rc = ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  }
  double *y0 = buf, *ydot = buf ? buf + n : NULL, *row = buf ? buf + 2 * n : NULL;
  if (!rc) rc = ae_model_initial_state(m, y0, err);
  /* The RHS at the initial state: a refusing polar or a bad state fails here, before any
   * file exists. */
  if (!rc) rc = ae_model_rhs(m, 0.0, y0, ydot, err);
  ae_events_config ecfg;
  if (!rc) rc = ae_events_config_from_params(p, polar, AE_STOP_NEVER, &ecfg, err);
  ae_events *ev = NULL;
  if (!rc) rc = ae_events_create(m, &ecfg, y0, &ev, err);
  if (rc) goto done;
  res->n_states = n;
  snprintf(res->aero_model, sizeof res->aero_model, "%s", ae_model_aero_name(m));
  for (size_t i = 0; i < n; i++)
    snprintf(res->state_names[i], sizeof res->state_names[i], "%s", ae_model_state_name(m, i));

  const char *path = output_path && *output_path ? output_path : p->output_path;
  rc = ae_h5_create(path, &h, err);
  if (!rc) rc = write_header(h, s, m, polar, err);
  /* Trajectory channels: time, the states, the derived outputs. */
  ae_channel *ch = calloc(1 + n + n_out, sizeof *ch);
  if (!rc && !ch) rc = ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  ae_h5_table *table = NULL;
  if (!rc) {
    ch[0] = (ae_channel){"time", "s", "simulated time"};
    for (size_t i = 0; i < n; i++)
      ch[1 + i] = (ae_channel){ae_model_state_name(m, i), ae_model_state_units(m, i), "state"};
    for (size_t i = 0; i < n_out; i++) ch[1 + n + i] = *ae_model_output_channel(m, i);
    rc = ae_h5_table_create(h, "/trajectory", ch, 1 + n + n_out, &table, err);
  }
  free(ch);
  if (rc) {
    if (h) ae_h5_abandon(h);
    h = NULL;
    goto done;
  }
  sampler smp = {.model = m, .table = table, .row = row, .n_states = n, .n_out = n_out, .res = res};
  ae_sim_observer inner = {.user = &smp, .sample = sample}, obs;
  ae_events_observer(ev, &inner, &obs);
  ae_sim_options o;
  ae_sim_options_from_params(p, &o);
  ae_error run_err;
  ae_error_clear(&run_err);
  memcpy(res->y_final, y0, n * sizeof *y0);
  int run_rc = ae_simulate(m, y0, &o, &obs, res->y_final, &res->stats, &run_err);
  /* A run ended by the event layer at a root (a limit, a settled verdict) stops between
   * samples: its final state becomes the last trajectory row, as at t_end. */
  if (run_rc == AE_OK && res->stats.t_reached > res->t_reached)
    run_rc = sample(&smp, res->stats.t_reached, res->y_final, &run_err);
  res->wall_seconds = ae_clock_seconds() - t0;
  if (res->stats.t_reached > res->t_reached) res->t_reached = res->stats.t_reached;
  ae_events_finish(ev, res->t_reached, res->y_final, p->t_end);
  copy_events(res, ev);
  ae_error foot_err;
  int foot_rc = write_footer(h, res, m, ev, &foot_err);
  if (run_rc == AE_OK && foot_rc == AE_OK) {
    rc = ae_h5_close(h, AE_H5_COMPLETE, NULL, err);
  } else {
    char msg[1200];
    ae_error_format(run_rc ? &run_err : &foot_err, msg, sizeof msg);
    rc = run_rc ? run_rc : foot_rc;
    if (err) *err = run_rc ? run_err : foot_err;
    ae_error tmp;
    ae_h5_close(h, AE_H5_FAILED, msg, &tmp);
  }
  h = NULL;
  snprintf(res->output_path, sizeof res->output_path, "%s", path);
done:
  ae_events_free(ev);
  res->status = rc;
  if (!res->wall_seconds) res->wall_seconds = ae_clock_seconds() - t0;
  free(buf);
  ae_model_free(m);
  ae_polar_free(polar);
  return rc;
}
