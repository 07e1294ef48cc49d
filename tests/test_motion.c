/* Prescribed motion ([motion], src/motion.c): the Wagner indicial lift of a step in
 * incidence, the lift of a harmonic pitch against Theodorsen's theory with the same Wagner
 * approximation, the structural coupling of a driven heave on a free pitch, refusals. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aesim/model.h"
#include "aesim/scenario.h"
#include "aesim/simulate.h"
#include "check.h"
#include "fixture.h"

#define DEG (M_PI / 180.0)

static size_t channel(const ae_model *m, const char *name) {
  for (size_t k = 0; k < ae_model_noutputs(m); k++)
    if (!strcmp(ae_model_output_channel(m, k)->name, name)) return k;
  printf("FAIL no channel %s\n", name);
  exit(1);
}

/* Samples of one output channel (or a state, when state >= 0). */
typedef struct rec {
  const ae_model *m;
  size_t ch;
  long state;
  size_t n, cap;
  double *t, *v, *out;
} rec;

static int rec_sample(void *user, double t, const double *y, ae_error *err) {
  rec *r = user;
  if (r->n == r->cap) {
    r->cap = r->cap ? 2 * r->cap : 1024;
    r->t = realloc(r->t, r->cap * sizeof *r->t);
    r->v = realloc(r->v, r->cap * sizeof *r->v);
    if (!r->t || !r->v) return -1;
  }
  double v;
  if (r->state >= 0) v = y[r->state];
  else {
    int rc = ae_model_outputs(r->m, t, y, r->out, err);
    if (rc) return rc;
    v = r->out[r->ch];
  }
  r->t[r->n] = t, r->v[r->n++] = v;
  return 0;
}

static int record(const built *b, rec *r) {
  ae_sim_options o;
  ae_sim_options_from_params(ae_model_params(b->m), &o);
  size_t n = ae_model_nstates(b->m);
  double *y0 = calloc(n, sizeof *y0);
  r->out = calloc(ae_model_noutputs(b->m), sizeof *r->out);
  ae_error err;
  ae_model_initial_state(b->m, y0, &err);
  ae_sim_observer obs = {.user = r, .sample = rec_sample};
  int rc = ae_simulate(b->m, y0, &o, &obs, NULL, NULL, &err);
  if (rc) printf("info simulate: %s\n", err.msg);
  free(y0);
  return rc;
}

static void rec_free(rec *r) {
  free(r->t);
  free(r->v);
  free(r->out);
}

/* The first harmonic of v over whole periods at the end of the record: v ≈ a sin ωt + c cos ωt. */
static double complex first_harmonic(const rec *r, double omega, int periods) {
  double T = 2 * M_PI / omega, t1 = r->t[r->n - 1], t0 = t1 - periods * T;
  double s = 0, c = 0, w = 0;
  for (size_t i = 1; i < r->n; i++) {
    if (r->t[i - 1] < t0) continue;
    double h = r->t[i] - r->t[i - 1]; /* trapezoid */
    double f0 = r->v[i - 1], f1 = r->v[i];
    s += 0.5 * h * (f0 * sin(omega * r->t[i - 1]) + f1 * sin(omega * r->t[i]));
    c += 0.5 * h * (f0 * cos(omega * r->t[i - 1]) + f1 * cos(omega * r->t[i]));
    w += h;
  }
  return (2 * s / w) + I * (2 * c / w); /* amplitude of sin, of cos: a + i c */
}

/* A step of the incidence on a fixed thin airfoil: C_L(s) = 2π α φ(s) with the Wagner
 * function of the model (R.T. Jones: φ(s) = 1 − 0.165 e^{−0.0455 s} − 0.335 e^{−0.3 s}),
 * s = U t/b (Bisplinghoff, Ashley & Halfman 1955 §5-6). No motion: no apparent mass. */
static void test_wagner_step(void) {
  built b = build("[structure]\nm = 1\ndofs = none\n[geometry]\nchord = 2\n[flow]\nU = 10\n"
                  "[aero]\nmodel = unsteady\n[polar]\nmodel = linear\n"
                  "[motion]\ntarget = incidence\ntype = step\namplitude_deg = 1\n"
                  "[solver]\nrtol = 1e-11\natol = 1e-13\n[run]\nt_end = 1.5\noutput_interval = 0.1\n",
                  NULL, 0);
  rec r = {.m = b.m, .ch = channel(b.m, "cl"), .state = -1};
  CHECK(record(&b, &r) == 0, "incidence step run");
  const double sv[2] = {1, 10}, want[2] = {0.594165, 0.878637};
  for (int k = 0; k < 2; k++) {
    double t = sv[k] / 10.0, got = NAN;
    for (size_t i = 0; i < r.n; i++)
      if (fabs(r.t[i] - t) < 1e-9) got = r.v[i] / (2 * M_PI * 1 * DEG);
    char what[128];
    snprintf(what, sizeof what, "step in incidence: C_L/(2 pi alpha) at s = %g = Jones phi(s)", sv[k]);
    CHECK_CLOSE(got, want[k], 0, 1e-4, what);
  }
  size_t ia = channel(b.m, "alpha0_prescribed");
  CHECK(ia > 0, "the prescribed incidence is an output channel");
  rec_free(&r);
  unbuild(&b);
}

/* A harmonic pitch θ = θ0 sin ωt about the elastic axis (a = −0.3) of a fixed-heave thin
 * airfoil: L = πρb²(Uθ̇ − b a θ̈) + 2πρUb C(k)[Uθ + b(½ − a)θ̇] (Theodorsen 1935, NACA
 * Report 496, in aesim's frame), with C(k) = 1 − Σ A_i ik/(b_i + ik), the frequency response
 * of the same two-term Wagner function (Jones). */
/* The impulsively started flow ([initial] aero_states = zero) past a fixed airfoil at 2°:
 * the same indicial response, without any motion. */
static void test_impulsive_start(void) {
  built b = build("[structure]\nm = 1\ndofs = none\n[geometry]\nchord = 2\n[flow]\nU = 10\n"
                  "alpha0_deg = 2\n[aero]\nmodel = unsteady\n[polar]\nmodel = linear\n"
                  "[initial]\naero_states = zero\n"
                  "[solver]\nrtol = 1e-11\natol = 1e-13\n[run]\nt_end = 1.5\noutput_interval = 0.1\n",
                  NULL, 0);
  rec r = {.m = b.m, .ch = channel(b.m, "cl"), .state = -1};
  CHECK(record(&b, &r) == 0, "impulsive start run");
  const double sv[3] = {0, 1, 10}, want[3] = {0.5, 0.594165, 0.878637};
  for (int k = 0; k < 3; k++) {
    double got = NAN;
    for (size_t i = 0; i < r.n; i++)
      if (fabs(r.t[i] - sv[k] / 10.0) < 1e-9) got = r.v[i] / (2 * M_PI * 2 * DEG);
    char what[128];
    snprintf(what, sizeof what, "aero_states = zero: C_L/(2 pi alpha) at s = %g = Jones phi(s)", sv[k]);
    CHECK_CLOSE(got, want[k], 0, 1e-4, what);
  }
  rec_free(&r);
  unbuild(&b);
}

static void test_harmonic_pitch(void) {
  const double U = 10, b = 1, k = 0.2, omega = k * U / b, th0 = 0.5 * DEG, rho = 1.225;
  const double a = 2 * 0.35 - 1;
  built s = build("[structure]\nm = 1\ndofs = none\n[geometry]\nchord = 2\n"
                  "elastic_axis = 0.35\n[flow]\nU = 10\n[aero]\nmodel = unsteady\n"
                  "[polar]\nmodel = linear\n[motion]\ntarget = pitch\ntype = harmonic\n"
                  "amplitude_deg = 0.5\nreduced_frequency = 0.2\n"
                  "[solver]\nrtol = 1e-10\natol = 1e-14\n[run]\nt_end = 80\noutput_interval = 0.005\n",
                  NULL, 0);
  rec r = {.m = s.m, .ch = channel(s.m, "F_x"), .state = -1};
  CHECK(record(&s, &r) == 0, "harmonic pitch run");
  double complex ik = I * k, C = 1 - 0.165 * ik / (0.0455 + ik) - 0.335 * ik / (0.3 + ik);
  /* θ = θ0 Im(e^{iωt}) = θ0 sin ωt: the lift is Im(L̂ e^{iωt}) with L̂ below. */
  double complex th = th0, thd = I * omega * th0, thdd = -omega * omega * th0;
  double complex L = M_PI * rho * b * b * (U * thd - b * a * thdd) +
                     2 * M_PI * rho * U * b * C * (U * th + b * (0.5 - a) * thd);
  /* Im(L̂ e^{iωt}) = Re L̂ sin ωt + Im L̂ cos ωt */
  double complex got = first_harmonic(&r, omega, 6);
  double amp_got = cabs(got), amp_want = cabs(L);
  double ph_got = atan2(cimag(got), creal(got)) / DEG, ph_want = atan2(cimag(L), creal(L)) / DEG;
  printf("info harmonic pitch k = 0.2: |L| %.6g (theory %.6g), phase %.4f deg (theory %.4f)\n",
         amp_got, amp_want, ph_got, ph_want);
  CHECK_CLOSE(amp_got, amp_want, 0.005, 0, "harmonic pitch: lift magnitude = Theodorsen with Jones C(k) (0.5 %)");
  CHECK_CLOSE(ph_got, ph_want, 0, 0.5, "harmonic pitch: lift phase = Theodorsen with Jones C(k) (0.5 deg)");
  rec_free(&r);
  unbuild(&s);
}

/* A driven heave x = A sin ωt on a section whose pitch is free and coupled only by the static
 * unbalance (no air): J θ̈ + c θ̇ + k θ = m x_cg ẍ, steady amplitude
 * m x_cg A ω² / |k − J ω² + i c ω|. */
/* theory = classical is the linear theory exactly: a 10° harmonic pitch gives Theodorsen's
 * lift (same Wagner C(k)) and twice the lift of a 5° one to round-off; the exact theory's
 * nonlinearity (local speed, lift normal to the local inflow, drag) shows at 10°. */
static double complex pitch_lift(const char *theory, double amp_deg) {
  char text[1024];
  snprintf(text, sizeof text,
           "[structure]\nm = 1\ndofs = none\n[geometry]\nchord = 2\nelastic_axis = 0.35\n"
           "[flow]\nU = 10\n[aero]\nmodel = unsteady\ntheory = %s\n[polar]\nmodel = linear\n"
           "cd0 = 0.01\n[motion]\ntarget = pitch\ntype = harmonic\namplitude_deg = %g\n"
           "reduced_frequency = 0.2\n[solver]\nrtol = 1e-10\natol = 1e-14\n[run]\nt_end = 80\n"
           "output_interval = 0.005\n", theory, amp_deg);
  built s = build(text, NULL, 0);
  rec r = {.m = s.m, .ch = channel(s.m, "F_x"), .state = -1};
  double complex h = record(&s, &r) == 0 ? first_harmonic(&r, 2.0, 6) : NAN;
  rec_free(&r);
  unbuild(&s);
  return h;
}

static void test_classical_theory(void) {
  double complex c5 = pitch_lift("classical", 5), c10 = pitch_lift("classical", 10);
  double complex e5 = pitch_lift("exact", 5), e10 = pitch_lift("exact", 10);
  CHECK_CLOSE(cabs(c10 / c5), 2, 0, 1e-9, "classical: lift exactly linear in the amplitude (10 deg / 5 deg)");
  double dev = fabs(cabs(e10 / e5) - 2) / 2;
  printf("info exact theory at 10 deg: first-harmonic lift ratio 10/5 deg departs from 2 by %.3g\n", dev);
  CHECK(dev > 1e-6, "exact theory: its nonlinearity is visible at 10 deg (ratio differs from 2)");
  const double U = 10, b = 1, k = 0.2, omega = 2, rho = 1.225, a = -0.3, th0 = 10 * DEG;
  double complex ik = I * k, C = 1 - 0.165 * ik / (0.0455 + ik) - 0.335 * ik / (0.3 + ik);
  double complex L = M_PI * rho * b * b * (U * I * omega * th0 + b * a * omega * omega * th0) +
                     2 * M_PI * rho * U * b * C * (U * th0 + b * (0.5 - a) * I * omega * th0);
  CHECK_CLOSE(cabs(c10), cabs(L), 0.005, 0, "classical, 10 deg pitch: lift magnitude = Theodorsen/Jones (0.5 %)");
}

static void test_driven_heave_coupling(void) {
  const double m = 2, J = 0.05, xcg = 0.02, kt = 20, zeta = 0.05, A = 0.01, f = 1.5;
  char text[1024];
  snprintf(text, sizeof text,
           "[structure]\ndofs = pitch\nm = %g\nJ = %g\nx_cg = %g\nk_theta = %g\nzeta_theta = %g\n"
           "[geometry]\nchord = 0.3\n[flow]\nU = 0\nrho = 1e-12\n[polar]\nmodel = linear\n"
           "[motion]\ntarget = heave\ntype = harmonic\namplitude = %g\nfrequency_hz = %g\n"
           "[solver]\nrtol = 1e-11\natol = 1e-14\n[run]\nt_end = 60\noutput_interval = 0.0005\n",
           m, J, xcg, kt, zeta, A, f);
  built b = build(text, NULL, 0);
  const ae_dof *th = ae_model_dof(b.m, (size_t)ae_model_dof_index(b.m, AE_DOF_PITCH));
  rec r = {.m = b.m, .state = (long)th->q};
  CHECK(record(&b, &r) == 0, "driven heave run");
  double w = 2 * M_PI * f, c = 2 * zeta * sqrt(kt * J);
  double want = m * xcg * A * w * w / cabs(kt - J * w * w + I * c * w);
  double got = cabs(first_harmonic(&r, w, 10));
  /* 1e-4: the trapezoidal first-harmonic projection of 0.5 ms samples over 10 periods
   * (measured 2.5e-5) */
  CHECK_CLOSE(got, want, 1e-4, 0, "driven heave: pitch amplitude = m x_cg A w^2/|k - J w^2 + i c w|");
  rec_free(&r);
  unbuild(&b);
}

static void refused(const char *text, const char *key, const char *words) {
  ae_scenario *s = NULL;
  ae_error err;
  ae_error_clear(&err);
  int rc = ae_scenario_parse("bad.ini", text, ".", NULL, 0, &s, &err);
  char what[2048];
  snprintf(what, sizeof what, "refused: %s '%s' (got %s: %s)", key, words, err.key, err.msg);
  CHECK(rc == AE_ERR_INPUT && strstr(err.key, key) && strstr(err.msg, words), what);
  ae_scenario_free(s);
}

static void test_refusals(void) {
  const char *base = "[structure]\nm = 2\nJ = 0.1\nk_x = 1\nk_theta = 1\n[geometry]\nchord = 0.3\n"
                     "[flow]\nU = 1\n[polar]\nmodel = linear\n[run]\nt_end = 1\n";
  char t[1024];
  snprintf(t, sizeof t, "%s[motion]\namplitude = 1\n", base);
  refused(t, "motion.amplitude", "motion.target is none");
  snprintf(t, sizeof t, "%s[motion]\ntarget = pitch\ntype = harmonic\namplitude_deg = 1\n", base);
  refused(t, "frequency_hz", "needs frequency_hz or reduced_frequency");
  snprintf(t, sizeof t, "%s[motion]\ntarget = heave\namplitude_deg = 1\n", base);
  refused(t, "motion.amplitude_deg", "is a length");
  snprintf(t, sizeof t, "[structure]\ndofs = heave, pitch\nm = 2\nJ = 0.1\nk_x = 1\nk_theta = 1\n"
                        "[geometry]\nchord = 0.3\n[flow]\nU = 1\n[polar]\nmodel = linear\n"
                        "[run]\nt_end = 1\n[motion]\ntarget = pitch\n");
  refused(t, "structure.dofs", "prescribes");
  snprintf(t, sizeof t, "%s[motion]\ntarget = pitch\ntype = file\n", base);
  refused(t, "file", "needs a CSV record");
}

int main(void) {
  test_wagner_step();
  test_impulsive_start();
  test_harmonic_pitch();
  test_classical_theory();
  test_driven_heave_coupling();
  test_refusals();
  return check_done();
}
