/* aesim (internal) — elapsed time for the results' wall_seconds. */
#ifndef AESIM_CLOCK_H
#define AESIM_CLOCK_H

/* Seconds on the monotonic clock (CLOCK_MONOTONIC: never set back, unlike the time of
 * day), from an arbitrary origin: only differences mean anything. */
double ae_clock_seconds(void);

#endif
