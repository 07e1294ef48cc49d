/* aesim — a named output channel: what a column of a result table means.
 *
 * Models, aero models, the event layer and the analyses declare their results as channels;
 * the output module writes each one as a dataset with these three attributes. */
#ifndef AESIM_CHANNEL_H
#define AESIM_CHANNEL_H

typedef struct ae_channel {
  const char *name;        /* dataset name, e.g. "alpha" */
  const char *units;       /* SI units, e.g. "rad", "N/m" */
  const char *description; /* one sentence */
} ae_channel;

#endif
