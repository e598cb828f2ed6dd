// vm_model.c - compile muscle specs into an immutable vm_model (VMref §2, §4, §7).
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vm.h"
#include "vm_internal.h"

static int fail(vm_error* err, int muscle, int group, const char* field, const char* fmt, ...) {
  if (!err) return -1;
  err->muscle = muscle;
  err->group = group;
  snprintf(err->field, sizeof err->field, "%s", field);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->msg, sizeof err->msg, fmt, ap);
  va_end(ap);
  return -1;
}

// a finite value in [lo, hi]
static int in_range(double x, double lo, double hi) { return isfinite(x) && x >= lo && x <= hi; }

int vm_fibre_type_check(const vm_fibre_type* t, vm_error* err) {
  struct { const char* field; double value, lo, hi; } checks[] = {
      {"omega", t->omega, 1e-3, 10}, {"beta", t->beta, 1e-3, 10}, {"rho", t->rho, 1e-3, 10},
      {"vmax", t->vmax, -100, -1e-3}, {"cv0", t->cv0, -100, 100}, {"cv1", t->cv1, -100, 100},
      {"av0", t->av0, -100, 100}, {"av1", t->av1, -100, 100}, {"av2", t->av2, -100, 100},
      {"bv", t->bv, 1e-3, 100}, {"af", t->af, 1e-3, 10}, {"nf0", t->nf0, 0.1, 20},
      {"nf1", t->nf1, 0, 50}, {"tf1", t->tf1, 1e-4, 1}, {"tf2", t->tf2, 0, 1},
      {"tf3", t->tf3, 1e-4, 1}, {"tf4", t->tf4, 0, 1}, {"cy", t->cy, 0, 0.99},
      {"vy", t->vy, 1e-4, 100}, {"ty", t->ty, 1e-4, 100}, {"as1", t->as1, 0.01, 10},
      {"as2", t->as2, 0.01, 10}, {"ts", t->ts, 1e-4, 100}, {"f05", t->f05, 0.1, 1000},
      {"e1", t->e1, -1e5, 1e5}, {"e2", t->e2, -1e5, 1e5}, {"e3", t->e3, 0, 1e5}, {"e4", t->e4, 0, 100},
      {"erec", t->erec, 0, 100},
  };
  for (size_t k = 0; k < sizeof checks / sizeof checks[0]; k++) {
    if (!in_range(checks[k].value, checks[k].lo, checks[k].hi))
      return fail(err, -1, -1, checks[k].field, "%s must be in [%g, %g], got %g",
                  checks[k].field, checks[k].lo, checks[k].hi, checks[k].value);
  }
  if ((t->e1 != 0 || t->e2 != 0 || t->e3 != 0) && !(t->e4 > 0))
    return fail(err, -1, -1, "e4", "e4 must be positive when the energy coefficients are given");
  if (t->rank < 0 || t->rank > 1000)
    return fail(err, -1, -1, "rank", "rank must be in [0, 1000], got %d", t->rank);
  return 0;
}

static int units_of(const vm_muscle_spec* s, int g) {
  if (s->recruitment == VM_RECRUIT_CONTINUOUS) return 1;
  return s->group[g].units > 0 ? s->group[g].units : VM_DEFAULT_UNITS;
}

static int check_spec(const vm_fibre_type* types, int ntype, const vm_passive* p,
                      const vm_muscle_spec* s, int i, vm_error* err) {
  if (!in_range(s->mass, 1e-6, 100)) return fail(err, i, -1, "mass", "mass must be in (0, 100] kg, got %g", s->mass);
  if (!in_range(s->l0, 1e-4, 2)) return fail(err, i, -1, "l0", "l0 must be in (0, 2] m, got %g", s->l0);
  if (!in_range(s->l0t, 1e-5, 5)) return fail(err, i, -1, "l0t", "l0t must be in (0, 5] m, got %g", s->l0t);
  if (!in_range(s->pennation, 0, 1.047))
    return fail(err, i, -1, "pennation", "pennation must be in [0, 1.047) rad, got %g", s->pennation);
  if (!in_range(s->ur, 1e-3, 1)) return fail(err, i, -1, "ur", "ur must be in (0, 1], got %g", s->ur);
  if (s->recruitment < VM_RECRUIT_CONTINUOUS || s->recruitment > VM_RECRUIT_FES)
    return fail(err, i, -1, "recruitment", "recruitment must be continuous, discrete or fes");
  if (s->ngroup < 1 || s->ngroup > VM_MAX_GROUPS)
    return fail(err, i, -1, "fibers", "a muscle needs 1 to %d <fibers> elements, got %d", VM_MAX_GROUPS, s->ngroup);
  double sum = 0.0;
  for (int g = 0; g < s->ngroup; g++) {
    const vm_group_spec* gs = &s->group[g];
    if (gs->type < 0 || gs->type >= ntype) return fail(err, i, g, "type", "unknown fibre type index %d", gs->type);
    for (int h = 0; h < g; h++)
      if (s->group[h].type == gs->type)
        return fail(err, i, g, "type", "fibre type '%s' is listed twice", types[gs->type].name);
    if (!in_range(gs->fraction, 1e-9, 1))
      return fail(err, i, g, "fraction", "fraction must be in (0, 1], got %g", gs->fraction);
    sum += gs->fraction;
    if (s->recruitment == VM_RECRUIT_CONTINUOUS) {
      if (gs->units > 1) return fail(err, i, g, "units", "continuous recruitment has one lumped unit per fibre type; units must be 1");
    } else {
      if (gs->units < 0 || gs->units > VM_MAX_UNITS)
        return fail(err, i, g, "units", "units must be in [1, %d], got %d", VM_MAX_UNITS, gs->units);
      if (gs->threshold >= 0) return fail(err, i, g, "threshold", "threshold applies to continuous recruitment only");
    }
    if (gs->threshold >= 0 && !in_range(gs->threshold, 0, 0.999))
      return fail(err, i, g, "threshold", "threshold must be in [0, 1), got %g", gs->threshold);
  }
  if (fabs(sum - 1.0) > 1e-6) return fail(err, i, -1, "fraction", "fibre fractions must add up to 1, got %.9g", sum);
  if (!in_range(s->lmt_max, 1e-4, 10)) return fail(err, i, -1, "lmt_max", "lmt_max must be in (0, 10] m, got %g", s->lmt_max);
  double lmax = vm_lmax(p, s->l0 * cos(s->pennation), s->l0t, s->lmt_max);
  if (!(lmax >= 0.6 && lmax < 0.96 * VM_L_MAX))
    return fail(err, i, -1, "lmt_max", "lmt_max %g m gives L_max = %.4g L0 (VMref §4); it must be in [0.6, %.3g)",
                s->lmt_max, lmax, 0.96 * VM_L_MAX);
  return 0;
}

// bump allocator over one buffer, so the model has one owner and one free
typedef struct { char* p; size_t used, cap; } arena;
static void* take(arena* a, size_t bytes) {
  size_t at = (a->used + 15) & ~(size_t)15;
  a->used = at + bytes;
  return a->p ? a->p + at : NULL;
}

static void layout(vm_model* m, arena* a, int ntype, int nmuscle, int ngroup, int nunit) {
#define TAKE(field, n) m->field = take(a, sizeof(*m->field) * (size_t)(n))
  TAKE(type, ntype);
  TAKE(mass, nmuscle); TAKE(l0, nmuscle); TAKE(l0t, nmuscle); TAKE(lmt_max, nmuscle);
  TAKE(cos_penn, nmuscle); TAKE(ur, nmuscle); TAKE(recruitment, nmuscle); TAKE(pcsa, nmuscle);
  TAKE(f0, nmuscle); TAKE(lmax, nmuscle); TAKE(m_eff, nmuscle); TAKE(lmt_min, nmuscle);
  TAKE(l_limit, nmuscle); TAKE(group_adr, nmuscle); TAKE(group_num, nmuscle);
  TAKE(unit_num, nmuscle);
  TAKE(group_type, ngroup); TAKE(group_muscle, ngroup); TAKE(group_fraction, ngroup);
  TAKE(group_unit_adr, ngroup); TAKE(group_unit_num, ngroup);
  TAKE(unit_group, nunit); TAKE(unit_pcsa, nunit); TAKE(unit_threshold, nunit);
  TAKE(unit_rate_slope, nunit);
  TAKE(fl_table, (size_t)ntype * VM_TABLE_NODES * 4);
  TAKE(pe1_table, VM_TABLE_NODES * 4);
  TAKE(softplus_table, VM_SP_NODES * 4);
#undef TAKE
}

// order of a muscle's groups for recruitment: by rank, then by list order (VMref §2.1)
static void rank_order(const vm_fibre_type* types, const vm_muscle_spec* s, int* order) {
  for (int g = 0; g < s->ngroup; g++) order[g] = g;
  for (int a = 1; a < s->ngroup; a++)
    for (int b = a; b > 0 && types[s->group[order[b]].type].rank < types[s->group[order[b - 1]].type].rank; b--) {
      int tmp = order[b]; order[b] = order[b - 1]; order[b - 1] = tmp;
    }
}

static void fill_units(vm_model* m, const vm_fibre_type* types, const vm_muscle_spec* s, int i) {
  int order[VM_MAX_GROUPS];
  rank_order(types, s, order);
  int g0 = m->group_adr[i];
  // unit sizes: VM4 "default" apportioning, PCSA_j = F (RR + j) / sum_k (RR + k) (VMref §2.1);
  // ascending within a type, so list order is also "smallest first" for FES
  for (int g = 0; g < s->ngroup; g++) {
    int gi = g0 + g, n = m->group_unit_num[gi], rr = types[s->group[g].type].rank;
    double denom = 0.0;
    for (int j = 1; j <= n; j++) denom += rr + j;
    for (int j = 0; j < n; j++) {
      int u = m->group_unit_adr[gi] + j;
      m->unit_group[u] = gi;
      m->unit_pcsa[u] = n == 1 ? s->group[g].fraction : s->group[g].fraction * (rr + j + 1) / denom;
    }
  }
  double cum = 0.0;
  for (int k = 0; k < s->ngroup; k++) {
    int g = order[k], gi = g0 + g;
    int u0 = m->group_unit_adr[gi], n = m->group_unit_num[gi];
    switch (s->recruitment) {
      case VM_RECRUIT_CONTINUOUS:
        // VMref §2.2: exclusive thresholds (VM4-C code): max(floor, U_r sum_{k<i} F_k)
        m->unit_threshold[u0] = s->group[g].threshold >= 0 ? s->group[g].threshold
                                                           : fmax(VM_THRESHOLD_FLOOR, s->ur * cum);
        cum += s->group[g].fraction;
        break;
      case VM_RECRUIT_DISCRETE:
        // VMref §2.1: inclusive cumulative PCSA, so the last unit is recruited at U_r
        for (int u = u0; u < u0 + n; u++) {
          cum += m->unit_pcsa[u];
          m->unit_threshold[u] = fmax(VM_THRESHOLD_FLOOR, s->ur * cum);
        }
        break;
      case VM_RECRUIT_FES: {
        // VMref §2.4 (VM3): every type keeps the same recruited fraction, smallest units first,
        // so unit j is recruited when U reaches its type's cumulative fraction including j
        double in_type = 0.0;
        for (int u = u0; u < u0 + n; u++) {
          in_type += m->unit_pcsa[u];
          m->unit_threshold[u] = in_type / s->group[g].fraction;
        }
        break;
      }
    }
  }
}

// FL and dFL/dL, exact (VMref §4)
static void fl_exact(const vm_fibre_type* t, double L, double* fl, double* fl_L) {
  double Lb = pow(L, t->beta), s = (Lb - 1.0) / t->omega, as = fabs(s);
  double pw = as > 0.0 ? pow(as, t->rho) : 0.0;
  *fl = exp(-pw);
  double dp_ds = as > 0.0 ? t->rho * pw / s : 0.0;
  *fl_L = -(*fl) * dp_ds * t->beta * Lb / (L * t->omega);
}

// ---------------------------------------------------------------------------
// The tables depend on a few coefficients only: FL on a type's (omega, beta, rho), PE1 on
// the passive (c1, k1, lr1), the softplus on nothing. They are built for each model (no
// process-wide cache: the core keeps no state outside its objects), once per distinct set
// within it, each node's value computed once.

// do two types have the same FL coefficients, bit for bit?
static int same_fl(const vm_fibre_type* a, const vm_fibre_type* b) {
  return !memcmp(&a->omega, &b->omega, sizeof a->omega) && !memcmp(&a->beta, &b->beta, sizeof a->beta) &&
         !memcmp(&a->rho, &b->rho, sizeof a->rho);
}

// FL and dFL/dL of type t, tabulated (VMref §4)
static void fl_fill(const vm_fibre_type* t, double* tab) {
  double fa, sa, fb, sb;
  fl_exact(t, VM_TABLE_L0, &fa, &sa);
  for (int k = 0; k + 1 < VM_TABLE_NODES; k++, fa = fb, sa = sb) {
    fl_exact(t, VM_TABLE_L0 + (double)(k + 1) / VM_TABLE_N, &fb, &sb);
    vm_table_fill(tab + (size_t)k * 4, fa, sa, fb, sb, VM_TABLE_N);
  }
}

// PE1 over x = L/L_max; each node's value and slope computed once, shared by the two
// intervals that meet there (the same expressions, so the same bits, as computing them twice)
static void pe1_fill(const vm_passive* passive, double* tab) {
  double xa = (VM_TABLE_L0 + (double)0 / VM_TABLE_N - passive->lr1) / passive->k1;
  double fa = passive->c1 * passive->k1 * vm_softplus(xa), sa = passive->c1 * vm_sigmoid(xa);
  for (int k = 0; k + 1 < VM_TABLE_NODES; k++) {
    double xb = (VM_TABLE_L0 + (double)(k + 1) / VM_TABLE_N - passive->lr1) / passive->k1;
    double fb = passive->c1 * passive->k1 * vm_softplus(xb), sb = passive->c1 * vm_sigmoid(xb);
    vm_table_fill(tab + 4 * k, fa, sa, fb, sb, VM_TABLE_N);
    fa = fb;
    sa = sb;
  }
}

// the tendon's softplus over [-VM_SP_X, VM_SP_X], each node computed once
static void softplus_fill(double* tab) {
  double x0 = -VM_SP_X + (double)0 / VM_SP_N, f0 = vm_softplus(x0), s0 = vm_sigmoid(x0);
  for (int k = 0; k + 1 < VM_SP_NODES; k++) {
    double x1 = -VM_SP_X + (double)(k + 1) / VM_SP_N, f1 = vm_softplus(x1), s1 = vm_sigmoid(x1);
    vm_table_fill(tab + 4 * k, f0, s0, f1, s1, VM_SP_N);
    f0 = f1;
    s0 = s1;
  }
}

// Unit addresses (vm.h): each group's units are contiguous. Continuous muscles' lumped units
// are interleaved in runs of VM_UNIT_RUN muscles, slot by slot (every muscle's first group,
// then every muscle's second, ...), so that SIMD lanes over muscles (vm_lanes.h) load and
// store a group slot of consecutive muscles as one vector instead of lane by lane; other
// muscles' units follow their run's, muscle by muscle. Nothing computes by unit order.
static void assign_units(vm_model* m, const vm_muscle_spec* specs) {
  int ui = 0;
  for (int r0 = 0; r0 < m->nmuscle; r0 += VM_UNIT_RUN) {
    const int r1 = r0 + VM_UNIT_RUN < m->nmuscle ? r0 + VM_UNIT_RUN : m->nmuscle;
    for (int k = 0; k < VM_MAX_GROUPS; k++)
      for (int i = r0; i < r1; i++)
        if (specs[i].recruitment == VM_RECRUIT_CONTINUOUS && k < m->group_num[i]) m->group_unit_adr[m->group_adr[i] + k] = ui++;
    for (int i = r0; i < r1; i++)
      if (specs[i].recruitment != VM_RECRUIT_CONTINUOUS)
        for (int gi = m->group_adr[i]; gi < m->group_adr[i] + m->group_num[i]; gi++) {
          m->group_unit_adr[gi] = ui;
          ui += m->group_unit_num[gi];
        }
  }
}

vm_model* vm_model_new(const vm_fibre_type* types, int ntype, const vm_passive* passive,
                       const vm_muscle_spec* specs, int nmuscle, vm_error* err) {
  if (ntype < 1 || nmuscle < 1) {
    fail(err, -1, -1, "muscle", "a model needs at least one fibre type and one muscle");
    return NULL;
  }
  for (int k = 0; k < ntype; k++)
    if (vm_fibre_type_check(&types[k], err)) return NULL;
  int ngroup = 0, nunit = 0;
  for (int i = 0; i < nmuscle; i++) {
    if (check_spec(types, ntype, passive, &specs[i], i, err)) return NULL;
    ngroup += specs[i].ngroup;
    for (int g = 0; g < specs[i].ngroup; g++) nunit += units_of(&specs[i], g);
  }
  vm_model probe = {0};
  arena a = {0};
  layout(&probe, &a, ntype, nmuscle, ngroup, nunit);
  vm_model* m = calloc(1, sizeof *m);
  char* buf = calloc(1, a.used + 16);
  if (!m || !buf) {
    free(m);
    free(buf);
    fail(err, -1, -1, "muscle", "out of memory");
    return NULL;
  }
  a = (arena){.p = buf, .used = 0, .cap = a.used};
  layout(m, &a, ntype, nmuscle, ngroup, nunit);
  m->buffer_ = buf;
  m->ntype = ntype;
  m->nmuscle = nmuscle;
  m->ngroup = ngroup;
  m->nunit = nunit;
  memcpy(m->type, types, sizeof *types * (size_t)ntype);
  m->passive = *passive;
  // the tendon's softplus and the length-only curves, tabulated from their exact values and
  // slopes (VMref §4); a table the fibre list holds twice (types with the same FL
  // coefficients) is copied within the model
  softplus_fill(m->softplus_table);
  m->table_nodes = VM_TABLE_NODES;
  const size_t fl_n = (size_t)VM_TABLE_NODES * 4;
  for (int t = 0; t < ntype; t++) {
    int same = -1;
    for (int u = 0; u < t && same < 0; u++)
      if (same_fl(&types[u], &types[t])) same = u;
    if (same >= 0)
      memcpy(m->fl_table + (size_t)t * fl_n, m->fl_table + (size_t)same * fl_n, fl_n * sizeof(double));
    else
      fl_fill(&types[t], m->fl_table + (size_t)t * fl_n);
  }
  pe1_fill(passive, m->pe1_table);
  int gi = 0;
  for (int i = 0; i < nmuscle; i++) {
    const vm_muscle_spec* s = &specs[i];
    m->mass[i] = s->mass;
    m->l0[i] = s->l0;
    m->l0t[i] = s->l0t;
    m->lmt_max[i] = s->lmt_max;
    m->cos_penn[i] = cos(s->pennation);
    m->ur[i] = s->ur;
    m->recruitment[i] = s->recruitment;
    // VMref §7: PCSA = M / (rho L0); F0 = 31.8 N/cm^2 PCSA
    m->pcsa[i] = s->mass / (VM_DENSITY * s->l0);
    m->f0[i] = VM_SPECIFIC_TENSION * m->pcsa[i];
    // VMref §6: one lumped mass, half the muscle (VM3-CSB, VM4-C "Mass/2000")
    m->m_eff[i] = 0.5 * s->mass;
    m->lmax[i] = vm_lmax(passive, s->l0 * m->cos_penn[i], s->l0t, s->lmt_max);
    m->l_limit[i] = VM_L_MAX;
    m->group_adr[i] = gi;
    m->group_num[i] = s->ngroup;
    m->unit_num[i] = 0;
    for (int g = 0; g < s->ngroup; g++, gi++) {
      m->group_type[gi] = s->group[g].type;
      m->group_muscle[gi] = i;
      m->group_fraction[gi] = s->group[g].fraction;
      m->group_unit_num[gi] = units_of(s, g);
      m->unit_num[i] += m->group_unit_num[gi];
    }
  }
  assign_units(m, specs);
  for (int i = 0; i < nmuscle; i++) {
    fill_units(m, types, &specs[i], i);
    m->lmt_min[i] = vm_passive_lmt(m, i, 0.5 * specs[i].l0);
  }
  // VMref §2.1 rate coding f_min + (f_max - f_min)(U - U_th)/(1 - U_th): a unit's own slope
  for (int u = 0; u < m->nunit; u++)
    m->unit_rate_slope[u] = m->unit_threshold[u] < 1.0 ? (VM_FMAX - VM_FMIN) / (1.0 - m->unit_threshold[u]) : 0.0;
  return m;
}

void vm_model_free(vm_model* m) {
  if (!m) return;
  free(m->buffer_);
  free(m);
}
