/* The library's side of interrupts and guards (issue 14): a cancellation flag in the
 * options stops ae_simulate at the next step (not at the next sample, not at t_end), the
 * step budget holds at every step even with one sample for the whole run, and
 * ae_run_cancellable completes its file as status = "interrupted". No signal is involved:
 * the flag is what a handler would set. */
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "aesim/run.h"
#include "aesim/simulate.h"
#include "check.h"
#include "fixture.h"

typedef struct watcher {
  volatile sig_atomic_t *flag;
  double t_cancel;
  double t_last;
  int samples;
} watcher;

/* Sets the flag at the first sample at or after t_cancel, as a SIGINT would. */
static int watch(void *user, double t, const double *y, ae_error *err) {
  (void)y;
  (void)err;
  watcher *w = user;
  w->t_last = t;
  w->samples++;
  if (t >= w->t_cancel) *w->flag = 1;
  return 0;
}

int main(void) {
  const char *root = getenv("AESIM_SOURCE_ROOT");
  char path[1024];
  snprintf(path, sizeof path, "%s/scenarios/naca0012_above_flutter.ini", root ? root : ".");
  ae_error err;
  ae_scenario *s = NULL;
  const char *sets[] = {"run.t_end=100", "run.output_interval=0.5"};
  CHECK(ae_scenario_load(path, sets, 2, &s, &err) == 0, "load naca0012_above_flutter.ini, t_end 100 s");
  ae_polar *polar = NULL;
  ae_model *m = NULL;
  CHECK(s && ae_scenario_make_polar(s, &polar, &err) == 0 &&
            ae_model_create(ae_scenario_params(s), polar, &m, &err) == 0,
        "model");
  if (!m) return check_done();
  size_t n = ae_model_nstates(m);
  double y0[AE_MAX_STATES], yf[AE_MAX_STATES];
  ae_model_initial_state(m, y0, &err);

  /* Cancel at t = 2 s: the run ends there, with one more sample at most and far fewer
   * steps than a run to t_end. */
  volatile sig_atomic_t flag = 0;
  watcher w = {.flag = &flag, .t_cancel = 2.0};
  ae_sim_observer obs = {.user = &w, .sample = watch};
  ae_sim_options o;
  ae_sim_options_from_params(ae_scenario_params(s), &o);
  CHECK(o.cancel == NULL, "ae_sim_options_from_params leaves cancel NULL");
  o.cancel = &flag;
  ae_sim_stats st;
  int rc = ae_simulate(m, y0, &o, &obs, yf, &st, &err);
  CHECK(rc == AE_ERR_INTERRUPTED, "a set flag ends ae_simulate with AE_ERR_INTERRUPTED");
  printf("     (stopped at t = %.9g s after %ld steps, %d samples; %s)\n", st.t_reached, st.steps,
         w.samples, err.msg);
  CHECK(st.t_reached >= 2.0 && st.t_reached < 2.0 + 0.5, "stopped right after the sample at 2 s, before the next");
  CHECK(w.samples == 5, "no sample after the cancellation (0, 0.5, 1, 1.5, 2)");
  int finite = 1;
  for (size_t i = 0; i < n; i++) finite &= isfinite(yf[i]);
  CHECK(finite, "y_final is the last completed step (finite)");

  /* The same run to t_end: the cancelled one used a small part of its steps. */
  ae_sim_stats full;
  o.cancel = NULL;
  w = (watcher){.flag = &flag, .t_cancel = 1e300};
  CHECK(ae_simulate(m, y0, &o, &obs, yf, &full, &err) == 0, "the uncancelled run reaches t_end");
  CHECK(st.steps < full.steps / 10, "the cancelled run took under a tenth of the steps");

  /* A flag set before the start: nothing but the initial sample. */
  flag = 1;
  o.cancel = &flag;
  w = (watcher){.flag = &flag, .t_cancel = 0};
  rc = ae_simulate(m, y0, &o, &obs, yf, &st, &err);
  CHECK(rc == AE_ERR_INTERRUPTED && w.samples == 1 && st.t_reached == 0,
        "a flag set before the start: only t = 0");

  /* The step budget holds at every step: one sample for the whole run (output_interval =
   * t_end), a budget of 300 steps. The old check at samples only let it run to t_end. */
  o.cancel = NULL;
  o.output_interval = o.t_end;
  o.max_steps = 300;
  w = (watcher){.flag = &flag, .t_cancel = 1e300};
  rc = ae_simulate(m, y0, &o, &obs, yf, &st, &err);
  CHECK(rc == AE_ERR_SOLVER && st.steps <= 300 && st.t_reached < o.t_end,
        "max_steps = 300 with one sample per run: stopped at 300 steps");
  printf("     (%ld steps, t = %.6g s: %s)\n", st.steps, st.t_reached, err.msg);
  CHECK(strstr(err.msg, "step budget of 300 steps") != NULL, "the message names the budget");

  /* ae_run_cancellable with the flag set: the file is completed as interrupted. */
  char dir[] = "/tmp/aesim_cancel_XXXXXX", out[128];
  if (!mkdtemp(dir)) return 1;
  snprintf(out, sizeof out, "%s/int.h5", dir);
  flag = 1;
  ae_run_result res;
  rc = ae_run_cancellable(s, out, &flag, &res, &err);
  CHECK(rc == AE_ERR_INTERRUPTED && !strcmp(res.output_path, out), "ae_run_cancellable: AE_ERR_INTERRUPTED, file named");
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  hid_t f = H5Fopen(out, H5F_ACC_RDONLY, H5P_DEFAULT);
  char buf[512];
  CHECK(f >= 0 && read_string_attr(f, "status", buf, sizeof buf) == 0 && !strcmp(buf, "interrupted"),
        "the file is at its final path with status = interrupted");
  CHECK(f >= 0 && read_string_attr(f, "interruption", buf, sizeof buf) == 0 &&
            strstr(buf, "interrupted at t = 0 s"),
        "and says where: interrupted at t = 0 s");
  if (f >= 0) H5Fclose(f);
  unlink(out);
  rmdir(dir);

  ae_model_free(m);
  ae_polar_free(polar);
  ae_scenario_free(s);
  return check_done();
}
