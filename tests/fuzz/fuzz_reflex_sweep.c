// fuzz_reflex_sweep.c - libFuzzer target: the reflex files (src/api/reflex.c) and the sweep
// table (src/api/sweep.c). The same input is read as a reflex file into a data of the shipped
// planar arm, which then steps, saves, restores and resets with the loops (and their delay
// lines) in place, and as a SWEEP.csv against the arm's joints. Every failure must leave a
// message; every ring of the delay lines must lie inside them.
#include "api_internal.h"
#include "fuzz_common.h"
#include "reflex.h"
#include "sweep.h"

static sinew_model* arm;
static sinew_data* data;

int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size) {
  sinew_error err;
  if (!arm) {
    arm = sinew_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
    // 0.1 ms steps: a 1 s delay is a ring of 10 001 values, yet loading stays fast
    sinew_options o = {.dt = 1e-4};
    data = arm ? sinew_data_new(arm, NULL, &o, &err) : NULL;
    if (!data) abort();
  }
  char path[512];
  fuzz_write("reflexes.xml", bytes, size, path, sizeof path);
  memset(&err, 0, sizeof err);
  if (sinew_load_reflexes(data, path, &err) == 0) {
    const reflex_set* r = &data->rx;
    if (r->hist_size > REFLEX_HISTORY_MAX || data->hist_len != r->hist_size) abort();
    for (int s = 0; s < r->nsrc; s++)
      if (r->src_off[s] < 0 || r->src_len[s] < 2 || r->src_off[s] + r->src_len[s] > r->hist_size) abort();
    for (int k = 0; k < r->n; k++)
      if (r->src[k] < 0 || r->src[k] >= r->nsrc || r->delay[k] < 1 || r->delay[k] >= r->src_len[r->src[k]]) abort();
    // a few steps with an excitation that makes the afferents move, a state round trip, a reset
    double* e = sinew_inputs(data, SINEW_EXCITATION);
    for (int i = 0; i < sinew_model_count(arm, SINEW_MUSCLE); i++) e[i] = 0.3;
    size_t n = sinew_state_size(data);
    char* st = malloc(n);
    if (!st) abort();
    if (sinew_step(data, 3, &err) == 0 && sinew_get_state(data, st, n, &err) == 0) {
      sinew_step(data, 2, &err);
      if (sinew_set_state(data, st, n, &err)) abort();
    }
    free(st);
    if (sinew_reset(data, NULL, &err)) abort();
    sinew_step(data, 2, &err);
    sinew_load_reflexes(data, NULL, &err);  // none again, for the next input
    if (sinew_reset(data, NULL, &err)) abort();
  } else if (!err.msg[0]) {
    abort();
  }
  fuzz_write("sweep.csv", bytes, size, path, sizeof path);
  diag d = {0};
  int nrow = 0, ncol = 0;
  if (sweep_table_probe(path, arm, &nrow, &ncol, &d) == 0) {
    if (nrow < 1 || ncol < 1) abort();
  } else if (!d.msg[0]) {
    abort();
  }
  return 0;
}
