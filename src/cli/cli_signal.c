/* aesim (program) — SIGINT, SIGTERM and SIGHUP during long work (issue 14).
 *
 * The first signal only sets a flag (sig_atomic_t, the one thing a handler may safely
 * write); the library polls it through its options at every integration step, stops,
 * and completes the file as status = "interrupted". A second signal means "now": the
 * default action is restored and the signal re-raised, so the process dies at once by
 * that signal, leaving at most the hidden temporary file, never a file at the final path
 * that looks complete. The flag lives here, in the program: the library keeps no mutable
 * global state. */
#define _POSIX_C_SOURCE 200809L

#include <signal.h>
#include <string.h>

#include "cli.h"

static volatile sig_atomic_t received = 0;

static void on_signal(int sig) {
  if (received) {
    signal(sig, SIG_DFL);
    raise(sig); /* delivered as soon as this handler returns */
    return;
  }
  received = sig;
}

void cli_signals_install(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART; /* a write to stdout or the file is not cut short */
  static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
  for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
    struct sigaction old;
    /* A signal ignored by the parent (nohup's SIGHUP) stays ignored. */
    if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(sigs[i], &sa, NULL);
  }
}

const volatile sig_atomic_t *cli_cancel_flag(void) { return &received; }

int cli_signal_received(void) { return received; }

const char *cli_signal_name(void) {
  switch (received) {
  case SIGINT: return "SIGINT";
  case SIGTERM: return "SIGTERM";
  case SIGHUP: return "SIGHUP";
  default: return "a signal";
  }
}
