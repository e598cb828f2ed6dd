// fuzz_controller.c - libFuzzer target: locomotor controller files (src/api/phase_ctl.c). The
// input is read as a controller file into a data of the treadmill cat (it has contacts for
// the contact rules), which then steps, saves, restores and resets with the controller's
// phase and delay lines in place. Every failure must leave a message; every index the
// controller holds must lie inside the model and its own arrays.
#include "api_internal.h"
#include "fuzz_common.h"
#include "phase_ctl.h"

static sinew_model* cat;
static sinew_data* data;

static void check(const phase_ctl* c, const limb_model* m) {
  if (c->nphase < 1 || c->initial < 0 || c->initial >= c->nphase) abort();
  for (int p = 0; p < c->nphase; p++) {
    if (c->drive_first[p] < 0 || c->drive_first[p] + c->drive_n[p] > c->ndrive) abort();
    if (c->rule_first[p] < 0 || c->rule_first[p] + c->rule_n[p] > c->nrule) abort();
  }
  for (int d = 0; d < c->ndrive; d++)
    if (c->drive[d].muscle < 0 || c->drive[d].muscle >= m->nmuscle || c->drive[d].n < 1 ||
        c->drive[d].first + c->drive[d].n > c->npoint)
      abort();
  for (int r = 0; r < c->nrule; r++)
    if (c->rule[r].to < 0 || c->rule[r].to >= c->nphase || c->rule[r].n < 1 || c->rule[r].first + c->rule[r].n > c->ncond)
      abort();
  for (int k = 0; k < c->ncond; k++) {
    const pc_cond* cd = &c->cond[k];
    if (cd->first < 0 || cd->first + cd->n > c->nitem) abort();
    for (int i = cd->first; i < cd->first + cd->n; i++) {
      int v = c->item[i];
      int lim = cd->kind == PC_JOINT ? m->njoint : cd->kind == PC_CONTACT ? m->ncontact
                : cd->kind == PC_FORCE ? m->nmuscle : c->rx.n;
      if (v < 0 || v >= lim) abort();
    }
  }
  for (int k = 0; k < c->rx.n; k++)
    if (c->loop_phase[k] < -1 || c->loop_phase[k] >= c->nphase) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size) {
  sinew_error err;
  if (!cat) {
    cat = sinew_load(SINEW_ROOT "/limbs/cat_treadmill.xml", &err);
    data = cat ? sinew_data_new(cat, NULL, NULL, &err) : NULL;
    if (!data) abort();
  }
  char path[512];
  fuzz_write("controller.xml", bytes, size, path, sizeof path);
  memset(&err, 0, sizeof err);
  if (sinew_load_controller(data, path, &err) == 0) {
    check(&data->ctl, data->m);
    if (data->ctl_hist_len != data->ctl.rx.hist_size) abort();
    size_t n = sinew_state_size(data);
    char* st = malloc(n);
    if (!st) abort();
    if (sinew_step(data, 3, &err) == 0 && sinew_get_state(data, st, n, &err) == 0) {
      sinew_step(data, 2, &err);
      if (sinew_set_state(data, st, n, &err)) abort();
    }
    int p = sinew_controller_phase(data);
    if (p < 0 || p >= sinew_controller_phase_count(data)) abort();
    free(st);
    if (sinew_reset(data, NULL, &err)) abort();
    sinew_load_controller(data, NULL, &err);  // none again, for the next input
  } else if (!err.msg[0]) {
    abort();
  }
  return 0;
}
