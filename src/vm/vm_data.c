// vm_data.c - state allocation, rest state, passive equilibrium (VMref §6).
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vm.h"
#include "vm_internal.h"
#include "vm_paths.h"

// the state buffer's size: 11 doubles per muscle and per unit, one per group, 2 ints per muscle
static size_t data_buffer_size(const vm_model* m) {
  size_t nm = (size_t)m->nmuscle, nu = (size_t)m->nunit, ng = (size_t)m->ngroup;
  return (11 * nm + 11 * nu + ng) * sizeof(double) + 2 * nm * sizeof(int);
}

vm_data* vm_data_new(const vm_model* m) {
  size_t nm = (size_t)m->nmuscle, nu = (size_t)m->nunit;
  vm_data* d = calloc(1, sizeof *d);
  void* buf = calloc(1, data_buffer_size(m));
  // the lane paths' vectors want their own alignment: 64 bytes covers AVX-512
  size_t lane_bytes = (vm_path_scratch_size(m) + 63) / 64 * 64;
  void* lanes = lane_bytes ? aligned_alloc(64, lane_bytes) : NULL;
  if (!d || !buf || (lane_bytes && !lanes)) {
    free(d);
    free(buf);
    free(lanes);
    return NULL;
  }
  if (lanes) memset(lanes, 0, lane_bytes);
  d->lane_scratch_ = lanes;
  d->path_ = vm_path_default(m->nmuscle);  // the caller's choice, if any: vm_data_set_path
  d->buffer_ = buf;
  double* p = buf;
  d->excitation = p; p += nm;
  d->excitation_rate = p; p += nm;
  d->fes_rate = p; p += nm;
  d->lmt = p; p += nm;
  d->vmt = p; p += nm;
  d->lce = p; p += nm;
  d->vce = p; p += nm;
  d->ace = p; p += nm;
  d->force = p; p += nm;
  d->u_eff = p; p += nm;
  d->weight_ueff_ = p; p += nm;
  d->f_env = p; p += nu;
  d->f_int = p; p += nu;
  d->f_eff = p; p += nu;
  d->yield = p; p += nu;
  d->sag = p; p += nu;
  d->af = p; p += nu;
  d->weight = p; p += nu;
  d->af_slope_ = p; p += nu;
  d->af_start_ = p; p += nu;
  d->af_rate_ = p; p += nu;
  d->weight_start_ = p; p += nu;
  d->group_fl_ = p; p += m->ngroup;
  int* q = (int*)p;
  d->drive = q; q += nm;
  d->clamped = q;
  vm_data_init(m, d);
  return d;
}

void vm_data_init(const vm_model* m, vm_data* d) {
  memset(d->buffer_, 0, data_buffer_size(m));
  d->newton_iters = 0;
  d->floor_hits = 0;
  for (int g = 0; g < m->ngroup; g++) d->group_fl_[g] = 1.0;  // FL(L0)
  for (int i = 0; i < m->nmuscle; i++) {
    d->lce[i] = m->l0[i];
    d->lmt[i] = vm_passive_lmt(m, i, m->l0[i]);
    vm_rest(m, d, i);
  }
}

// the state is the buffer and the floor count: the scratch (vm_step's per-muscle constants,
// pointers into the model, keyed by the step size) and the decays keyed by the step size are
// the data's own, recomputed as the next step needs them, so no bytes of a snapshot can make
// them point elsewhere
size_t vm_data_state_size(const vm_model* m) { return data_buffer_size(m) + sizeof(long); }

void vm_data_save(const vm_model* m, const vm_data* d, void* out) {
  char* p = out;
  memcpy(p, d->buffer_, data_buffer_size(m));
  p += data_buffer_size(m);
  memcpy(p, &d->floor_hits, sizeof(long));
}

void vm_data_restore(const vm_model* m, vm_data* d, const void* in) {
  const char* p = in;
  memcpy(d->buffer_, p, data_buffer_size(m));
  p += data_buffer_size(m);
  memcpy(&d->floor_hits, p, sizeof(long));
}

// the muscle that owns double k of the buffer (vm_data_new's layout)
static int owner(const vm_model* m, size_t k) {
  size_t nm = (size_t)m->nmuscle, nu = (size_t)m->nunit;
  if (k < 11 * nm) return (int)(k % nm);
  k -= 11 * nm;
  if (k < 11 * nu) return m->group_muscle[m->unit_group[k % nu]];
  return m->group_muscle[k - 11 * nu];
}

int vm_data_state_check(const vm_model* m, const void* in) {
  size_t nm = (size_t)m->nmuscle, nd = 11 * nm + 11 * (size_t)m->nunit + (size_t)m->ngroup;
  const char* p = in;
  for (size_t k = 0; k < nd; k++) {
    double v;
    memcpy(&v, p + k * sizeof v, sizeof v);
    // weight_ueff_ (the eleventh array) is only compared with U_eff; NaN means "none"
    if (!isfinite(v) && !(k >= 10 * nm && k < 11 * nm)) return 1 + owner(m, k);
  }
  for (size_t i = 0; i < nm; i++) {
    int drive, clamped;
    double lce;
    memcpy(&drive, p + nd * sizeof(double) + i * sizeof(int), sizeof drive);
    memcpy(&clamped, p + nd * sizeof(double) + (nm + i) * sizeof(int), sizeof clamped);
    memcpy(&lce, p + (5 * nm + i) * sizeof(double), sizeof lce);  // the sixth array
    if (drive < VM_DRIVE_EXCITATION || drive > VM_DRIVE_FENV || (clamped != 0 && clamped != 1) || !(lce > 0.0))
      return 1 + (int)i;
  }
  return 0;
}

int vm_data_set_path(const vm_model* m, vm_data* d, int k) {
  if (!vm_path_available(k)) return -1;
  if (k != d->path_ && d->lane_scratch_) memset(d->lane_scratch_, 0, vm_path_scratch_size(m));  // constants for another width
  d->path_ = k;
  return 0;
}

int vm_data_path(const vm_data* d) { return d->path_; }

void vm_data_free(vm_data* d) {
  if (!d) return;
  free(d->lane_scratch_);
  free(d->buffer_);
  free(d);
}

void vm_rest(const vm_model* m, vm_data* d, int i) {
  d->u_eff[i] = 0.0;
  d->weight_ueff_[i] = NAN;
  d->vce[i] = 0.0;
  d->ace[i] = 0.0;
  for (int g = m->group_adr[i]; g < m->group_adr[i] + m->group_num[i]; g++) {
    const vm_fibre_type* t = &m->type[m->group_type[g]];
    for (int u = m->group_unit_adr[g]; u < m->group_unit_adr[g] + m->group_unit_num[g]; u++) {
      d->f_env[u] = d->f_int[u] = d->f_eff[u] = d->af[u] = d->weight[u] = d->af_rate_[u] = 0.0;
      d->yield[u] = 1.0;     // VM convention: Y(0) = 1
      d->sag[u] = t->as1;    // VM convention: S(0) = a_S1
    }
  }
}

// passive force balance along the path, F_SE - cos(a) F_PE1 [F0]; decreasing in L
static double passive_balance(const vm_model* m, int i, double lmt, double L) {
  double lt = (lmt - L * m->l0[i] * m->cos_penn[i]) / m->l0t[i];
  return vm_se(&m->passive, lt) - m->cos_penn[i] * vm_pe1(&m->passive, L, m->lmax[i], 0.0);
}

double vm_passive_lce(const vm_model* m, int i, double lmt) {
  double lo = VM_L_MIN, hi = m->l_limit[i];
  if (!(passive_balance(m, i, lmt, lo) >= 0.0) || !(passive_balance(m, i, lmt, hi) <= 0.0)) return -1.0;
  // bisection: robust, and not on the hot path
  for (int k = 0; k < 200 && hi - lo > 1e-15; k++) {
    double mid = 0.5 * (lo + hi);
    if (passive_balance(m, i, lmt, mid) > 0.0) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi) * m->l0[i];
}

double vm_tendon_length(const vm_model* m, int i, double force) {
  const vm_passive* p = &m->passive;
  // SE inverted (VMref §4); forces below 1e-9 F0 leave the tendon at its toe, where
  // the softplus has no finite slack length
  double f = fmax(force / m->f0[i], 1e-9);
  return m->l0t[i] * (p->lrt + p->kt * log(expm1(f / (p->ct * p->kt))));
}

double vm_passive_lmt(const vm_model* m, int i, double lce) {
  double f = m->cos_penn[i] * vm_pe1(&m->passive, lce / m->l0[i], m->lmax[i], 0.0) * m->f0[i];
  return lce * m->cos_penn[i] + vm_tendon_length(m, i, f);
}

int vm_equilibrate(const vm_model* m, vm_data* d, int i) {
  double lce = vm_passive_lce(m, i, d->lmt[i]);
  if (lce < 0.0) return -1;
  d->lce[i] = lce;
  d->vce[i] = 0.0;
  d->ace[i] = 0.0;
  double lt = (d->lmt[i] - lce * m->cos_penn[i]) / m->l0t[i];
  d->force[i] = m->f0[i] * vm_se(&m->passive, lt);
  return 0;
}
