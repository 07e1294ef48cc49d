/* aesim (internal) — how a scenario key is declared.
 *
 * The scenario layer's own key table (scenario.c) and every aerodynamic model's key table
 * (aero.h) use this one description, so that `aesim keys`, docs/scenario.md and the
 * parser's checks and messages are the same for both. */
#ifndef AESIM_KEYS_H
#define AESIM_KEYS_H

typedef enum ae_key_kind {
  AE_KEY_NUM,    /* real number, SI */
  AE_KEY_DEG,    /* real number given in degrees (or deg/s), stored in radians */
  AE_KEY_INT,    /* positive integer */
  AE_KEY_CHOICE, /* one of a list of words, stored as its index */
  AE_KEY_PATH,   /* a file path or a name */
  AE_KEY_LIST,   /* comma-separated reals (at most AE_LIST_MAX; flags apply to each) */
  AE_KEY_MATRIX  /* comma-separated reals, a square matrix over the moving dofs */
} ae_key_kind;

enum {
  AE_KEY_POS = 1u << 0,    /* must be > 0 */
  AE_KEY_NONNEG = 1u << 1, /* must be >= 0 */
  AE_KEY_FRAC = 1u << 2    /* must be within [0, 1] */
};

/* One key of a model's own table (its section is the model's: [aero]). */
typedef struct ae_key_spec {
  const char *key;
  ae_key_kind kind;       /* AE_KEY_NUM, _DEG, _INT, _CHOICE or _LIST */
  const char *def;        /* default as text; NULL: the model requires it */
  const char *units;
  const char *meaning;
  unsigned flags;
  const char *const *choices; /* AE_KEY_CHOICE: NULL-terminated */
} ae_key_spec;

#endif
