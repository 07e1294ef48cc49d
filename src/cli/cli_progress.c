/* aesim (program) — progress bar on stderr, only when stderr is a terminal (a log or a pipe
 * stays clean). */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "cli.h"

void cli_progress_init(cli_progress *p, const char *label) {
  p->label = label;
  p->enabled = isatty(STDERR_FILENO);
  p->drawn = 0;
}

void cli_progress_update(void *user, size_t done, size_t total) {
  cli_progress *p = user;
  if (!p || !p->enabled) return;
  enum { WIDTH = 30 };
  if (total) {
    size_t fill = done * WIDTH / total;
    char bar[WIDTH + 1];
    for (size_t i = 0; i < WIDTH; i++) bar[i] = i < fill ? '#' : '.';
    bar[WIDTH] = '\0';
    fprintf(stderr, "\r%s [%s] %zu/%zu runs", p->label, bar, done, total);
  } else {
    fprintf(stderr, "\r%s: run %zu%-20s", p->label, done, "");
  }
  fflush(stderr);
  p->drawn = 1;
}

void cli_progress_end(cli_progress *p) {
  if (p->enabled && p->drawn) fprintf(stderr, "\r%-70s\r", "");
  p->drawn = 0;
}

int cli_parse_jobs(const char *text) {
  char *end;
  long j = strtol(text, &end, 10);
  if (end == text || *end || j < 1 || j > 4096) return -1;
  return (int)j;
}
