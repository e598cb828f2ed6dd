// api.c - the public simulator API (sinew/sinew.h) over the limb model, the ODE bridge and
// the muscle core: models, data, inputs and outputs, schedules, reflexes, controllers,
// snapshots and the kinematic drive.
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "api_internal.h"
#include "steps.h"

// ---------------------------------------------------------------------------
// errors: sinew_error is diag with a public name

_Static_assert(sizeof(sinew_error) == sizeof(diag), "sinew_error and diag must agree");

static diag* D(sinew_error* e) { return (diag*)e; }

// ---------------------------------------------------------------------------
// models

// FNV-1a, 64 bits, over bytes
static uint64_t fnv(uint64_t h, const void* p, size_t n) {
  const unsigned char* b = p;
  for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 0x100000001b3ull;
  return h;
}
static uint64_t fnv_d(uint64_t h, const double* v, size_t n) { return v ? fnv(h, v, sizeof(double) * n) : h; }
static uint64_t fnv_i(uint64_t h, const int* v, size_t n) { return v ? fnv(h, v, sizeof(int) * n) : h; }
static uint64_t fnv_s(uint64_t h, const char* name) { return fnv(h, name, strlen(name) + 1); }

// A controller's identity for the states taken under it: what its file compiled to (names,
// drives, rules, conditions field by field since a struct's padding is not data, loops).
static uint64_t controller_hash(const phase_ctl* c) {
  uint64_t h = 0xcbf29ce484222325ull;
  const size_t np = (size_t)c->nphase;
  int counts[] = {c->nphase, c->initial, c->ndrive, c->npoint, c->nrule, c->ncond, c->nitem, c->rx.n};
  h = fnv_i(h, counts, sizeof counts / sizeof counts[0]);
  for (size_t p = 0; p < np; p++) h = fnv_s(h, c->name[p]);
  h = fnv_i(h, c->drive_first, np);
  h = fnv_i(h, c->drive_n, np);
  h = fnv_i(h, c->rule_first, np);
  h = fnv_i(h, c->rule_n, np);
  for (int d = 0; d < c->ndrive; d++) {
    int ints[] = {c->drive[d].muscle, c->drive[d].first, c->drive[d].n};
    h = fnv_i(h, ints, 3);
  }
  h = fnv_d(h, c->t, (size_t)c->npoint);
  h = fnv_d(h, c->u, (size_t)c->npoint);
  for (int r = 0; r < c->nrule; r++) {
    int ints[] = {c->rule[r].to, c->rule[r].all, c->rule[r].first, c->rule[r].n};
    h = fnv_i(h, ints, 4);
  }
  for (int k = 0; k < c->ncond; k++) {
    const pc_cond* cd = &c->cond[k];
    int ints[] = {cd->kind, cd->above, cd->first, cd->n};
    h = fnv_i(h, ints, 4);
    h = fnv_d(h, &cd->threshold, 1);
  }
  h = fnv_i(h, c->item, (size_t)c->nitem);
  const reflex_set* r = &c->rx;
  const size_t nl = (size_t)r->n;
  h = fnv_i(h, c->loop_phase, nl);
  h = fnv_i(h, r->from, nl);
  h = fnv_i(h, r->to, nl);
  h = fnv_i(h, r->afferent, nl);
  h = fnv_i(h, r->delay, nl);
  h = fnv_d(h, r->gain, nl);
  return fnv_d(h, r->threshold, nl);
}

// The model's identity for its states: the parsed parameters' values (names, counts, every
// body, joint (springs included), contact and the ground, path point and wrap, the muscle core's per-muscle, group and unit values and
// tables), never an address, so that a model loaded again from the same file (in this or
// another process) has the same hash and a model at a freed model's address another.
static uint64_t model_hash(const limb_model* l) {
  uint64_t h = 0xcbf29ce484222325ull;
  size_t nb = (size_t)l->nbody, nj = (size_t)l->njoint, nm = (size_t)l->nmuscle, np = (size_t)l->npoint,
         nw = (size_t)l->nwrap;
  int counts[] = {l->planar, l->nbody, l->njoint, l->nmuscle, l->npoint, l->nwrap};
  h = fnv_s(h, l->name);
  h = fnv_i(h, counts, sizeof counts / sizeof counts[0]);
  h = fnv_d(h, l->gravity, 3);
  for (size_t b = 0; b < nb; b++) h = fnv_s(h, l->body_name[b]);
  h = fnv_i(h, l->body_parent, nb);
  h = fnv_d(h, l->body_pos, 3 * nb);
  h = fnv_d(h, l->body_mass, nb);
  h = fnv_d(h, l->body_com, 3 * nb);
  h = fnv_d(h, l->body_inertia, 6 * nb);
  for (size_t j = 0; j < nj; j++) h = fnv_s(h, l->joint_name[j]);
  h = fnv_d(h, l->joint_axis, 3 * nj);
  h = fnv_d(h, l->joint_sign, nj);
  h = fnv_d(h, l->joint_offset, nj);
  h = fnv_d(h, l->joint_lo, nj);
  h = fnv_d(h, l->joint_hi, nj);
  h = fnv_d(h, l->joint_init, nj);
  h = fnv_d(h, l->joint_damping, nj);
  h = fnv_i(h, l->joint_type, nj);
  h = fnv_d(h, l->joint_stiffness, nj);
  h = fnv_d(h, l->joint_rest, nj);
  h = fnv_d(h, l->joint_force, nj);
  int ground[] = {l->support_body, l->ncontact, l->has_ground};
  h = fnv_i(h, ground, 3);
  for (int c = 0; c < l->ncontact; c++) h = fnv_s(h, l->contact_name[c]);
  h = fnv_i(h, l->contact_body, (size_t)l->ncontact);
  h = fnv_d(h, l->contact_pos, 3 * (size_t)l->ncontact);
  h = fnv_d(h, l->contact_radius, (size_t)l->ncontact);
  h = fnv_d(h, l->contact_stiffness, (size_t)l->ncontact);
  h = fnv_d(h, l->contact_damping, (size_t)l->ncontact);
  const double plane[] = {l->ground_normal[0], l->ground_normal[1], l->ground_normal[2], l->ground_height,
                          l->ground_mu,        l->ground_belt};
  h = fnv_d(h, plane, 6);
  for (size_t i = 0; i < nm; i++) h = fnv_s(h, l->muscle_name[i]);
  h = fnv_i(h, l->point_adr, nm);
  h = fnv_i(h, l->point_num, nm);
  h = fnv_i(h, l->point_body, np);
  h = fnv_d(h, l->point_pos, 3 * np);
  h = fnv_i(h, l->point_wrap, np);
  h = fnv_d(h, l->gamma_dynamic, nm);
  h = fnv_d(h, l->gamma_static, nm);
  for (size_t w = 0; w < nw; w++) h = fnv_s(h, l->wrap_name[w]);
  h = fnv_i(h, l->wrap_body, nw);
  h = fnv_d(h, l->wrap_center, 3 * nw);
  h = fnv_d(h, l->wrap_axis, 3 * nw);
  h = fnv_d(h, l->wrap_radius, nw);
  // finite cylinders' lengths (imported models) only where there are any, so that the models
  // made before lengths existed keep their hashes
  for (size_t w = 0; w < nw; w++)
    if (isfinite(l->wrap_half_len[w])) {
      h = fnv_d(h, l->wrap_half_len, nw);
      break;
    }
  for (size_t w = 0; w < nw; w++)  // ellipsoids likewise
    if (l->wrap_type[w] != LIMB_WRAP_CYLINDER) {
      h = fnv_i(h, l->wrap_type, nw);
      h = fnv_d(h, l->wrap_radii, 3 * nw);
      h = fnv_d(h, l->wrap_e1, 3 * nw);
      break;
    }
  h = fnv_i(h, l->wrap_dir, nw);
  const vm_model* v = l->vm;
  if (v) {
    size_t m = (size_t)v->nmuscle, g = (size_t)v->ngroup, u = (size_t)v->nunit;
    int vc[] = {v->ntype, v->nmuscle, v->ngroup, v->nunit, v->table_nodes};
    h = fnv_i(h, vc, sizeof vc / sizeof vc[0]);
    const double* pm[] = {v->mass, v->l0, v->l0t, v->lmt_max, v->cos_penn, v->ur, v->f0, v->lmax, v->m_eff, v->l_limit};
    for (size_t k = 0; k < sizeof pm / sizeof pm[0]; k++) h = fnv_d(h, pm[k], m);
    h = fnv_i(h, v->recruitment, m);
    h = fnv_i(h, v->group_adr, m);
    h = fnv_i(h, v->group_num, m);
    h = fnv_i(h, v->group_type, g);
    h = fnv_d(h, v->group_fraction, g);
    h = fnv_i(h, v->unit_group, u);
    h = fnv_d(h, v->unit_pcsa, u);
    h = fnv_d(h, v->unit_threshold, u);
    h = fnv_d(h, v->unit_rate_slope, u);
    // the fibre types' and passive curves, as the step's tables hold them
    h = fnv_d(h, v->fl_table, (size_t)v->ntype * (size_t)v->table_nodes * 4);
    h = fnv_d(h, v->pe1_table, (size_t)v->table_nodes * 4);
  }
  return h;
}

sinew_model* sinew_load_overrides(const char* path, const char* const* keys, const double* values, int n,
                                  sinew_error* err) {
  if (!path) return diag_set(D(err), "", 0, "no limb file given (NULL path)"), NULL;
  if (n < 0 || (n > 0 && (!keys || !values)))
    return diag_set(D(err), path, 0, "%d parameter overrides with keys %s and values %s", n, keys ? "given" : "NULL",
                    values ? "given" : "NULL"),
           NULL;
  for (int k = 0; k < n; k++)
    if (!keys[k]) return diag_set(D(err), path, 0, "parameter override %d: the key is NULL", k), NULL;
  sinew_model* m = calloc(1, sizeof *m);
  if (!m) {
    diag_set(D(err), path, 0, "out of memory");
    return NULL;
  }
  m->limb = n > 0 ? limb_load_overrides(path, keys, values, n, D(err)) : limb_load(path, D(err));
  if (!m->limb) {
    free(m);
    return NULL;
  }
  m->hash = model_hash(m->limb);
  if (n > 0) {
    m->override_key = calloc((size_t)n, sizeof *m->override_key);
    m->override_value = malloc(sizeof(double) * (size_t)n);
    if (!m->override_key || !m->override_value) {
      sinew_model_free(m);
      diag_set(D(err), path, 0, "out of memory");
      return NULL;
    }
    for (int k = 0; k < n; k++) {
      m->override_key[k] = strdup(keys[k]);
      m->override_value[k] = values[k];
      if (!m->override_key[k]) {
        m->noverride = k;
        sinew_model_free(m);
        diag_set(D(err), path, 0, "out of memory");
        return NULL;
      }
    }
    m->noverride = n;
  }
  return m;
}

sinew_model* sinew_load(const char* path, sinew_error* err) { return sinew_load_overrides(path, NULL, NULL, 0, err); }

void sinew_model_free(sinew_model* m) {
  if (!m) return;
  for (int k = 0; k < m->noverride; k++) free(m->override_key[k]);
  free(m->override_key);
  free(m->override_value);
  limb_free(m->limb);
  free(m);
}

int sinew_model_count(const sinew_model* m, sinew_kind kind) {
  if (!m) return 0;
  const limb_model* l = m->limb;
  return kind == SINEW_JOINT ? l->njoint : kind == SINEW_MUSCLE ? l->nmuscle : kind == SINEW_BODY ? l->nbody
         : kind == SINEW_SITE ? l->nsite : kind == SINEW_CONTACT ? l->ncontact : 0;
}

const char* sinew_model_name(const sinew_model* m, sinew_kind kind, int i) {
  if (i < 0 || i >= sinew_model_count(m, kind)) return NULL;
  const limb_model* l = m->limb;
  return kind == SINEW_JOINT ? l->joint_name[i] : kind == SINEW_MUSCLE ? l->muscle_name[i]
         : kind == SINEW_SITE ? l->site_name[i] : kind == SINEW_CONTACT ? l->contact_name[i] : l->body_name[i];
}

int sinew_model_index(const sinew_model* m, sinew_kind kind, const char* name) {
  if (!m || !name) return -1;
  const limb_model* l = m->limb;
  if (kind == SINEW_SITE || kind == SINEW_CONTACT) {
    const int n = kind == SINEW_SITE ? l->nsite : l->ncontact;
    for (int k = 0; k < n; k++)
      if (!strcmp(kind == SINEW_SITE ? l->site_name[k] : l->contact_name[k], name)) return k;
    return -1;
  }
  return kind == SINEW_JOINT ? limb_joint(l, name) : kind == SINEW_MUSCLE ? limb_muscle(l, name) : limb_body(l, name);
}

const char* sinew_model_title(const sinew_model* m) { return m ? m->limb->name : NULL; }
const char* sinew_model_file(const sinew_model* m) { return m ? m->limb->file : NULL; }
double sinew_model_dt(const sinew_model* m) {
  (void)m;
  return 1e-3;
}

void sinew_joint_range(const sinew_model* m, int j, double* lo, double* hi, double* init) {
  int ok = m && j >= 0 && j < m->limb->njoint;  // else NaN: no joint j
  const limb_model* l = ok ? m->limb : NULL;
  if (lo) *lo = ok ? l->joint_lo[j] : NAN;
  if (hi) *hi = ok ? l->joint_hi[j] : NAN;
  if (init) *init = ok ? l->joint_init[j] : NAN;
}

int sinew_joint_is_slide(const sinew_model* m, int j) {
  if (!m || j < 0 || j >= m->limb->njoint) return -1;
  return m->limb->joint_type[j] == LIMB_SLIDE;
}

// ---------------------------------------------------------------------------
// data

// the active state of each muscle, the sum of weight x Af over its units: in unit order,
// which visits each muscle's units group by group (vm.h's layout), as a loop per muscle would
static void compute_activation(sinew_data* d) {
  const limb_model* m = d->m;
  const vm_model* vm = m->vm;
  const vm_data* v = sim_muscles(d->s);
  if (!v) return;  // a limb without muscles (no vm model): no units, nothing active
  for (int i = 0; i < m->nmuscle; i++) d->activation[i] = 0.0;
  for (int u = 0; u < vm->nunit; u++) d->activation[vm->group_muscle[vm->unit_group[u]]] += v->weight[u] * v->af[u];
}

// this instant's afferents into the delay lines of a loop set (slot steps mod length): after
// a reset or restore every slot holds a(t_0) until overwritten
static void rings_push(const reflex_set* r, double* hist, long steps, const vm_afferents* a) {
  const double* const aff[3] = {a->ia, a->ii, a->ib};  // indexed by reflex_afferent
  for (int k = 0; k < r->nsrc; k++) hist[r->src_off[k] + steps % r->src_len[k]] = aff[r->src_afferent[k]][r->src_muscle[k]];
}

static void history_push(sinew_data* d) {
  if (d->hist_len) rings_push(&d->rx, d->hist, d->steps, sim_afferents(d->s));
  if (d->ctl_hist_len) rings_push(&d->ctl.rx, d->ctl_hist, d->steps, sim_afferents(d->s));
}

// a loop set just loaded: the history before now is this instant's afferents, in every slot
static void rings_fill_now(const reflex_set* r, double* hist, long steps, const vm_afferents* a) {
  rings_push(r, hist, steps, a);
  for (int k = 0; k < r->nsrc; k++) {
    double* ring = &hist[r->src_off[k]];
    double now = ring[steps % r->src_len[k]];
    for (int j = 0; j < r->src_len[k]; j++) ring[j] = now;
  }
}

// after a reset: inputs at their defaults, time 0, the reflex history at a(t_0)
static void data_rewind(sinew_data* d) {
  const limb_model* m = d->m;
  d->steps = 0;
  d->clamped_steps = 0;
  for (int i = 0; i < m->nmuscle; i++) d->in_excitation[i] = d->in_rate[i] = d->exc_used[i] = 0.0;
  d->exc.row = d->fus.row = d->pert.row = 0;
  d->ctl_phase = d->ctl.initial;
  d->ctl_onset = 0;
  d->ctl_decided = -1;
  if (d->fus.loaded && m->nmuscle > 0) {
    // the spindles settle at the drive of the fusimotor table's first row, as after loading it
    vm_afferents* a = sim_afferents_mut(d->s);
    limb_fusimotor_at(&d->fus, d->table_origin, a->gamma_dynamic, a->gamma_static);
    sim_reset_afferents(d->s);
  }
  compute_activation(d);
  history_push(d);
}

static int alloc_history(sinew_data* d, long size) {
  free(d->hist);
  d->hist = NULL;
  d->hist_len = 0;
  if (size <= 0) return 0;
  d->hist = calloc((size_t)size, sizeof(double));
  if (!d->hist) return -1;
  d->hist_len = size;
  return 0;
}

sinew_data* sinew_data_new(const sinew_model* model, const double* q0, const sinew_options* opt, sinew_error* err) {
  if (!model) return diag_set(D(err), "", 0, "no model given (NULL)"), NULL;
  const limb_model* m = model->limb;
  // 0 is "the model's step"; anything else (negative, NaN) is checked as given
  double dt = opt && opt->dt != 0.0 ? opt->dt : 1e-3;
  if (steps_check(dt, dt, 0.0, 0, NULL, NULL, D(err))) return NULL;
  sinew_data* d = calloc(1, sizeof *d);
  if (!d) {
    diag_set(D(err), m->file, 0, "out of memory");
    return NULL;
  }
  d->model = model;
  d->m = m;
  sim_options so = {.dt = dt};
  if (opt) {
    so.muscles_off = opt->muscles_off;
    so.no_damping = opt->no_damping;
    so.no_afferents = opt->no_afferents;
  }
  d->s = sim_new(m, q0, &so, D(err));
  size_t nm = (size_t)(m->nmuscle > 0 ? m->nmuscle : 1);
  d->buf = calloc(6 * nm, sizeof(double));
  if (!d->s || !d->buf) {
    if (d->s) diag_set(D(err), m->file, 0, "out of memory");
    sinew_data_free(d);
    return NULL;
  }
  d->in_excitation = d->buf;
  d->in_rate = d->in_excitation + nm;
  d->activation = d->in_rate + nm;
  d->exc_used = d->activation + nm;
  d->zeros = d->exc_used + nm;
  d->scratch = d->zeros + nm;
  data_rewind(d);
  // the caller's path (the command's SINEW_VM_PATH), from the first step on
  if (opt && opt->path && *opt->path && sinew_set_path(d, opt->path, err)) {
    sinew_data_free(d);
    return NULL;
  }
  return d;
}

static void data_free_now(sinew_data* d) {
  sim_free(d->s);
  limb_excitation_free(&d->exc);
  limb_fusimotor_free(&d->fus);
  limb_perturb_free(&d->pert);
  reflex_free(&d->rx);
  free(d->hist);
  phase_ctl_free(&d->ctl);
  free(d->ctl_hist);
  free(d->buf);
  free(d);
}

// Every call that changes a data holds its busy flag: a second call meanwhile (another
// thread's, or a controller's on its own data) fails loudly instead of racing. A free
// meanwhile (a controller freeing its own data) is deferred to the end of the call.
static int data_enter(sinew_data* d, diag* err) {
  if (!atomic_exchange(&d->busy, 1)) return 0;
  return diag_set(err, d->m->file, 0,
                  "the data is in use by another call (a data belongs to one thread at a time, and a controller "
                  "may not step, reset or restore its own data)");
}

// 1 if a free came during the call: the data is gone
static int data_leave(sinew_data* d) {
  if (atomic_load(&d->free_pending)) {
    data_free_now(d);
    return 1;
  }
  atomic_store(&d->busy, 0);
  return 0;
}

void sinew_data_free(sinew_data* d) {
  if (!d) return;
  if (atomic_exchange(&d->busy, 1)) {
    atomic_store(&d->free_pending, 1);
    return;
  }
  data_free_now(d);
}

int sinew_reset(sinew_data* d, const double* q0, sinew_error* err) {
  if (!d) return diag_set(D(err), "", 0, "no data given (NULL)");
  if (data_enter(d, D(err))) return -1;
  int rc = sim_reset(d->s, q0, D(err));
  if (!rc) data_rewind(d);
  return data_leave(d) ? -1 : rc;
}

// the getters' precondition: a data (sinew.h)
const sinew_model* sinew_data_model(const sinew_data* d) { return d ? d->model : NULL; }
double sinew_time(const sinew_data* d) { return d ? sim_time(d->s) : NAN; }
long sinew_steps(const sinew_data* d) { return d ? d->steps : -1; }
long sinew_clamped_steps(const sinew_data* d) { return d ? d->clamped_steps : -1; }
double sinew_dt(const sinew_data* d) { return d ? sim_dt(d->s) : NAN; }
int sinew_failed(const sinew_data* d) { return d ? sim_failed(d->s) : 1; }

// sinew_reset, then the muscles settled at the held excitations (sim_settle_muscles), which
// become the base excitation input; the reflex history then holds the held afferents (a
// reflex reads a(t_0) before the start: slot 0, written here)
int sinew_reset_held(sinew_data* d, const double* q0, const double* excitation, sinew_error* err) {
  if (!d || !excitation) return diag_set(D(err), "", 0, "no %s given (NULL)", d ? "excitations" : "data");
  const limb_model* m = d->m;
  for (int i = 0; i < m->nmuscle; i++)
    if (!(excitation[i] >= 0.0 && excitation[i] <= 1.0))
      return diag_set(D(err), m->file, 0, "muscle '%s': held excitation %.17g is outside [0, 1]", m->muscle_name[i],
                      excitation[i]);
  if (sinew_reset(d, q0, err)) return -1;
  if (data_enter(d, D(err))) return -1;
  int rc = sim_settle_muscles(d->s, excitation, (long)ceil(SINEW_HOLD_SETTLE_S / sim_dt(d->s)), D(err));
  if (!rc) {
    for (int i = 0; i < m->nmuscle; i++) d->in_excitation[i] = excitation[i];
    compute_activation(d);
    history_push(d);
  }
  return data_leave(d) ? -1 : rc;
}

const char* sinew_path_name(int k) { return vm_path_name(k); }

int sinew_path_available(int k) { return vm_path_available(k); }

const char* sinew_data_path(const sinew_data* d) {
  if (!d) return NULL;
  const vm_data* v = sim_muscles(d->s);
  return vm_path_name(v ? vm_data_path(v) : vm_path_default(0));
}

int sinew_set_path(sinew_data* d, const char* name, sinew_error* err) {
  if (!d) return diag_set(D(err), "", 0, "no data given (NULL)");
  int k = name ? vm_path_find(name) : -1;
  if (k < 0) return diag_set(D(err), d->m->file, 0, "unknown muscle-core path '%s'", name ? name : "(null)");
  if (!vm_path_available(k))
    return diag_set(D(err), d->m->file, 0, "muscle-core path '%s' is not available on this CPU", name);
  if (data_enter(d, D(err))) return -1;
  vm_data* v = sim_muscles_mut(d->s);
  vm_afferents* a = sim_afferents_mut(d->s);
  if (v) vm_data_set_path(d->m->vm, v, k);
  if (a) vm_afferents_set_path(a, k);
  return data_leave(d) ? -1 : 0;
}

double* sinew_inputs(sinew_data* d, sinew_input which) {
  if (!d) return NULL;
  vm_afferents* a = sim_afferents_mut(d->s);
  switch (which) {
    case SINEW_EXCITATION: return d->in_excitation;
    case SINEW_EXCITATION_RATE: return d->in_rate;
    // a limb without muscles: a scratch slot, never the zeros the outputs hand out
    case SINEW_GAMMA_DYNAMIC: return a ? a->gamma_dynamic : d->scratch;
    case SINEW_GAMMA_STATIC: return a ? a->gamma_static : d->scratch;
    case SINEW_JOINT_TORQUE: return sim_joint_torque(d->s);
    default: return NULL;
  }
}

const double* sinew_outputs(const sinew_data* d, sinew_output which) {
  if (!d || (int)which < 0 || which >= SINEW_NOUTPUT) return NULL;
  const vm_data* v = sim_muscles(d->s);
  const vm_afferents* a = sim_afferents(d->s);
  const limb_path* p = sim_path(d->s);
  if (!v && which >= SINEW_LMT && which <= SINEW_EXCITATION_USED && which != SINEW_ACTIVATION) return d->zeros;
  switch (which) {
    case SINEW_Q: return sim_q(d->s);
    case SINEW_QD: return sim_qd(d->s);
    case SINEW_LMT: return p->lmt;
    case SINEW_VMT: return p->vmt;
    case SINEW_LCE: return v->lce;
    case SINEW_VCE: return v->vce;
    case SINEW_ACE: return v->ace;
    case SINEW_FORCE: return v->force;
    case SINEW_ACTIVATION: return d->activation;
    case SINEW_U_EFF: return v->u_eff;
    case SINEW_IA: return a->ia;
    case SINEW_II: return a->ii;
    case SINEW_IB: return a->ib;
    case SINEW_POWER: return a->power;
    case SINEW_ENERGY: return a->energy;
    case SINEW_EXCITATION_USED: return v ? d->exc_used : d->zeros;  // the step's start value
    case SINEW_CONTACT_FORCE: return sim_contacts(d->s)->force;
    case SINEW_CONTACT_DEPTH: return sim_contacts(d->s)->depth;
    case SINEW_CONTACT_ON: return sim_contacts(d->s)->on;
    case SINEW_GRF: return sim_contacts(d->s)->grf;
    case SINEW_COP: return sim_contacts(d->s)->cop;
    default: return NULL;
  }
}

// the inputs' and outputs' rows, from sinew.h's tables (one description of each)
typedef struct {
  const char *name, *column, *unit;
  int kind, width;
  const char* doc;
} io_row;
#define IO_ROW_(id, name, column, unit, kind, width, doc) {name, column, unit, kind, width, doc},
static const io_row input_rows[SINEW_NINPUT] = {SINEW_INPUT_TABLE(IO_ROW_)};
static const io_row output_rows[SINEW_NOUTPUT] = {SINEW_OUTPUT_TABLE(IO_ROW_)};
#undef IO_ROW_

const char* sinew_output_name(sinew_output which) {
  return (int)which >= 0 && which < SINEW_NOUTPUT ? output_rows[which].name : NULL;
}
const char* sinew_input_name(sinew_input which) {
  return (int)which >= 0 && which < SINEW_NINPUT ? input_rows[which].name : NULL;
}
const char* sinew_output_unit(sinew_output which) {
  return (int)which >= 0 && which < SINEW_NOUTPUT ? output_rows[which].unit : NULL;
}
const char* sinew_input_unit(sinew_input which) {
  return (int)which >= 0 && which < SINEW_NINPUT ? input_rows[which].unit : NULL;
}

static int io_info(const io_row* rows, int n, int i, const char** name, const char** column, const char** unit,
                   int* kind, int* width, const char** doc) {
  if (i < 0 || i >= n) return -1;
  const io_row* r = &rows[i];
  if (name) *name = r->name;
  if (column) *column = r->column;
  if (unit) *unit = r->unit;
  if (kind) *kind = r->kind;
  if (width) *width = r->width;
  if (doc) *doc = r->doc;
  return 0;
}

int sinew_input_count(void) { return SINEW_NINPUT; }
int sinew_input_info(int i, const char** name, const char** column, const char** unit, int* kind, int* width,
                     const char** doc) {
  return io_info(input_rows, SINEW_NINPUT, i, name, column, unit, kind, width, doc);
}
int sinew_output_count(void) { return SINEW_NOUTPUT; }
int sinew_output_info(int i, const char** name, const char** column, const char** unit, int* kind, int* width,
                      const char** doc) {
  return io_info(output_rows, SINEW_NOUTPUT, i, name, column, unit, kind, width, doc);
}

static const struct {
  int flag;
  const char *name, *doc;
} record_rows[] = {
#define RECORD_ROW_(id, flag, name, doc) {flag, name, doc},
    SINEW_RECORD_TABLE(RECORD_ROW_)
#undef RECORD_ROW_
};
#define NRECORD ((int)(sizeof record_rows / sizeof record_rows[0]))

int sinew_record_count(void) { return NRECORD; }
int sinew_record_info(int i, int* flag, const char** name, const char** doc) {
  if (i < 0 || i >= NRECORD) return -1;
  if (flag) *flag = record_rows[i].flag;
  if (name) *name = record_rows[i].name;
  if (doc) *doc = record_rows[i].doc;
  return 0;
}

void sinew_set_controller(sinew_data* d, sinew_controller fn, void* user) {
  if (!d) return;
  d->controller = fn;
  d->controller_user = user;
}

#define EXC_TOL 1e-12

// base + reflexes, clamped: the excitation the step from t_k uses; rate is the base's slope
// where the value is not clamped (the reflex term is held over the step), limited so that
// the excitation stays in [0, 1] across the step: (0 - e)/dt <= rate <= (1 - e)/dt
// (to EXC_TOL)
static void excitation_compose(const sinew_data* d, int phase, const double* base, const double* base_rate, double* e,
                               double* rate) {
  const limb_model* m = d->m;
  int nm = m->nmuscle;
  double dt = sim_dt(d->s);
  for (int i = 0; i < nm; i++) {
    e[i] = base[i];
    rate[i] = base_rate[i];
  }
  const reflex_set* r = &d->rx;
  for (int k = 0; k < r->n; k++) {
    long j = d->steps - r->delay[k];
    if (j < 0) j = 0;  // before the start: a(t_0)
    int src = r->src[k];
    double a = d->hist[r->src_off[src] + j % r->src_len[src]] - r->threshold[k];
    if (a > 0.0) e[r->to[k]] += r->gain[k] * a;
  }
  // the controller's loops of this phase, the same way (its rules' delay lines excite nothing)
  const reflex_set* cr = &d->ctl.rx;
  for (int k = 0; k < cr->n; k++) {
    if (d->ctl.loop_phase[k] != phase) continue;
    long j = d->steps - cr->delay[k];
    if (j < 0) j = 0;
    int src = cr->src[k];
    double a = d->ctl_hist[cr->src_off[src] + j % cr->src_len[src]] - cr->threshold[k];
    if (a > 0.0) e[cr->to[k]] += cr->gain[k] * a;
  }
  for (int i = 0; i < nm; i++) {
    double c = e[i] < 0.0 ? 0.0 : e[i] > 1.0 ? 1.0 : e[i];
    if (c != e[i]) rate[i] = 0.0;
    e[i] = c;
    // the step ends at e + rate dt (vm_step's linear ramp): not past 0 or 1 by more than
    // EXC_TOL (a table's ramp into a corner ends off by rounding, 1e-17: left as it was)
    double end = c + rate[i] * dt;
    if (end > 1.0 + EXC_TOL) rate[i] = (1.0 - c) / dt;
    else if (end < -EXC_TOL) rate[i] = -c / dt;
  }
}

// the phase the step from this instant runs in (the last step's, or where a rule moves it) and
// the step at which it began; -1 without a controller
static int ctl_next(const sinew_data* d, long* onset) {
  *onset = d->ctl_onset;
  if (!d->ctl.nphase) return -1;
  if (d->ctl_decided == d->steps) return d->ctl_phase;  // inside this step: already decided
  const vm_data* v = sim_muscles(d->s);
  pc_view view = {sim_q(d->s), v ? v->force : d->zeros, sim_contacts(d->s)->on, d->ctl_hist, d->steps, sim_dt(d->s)};
  int p = phase_ctl_next(&d->ctl, d->ctl_phase, d->ctl_onset, &view);
  if (p != d->ctl_phase) *onset = d->steps;
  return p;
}

void data_excitation_for_step(const sinew_data* d, double* e, double* rate) {
  const limb_model* m = d->m;
  for (int i = 0; i < m->nmuscle; i++) {
    e[i] = d->in_excitation[i];
    rate[i] = d->in_rate[i];
  }
  // the table at this instant, as the next step will apply it (the table's running segment
  // is a memo of where the last look-up was, not state: hence the cast), then the controller
  if (d->exc.loaded)
    limb_excitation_at((limb_excitation*)&d->exc, d->table_origin + (double)d->steps * sim_dt(d->s), e, rate,
                       m->nmuscle);
  long onset;
  int phase = ctl_next(d, &onset);
  if (phase >= 0) phase_ctl_drive(&d->ctl, phase, (double)(d->steps - onset) * sim_dt(d->s), e, rate);
  excitation_compose(d, phase, e, rate, e, rate);
}

int data_controller_now(const sinew_data* d, double* phase_time) {
  long onset;
  int p = ctl_next(d, &onset);
  *phase_time = p < 0 ? NAN : (double)(d->steps - onset) * sim_dt(d->s);
  return p;
}

int sinew_controller_phase(const sinew_data* d) {
  double tau;
  return d ? data_controller_now(d, &tau) : -1;
}

double sinew_controller_phase_time(const sinew_data* d) {
  double tau = NAN;
  if (d) data_controller_now(d, &tau);
  return tau;
}

int sinew_controller_phase_count(const sinew_data* d) { return d ? d->ctl.nphase : 0; }

const char* sinew_controller_phase_name(const sinew_data* d, int k) {
  return d && k >= 0 && k < d->ctl.nphase ? d->ctl.name[k] : NULL;
}

// the data's tables at the step's start t, in their own time (fusimotor at its end, as the spindle step takes it)
static void apply_schedules(sinew_data* d, double t) {
  const limb_model* m = d->m;
  if (d->exc.loaded) limb_excitation_at(&d->exc, t, d->in_excitation, d->in_rate, m->nmuscle);
  if (d->fus.loaded) {
    vm_afferents* a = sim_afferents_mut(d->s);
    limb_fusimotor_at(&d->fus, t + sim_dt(d->s), a->gamma_dynamic, a->gamma_static);
  }
  if (d->pert.loaded) limb_perturb_at(&d->pert, t, sim_joint_torque(d->s), m->njoint);
}

// the culprit of a bad input, for the message (off the step's path); 0 if there is none
static int bad_input(sinew_data* d, diag* err) {
  const limb_model* m = d->m;
  double t = sim_time(d->s);
  const vm_afferents* a = sim_afferents(d->s);
  for (int i = 0; i < m->nmuscle; i++) {
    if (!isfinite(d->in_excitation[i]) || !isfinite(d->in_rate[i]))
      return diag_set(err, m->file, 0, "t=%.15g s: muscle '%s': the excitation input is not finite", t, m->muscle_name[i]);
    if (!(a->gamma_dynamic[i] >= 0.0 && a->gamma_dynamic[i] <= 1000.0 && a->gamma_static[i] >= 0.0 &&
          a->gamma_static[i] <= 1000.0))
      return diag_set(err, m->file, 0, "t=%.15g s: muscle '%s': a fusimotor drive is outside [0, 1000] pps", t,
                      m->muscle_name[i]);
  }
  const double* tq = sim_joint_torque(d->s);
  for (int j = 0; j < m->njoint; j++)
    if (!(fabs(tq[j]) <= SIM_MAX_TORQUE))
      return diag_set(err, m->file, 0, "t=%.15g s: joint '%s': the external torque %.17g N m is not within [-1e4, 1e4] N m",
                      t, m->joint_name[j], tq[j]);
  return 0;  // finite values whose sum overflowed: nothing is wrong
}

// every input finite and every drive in range: sums and plain comparisons in one pass (a NaN
// or an infinity makes a sum non-finite), the culprit looked for only when one is bad
static int check_inputs(sinew_data* d, diag* err) {
  const limb_model* m = d->m;
  const vm_afferents* a = sim_afferents(d->s);
  double sum = 0.0;
  int out = 0;
  for (int i = 0; i < m->nmuscle; i++) {
    sum += d->in_excitation[i] + d->in_rate[i];
    out |= !(a->gamma_dynamic[i] >= 0.0) | !(a->gamma_dynamic[i] <= 1000.0) | !(a->gamma_static[i] >= 0.0) |
           !(a->gamma_static[i] <= 1000.0);
  }
  const double* tq = sim_joint_torque(d->s);
  for (int j = 0; j < m->njoint; j++) out |= !(fabs(tq[j]) <= SIM_MAX_TORQUE);
  return isfinite(sum) && !out ? 0 : bad_input(d, err);
}

static int step_n(sinew_data* d, int n, diag* err) {
  const limb_model* m = d->m;
  vm_data* v = sim_muscles_mut(d->s);
  for (int k = 0; k < n; k++) {
    if (sim_failed(d->s))
      return diag_set(err, m->file, 0, "t=%.15g s: the simulation failed earlier; reset it", sim_time(d->s));
    double t = (double)d->steps * sim_dt(d->s);
    apply_schedules(d, d->table_origin + t);  // the tables' own time (0 + t is t: runs keep their bits)
    if (d->ctl.nphase) {
      // the locomotor controller: its rules read this instant, its phase drives the muscles
      d->ctl_phase = ctl_next(d, &d->ctl_onset);
      d->ctl_decided = d->steps;
      phase_ctl_drive(&d->ctl, d->ctl_phase, (double)(d->steps - d->ctl_onset) * sim_dt(d->s), d->in_excitation,
                      d->in_rate);
    }
    if (d->controller) {
      int stop = d->controller(d, d->controller_user);
      if (atomic_load(&d->free_pending))
        return diag_set(err, "", 0, "t=%.15g s: the controller freed its own data (the data is gone)", t);
      if (stop) return diag_set(err, m->file, 0, "t=%.15g s: the controller stopped the run", t);
    }
    if (check_inputs(d, err)) return -1;
    // straight into the muscle core's inputs, which SINEW_EXCITATION_USED shows
    if (v) {
      // an excitation written outside [0, 1] is clamped (sinew.h), and counted: not silent
      int outside = 0;
      for (int i = 0; i < m->nmuscle; i++)
        outside |= !(d->in_excitation[i] >= -EXC_TOL && d->in_excitation[i] <= 1.0 + EXC_TOL);  // not a table's rounding
      d->clamped_steps += outside;
      excitation_compose(d, d->ctl.nphase ? d->ctl_phase : -1, d->in_excitation, d->in_rate, v->excitation,
                         v->excitation_rate);
      // vm_step moves its input along the rate to the step's end: what the step used is this
      memcpy(d->exc_used, v->excitation, sizeof(double) * (size_t)m->nmuscle);
    }
    if (sim_step(d->s, err)) return -1;
    d->steps++;
    compute_activation(d);
    history_push(d);
  }
  return 0;
}

int sinew_step(sinew_data* d, int n, sinew_error* err) {
  if (!d) return diag_set(D(err), "", 0, "no data given (NULL)");
  if (n < 0) return diag_set(D(err), d->m->file, 0, "a negative step count (%d)", n);
  if (data_enter(d, D(err))) return -1;
  int rc = step_n(d, n, D(err));
  return data_leave(d) ? -1 : rc;
}

int sinew_set_kinematics(sinew_data* d, const double* q, const double* qd, sinew_error* err) {
  if (!d) return diag_set(D(err), "", 0, "no data given (NULL)");
  if (!q) return diag_set(D(err), d->m->file, 0, "no joint angles given (NULL q)");
  if (data_enter(d, D(err))) return -1;
  int rc = sim_set_kinematics(d->s, q, qd, D(err));
  return data_leave(d) ? -1 : rc;
}

// ---------------------------------------------------------------------------
// tables and reflexes

// the loaders' shared guard: a data, not busy
#define LOAD_GUARD(call)                                                         \
  if (!d) return diag_set(D(err), path ? path : "", 0, "no data given (NULL)"); \
  if (data_enter(d, D(err))) return -1;                                          \
  int rc = (call);                                                               \
  return data_leave(d) ? -1 : rc ? -1 : 0

int data_load_excitation(sinew_data* d, const char* path, const csv_poll* poll, diag* err) {
  limb_excitation_free(&d->exc);
  int rc = path ? limb_excitation_load(&d->exc, path, d->m, poll, err) : 0;
  if (rc) limb_excitation_free(&d->exc);
  return rc;
}

int data_load_fusimotor(sinew_data* d, const char* path, const csv_poll* poll, diag* err) {
  limb_fusimotor_free(&d->fus);
  if (!path) return 0;
  int rc = limb_fusimotor_load(&d->fus, path, d->m, poll, err);
  if (rc) {
    limb_fusimotor_free(&d->fus);
    return rc;
  }
  // before the first step, the spindles settle at the drive of the table's first row
  if (d->steps == 0 && d->m->nmuscle > 0) {
    vm_afferents* a = sim_afferents_mut(d->s);
    limb_fusimotor_at(&d->fus, d->table_origin, a->gamma_dynamic, a->gamma_static);
    sim_reset_afferents(d->s);
    history_push(d);
  }
  return 0;
}

int data_load_perturbation(sinew_data* d, const char* path, const csv_poll* poll, diag* err) {
  limb_perturb_free(&d->pert);
  int rc = path ? limb_perturb_load(&d->pert, path, d->m, poll, err) : 0;
  if (rc) limb_perturb_free(&d->pert);
  return rc;
}

static int reflexes_installed(sinew_data* d, const char* path, sinew_error* err);
static int need_afferents(sinew_data* d);

static int load_reflexes(sinew_data* d, const char* path, sinew_error* err) {
  reflex_free(&d->rx);
  if (need_afferents(d)) return diag_set(D(err), path ? path : "", 0, "out of memory");
  if (!path) return alloc_history(d, 0);
  if (reflex_load(&d->rx, path, d->m, sim_dt(d->s), D(err))) {
    alloc_history(d, 0);
    return -1;
  }
  return reflexes_installed(d, path, err);
}

static int set_reflexes(sinew_data* d, const sinew_reflex* loops, int n, sinew_error* err) {
  const limb_model* m = d->m;
  if (n < 0 || (n > 0 && !loops)) return diag_set(D(err), "", 0, "reflexes: %d loops%s", n, n > 0 ? " and no list" : "");
  reflex_free(&d->rx);
  alloc_history(d, 0);
  if (need_afferents(d)) return diag_set(D(err), "", 0, "out of memory");
  if (n == 0) return 0;
  reflex_spec* spec = calloc((size_t)n, sizeof *spec);
  if (!spec) return diag_set(D(err), "", 0, "out of memory");
  int rc = 0;
  for (int k = 0; k < n && !rc; k++) {
    const sinew_reflex* l = &loops[k];
    spec[k] = (reflex_spec){.gain = l->gain, .delay = l->delay, .threshold = l->threshold};
    spec[k].from = l->from ? limb_muscle(m, l->from) : -1;
    spec[k].to = l->to ? limb_muscle(m, l->to) : -1;
    spec[k].afferent = l->afferent ? reflex_afferent_of(l->afferent) : -1;
    if (spec[k].from < 0 || spec[k].to < 0)
      rc = diag_set(D(err), "", 0, "reflex %d: %s has no muscle '%s'", k, m->file,
                    spec[k].from < 0 ? (l->from ? l->from : "(null)") : (l->to ? l->to : "(null)"));
    else if (spec[k].afferent < 0)
      rc = diag_set(D(err), "", 0, "reflex %d: afferent '%s' is not ia, ii or ib", k, l->afferent ? l->afferent : "(null)");
  }
  if (!rc) rc = reflex_compile(&d->rx, spec, n, m, sim_dt(d->s), "", 0, 1, D(err));
  free(spec);
  return rc ? -1 : reflexes_installed(d, "", err);
}

int sinew_set_reflexes(sinew_data* d, const sinew_reflex* loops, int n, sinew_error* err) {
  if (!d) return diag_set(D(err), "", 0, "no data given (NULL)");
  if (data_enter(d, D(err))) return -1;
  int rc = set_reflexes(d, loops, n, err);
  return data_leave(d) ? -1 : rc;
}

// a data made without afferents still steps the spindles (ia, ii) and tendon organs (ib)
// that the reflex loops and the controller read
static int need_afferents(sinew_data* d) {
  const reflex_set* sets[2] = {&d->rx, &d->ctl.rx};
  int n = d->rx.n + d->ctl.rx.n;
  int* need = malloc(sizeof(int) * 2 * (size_t)(n > 0 ? n : 1));
  if (!need) return -1;
  int ns = 0, no = 0;
  for (int s = 0; s < 2; s++)
    for (int k = 0; k < sets[s]->n; k++) {
      if (sets[s]->afferent[k] == REFLEX_IB) need[n + no++] = sets[s]->from[k];
      else need[ns++] = sets[s]->from[k];
    }
  int rc = sim_need_afferents(d->s, need, ns, need + n, no);
  free(need);
  return rc;
}

// a loaded reflex set in place: the afferents it reads kept stepping, its delay lines made
static int reflexes_installed(sinew_data* d, const char* path, sinew_error* err) {
  if (need_afferents(d) || alloc_history(d, d->rx.hist_size)) {
    reflex_free(&d->rx);
    need_afferents(d);
    return diag_set(D(err), path, 0, "out of memory");
  }
  // the history before now is this instant's afferents: every slot holds them
  rings_fill_now(&d->rx, d->hist, d->steps, sim_afferents(d->s));
  return 0;
}

// sinew_load_controller: its loops' and rules' delay lines made and filled with this
// instant's afferents, the initial phase beginning now
static int load_controller(sinew_data* d, const char* path, sinew_error* err) {
  // the muscles it drove go back to the default base excitation (0), not its last drive
  for (int i = 0; d->ctl.nphase && i < d->m->nmuscle; i++)
    if (d->ctl.driven[i]) d->in_excitation[i] = d->in_rate[i] = 0.0;
  phase_ctl_free(&d->ctl);
  free(d->ctl_hist);
  d->ctl_hist = NULL;
  d->ctl_hist_len = 0;
  d->ctl_phase = 0;
  d->ctl_onset = 0;
  d->ctl_decided = -1;
  if (!path || phase_ctl_load(&d->ctl, path, d->m, sim_dt(d->s), D(err))) {
    if (need_afferents(d)) return diag_set(D(err), path ? path : "", 0, "out of memory");
    return path ? -1 : 0;
  }
  long size = d->ctl.rx.hist_size;
  d->ctl_hist = size > 0 ? calloc((size_t)size, sizeof(double)) : NULL;
  if ((size > 0 && !d->ctl_hist) || need_afferents(d)) {
    phase_ctl_free(&d->ctl);
    free(d->ctl_hist);
    d->ctl_hist = NULL;
    need_afferents(d);
    return diag_set(D(err), path, 0, "out of memory");
  }
  d->ctl_hist_len = size;
  d->ctl.hash = controller_hash(&d->ctl);
  if (size > 0) rings_fill_now(&d->ctl.rx, d->ctl_hist, d->steps, sim_afferents(d->s));
  d->ctl_phase = d->ctl.initial;
  d->ctl_onset = d->steps;
  return 0;
}

int sinew_load_excitation(sinew_data* d, const char* path, sinew_error* err) {
  LOAD_GUARD(data_load_excitation(d, path, NULL, D(err)));
}
int sinew_load_fusimotor(sinew_data* d, const char* path, sinew_error* err) {
  LOAD_GUARD(data_load_fusimotor(d, path, NULL, D(err)));
}
int sinew_load_perturbation(sinew_data* d, const char* path, sinew_error* err) {
  LOAD_GUARD(data_load_perturbation(d, path, NULL, D(err)));
}
int sinew_load_reflexes(sinew_data* d, const char* path, sinew_error* err) { LOAD_GUARD(load_reflexes(d, path, err)); }
int sinew_load_controller(sinew_data* d, const char* path, sinew_error* err) {
  LOAD_GUARD(load_controller(d, path, err));
}

int sinew_reflex_min_delay(const sinew_data* d) { return d ? d->rx.min_delay : 0; }

// ---------------------------------------------------------------------------
// the experiments' building blocks (sinew.h: sinew_run, sinew_replay and sinew_sweep use these)

int sinew_load_table(sinew_data* d, sinew_table which, const char* path, int (*stop)(void* user), void* user,
                     sinew_error* err) {
  if (!d) return diag_set(D(err), path ? path : "", 0, "no data given (NULL)");
  if ((int)which < SINEW_TABLE_EXCITATION || which > SINEW_TABLE_PERTURBATION)
    return diag_set(D(err), path ? path : "", 0, "unknown table %d (SINEW_TABLE_EXCITATION, _FUSIMOTOR, _PERTURBATION)",
                    (int)which);
  if (data_enter(d, D(err))) return -1;
  csv_poll poll = {stop, user};
  const csv_poll* pp = stop ? &poll : NULL;
  int rc = which == SINEW_TABLE_EXCITATION  ? data_load_excitation(d, path, pp, D(err))
           : which == SINEW_TABLE_FUSIMOTOR ? data_load_fusimotor(d, path, pp, D(err))
                                            : data_load_perturbation(d, path, pp, D(err));
  if (data_leave(d)) return -1;
  return rc == CSV_STOPPED ? 1 : rc ? -1 : 0;
}

double sinew_excitation_end(const sinew_data* d) { return d && d->exc.loaded ? limb_excitation_end(&d->exc) : NAN; }

int sinew_set_table_origin(sinew_data* d, double t0, sinew_error* err) {
  if (!d) return diag_set(D(err), "", 0, "no data given (NULL)");
  if (!isfinite(t0)) return diag_set(D(err), d->m->file, 0, "the tables' time origin %g s is not finite", t0);
  d->table_origin = t0;
  return 0;
}

double sinew_table_origin(const sinew_data* d) { return d ? d->table_origin : NAN; }

void sinew_excitation_for_step(const sinew_data* d, double* excitation, double* rate) {
  if (d && excitation && rate) data_excitation_for_step(d, excitation, rate);
}

int sinew_controller_now(const sinew_data* d, double* phase_time) {
  double tau = NAN;
  int p = d ? data_controller_now(d, &tau) : -1;
  if (phase_time) *phase_time = tau;
  return p;
}

int sinew_fibre_activation(const sinew_data* d, double* af) {
  if (!d || !af) return -1;
  const vm_model* vm = d->m->vm;
  const vm_data* v = sim_muscles(d->s);
  if (!v) return 0;  // no muscles, no groups
  int c = 0;
  for (int i = 0; i < d->m->nmuscle; i++)
    for (int g = vm->group_adr[i]; g < vm->group_adr[i] + vm->group_num[i]; g++) {
      double w = 0, a = 0;  // PCSA-weighted mean Af over the type's units
      for (int u = vm->group_unit_adr[g]; u < vm->group_unit_adr[g] + vm->group_unit_num[g]; u++) {
        w += vm->unit_pcsa[u];
        a += vm->unit_pcsa[u] * v->af[u];
      }
      af[c++] = a / w;
    }
  return 0;
}

unsigned long long sinew_model_hash(const sinew_model* m) { return m ? (unsigned long long)m->hash : 0; }

int sinew_model_override_count(const sinew_model* m) { return m ? m->noverride : 0; }

const char* sinew_model_override(const sinew_model* m, int k, double* value) {
  if (!m || k < 0 || k >= m->noverride) return NULL;
  if (value) *value = m->override_value[k];
  return m->override_key[k];
}

int sinew_model_planar(const sinew_model* m) { return m ? m->limb->planar != 0 : -1; }

int sinew_contact_body(const sinew_model* m, int k) {
  return m && k >= 0 && k < m->limb->ncontact ? m->limb->contact_body[k] : -1;
}

double sinew_muscle_rigid_fascicle(const sinew_model* m, int i, double lmt) {
  if (!m || i < 0 || i >= m->limb->nmuscle) return NAN;
  const vm_model* vm = m->limb->vm;
  return (lmt - vm->l0t[i]) / vm->cos_penn[i];
}

// a joint-angle table of a model (limb_inputs.h), for a replay's drive
struct sinew_kinematics {
  const limb_model* m;
  limb_kinematics k;
};

int sinew_kinematics_load(const sinew_model* m, const char* path, int (*stop)(void* user), void* user,
                          sinew_kinematics** out, sinew_error* err) {
  if (out) *out = NULL;
  if (!m || !path || !out)
    return diag_set(D(err), path ? path : "", 0, "no %s given (NULL)", !m ? "model" : !path ? "table" : "result");
  sinew_kinematics* k = calloc(1, sizeof *k);
  if (!k) return diag_set(D(err), path, 0, "out of memory");
  k->m = m->limb;
  csv_poll poll = {stop, user};
  int rc = limb_kinematics_load(&k->k, path, m->limb, stop ? &poll : NULL, D(err));
  if (rc) {
    sinew_kinematics_free(k);
    return rc == CSV_STOPPED ? 1 : -1;
  }
  *out = k;
  return 0;
}

void sinew_kinematics_free(sinew_kinematics* k) {
  if (!k) return;
  limb_kinematics_free(&k->k);
  free(k);
}

int sinew_kinematics_span(const sinew_kinematics* k, double* t0, double* t1) {
  if (!k) return -1;
  if (t0) *t0 = csv_at(&k->k.t, 0, 0);
  if (t1) *t1 = csv_at(&k->k.t, k->k.t.nrow - 1, 0);
  return 0;
}

int sinew_kinematics_at(sinew_kinematics* k, double t, double* q, double* qd) {
  if (!k || !q) return -1;
  limb_kinematics_at(&k->k, k->m, t, q, qd);
  return 0;
}

int sinew_kinematics_line(const sinew_kinematics* k) { return k ? limb_kinematics_line(&k->k) : 0; }

// ---------------------------------------------------------------------------
// snapshots: a header naming the model, the sim, the data's inputs and reflex history

typedef struct {
  uint32_t magic;
  uint32_t version;
  uint64_t size;
  uint64_t model;               // the model's hash (model_hash): restored only into its data
  int64_t steps;
  int64_t hist_len;
  int64_t ctl_hist_len;         // the controller's delay lines, its phase's onset step,
  int64_t ctl_onset;            // its phase and its phase count (0: no controller)
  int32_t ctl_phase, ctl_nphase;
  uint64_t ctl_hash;            // the controller's (phase_ctl's hash of its compiled file)
  char title[LIMB_NAME_MAX];    // the model's <limb name>, for the message of a mismatch
} state_head;

#define STATE_MAGIC 0x534e5731u  // "SNW1"
// 2: the model's hash, not its address; no muscle-core scratch; 3: the excitation used, the
// model's name; 4: the locomotor controller's phase and delay lines
#define STATE_VERSION 4

// the data's own state: base excitation, its rate, the activation output and the excitation
// the last step used (not the zeros or the scratch after them)
static size_t inputs_doubles(const sinew_data* d) { return 4 * (size_t)(d->m->nmuscle > 0 ? d->m->nmuscle : 1); }
// the reflex delay lines' values (hist_len counts doubles: one ring per source the loops read)
static size_t hist_doubles(const sinew_data* d) { return (size_t)d->hist_len; }

size_t sinew_state_size(const sinew_data* d) {
  if (!d) return 0;
  return sizeof(state_head) + sim_state_size(d->s) + sizeof(double) * inputs_doubles(d) +
         sizeof(double) * (size_t)(d->hist_len + d->ctl_hist_len);
}

static int get_state(sinew_data* d, void* buf, size_t size, diag* err) {
  size_t need = sinew_state_size(d);
  if (size < need) return diag_set(err, "", 0, "the state needs %zu bytes, the buffer has %zu", need, size);
  // a failed data's bodies may be anything (ODE would assert renormalising them)
  if (sim_failed(d->s))
    return diag_set(err, d->m->file, 0, "t=%.15g s: the simulation failed; a failed data has no state to take (reset it)",
                    sim_time(d->s));
  char* p = buf;
  state_head h = {STATE_MAGIC, STATE_VERSION, need, d->model->hash, d->steps, d->hist_len, d->ctl_hist_len,
                  d->ctl_onset, d->ctl_phase, d->ctl.nphase, d->ctl.hash, {0}};
  snprintf(h.title, sizeof h.title, "%s", d->m->name);
  memcpy(p, &h, sizeof h);
  p += sizeof h;
  sim_save(d->s, p);
  p += sim_state_size(d->s);
  memcpy(p, d->buf, sizeof(double) * inputs_doubles(d));
  p += sizeof(double) * inputs_doubles(d);
  if (d->hist_len) memcpy(p, d->hist, sizeof(double) * hist_doubles(d));
  p += sizeof(double) * hist_doubles(d);
  if (d->ctl_hist_len) memcpy(p, d->ctl_hist, sizeof(double) * (size_t)d->ctl_hist_len);
  return 0;
}

// n doubles at p all finite
static int all_finite(const char* p, size_t n) {
  for (size_t k = 0; k < n; k++) {
    double v;
    memcpy(&v, p + k * sizeof v, sizeof v);
    if (!isfinite(v)) return 0;
  }
  return 1;
}

// every header field and count checked, then every value (sim_restore checks the sim's
// before any reaches ODE); nothing changes unless all pass
static int set_state(sinew_data* d, const void* buf, size_t size, diag* err) {
  state_head h;
  if (!buf || size < sizeof h) return diag_set(err, "", 0, "not a sinew state (%zu bytes)", buf ? size : 0);
  memcpy(&h, buf, sizeof h);
  if (h.magic != STATE_MAGIC) return diag_set(err, "", 0, "not a sinew state");
  if (h.version != STATE_VERSION)
    return diag_set(err, "", 0, "a sinew state of version %u (this library reads %u)", (unsigned)h.version, STATE_VERSION);
  if (h.model != d->model->hash) {
    h.title[sizeof h.title - 1] = '\0';
    for (char* c = h.title; *c; c++)
      if ((unsigned char)*c < 0x20 || (unsigned char)*c > 0x7e) *c = '?';  // a name read from bytes
    return diag_set(err, "", 0,
                    "the state belongs to another model: it is of '%s' (parameters hash %016llx), this data of "
                    "'%s' (%s, hash %016llx)",
                    h.title, (unsigned long long)h.model, d->m->name, d->m->file, (unsigned long long)d->model->hash);
  }
  size_t need = sinew_state_size(d);
  if (h.size != need || size < need || h.hist_len != d->hist_len || h.ctl_hist_len != d->ctl_hist_len ||
      h.ctl_nphase != d->ctl.nphase)
    return diag_set(err, "", 0, "the state's size does not match this data (reflexes or a controller loaded since?)");
  const char* p = (const char*)buf + sizeof h;
  if (h.steps < 0 || h.steps != sim_state_steps(p))
    return diag_set(err, "", 0, "the state's step count (%lld) is inconsistent", (long long)h.steps);
  const char* in = p + sim_state_size(d->s);
  if (!all_finite(in, inputs_doubles(d) + hist_doubles(d) + (size_t)d->ctl_hist_len))
    return diag_set(err, "", 0, "the state's inputs or reflex history are not finite");
  if (h.ctl_hash != d->ctl.hash)
    return diag_set(err, "", 0, "the state was taken under another controller (hash %016llx, this data's %016llx)",
                    (unsigned long long)h.ctl_hash, (unsigned long long)d->ctl.hash);
  if (d->ctl.nphase && (h.ctl_phase < 0 || h.ctl_phase >= d->ctl.nphase || h.ctl_onset < 0 || h.ctl_onset > h.steps))
    return diag_set(err, "", 0, "the state's controller phase (%d, from step %lld) is inconsistent", (int)h.ctl_phase,
                    (long long)h.ctl_onset);
  if (sim_restore(d->s, p, err)) return -1;
  memcpy(d->buf, in, sizeof(double) * inputs_doubles(d));
  in += sizeof(double) * inputs_doubles(d);
  if (d->hist_len) memcpy(d->hist, in, sizeof(double) * hist_doubles(d));
  in += sizeof(double) * hist_doubles(d);
  if (d->ctl_hist_len) memcpy(d->ctl_hist, in, sizeof(double) * (size_t)d->ctl_hist_len);
  if (d->ctl.nphase) {
    d->ctl_phase = h.ctl_phase;
    d->ctl_onset = (long)h.ctl_onset;
  }
  d->ctl_decided = -1;
  d->steps = (long)h.steps;
  return 0;
}

int sinew_get_state(sinew_data* d, void* buf, size_t size, sinew_error* err) {
  if (!d || !buf) return diag_set(D(err), "", 0, "no %s given (NULL)", d ? "buffer" : "data");
  if (data_enter(d, D(err))) return -1;
  int rc = get_state(d, buf, size, D(err));
  return data_leave(d) ? -1 : rc;
}

int sinew_set_state(sinew_data* d, const void* buf, size_t size, sinew_error* err) {
  if (!d) return diag_set(D(err), "", 0, "no data given (NULL)");
  if (data_enter(d, D(err))) return -1;
  int rc = set_state(d, buf, size, D(err));
  return data_leave(d) ? -1 : rc;
}
