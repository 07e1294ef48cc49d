/* aesim (internal) — Brent's root finder and the Illinois bracketing search (roots.h). */
#include "roots.h"

#include <float.h>
#include <math.h>

static int opposite(double u, double v) { return (u > 0 && v < 0) || (u < 0 && v > 0); }
static int same_sign(double u, double v) { return (u > 0 && v > 0) || (u < 0 && v < 0); }

/* Brent (1973) ch. 4, procedure zero, in his notation: b is the best estimate, c the
 * other end of the bracket [b, c], a the previous b; d the step, e the step before. The
 * sign test compares signs rather than the product, which could underflow. */
int ae_root_brent(ae_root_fn f, void *ctx, double a, double b, double fa, double fb,
                  double tol, int max_iter, double *root, ae_error *err) {
  if (!(fa == 0 || fb == 0 || opposite(fa, fb)))
    return ae_error_set(err, AE_ERR_INPUT, NULL, 0, NULL,
                        "Brent's method: f(%.17g) = %g and f(%.17g) = %g do not bracket a root",
                        a, fa, b, fb);
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < max_iter; it++) {
    if (same_sign(fb, fc)) c = a, fc = fa, d = e = b - a;
    if (fabs(fc) < fabs(fb)) a = b, b = c, c = a, fa = fb, fb = fc, fc = fa;
    double tol1 = 2 * DBL_EPSILON * fabs(b) + 0.5 * tol, xm = 0.5 * (c - b);
    if (fabs(xm) <= tol1 || fb == 0) {
      *root = b;
      return AE_OK;
    }
    if (fabs(e) >= tol1 && fabs(fa) > fabs(fb)) { /* inverse quadratic or secant step */
      double s = fb / fa, p, q;
      if (a == c) {
        p = 2 * xm * s, q = 1 - s;
      } else {
        double qa = fa / fc, r = fb / fc;
        p = s * (2 * xm * qa * (qa - r) - (b - a) * (r - 1));
        q = (qa - 1) * (r - 1) * (s - 1);
      }
      if (p > 0) q = -q;
      p = fabs(p);
      /* Accept the interpolation only if it stays well inside the bracket and shrinks
       * faster than the step before last; otherwise bisect. */
      if (2 * p < fmin(3 * xm * q - fabs(tol1 * q), fabs(e * q))) e = d, d = p / q;
      else d = xm, e = d;
    } else {
      d = xm, e = d;
    }
    a = b, fa = fb;
    b += fabs(d) > tol1 ? d : copysign(tol1, xm);
    int rc = f(ctx, b, &fb, err);
    if (rc) return rc;
  }
  return ae_error_set(err, AE_ERR_NUMERIC, NULL, 0, NULL,
                      "Brent's method did not converge in %d evaluations (bracket %.17g ... %.17g)",
                      max_iter, b, c);
}

/* The secant's root through the two ends, NaN where an end has no value. */
static double secant_root(const ae_bracket *b) {
  if (!(isfinite(b->fneg) && isfinite(b->fpos) && b->fpos != b->fneg)) return NAN;
  return b->pos - b->fpos * (b->pos - b->neg) / (b->fpos - b->fneg);
}

double ae_bracket_estimate(const ae_bracket *b) {
  double x = secant_root(b);
  return isnan(x) ? 0.5 * (b->neg + b->pos) : x;
}

int ae_bracket_illinois(ae_bracket_fn f, void *ctx, ae_bracket *b, double rtol, int max_iter,
                        ae_bracket_end *end, ae_error *err) {
  for (int it = 0;; it++) {
    if (fabs(b->pos - b->neg) <= rtol * fmax(fabs(b->neg), fabs(b->pos))) {
      *end = AE_BRACKET_NARROW;
      return AE_OK;
    }
    if (it >= max_iter) {
      *end = AE_BRACKET_MAX_ITER;
      return AE_OK;
    }
    double lo = fmin(b->neg, b->pos), hi = fmax(b->neg, b->pos), x = secant_root(b);
    if (!(x > lo && x < hi)) x = 0.5 * (b->neg + b->pos); /* no usable secant point */
    ae_reading r = {AE_SIDE_NONE, NAN};
    int rc = f(ctx, x, &r, err);
    if (rc) return rc;
    b->x = x;
    switch (r.side) {
    case AE_SIDE_ROOT:
      *end = AE_BRACKET_ROOT;
      return AE_OK;
    case AE_SIDE_NONE:
      *end = AE_BRACKET_NO_READING;
      return AE_OK;
    case AE_SIDE_NEG:
      b->neg = x, b->fneg = r.value;
      if (b->last == AE_SIDE_NEG && isfinite(b->fpos)) b->fpos *= 0.5;
      b->last = AE_SIDE_NEG;
      break;
    case AE_SIDE_POS:
      b->pos = x, b->fpos = r.value;
      if (b->last == AE_SIDE_POS && isfinite(b->fneg)) b->fneg *= 0.5;
      b->last = AE_SIDE_POS;
      break;
    }
  }
}
