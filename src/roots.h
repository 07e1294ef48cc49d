/* aesim (internal) — the one root finder and the one bracketing search of the library.
 *
 * Brent's method refines a sign change of a continuous function (critical speeds of the
 * linear sweep, the p-k flutter speed). The bracketing search shrinks a bracket whose
 * ends are known only by the side of the root they lie on, with a value where there is
 * one: regula falsi with the Illinois modification where both ends have values,
 * bisection where not (the nonlinear flutter search, the p-k frequency iteration, the end
 * of an equilibrium branch). Callbacks return 0 or a negative AE_ERR_* code with err
 * filled; a code stops the search and is returned as it is. */
#ifndef AESIM_ROOTS_H
#define AESIM_ROOTS_H

#include "aesim/error.h"

/* f(x) into *fx. */
typedef int (*ae_root_fn)(void *ctx, double x, double *fx, ae_error *err);

/* A root of f in [a, b], given fa = f(a) and fb = f(b) of opposite signs (or one of them
 * 0), by Brent's method: R.P. Brent, "Algorithms for Minimization without Derivatives"
 * (Prentice-Hall 1973), ch. 4, procedure zero — inverse quadratic interpolation or a
 * secant step where they stay well inside the bracket, bisection otherwise, so it never
 * needs more than about the square of the bisection count of evaluations. Ends when the
 * bracket is narrower than 4·DBL_EPSILON·|x| + tol (Brent's 2·macheps·|x| + t on each side),
 * with *root the end of smaller |f|. Returns AE_OK; AE_ERR_INPUT if fa, fb do not bracket
 * a root; AE_ERR_NUMERIC after max_iter evaluations; or the callback's code. */
int ae_root_brent(ae_root_fn f, void *ctx, double a, double b, double fa, double fb,
                  double tol, int max_iter, double *root, ae_error *err);

/* What one evaluation of the bracketing search says about its point. */
typedef enum ae_side {
  AE_SIDE_NONE = 0,  /* no reading: the side of the root is unknown; the search stops */
  AE_SIDE_NEG = -1,  /* on the side where f < 0 */
  AE_SIDE_POS = 1,   /* on the side where f > 0 */
  AE_SIDE_ROOT = 2   /* close enough to the root by the caller's own measure: accepted */
} ae_side;

typedef struct ae_reading {
  ae_side side;
  double value; /* f(x); NaN where only the side is known */
} ae_reading;

typedef int (*ae_bracket_fn)(void *ctx, double x, ae_reading *r, ae_error *err);

/* A bracket: one end on each side. The ends are not ordered (neg may be the larger). */
typedef struct ae_bracket {
  double neg, pos;   /* ends on the negative and the positive side */
  double fneg, fpos; /* their values; NaN where only the side is known */
  ae_side last;      /* the end moved last (AE_SIDE_NEG or AE_SIDE_POS), AE_SIDE_NONE if
                        neither: it decides the Illinois halving of the first step */
  double x;          /* the last point evaluated (the root with AE_BRACKET_ROOT) */
} ae_bracket;

typedef enum ae_bracket_end {
  AE_BRACKET_NARROW,     /* |pos − neg| <= rtol·max(|neg|, |pos|) */
  AE_BRACKET_ROOT,       /* a reading said AE_SIDE_ROOT at b->x */
  AE_BRACKET_NO_READING, /* the reading at b->x was AE_SIDE_NONE; the bracket is unchanged */
  AE_BRACKET_MAX_ITER    /* max_iter evaluations without one of the above */
} ae_bracket_end;

/* Shrink b by evaluating f at the root of the secant through the two ends where both
 * have values and that root lies strictly inside, else at the midpoint; the point
 * replaces the end on its side. Illinois modification (M. Dowell & P. Jarratt, "A
 * modified regula falsi method for computing the root of an equation", BIT 11 (1971)
 * 168–174): when the same end moves twice in a row, the value of the end that stayed is
 * halved, so that end moves too and the convergence is superlinear instead of one-sided.
 * Returns AE_OK with *end saying why it stopped, or the callback's code. */
int ae_bracket_illinois(ae_bracket_fn f, void *ctx, ae_bracket *b, double rtol, int max_iter,
                        ae_bracket_end *end, ae_error *err);

/* The best estimate of the root from the ends alone: the root of their secant where both
 * have values (and differ), else the midpoint. */
double ae_bracket_estimate(const ae_bracket *b);

#endif
