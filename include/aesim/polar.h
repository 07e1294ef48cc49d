/* aesim — aerodynamic coefficient tables (polars) and analytic coefficient models.
 *
 * A polar gives C_L, C_D, C_M and their slopes dC/dα at any angle of attack α (radians,
 * ordinary wind-tunnel convention: α nose-up relative to the relative wind, C_L
 * perpendicular to it, C_D along it, C_M nose-up about the polar's reference point).
 *
 * Tables come from CSV files with the header `alpha_deg,cl,cd[,cm]` (α in degrees, strictly
 * increasing, finite values, C_D >= 0). A table that spans −180…180° is periodic and wraps.
 * A partial table either refuses angles outside its range (AE_ERR_RANGE from
 * ae_polar_eval, with the angle in the message) or extends by the Viterna–Corrigan rule —
 * the choice is the caller's, nothing is silently clamped.
 *
 * Objects are immutable after creation: ae_polar_eval may be called from many threads. */
#ifndef AESIM_POLAR_H
#define AESIM_POLAR_H

#include <stddef.h>
#include "aesim/api.h"
#include "aesim/error.h"

typedef enum ae_interp {
  AE_INTERP_LINEAR = 0, /* piecewise linear; slope is the segment's (one-sided at nodes) */
  AE_INTERP_PCHIP = 1,  /* monotone piecewise cubic Hermite (Fritsch–Carlson): C¹, no overshoot */
  AE_INTERP_AKIMA = 2   /* Akima spline: C¹, local, little overshoot */
} ae_interp;

typedef enum ae_extend {
  AE_EXTEND_REFUSE = 0,  /* outside the table: AE_ERR_RANGE */
  AE_EXTEND_VITERNA = 1  /* Viterna–Corrigan post-stall extension to ±180°, matched at the ends */
} ae_extend;

/* Coefficients and their derivatives with respect to α (per radian). */
typedef struct ae_coeffs {
  double cl, cd, cm;
  double dcl, dcd, dcm;
} ae_coeffs;

typedef struct ae_polar ae_polar;

/* Load a CSV polar. Errors name the file, the 1-based line and the column (err->file,
 * err->line, err->key). A missing or unreadable file is AE_ERR_IO; anything wrong with the
 * content is AE_ERR_INPUT. Blank lines, `#` comment lines, a UTF-8 BOM, CRLF line ends and
 * blanks around fields are accepted; files over 16 MiB, lines over 4096 characters and
 * tables over 100000 rows are refused. AE_EXTEND_VITERNA needs a table that starts in
 * (−90°, 0°) and ends in (0°, 90°) (or a full −180…180° table, which needs no extension). */
AE_API int ae_polar_load_csv(const char *path, ae_interp interp, ae_extend extend,
                             ae_polar **out, ae_error *err);

/* Build a polar from arrays (α in radians, strictly increasing). cm may be NULL (then 0).
 * name labels error messages. Same validation as the CSV loader. */
AE_API int ae_polar_from_table(const char *name, const double *alpha_rad, const double *cl,
                               const double *cd, const double *cm, size_t n, ae_interp interp,
                               ae_extend extend, ae_polar **out, ae_error *err);

/* Analytic thin-airfoil-like polar, valid for every α:
 *   C_L = cl0 + cl_alpha·α,  C_D = cd0 + cd2·α²,  C_M = cm0 + cm_alpha·α.
 * (cl_alpha = 2π gives thin-airfoil theory.) */
AE_API int ae_polar_linear(double cl0, double cl_alpha, double cd0, double cd2, double cm0,
                           double cm_alpha, ae_polar **out, ae_error *err);

/* Parkinson–Smith galloping polynomial for a prism (Parkinson & Smith 1964):
 * the across-wind force coefficient normal to the *free stream*, normalised by U²,
 *   C_y(tan β) = Σ_i A_i (−1)^i tan^(2i+1) β   (A given as A1, A3, A5, A7, ... ≥ 0 style:
 *   C_y = A1 t − A3 t³ + A5 t⁵ − A7 t⁷ with t = tan β, β the angle at which the wind meets
 *   the moving body, t = ẏ/U),
 * expressed in aesim's lift/drag convention so that the quasi-steady force of model.h
 * reproduces F_y = ½ρU²D·C_y exactly: with aesim's α = −β (a body moving up sees the wind
 * coming from above, α < 0),  C_L(α) = −cos α · C_y(tan α),  C_D(α) = 0, C_M = 0.
 * Valid for |α| < 90°; outside that it returns AE_ERR_RANGE. A holds n coefficients
 * A1, A3, A5, ... (all given with the sign convention above). */
AE_API int ae_polar_parkinson_smith(const double *A, size_t n, ae_polar **out,
                                    ae_error *err);

/* Evaluate at α (radians, any value; periodic tables wrap). Returns 0, or AE_ERR_RANGE
 * (α outside a refusing table: the message gives α in degrees and the table's range),
 * or AE_ERR_INPUT for a non-finite α. err may be NULL.
 * A Viterna-extended table covers the full circle and wraps like a periodic one; a
 * refusing partial table does not wrap (α = 2π + 1° is outside a −8…8° table). */
AE_API int ae_polar_eval(const ae_polar *p, double alpha_rad, ae_coeffs *c, ae_error *err);

/* Trusted range of the underlying data, in radians (a periodic table: −π, π; a partial
 * table: its first and last α, also when extended; ae_polar_linear: ±HUGE_VAL;
 * Parkinson–Smith: ±89.9°). */
AE_API void ae_polar_range(const ae_polar *p, double *lo, double *hi);

AE_API int ae_polar_is_periodic(const ae_polar *p);
/* 1 for a partial table that refuses angles outside its data (extend = refuse): beyond
 * ae_polar_range the model is not defined. 0 for periodic or extended tables and for the
 * analytic polars (Parkinson–Smith's ±89.9° is the formula's validity, not data). */
AE_API int ae_polar_refuses_outside_range(const ae_polar *p);
AE_API int ae_polar_has_cm(const ae_polar *p); /* table: has a cm column; linear: 1;
                                                  Parkinson–Smith: 0 (C_M ≡ 0) */
AE_API size_t ae_polar_rows(const ae_polar *p); /* 0 for analytic polars */
AE_API const char *ae_polar_name(const ae_polar *p);

AE_API const char *ae_interp_name(ae_interp i);
AE_API const char *ae_extend_name(ae_extend e);

/* ae_polar_free(NULL) is fine. */
AE_API void ae_polar_free(ae_polar *p);

#endif
