/* aesim (program) — `aesim random`: the linear random response to the scenario's
 * turbulence (random.h) — standard deviations from the Lyapunov equation beside the
 * frequency-domain integral, Rice's zero-level crossing rate and Davenport's peak factor —
 * a table on stdout, an HDF5 file and a --json summary; with --run the nonlinear run of the
 * same scenario, its measured statistics beside the prediction with their 3-sigma intervals. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aesim/output.h"
#include "aesim/random.h"
#include "aesim/run.h"
#include "aesim/scenario.h"
#include "cli.h"
#include "json.h"

static const char RANDOM_USAGE[] =
    "usage: aesim random SCENARIO [--set section.key=value ...] [-o OUT.h5] [--json] [--run]\n"
    "\n"
    "Linear random response to the scenario's continuous turbulence ([gust] type =\n"
    "turbulence): the model linearised about its equilibrium in the undisturbed flow,\n"
    "augmented with the shaping filters of the Dryden (exact) or von Karman (rational\n"
    "approximation) spectra, the state covariance from the Lyapunov equation (Bartels-\n"
    "Stewart), the standard deviation of every state and output beside the frequency-domain\n"
    "integral, Rice's up-crossing rate of the mean level and Davenport's peak factor over\n"
    "t_end - statistics.burn_in (docs/models.md).\n"
    "\n"
    "  --set S.K=V        override a scenario key (repeatable)\n"
    "  -o, --output PATH  HDF5 file (default NAME_random.h5)\n"
    "  --json             JSON summary on stdout instead of the table\n"
    "  --run              also run the nonlinear scenario (its file: [output] path) and show\n"
    "                     its measured std +- 3 standard errors beside the prediction\n"
    "\n"
    "exit codes: 0 ok, 1 usage, 2 bad input, 3 numerical failure (e.g. unstable), 4 I/O\n";

typedef struct random_args {
  cli_common c;
  int run;
} random_args;

static int random_option(void *ctx, const char *opt, const char *val) {
  (void)val;
  random_args *a = ctx;
  if (strcmp(opt, "--run")) return CLI_OPT_UNKNOWN;
  a->run = 1;
  return CLI_OPT_FLAG;
}

/* The measured statistics of a prediction's output (NULL when not run or not a channel). */
static const ae_stats_summary *measured(const ae_run_result *res, const char *name) {
  if (!res || !res->have_stats) return NULL;
  for (size_t i = 0; i < res->n_stats; i++)
    if (!strcmp(res->stats_name[i], name)) return &res->statistics[i];
  return NULL;
}

static void print_table(const ae_scenario *s, const ae_random_result *r, const ae_run_result *res) {
  printf("%s: linear random response at U = %g m/s (%zu model + %zu filter states), peak "
         "factors over T = %g s\n", ae_scenario_name(s), r->U, r->n_model, r->n_filter, r->duration);
  printf("%-10s %-8s %12s %12s %12s %10s %8s %12s", "output", "units", "mean", "std", "std (freq)",
         "nu0 [Hz]", "peak g", "expected max");
  if (res) printf(" %12s %10s %8s", "measured std", "+-3 se", "ratio");
  printf("\n");
  for (size_t i = 0; i < r->n_out; i++) {
    const ae_random_output *o = &r->out[i];
    if (!(o->std > 0)) continue;
    printf("%-10s %-8s %12.5g %12.5g %12.5g %10.4g %8.3f %12.5g", o->name, o->units, o->mean, o->std,
           o->std_freq, o->nu0, o->peak_factor, o->expected_max);
    const ae_stats_summary *m = measured(res, o->name);
    if (m) printf(" %12.5g %10.2g %8.4f%s", m->std, 3 * m->std_se, m->std / o->std,
                  fabs(m->std - o->std) <= 3 * m->std_se ? "" : "  outside");
    printf("\n");
  }
  printf("nu0 = inf: the output follows the white-noise part of the gust's rate (Dryden w loads)\n");
}

static void print_json(const ae_scenario *s, const ae_random_result *r, const ae_run_result *res,
                       const char *path) {
  json_writer w = {.f = stdout};
  json_begin_object(&w, NULL);
  json_string(&w, "scenario", ae_scenario_name(s));
  json_string(&w, "status", "ok");
  json_number(&w, "U", r->U);
  json_number(&w, "duration", r->duration);
  json_int(&w, "model_states", (long)r->n_model);
  json_int(&w, "filter_states", (long)r->n_filter);
  json_begin_object(&w, "outputs");
  for (size_t i = 0; i < r->n_out; i++) {
    const ae_random_output *o = &r->out[i];
    json_begin_object(&w, o->name);
    json_string(&w, "units", o->units);
    json_number(&w, "mean", o->mean);
    json_number(&w, "std", o->std);
    json_number(&w, "std_frequency_domain", o->std_freq);
    json_number(&w, "std_rate", o->std_rate);
    json_number(&w, "nu0", o->nu0);
    json_number(&w, "peak_factor", o->peak_factor);
    json_number(&w, "expected_max", o->expected_max);
    const ae_stats_summary *m = measured(res, o->name);
    if (m) {
      json_begin_object(&w, "measured");
      json_number(&w, "mean", m->mean);
      json_number(&w, "std", m->std);
      json_number(&w, "std_se", m->std_se);
      json_number(&w, "max", m->max);
      json_end_object(&w);
    }
    json_end_object(&w);
  }
  json_end_object(&w);
  json_string(&w, "output", path);
  if (res) json_string(&w, "run_output", res->output_path);
  json_end_object(&w);
}

int cli_random(int argc, char **argv) {
  random_args a = {0};
  cli_spec spec = {.cmd = "random", .usage = RANDOM_USAGE, .option = random_option, .ctx = &a};
  int rc = cli_parse_args(argc, argv, &spec, &a.c);
  if (rc) {
    free(a.c.sets);
    return rc < 0 ? EXIT_OK : rc;
  }
  ae_error err;
  ae_error_clear(&err);
  ae_scenario *s = NULL;
  ae_random_result *r = NULL;
  ae_run_result *res = NULL;
  int status = ae_scenario_load(a.c.scenario, a.c.sets, a.c.n_sets, &s, &err);
  if (!status) status = ae_random_predict(s, &r, &err);
  char path[1100];
  if (a.c.output) snprintf(path, sizeof path, "%s", a.c.output);
  else cli_default_output(a.c.scenario, "random", path, sizeof path);
  if (!status) status = ae_output_random(path, s, r, &err);
  if (!status && a.run) {
    res = malloc(sizeof *res);
    if (!res) status = ae_error_set(&err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
    else status = ae_run(s, NULL, res, &err);
    if (!status && !res->have_stats)
      fprintf(stderr, "aesim random: the run has no statistics ([statistics] enabled = no)\n");
  }
  if (status) cli_report("random", &err);
  else if (a.c.json) print_json(s, r, res, path);
  else {
    print_table(s, r, res);
    printf("-> %s%s%s\n", path, res ? ", run -> " : "", res ? res->output_path : "");
  }
  free(res);
  ae_random_free(r);
  ae_scenario_free(s);
  free(a.c.sets);
  return cli_exit_code(status);
}
