/* A test-only aerodynamic model, added to a test build of aesim in this one file plus one
 * entry in tests/meson.build's model list, to check that a new model needs no other edit:
 * its keys appear in `aesim keys`, its state and channel in the HDF5 output.
 *
 * Physics (simple on purpose, so the test can check it exactly): a lift that lags the
 * pitch angle through one first-order state, dz/dt = (θ − z)/tau, L = gain·z, on the heave
 * dof; no moment, no drag. */
#include <stdlib.h>
#include <string.h>

#include "aero.h"

typedef struct dummy {
  double gain, tau;
} dummy;

enum { K_GAIN, K_TAU, NKEYS };
static const ae_key_spec KEYS[NKEYS] = {
    {"dummy_gain", AE_KEY_NUM, "2.5", "N/m/rad", "lift per radian of the lagged pitch", 0, NULL},
    {"dummy_tau", AE_KEY_NUM, "0.1", "s", "time constant of the lag", AE_KEY_POS, NULL},
};
static const ae_channel CHANNELS[] = {{"dummy_lift", "N/m", "the lagged lift gain*z"}};

static int d_create(const ae_aero_setup *setup, void **self, ae_error *err) {
  dummy *d = calloc(1, sizeof *d);
  if (!d) return ae_error_set(err, AE_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  d->gain = setup->keys[K_GAIN].num;
  d->tau = setup->keys[K_TAU].num;
  *self = d;
  return AE_OK;
}
static void d_destroy(void *self) { free(self); }
static size_t d_nstates(const void *self) { (void)self; return 1; }
static const char *d_state_name(const void *self, size_t i) { (void)self; (void)i; return "dummy_lag"; }
static const char *d_state_units(const void *self, size_t i) { (void)self; (void)i; return "rad"; }
static void d_initial(const void *self, const ae_aero_in *in, double *z0) {
  (void)self;
  z0[0] = in->theta;
}
static int d_eval(const void *self, const ae_aero_in *in, ae_aero_out *out, double *zdot,
                  ae_error *err) {
  (void)err;
  const dummy *d = self;
  memset(out, 0, sizeof *out);
  out->F[AE_DOF_HEAVE] = d->gain * in->z[0];
  out->Vr = in->U;
  zdot[0] = (in->theta - in->z[0]) / d->tau;
  return AE_OK;
}
static size_t d_nchannels(const void *self) { (void)self; return 1; }
static const ae_channel *d_channel(const void *self, size_t i) { (void)self; return &CHANNELS[i]; }
static void d_channel_values(const void *self, const ae_aero_in *in, const ae_aero_out *out,
                             double *v) {
  (void)self;
  (void)in;
  v[0] = out->F[AE_DOF_HEAVE];
}

const ae_aero_model ae_aero_dummy_test = {
    .name = "dummy_test",
    .summary = "test-only lagged lift",
    .keys = KEYS,
    .nkeys = NKEYS,
    .create = d_create,
    .destroy = d_destroy,
    .nstates = d_nstates,
    .state_name = d_state_name,
    .state_units = d_state_units,
    .initial = d_initial,
    .eval = d_eval,
    .nchannels = d_nchannels,
    .channel = d_channel,
    .channel_values = d_channel_values,
};
