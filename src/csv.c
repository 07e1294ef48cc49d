/* aesim (internal) — the numeric CSV table reader (csv.h). */
#include "csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FIELD_MAX 128 /* characters of one number, blanks trimmed */

struct ae_text_reader {
  FILE *f;
  const char *path;
  const char *what;     /* file kind, in messages */
  size_t max_bytes;     /* 0: no limit */
  const ae_csv_format *fmt; /* NULL for a plain text reader */
  size_t pos, len, bytes; /* in chunk; bytes read so far */
  int eof, line;
  char chunk[1 << 16];
  char buf[AE_CSV_MAX_LINE + 2]; /* one raw line, without its LF */
};
typedef struct ae_text_reader reader;

/* Copy at most 60 bytes of s for a message, with non-printable bytes shown as '?', so
 * binary junk cannot garble the error text. */
static void printable(char *dst, size_t size, const char *s, size_t len) {
  size_t k = 0, max = size - 4;
  if (max > 60) max = 60;
  for (size_t i = 0; i < len && k < max; i++) {
    unsigned char ch = (unsigned char)s[i];
    dst[k++] = (ch >= 0x20 && ch < 0x7f) ? (char)ch : '?';
  }
  if (len > max) {
    memcpy(dst + k, "...", 3);
    k += 3;
  }
  dst[k] = '\0';
}

static int is_blank(char c) { return c == ' ' || c == '\t'; }

/* The next line into r->buf, its BOM (line 1), LF, CR and blanks at both ends dropped:
 * *s, *len. Returns 1, 0 at the end of the file, or an error code. */
static int next_line(reader *r, const char **s, size_t *len, ae_error *err) {
  size_t n = 0;
  int any = 0, too_long = 0;
  for (;;) {
    if (r->pos == r->len) {
      if (r->eof) break;
      r->len = fread(r->chunk, 1, sizeof r->chunk, r->f);
      r->pos = 0;
      if (r->len < sizeof r->chunk) {
        if (ferror(r->f))
          return ae_error_set(err, AE_ERR_IO, r->path, r->line, "", "cannot read the %s: %s",
                              r->what, strerror(errno));
        r->eof = 1;
      }
      r->bytes += r->len;
      if (r->max_bytes && r->bytes > r->max_bytes)
        return ae_error_set(err, AE_ERR_INPUT, r->path, 0, "",
                            "file is larger than %zu MiB; expected a smaller %s",
                            r->max_bytes >> 20, r->what);
      if (r->len == 0) break;
    }
    const char *p = r->chunk + r->pos, *nl = memchr(p, '\n', r->len - r->pos);
    size_t take = nl ? (size_t)(nl - p) : r->len - r->pos, room = sizeof r->buf - n;
    any = 1;
    if (take > room) too_long = 1;
    memcpy(r->buf + n, p, take < room ? take : room);
    n += take < room ? take : room;
    r->pos += take + (nl != NULL);
    if (nl) break;
  }
  if (!any) return 0;
  r->line++;
  const char *b = r->buf, *e = r->buf + n;
  if (r->line == 1 && n >= 3 && memcmp(b, "\xEF\xBB\xBF", 3) == 0) b += 3;
  while (e > b && (e[-1] == '\r' || is_blank(e[-1]))) e--;
  while (b < e && is_blank(*b)) b++;
  if (too_long || e - b > AE_CSV_MAX_LINE)
    return ae_error_set(err, AE_ERR_INPUT, r->path, r->line, "",
                        "line is longer than %d characters; expected a short %s",
                        AE_CSV_MAX_LINE, r->fmt ? "CSV row" : "text line");
  if (memchr(b, '\0', (size_t)(e - b)))
    return ae_error_set(err, AE_ERR_INPUT, r->path, r->line, "",
                        "line contains a NUL byte; expected a text %s",
                        r->fmt ? "CSV file" : r->what);
  *s = b;
  *len = (size_t)(e - b);
  return 1;
}

/* "'a,b' or 'a,b,c'": the headers the format accepts. */
static void expected_headers(const ae_csv_format *fmt, char *buf, size_t size) {
  size_t n = 0;
  buf[0] = '\0';
  for (size_t k = fmt->n_required; k <= fmt->n_columns && n < size; k++) {
    const char *sep = k == fmt->n_required ? "" : k == fmt->n_columns ? " or " : ", ";
    n += (size_t)snprintf(buf + n, size - n, "%s'", sep);
    for (size_t j = 0; j < k && n < size; j++)
      n += (size_t)snprintf(buf + n, size - n, "%s%s", j ? "," : "", fmt->columns[j]);
    if (n < size) n += (size_t)snprintf(buf + n, size - n, "'");
  }
}

/* The number of columns a valid header names, or an error naming the first column that
 * differs, to point at the mistake. */
/* Any header (fmt->columns NULL): 1 to AE_CSV_MAX_COLS non-empty names, blanks trimmed. */
static int parse_any_header(const reader *r, const char *s, size_t len, ae_csv_table *t,
                            ae_error *err) {
  size_t count = 0;
  for (const char *b = s, *end = s + len;; count++) {
    const char *comma = memchr(b, ',', (size_t)(end - b));
    const char *e = comma ? comma : end;
    while (b < e && is_blank(*b)) b++;
    while (e > b && is_blank(e[-1])) e--;
    char shown[64];
    printable(shown, sizeof shown, s, len);
    if (count == AE_CSV_MAX_COLS)
      return ae_error_set(err, AE_ERR_INPUT, r->path, r->line, "",
                          "header '%s' has more than %d columns; expected at most %d",
                          shown, AE_CSV_MAX_COLS, AE_CSV_MAX_COLS);
    if (e == b || (size_t)(e - b) >= sizeof t->names[0])
      return ae_error_set(err, AE_ERR_INPUT, r->path, r->line, "",
                          "header '%s': column %zu has %s name; expected comma-separated "
                          "column names", shown, count + 1, e == b ? "an empty" : "too long a");
    printable(t->names[count], sizeof t->names[count], b, (size_t)(e - b));
    if (!comma) break;
    b = comma + 1;
  }
  t->n_cols = count + 1;
  return AE_OK;
}

static int parse_header(const reader *r, const char *s, size_t len, size_t *ncol,
                        ae_error *err) {
  const ae_csv_format *fmt = r->fmt;
  size_t i = 0, col = 0;
  int ended = 0; /* the header ends right after a column name */
  while (col < fmt->n_columns) {
    size_t w = strlen(fmt->columns[col]);
    if (len - i < w || memcmp(s + i, fmt->columns[col], w) != 0) break;
    if (len - i > w && s[i + w] != ',') break; /* e.g. "alpha_degs" */
    i += w;
    col++;
    if ((ended = i == len)) break;
    i++; /* the comma */
  }
  if (ended && col >= fmt->n_required) {
    *ncol = col;
    return AE_OK;
  }
  char shown[64], want[256];
  printable(shown, sizeof shown, s, len);
  expected_headers(fmt, want, sizeof want);
  return ae_error_set(err, AE_ERR_INPUT, r->path, r->line,
                      col < fmt->n_columns ? fmt->columns[col] : "",
                      "header is '%s'; expected exactly %s%s%s%s", shown, want,
                      fmt->header_note ? " (" : "", fmt->header_note ? fmt->header_note : "",
                      fmt->header_note ? ")" : "");
}

/* One numeric field: blanks around it allowed, the rest must be a finite number. */
static int parse_field(const reader *r, const char *key, const char *s, size_t len, double *v,
                       ae_error *err) {
  while (len > 0 && is_blank(*s)) s++, len--;
  while (len > 0 && is_blank(s[len - 1])) len--;
  if (len == 0)
    return ae_error_set(err, AE_ERR_INPUT, r->path, r->line, key,
                        "%s is empty; expected a number", key);
  char buf[FIELD_MAX], shown[64];
  printable(shown, sizeof shown, s, len);
  if (len >= sizeof buf)
    return ae_error_set(err, AE_ERR_INPUT, r->path, r->line, key,
                        "%s = '%s' is too long; expected a number", key, shown);
  memcpy(buf, s, len);
  buf[len] = '\0';
  char *end = NULL;
  errno = 0;
  *v = strtod(buf, &end);
  if (end != buf + len)
    return ae_error_set(err, AE_ERR_INPUT, r->path, r->line, key,
                        "%s = '%s' is not a number; expected a decimal number such as 0.25",
                        key, shown);
  /* An underflow (ERANGE with a tiny result) is a finite number; an overflow is not. */
  if (!isfinite(*v))
    return ae_error_set(err, AE_ERR_INPUT, r->path, r->line, key,
                        "%s = %s is not finite%s; expected a finite number", key, shown,
                        errno == ERANGE ? " (beyond the range of a double)" : "");
  return AE_OK;
}

/* Split a data line into exactly ncol numbers. */
static int parse_row(const reader *r, const ae_csv_table *t, const char *s, size_t len,
                     size_t ncol, double *v, ae_error *err) {
  const char *colname[AE_CSV_MAX_COLS];
  for (size_t j = 0; j < ncol; j++) colname[j] = r->fmt->columns ? r->fmt->columns[j] : t->names[j];
  const char *field[AE_CSV_MAX_COLS];
  size_t flen[AE_CSV_MAX_COLS], count = 0;
  for (const char *b = s, *end = s + len;; count++) {
    const char *comma = memchr(b, ',', (size_t)(end - b));
    const char *e = comma ? comma : end;
    if (count < AE_CSV_MAX_COLS) field[count] = b, flen[count] = (size_t)(e - b);
    if (!comma) break;
    b = comma + 1;
  }
  count++;
  if (count != ncol) {
    char names[256];
    size_t n = 0;
    names[0] = '\0';
    for (size_t j = 0; j < ncol && n < sizeof names; j++)
      n += (size_t)snprintf(names + n, sizeof names - n, "%s%s", j ? "," : "", colname[j]);
    return ae_error_set(err, AE_ERR_INPUT, r->path, r->line,
                        count < ncol ? colname[count] : "",
                        "row has %zu field%s; expected %zu (%s)", count, count == 1 ? "" : "s",
                        ncol, names);
  }
  for (size_t j = 0; j < ncol; j++) {
    int rc = parse_field(r, colname[j], field[j], flen[j], &v[j], err);
    if (rc) return rc;
  }
  return AE_OK;
}

static int push_row(ae_csv_table *t, size_t *cap, const double *v, int line) {
  if (t->n_rows == *cap) {
    size_t c = *cap ? 2 * *cap : 64;
    for (size_t j = 0; j < t->n_cols; j++) {
      double *nv = realloc(t->col[j], c * sizeof *nv);
      if (!nv) return AE_ERR_NOMEM;
      t->col[j] = nv;
    }
    int *nl = realloc(t->line, c * sizeof *nl);
    if (!nl) return AE_ERR_NOMEM;
    t->line = nl;
    *cap = c;
  }
  for (size_t j = 0; j < t->n_cols; j++) t->col[j][t->n_rows] = v[j];
  t->line[t->n_rows++] = line;
  return AE_OK;
}

static int read_lines(reader *r, ae_csv_table *t, ae_error *err) {
  const ae_csv_format *fmt = r->fmt;
  size_t cap = 0, len = 0;
  const char *s = NULL;
  int rc;
  while ((rc = next_line(r, &s, &len, err)) == 1) {
    if (len == 0 || s[0] == '#') continue;
    if (!t->header_line) {
      if (fmt->columns) {
        if ((rc = parse_header(r, s, len, &t->n_cols, err))) return rc;
        for (size_t j = 0; j < t->n_cols; j++)
          snprintf(t->names[j], sizeof t->names[j], "%s", fmt->columns[j]);
      } else if ((rc = parse_any_header(r, s, len, t, err))) {
        return rc;
      }
      t->header_line = r->line;
      continue;
    }
    double v[AE_CSV_MAX_COLS];
    if ((rc = parse_row(r, t, s, len, t->n_cols, v, err))) return rc;
    if (t->n_rows >= fmt->max_rows)
      return ae_error_set(err, AE_ERR_INPUT, r->path, r->line, "",
                          "more than %zu data rows; expected a smaller table", fmt->max_rows);
    if (push_row(t, &cap, v, r->line))
      return ae_error_set(err, AE_ERR_NOMEM, r->path, r->line, "", "out of memory");
  }
  if (rc) return rc;
  char want[256] = "column names";
  if (fmt->columns) expected_headers(fmt, want, sizeof want);
  const char *first = fmt->columns ? fmt->columns[0] : "";
  if (!t->header_line)
    return ae_error_set(err, AE_ERR_INPUT, r->path, r->line, first,
                        "no header found (the file is empty or only comments); expected the "
                        "header %s", want);
  if (t->n_rows < fmt->min_rows)
    return ae_error_set(err, AE_ERR_INPUT, r->path,
                        t->n_rows ? t->line[t->n_rows - 1] : t->header_line, first,
                        "the table has %zu data row%s; expected at least %zu", t->n_rows,
                        t->n_rows == 1 ? "" : "s", fmt->min_rows);
  return AE_OK;
}

int ae_text_open(const char *path, const char *what, size_t max_bytes, ae_text_reader **out,
                 ae_error *err) {
  *out = NULL;
  FILE *f = fopen(path, "rb");
  if (!f)
    return ae_error_set(err, AE_ERR_IO, path, 0, "", "cannot open the %s: %s", what,
                        strerror(errno));
  reader *r = malloc(sizeof *r); /* 70 kB: not on a worker thread's stack */
  if (!r) {
    fclose(f);
    return ae_error_set(err, AE_ERR_NOMEM, path, 0, "", "out of memory");
  }
  r->f = f, r->path = path, r->what = what, r->max_bytes = max_bytes, r->fmt = NULL;
  r->pos = r->len = r->bytes = 0;
  r->eof = r->line = 0;
  *out = r;
  return AE_OK;
}

int ae_text_next(ae_text_reader *r, const char **s, size_t *len, int *line, ae_error *err) {
  int rc = next_line(r, s, len, err);
  *line = r->line;
  return rc;
}

void ae_text_close(ae_text_reader *r) {
  if (!r) return;
  fclose(r->f);
  free(r);
}

int ae_csv_read(const char *path, const ae_csv_format *fmt, ae_csv_table *t, ae_error *err) {
  memset(t, 0, sizeof *t);
  reader *r = NULL;
  int rc = ae_text_open(path, fmt->what, fmt->max_bytes, &r, err);
  if (rc) return rc;
  r->fmt = fmt;
  rc = read_lines(r, t, err);
  ae_text_close(r);
  return rc;
}

void ae_csv_free(ae_csv_table *t) {
  if (!t) return;
  for (size_t j = 0; j < AE_CSV_MAX_COLS; j++) free(t->col[j]);
  free(t->line);
  memset(t, 0, sizeof *t);
}
