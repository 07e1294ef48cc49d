/* aesim — the output module's streaming half (src/output.c), internal to the library:
 * the files that ae_run and ae_sweep_run write while their runs go, because a trajectory
 * is too long to keep in memory. The layout is docs/output.md's, as for the whole-result
 * writers of aesim/output.h.
 *
 * Protocol: *_open creates FINAL.partial with every root attribute; then the run's rows
 * or the sweep's runs; then ae_output_run_finish + ae_output_close (run) or
 * ae_output_sweep_close (sweep); ae_output_abandon removes the partial file instead. One
 * thread only (HDF5). */
#ifndef AESIM_OUTPUT_STREAM_H
#define AESIM_OUTPUT_STREAM_H

#include <stddef.h>

#include "aesim/error.h"
#include "aesim/events.h"
#include "aesim/model.h"
#include "aesim/run.h"
#include "aesim/scenario.h"
#include "aesim/stats.h"
#include "aesim/sweep.h"

typedef struct ae_output ae_output;

/* kind = run: the root attributes and the empty /trajectory table, whose columns are time,
 * the states of m and its derived outputs (ae_model_outputs), in that order. */
int ae_output_run_open(const char *path, const ae_scenario *s, const ae_model *m,
                       const ae_polar *polar, ae_output **out, ae_error *err);
/* One trajectory row, in the column order above. */
int ae_output_run_sample(ae_output *o, const double *row, ae_error *err);
/* The /run group (statistics, final state) and, if ev, the /events group. */
int ae_output_run_finish(ae_output *o, const ae_run_result *res, const ae_events *ev,
                         ae_error *err);
/* The /statistics group of a finished ae_stats record (docs/output.md). */
int ae_output_run_statistics(ae_output *o, const ae_stats *st, ae_error *err);
/* Close: complete, or (failure not NULL) status = "failed" with failure as the reason.
 * o is freed in all cases. */
int ae_output_close(ae_output *o, const char *failure, ae_error *err);
/* Delete the partial file; FINAL is untouched. o (may be NULL) is freed. */
void ae_output_abandon(ae_output *o);

/* kind = sweep: the root attributes (r's parameter, values and names; s the base
 * scenario) and the /sweep group. */
int ae_output_sweep_open(const char *path, const ae_scenario *s, const ae_sweep_result *r,
                         ae_output **out, ae_error *err);
/* /sweep/runs/NNNN of row i: its trajectory (n_traj rows of time and the states of m) and,
 * if ev, its turning points. */
int ae_output_sweep_run(ae_output *o, size_t i, const ae_sweep_row *row, const ae_model *m,
                        const double *traj, size_t n_traj, const ae_events *ev, ae_error *err);
/* The rows table, verdicts and /sweep attributes; then close (failed if a run failed).
 * On a write error the partial file is removed. o is freed in all cases. */
int ae_output_sweep_close(ae_output *o, const ae_sweep_result *r, ae_error *err);

#endif
