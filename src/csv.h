/* aesim (internal) — the one reader of numeric CSV tables: polars (polar.c) and gust
 * records (gust.c).
 *
 * The format: an optional UTF-8 byte-order mark; lines ending in LF or CRLF; blanks
 * (spaces, tabs) at either end of a line ignored; blank lines and lines whose first
 * non-blank character is '#' are comments. The first other line is the header: exactly the
 * first k column names of the format, comma-separated, for one k from n_required to
 * n_columns. Every later line is a data row of exactly k comma-separated fields, each a
 * finite decimal number (strtod; blanks around it allowed). Anything else is refused with
 * the file, the line, the column and what was expected; so is a line longer than
 * AE_CSV_MAX_LINE characters, a NUL byte, and a file beyond the format's row or byte
 * limit: a file is never read unboundedly. The file is streamed, not held in memory. */
#ifndef AESIM_CSV_H
#define AESIM_CSV_H

#include <stddef.h>

#include "aesim/error.h"

#define AE_CSV_MAX_COLS 8
#define AE_CSV_MAX_LINE 4096

typedef struct ae_csv_format {
  const char *what;           /* the kind of file, in messages: "polar file" */
  const char *const *columns; /* the column names, in order; NULL: any header of 1 to
                                 AE_CSV_MAX_COLS names (the caller maps them, names[]) */
  size_t n_required;          /* a header names the first k columns, */
  size_t n_columns;           /*   n_required <= k <= n_columns <= AE_CSV_MAX_COLS */
  const char *header_note;    /* units, after the expected headers ("alpha in degrees"), or NULL */
  size_t min_rows, max_rows;  /* data rows */
  size_t max_bytes;           /* 0: no limit */
} ae_csv_format;

typedef struct ae_csv_table {
  size_t n_cols;                /* columns the header names (k) */
  size_t n_rows;                /* data rows */
  double *col[AE_CSV_MAX_COLS]; /* col[j][i]: column j of row i (NULL for j >= n_cols) */
  char names[AE_CSV_MAX_COLS][48]; /* the header's column names, blanks trimmed */
  int *line;                    /* line[i]: the file line of row i (1-based) */
  int header_line;
} ae_csv_table;

/* Read the table at path into *t (zeroed first; free it with ae_csv_free, also after a
 * failure). Returns AE_OK; AE_ERR_IO if the file cannot be opened or read; AE_ERR_INPUT for
 * a file that breaks the format; AE_ERR_NOMEM. */
int ae_csv_read(const char *path, const ae_csv_format *fmt, ae_csv_table *t, ae_error *err);
void ae_csv_free(ae_csv_table *t);

/* The same line reading, limits and messages for the other text formats (polar_io.c: the
 * OpenFAST and XFOIL polar files): ae_text_next gives the next line with its BOM, CR and
 * blanks at both ends dropped (not NUL-terminated), and its 1-based number; it returns 1,
 * 0 at the end of the file, or an error code (line too long, NUL byte, file over
 * max_bytes, read error). what names the file kind in messages. */
typedef struct ae_text_reader ae_text_reader;
int ae_text_open(const char *path, const char *what, size_t max_bytes, ae_text_reader **out,
                 ae_error *err);
int ae_text_next(ae_text_reader *r, const char **s, size_t *len, int *line, ae_error *err);
void ae_text_close(ae_text_reader *r);

#endif
