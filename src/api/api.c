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

sinew_model* sinew_load_overrides(const char* path, const char* const* keys, const double* values, int n,
                                  sinew_error* err) {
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
  return m;
}

sinew_model* sinew_load(const char* path, sinew_error* err) { return sinew_load_overrides(path, NULL, NULL, 0, err); }

void sinew_model_free(sinew_model* m) {
  if (!m) return;
  limb_free(m->limb);
  free(m);
}

int sinew_model_count(const sinew_model* m, sinew_kind kind) {
  const limb_model* l = m->limb;
  return kind == SINEW_JOINT ? l->njoint : kind == SINEW_MUSCLE ? l->nmuscle : kind == SINEW_BODY ? l->nbody
         : kind == SINEW_SITE ? l->nsite : 0;
}

const char* sinew_model_name(const sinew_model* m, sinew_kind kind, int i) {
  if (i < 0 || i >= sinew_model_count(m, kind)) return NULL;
  const limb_model* l = m->limb;
  return kind == SINEW_JOINT ? l->joint_name[i] : kind == SINEW_MUSCLE ? l->muscle_name[i]
         : kind == SINEW_SITE ? l->site_name[i] : l->body_name[i];
}

int sinew_model_index(const sinew_model* m, sinew_kind kind, const char* name) {
  const limb_model* l = m->limb;
  if (kind == SINEW_SITE) {
    for (int k = 0; name && k < l->nsite; k++)
      if (!strcmp(l->site_name[k], name)) return k;
    return -1;
  }
  return kind == SINEW_JOINT ? limb_joint(l, name) : kind == SINEW_MUSCLE ? limb_muscle(l, name) : limb_body(l, name);
}

const char* sinew_model_title(const sinew_model* m) { return m->limb->name; }
const char* sinew_model_file(const sinew_model* m) { return m->limb->file; }
double sinew_model_dt(const sinew_model* m) {
  (void)m;
  return 1e-3;
}

void sinew_joint_range(const sinew_model* m, int j, double* lo, double* hi, double* init) {
  const limb_model* l = m->limb;
  if (lo) *lo = l->joint_lo[j];
  if (hi) *hi = l->joint_hi[j];
  if (init) *init = l->joint_init[j];
}

// ---------------------------------------------------------------------------
// data

// the active state of each muscle, the sum of weight x Af over its units: in unit order,
// which visits each muscle's units group by group (vm.h's layout), as a loop per muscle would
static void compute_activation(sinew_data* d) {
  const limb_model* m = d->m;
  const vm_model* vm = m->vm;
  const vm_data* v = sim_muscles(d->s);
  for (int i = 0; i < m->nmuscle; i++) d->activation[i] = 0.0;
  for (int u = 0; u < vm->nunit; u++) d->activation[vm->group_muscle[vm->unit_group[u]]] += v->weight[u] * v->af[u];
}

// the reflex history after a reset or restore: every slot holds a(t_0) until overwritten
static void history_push(sinew_data* d) {
  if (!d->hist_len) return;
  const vm_afferents* a = sim_afferents(d->s);
  const reflex_set* r = &d->rx;
  const double* const aff[3] = {a->ia, a->ii, a->ib};  // indexed by reflex_afferent
  for (int k = 0; k < r->nsrc; k++)
    d->hist[r->src_off[k] + d->steps % r->src_len[k]] = aff[r->src_afferent[k]][r->src_muscle[k]];
}

// after a reset: inputs at their defaults, time 0, the reflex history at a(t_0)
static void data_rewind(sinew_data* d) {
  const limb_model* m = d->m;
  d->steps = 0;
  for (int i = 0; i < m->nmuscle; i++) d->in_excitation[i] = d->in_rate[i] = 0.0;
  d->exc.row = d->fus.row = d->pert.row = 0;
  if (d->fus.loaded && m->nmuscle > 0) {
    // the spindles settle at the drive of the fusimotor table's first row, as after loading it
    vm_afferents* a = sim_afferents_mut(d->s);
    limb_fusimotor_at(&d->fus, 0.0, a->gamma_dynamic, a->gamma_static);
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
  d->hist_len = size;
  d->hist = calloc((size_t)d->hist_len, sizeof(double));
  return d->hist ? 0 : -1;
}

sinew_data* sinew_data_new(const sinew_model* model, const double* q0, const sinew_options* opt, sinew_error* err) {
  const limb_model* m = model->limb;
  double dt = opt && opt->dt > 0 ? opt->dt : 1e-3;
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
  d->buf = calloc(5 * nm, sizeof(double));
  if (!d->s || !d->buf) {
    if (d->s) diag_set(D(err), m->file, 0, "out of memory");
    sinew_data_free(d);
    return NULL;
  }
  d->in_excitation = d->buf;
  d->in_rate = d->in_excitation + nm;
  d->activation = d->in_rate + nm;
  d->zeros = d->activation + nm;
  d->scratch = d->zeros + nm;
  data_rewind(d);
  return d;
}

void sinew_data_free(sinew_data* d) {
  if (!d) return;
  sim_free(d->s);
  limb_excitation_free(&d->exc);
  limb_fusimotor_free(&d->fus);
  limb_perturb_free(&d->pert);
  reflex_free(&d->rx);
  free(d->hist);
  free(d->buf);
  free(d);
}

int sinew_reset(sinew_data* d, const double* q0, sinew_error* err) {
  if (sim_reset(d->s, q0, D(err))) return -1;
  data_rewind(d);
  return 0;
}

// sinew_reset, then the muscles settled at the held excitations (sim_settle_muscles), which
// become the base excitation input; the reflex history then holds the held afferents.
int sinew_reset_held(sinew_data* d, const double* q0, const double* excitation, sinew_error* err) {
  const limb_model* m = d->m;
  for (int i = 0; i < m->nmuscle; i++)
    if (!(excitation[i] >= 0.0 && excitation[i] <= 1.0))
      return diag_set(D(err), m->file, 0, "muscle '%s': held excitation %.17g is outside [0, 1]", m->muscle_name[i],
                      excitation[i]);
  if (sinew_reset(d, q0, err)) return -1;
  if (sim_settle_muscles(d->s, excitation, (long)ceil(SINEW_HOLD_SETTLE_S / sim_dt(d->s)), D(err))) return -1;
  for (int i = 0; i < m->nmuscle; i++) d->in_excitation[i] = excitation[i];
  compute_activation(d);
  history_push(d);
  return 0;
}

const sinew_model* sinew_data_model(const sinew_data* d) { return d->model; }
double sinew_time(const sinew_data* d) { return sim_time(d->s); }
long sinew_steps(const sinew_data* d) { return d->steps; }
double sinew_dt(const sinew_data* d) { return sim_dt(d->s); }
int sinew_failed(const sinew_data* d) { return sim_failed(d->s); }

const char* sinew_path_name(int k) { return vm_path_name(k); }

int sinew_path_available(int k) { return vm_path_available(k); }

const char* sinew_data_path(const sinew_data* d) {
  const vm_data* v = sim_muscles(d->s);
  return vm_path_name(v ? vm_data_path(v) : vm_path_default(0));
}

int sinew_set_path(sinew_data* d, const char* name, sinew_error* err) {
  int k = name ? vm_path_find(name) : -1;
  if (k < 0) return diag_set(D(err), d->m->file, 0, "unknown muscle-core path '%s'", name ? name : "(null)");
  if (!vm_path_available(k))
    return diag_set(D(err), d->m->file, 0, "muscle-core path '%s' is not available on this CPU", name);
  vm_data* v = sim_muscles_mut(d->s);
  vm_afferents* a = sim_afferents_mut(d->s);
  if (v) vm_data_set_path(d->m->vm, v, k);
  if (a) vm_afferents_set_path(a, k);
  return 0;
}

double* sinew_inputs(sinew_data* d, sinew_input which) {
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
  const vm_data* v = sim_muscles(d->s);
  const vm_afferents* a = sim_afferents(d->s);
  const limb_path* p = sim_path(d->s);
  if (!v && which >= SINEW_LMT && which != SINEW_ACTIVATION) return d->zeros;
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
    case SINEW_EXCITATION_USED: return v ? v->excitation : d->zeros;  // what vm_step took
    default: return NULL;
  }
}

static const char* const output_names[SINEW_NOUTPUT] = {"q", "qd", "lmt", "vmt", "lce", "vce", "ace", "force",
                                                        "activation", "u_eff", "ia", "ii", "ib", "power", "energy",
                                                        "excitation_used"};
static const char* const input_names[SINEW_NINPUT] = {"excitation", "excitation_rate", "gamma_dynamic", "gamma_static",
                                                      "joint_torque"};

const char* sinew_output_name(sinew_output which) {
  return (int)which >= 0 && which < SINEW_NOUTPUT ? output_names[which] : NULL;
}
const char* sinew_input_name(sinew_input which) {
  return (int)which >= 0 && which < SINEW_NINPUT ? input_names[which] : NULL;
}

void sinew_set_controller(sinew_data* d, sinew_controller fn, void* user) {
  d->controller = fn;
  d->controller_user = user;
}

// base + reflexes, clamped: the excitation the step from t_k uses; rate is the base's slope
// where the value is not clamped (the reflex term is held over the step)
static void excitation_compose(const sinew_data* d, const double* base, const double* base_rate, double* e,
                               double* rate) {
  const limb_model* m = d->m;
  int nm = m->nmuscle;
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
  for (int i = 0; i < nm; i++) {
    double c = e[i] < 0.0 ? 0.0 : e[i] > 1.0 ? 1.0 : e[i];
    if (c != e[i]) rate[i] = 0.0;
    e[i] = c;
  }
}

void data_excitation_for_step(const sinew_data* d, double* e, double* rate) {
  const limb_model* m = d->m;
  if (d->exc.loaded) {
    // the table at this instant, as the next step will apply it (the table's running
    // segment is a memo of where the last look-up was, not state: hence the cast)
    limb_excitation_at((limb_excitation*)&d->exc, (double)d->steps * sim_dt(d->s), e, rate, m->nmuscle);
    excitation_compose(d, e, rate, e, rate);
  } else {
    excitation_compose(d, d->in_excitation, d->in_rate, e, rate);
  }
}

// the data's tables at the step's start t (fusimotor at its end, as the spindle step takes it)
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
    if (!isfinite(tq[j]))
      return diag_set(err, m->file, 0, "t=%.15g s: joint '%s': the external torque is not finite", t, m->joint_name[j]);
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
  for (int j = 0; j < m->njoint; j++) sum += tq[j];
  return isfinite(sum) && !out ? 0 : bad_input(d, err);
}

int sinew_step(sinew_data* d, int n, sinew_error* err) {
  const limb_model* m = d->m;
  vm_data* v = sim_muscles_mut(d->s);
  for (int k = 0; k < n; k++) {
    if (sim_failed(d->s))
      return diag_set(D(err), m->file, 0, "t=%.15g s: the simulation failed earlier; reset it", sim_time(d->s));
    double t = (double)d->steps * sim_dt(d->s);
    apply_schedules(d, t);
    if (d->controller && d->controller(d, d->controller_user))
      return diag_set(D(err), m->file, 0, "t=%.15g s: the controller stopped the run", t);
    if (check_inputs(d, D(err))) return -1;
    // straight into the muscle core's inputs, which SINEW_EXCITATION_USED shows
    if (v) excitation_compose(d, d->in_excitation, d->in_rate, v->excitation, v->excitation_rate);
    if (sim_step(d->s, D(err))) return -1;
    d->steps++;
    compute_activation(d);
    history_push(d);
  }
  return 0;
}

int sinew_set_kinematics(sinew_data* d, const double* q, const double* qd, sinew_error* err) {
  return sim_set_kinematics(d->s, q, qd, D(err));
}

// ---------------------------------------------------------------------------
// tables and reflexes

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
    limb_fusimotor_at(&d->fus, 0.0, a->gamma_dynamic, a->gamma_static);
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

int sinew_load_excitation(sinew_data* d, const char* path, sinew_error* err) {
  return data_load_excitation(d, path, NULL, D(err)) ? -1 : 0;
}

int sinew_load_fusimotor(sinew_data* d, const char* path, sinew_error* err) {
  return data_load_fusimotor(d, path, NULL, D(err)) ? -1 : 0;
}

int sinew_load_perturbation(sinew_data* d, const char* path, sinew_error* err) {
  return data_load_perturbation(d, path, NULL, D(err)) ? -1 : 0;
}

static int reflexes_installed(sinew_data* d, const char* path, sinew_error* err);

int sinew_load_reflexes(sinew_data* d, const char* path, sinew_error* err) {
  reflex_free(&d->rx);
  sim_need_afferents(d->s, NULL, 0, NULL, 0);
  if (!path) return alloc_history(d, 0);
  if (reflex_load(&d->rx, path, d->m, sim_dt(d->s), D(err))) return -1;
  return reflexes_installed(d, path, err);
}

int sinew_set_reflexes(sinew_data* d, const sinew_reflex* loops, int n, sinew_error* err) {
  const limb_model* m = d->m;
  if (n < 0 || (n > 0 && !loops)) return diag_set(D(err), "", 0, "reflexes: %d loops%s", n, n > 0 ? " and no list" : "");
  reflex_free(&d->rx);
  sim_need_afferents(d->s, NULL, 0, NULL, 0);
  alloc_history(d, 0);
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
  if (!rc) rc = reflex_compile(&d->rx, spec, n, m, sim_dt(d->s), "", 0, D(err));
  free(spec);
  return rc ? -1 : reflexes_installed(d, "", err);
}

// a loaded reflex set in place: the afferents it reads kept stepping, its delay lines made
static int reflexes_installed(sinew_data* d, const char* path, sinew_error* err) {
  // a data made without afferents still steps the spindles (ia, ii) and tendon organs (ib)
  // that the loops read
  int* need = malloc(sizeof(int) * 2 * (size_t)(d->rx.n > 0 ? d->rx.n : 1));
  int ns = 0, no = 0;
  for (int k = 0; need && k < d->rx.n; k++) {
    if (d->rx.afferent[k] == REFLEX_IB) need[d->rx.n + no++] = d->rx.from[k];
    else need[ns++] = d->rx.from[k];
  }
  if (!need || sim_need_afferents(d->s, need, ns, need + d->rx.n, no)) {
    free(need);
    reflex_free(&d->rx);
    return diag_set(D(err), path, 0, "out of memory");
  }
  free(need);
  if (alloc_history(d, d->rx.hist_size)) {
    reflex_free(&d->rx);
    return diag_set(D(err), path, 0, "out of memory");
  }
  // the history before now is this instant's afferents: every slot holds them
  history_push(d);
  const reflex_set* r = &d->rx;
  for (int k = 0; k < r->nsrc; k++) {
    double* ring = &d->hist[r->src_off[k]];
    double now = ring[d->steps % r->src_len[k]];
    for (int j = 0; j < r->src_len[k]; j++) ring[j] = now;
  }
  return 0;
}

int sinew_reflex_min_delay(const sinew_data* d) { return d->rx.min_delay; }

// ---------------------------------------------------------------------------
// snapshots: a header naming the model, the sim, the data's inputs and reflex history

typedef struct {
  uint32_t magic;
  uint32_t version;
  uint64_t size;
  const void* model;            // restored only into a data of the same model, in this process
  long steps;
  long hist_len;
} state_head;

#define STATE_MAGIC 0x534e5731u  // "SNW1"

// the data's own state: base excitation, its rate, the activation output (not the zeros or
// the scratch after them)
static size_t inputs_doubles(const sinew_data* d) { return 3 * (size_t)(d->m->nmuscle > 0 ? d->m->nmuscle : 1); }

size_t sinew_state_size(const sinew_data* d) {
  return sizeof(state_head) + sim_state_size(d->s) + sizeof(double) * inputs_doubles(d) +
         sizeof(double) * (size_t)d->hist_len;
}

int sinew_get_state(sinew_data* d, void* buf, size_t size, sinew_error* err) {
  size_t need = sinew_state_size(d);
  if (size < need) return diag_set(D(err), "", 0, "the state needs %zu bytes, the buffer has %zu", need, size);
  char* p = buf;
  state_head h = {STATE_MAGIC, 1, need, d->model, d->steps, d->hist_len};
  memcpy(p, &h, sizeof h);
  p += sizeof h;
  sim_save(d->s, p);
  p += sim_state_size(d->s);
  memcpy(p, d->buf, sizeof(double) * inputs_doubles(d));
  p += sizeof(double) * inputs_doubles(d);
  if (d->hist_len) memcpy(p, d->hist, sizeof(double) * (size_t)d->hist_len);
  return 0;
}

int sinew_set_state(sinew_data* d, const void* buf, size_t size, sinew_error* err) {
  state_head h;
  if (size < sizeof h) return diag_set(D(err), "", 0, "not a sinew state (%zu bytes)", size);
  memcpy(&h, buf, sizeof h);
  if (h.magic != STATE_MAGIC || h.version != 1) return diag_set(D(err), "", 0, "not a sinew state");
  if (h.model != (const void*)d->model) return diag_set(D(err), "", 0, "the state belongs to another model");
  if (h.size != sinew_state_size(d) || h.size > size || h.hist_len != d->hist_len)
    return diag_set(D(err), "", 0, "the state's size does not match this data (reflexes loaded since?)");
  const char* p = (const char*)buf + sizeof h;
  sim_restore(d->s, p);
  p += sim_state_size(d->s);
  memcpy(d->buf, p, sizeof(double) * inputs_doubles(d));
  p += sizeof(double) * inputs_doubles(d);
  if (d->hist_len) memcpy(d->hist, p, sizeof(double) * (size_t)d->hist_len);
  d->steps = h.steps;
  return 0;
}
