/* A worked example of the C API: run a scenario and read its verdict, the dof table and the
 * linear analysis at its speed. Build against an installed aesim:
 *   cc example_run.c $(pkg-config --cflags --libs aesim) -o example_run
 *   ./example_run /usr/local/share/aesim/scenarios/naca0012_below_flutter.ini out.h5 */
#include <stdio.h>
#include <stdlib.h>

#include "aesim/linear.h"
#include "aesim/model.h"
#include "aesim/run.h"
#include "aesim/scenario.h"

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s SCENARIO OUT.h5\n", argv[0]);
    return 1;
  }
  ae_error err;
  ae_scenario *s = NULL;
  ae_polar *polar = NULL;
  ae_model *m = NULL;
  ae_run_result res;
  char msg[2048];
  if (ae_scenario_load(argv[1], NULL, 0, &s, &err) || ae_run(s, argv[2], &res, &err) ||
      ae_scenario_make_polar(s, &polar, &err) ||
      ae_model_create(ae_scenario_params(s), polar, &m, &err)) {
    ae_error_format(&err, msg, sizeof msg);
    fprintf(stderr, "error: %s\n", msg);
    return 2;
  }
  printf("verdict %s, growth rate %.6g 1/s, frequency %.6g Hz\n", ae_verdict_name(res.verdict),
         res.growth_rate, res.frequency_hz);
  for (size_t i = 0; i < ae_model_ndofs(m); i++) {
    const ae_dof *d = ae_model_dof(m, i);
    printf("dof %s (%s): %s, final value %.6g %s\n", d->name, d->long_name,
           d->moving ? "moving" : "locked", res.y_final[d->q], d->units);
  }
  ae_linear_point *pt = malloc(sizeof *pt);
  if (pt && ae_linear_at_speed(m, ae_scenario_params(s)->U, NULL, pt, &err) == 0)
    for (size_t k = 0; k < pt->n; k++)
      printf("eigenvalue %zu: %.6g %+.6gi 1/s\n", k, creal(pt->lambda[k]), cimag(pt->lambda[k]));
  free(pt);
  ae_model_free(m);
  ae_polar_free(polar);
  ae_scenario_free(s);
  return 0;
}
