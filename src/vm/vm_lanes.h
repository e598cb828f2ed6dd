// vm_lanes.h - vm_step over VL_W muscles at once, one muscle per vector lane: the one source
// of the muscle step's equations (the scalar path is this at one lane).
//
// Integrator, and why:
// - Activation (U_eff, f_int, f_eff, Y, S) is linear in its state once its time constant is
//   frozen, so each stage is advanced by its exact solution for a linear input over the step
//   (exponential integrators). The switches that make these equations discontinuous (T_U
//   rising/falling, T_f rising/falling, a_S at f_eff = 0.1, each unit's recruitment threshold)
//   are located inside the step and the step is split there; otherwise a 1 ms step drifts by
//   ~3e-3 F0 against a fine one (VMref §3). T_f is frozen at mid-piece f_env and mid-step L.
// - The fascicle mass against the tendon is stiff when active: dF/dV / m is ~5e4 1/s, so
//   explicit steps diverge at 1 ms (VMref §6). The mechanics use the two-stage, L-stable,
//   stiffly accurate SDIRK of Alexander (1977) (gamma = 1 - 1/sqrt 2, second order), each
//   stage solved by a scalar Newton on fascicle velocity whose Jacobian includes dF/dV and the
//   tendon stiffness. L-stability damps the 150 Hz tendon-mass mode, an artefact of the
//   lumped mass, instead of letting it ring.
// - Within a step the fascicle moves ~1e-3 L0, so the length-dependent factors (FL, PE1,
//   PE2, Af through n_f) are expanded to first order about the mid-step length, and Af is
//   interpolated in time between its exact values at the step's start and end: one
//   evaluation of the transcendental factors per step, error O((V dt)^2). The tendon (stiff
//   toe, curvature c_T/k_T ~ 6e3) and FV are evaluated exactly at every Newton iterate.
//
// Included by vm_step_*.c, each compiled for one instruction set, with VL_W (lanes: 1, 2, 4
// or 8), VL_STEP and VL_SCRATCH (the functions' names) defined; VL_RANGE to export the step
// of a range of muscles, and VL_TAIL_RANGE and VL_TAIL_SCRATCH to hand a last one or two
// muscles to such a narrower step. It is GCC/Clang vector-extension C, so
// the same source becomes SSE2, AVX2 or AVX-512 code.
//
// Why lanes over muscles: a limb's muscles run the same equations in the same phases, so a
// block of W muscles is one vector in every phase: the SDIRK Newton, the activation of each
// group's units, Af and the mid-step factors. Padding lanes repeat the
// block's last muscle and are never stored; fibre-group slots that a muscle lacks carry no
// units and a zero Af sum, which vfce skips.
//
// Bit for bit: every lane performs the same operations in the same order whatever the width,
// those of the plain reference step of the tests (tests/reference/vm_reference.c): the build
// forbids FMA contraction; exp and log are the same polynomials, lane by lane. A branch becomes both arms and a select, or, when its arm is rare (a rise/fall
// switch inside the step, a recruitment threshold crossed, sag's switch, the tables'
// out-of-range fallbacks, a clamped or slack fascicle), the arm runs for the vector only when
// some lane takes it. Recruitment runs per muscle through the shared scalar code
// (vm_step_shared.h). Newton updates only the lanes not yet converged, so each muscle takes
// the iterations it takes alone, whatever shares its block. tests/test_vm_paths.c holds
// every path to the reference step's bytes.
#include <stdint.h>
#include <string.h>

#include "vm.h"
#include "vm_fastmath.h"
#include "vm_internal.h"
#include "vm_lanes_api.h"
#include "vm_step_shared.h"

#define W VL_W
typedef double vd __attribute__((vector_size(8 * W)));
typedef int64_t vi __attribute__((vector_size(8 * W)));
typedef uint64_t vu __attribute__((vector_size(8 * W)));
#ifdef VL_PROFILE
#define VL static __attribute__((noinline))
#else
#define VL static inline __attribute__((always_inline))
#endif

#include "vm_lanes_math.h"  // vsel, vany, vbc, vabs, vclamp, vexp, vlog

// ---------------------------------------------------------------------------
// the block's state across the step's phases (the lane form of vm_reference.c's muscle_step)

typedef struct {
  // constants for a step size: the lane's fibre type (any valid one where the slot is absent)
  vi has_sag, has_yield;
  vd tf1, tf2, tf3, tf4, nf0, nf1, af, cy, inv_vy, y_decay, s_decay, as1, as2, ts;
  vd vmax, cv0, cv1, av0, av1, av2, bv;
  int gi[W];                   // group index, -1 where the lane's muscle has no such group
  int all_present;             // every lane has the group
  int any_sag, any_yield;      // some lane's fibre type has sag, yield
  int unit_adr[W], unit_num[W];
  const double* fl_tab[W];
  const vm_fibre_type* t[W];
  // per step (VMref §3), frozen at mid-step, and the force factors linearised about it
  vd tf_rise_L, inv_L, nf, nf_L, inv_af_nf, y_target;
  vd A, A_t, A_tt, A_L, fl, fl_L;
} lane_group;

// A unit slot of a block: each lane's unit index (where a lane has none, some valid unit's,
// so that loads need no branch; its values are never stored) and how many lanes have one.
typedef struct {
  int u[W];
  int all;     // every lane has its own unit
  int contig;  // ... and they are consecutive, u[l] = u[0] + l: a slot of continuous muscles
               // (vm_model interleaves their units), loaded and stored as one vector
  vi has;
} unit_slot;

#define VL_SLOTS 12  // unit slots per group whose lane indices a block keeps

// What a block keeps per unit slot (j < VL_SLOTS) so that a step loads and stores each unit's
// values once: the rate-coding constants, and within a step the force weights and Af.
typedef struct {
  vd th, rate_slope;           // U_th and (f_max - f_min) / (1 - U_th), VMref §2.1
  vd w_start, w_end;           // force weights at the step's ends (continuous blocks)
  vd af_start, af_end, af_L;   // Af at the step's start and end, and dAf/dL
} slot_cache;

typedef struct {
  double h_const;              // the step size the constants are for (0: none yet)
  int nreal;                   // lanes holding a muscle of their own
  int first;                   // the block's first muscle
  int ngroup;                  // most groups of a muscle in the block
  int unit_max[VM_MAX_GROUPS]; // most units of slot k's group in the block
  int muscle[W];               // lane's muscle (padding: the last real one)
  vi real;
  vd l0, l0t, cosa, inv_l0, inv_lmax, K, se_scale, se_slope, f0, l_limit;
  lane_group g[VM_MAX_GROUPS];
  unit_slot slot[VM_MAX_GROUPS][VL_SLOTS];
  slot_cache sc[VM_MAX_GROUPS][VL_SLOTS];
  int weights_cached;          // this step's continuous weights are in sc[k][0]
  int contig_units;            // one unit per group slot, each slot's consecutive (unit_slot)
  // per step
  vi clamped, solved;
  int plain_drive;             // every lane's drive is VM_DRIVE_EXCITATION
  int continuous;              // every lane's muscle recruits continuously (VMref §2.2)
  vi continuous_lane;          // the real lanes whose muscle does
  vi excitation_lane;          // per step: the lanes driven by excitation (VM_DRIVE_EXCITATION)
  vd x0, xd;                   // the drive at the step's start and its rate
  vd L, V, L_mid, pe1, pe1_L, pe2, pe2_L, lmt0, vmt;
  vd Lhat, Vhat, Vs, fse, fse_L, L_eval;
} lane_block;


VL void unit_slot_fill(const lane_block* b, int k, int j, unit_slot* s) {
  const lane_group* g = &b->g[k];
  vi has;
  s->all = 1;
  for (int l = 0; l < W; l++) {
    int own = j < g->unit_num[l];
    s->u[l] = g->unit_adr[l] + (own ? j : 0);
    has[l] = own ? -1 : 0;
    s->all &= own;
  }
  s->has = has;
  s->contig = s->all;
  for (int l = 1; l < W; l++) s->contig &= s->u[l] == s->u[0] + l;
}

// the slot from the block's cache (the continuous model's one unit per group, and the first
// units of discrete groups), else computed
VL const unit_slot* unit_slot_of(const lane_block* b, int k, int j, unit_slot* room) {
  if (j < VL_SLOTS) return &b->slot[k][j];
  unit_slot_fill(b, k, j, room);
  return room;
}


VL int nblocks(int nmuscle) { return (nmuscle + W - 1) / W; }

// per-muscle array a at the block's lanes; stores skip padding lanes
VL vd ld(const double* a, const lane_block* b) {
  vd r;
  if (b->nreal == W) {
    memcpy(&r, a + b->first, sizeof r);
  } else {
    for (int l = 0; l < W; l++) r[l] = a[b->muscle[l]];
  }
  return r;
}
VL void st(double* a, vd v, const lane_block* b) {
  if (b->nreal == W) {
    memcpy(a + b->first, &v, sizeof v);
  } else {
    for (int l = 0; l < b->nreal; l++) a[b->muscle[l]] = v[l];
  }
}

// contig: the caller knows s->contig (1), or that it is 0 (0), or neither (-1)
VL vd ldu_k(const double* a, const unit_slot* s, int contig) {
  vd r;
  if (contig > 0 || (contig < 0 && s->contig)) {
    memcpy(&r, a + s->u[0], sizeof r);
    return r;
  }
  for (int l = 0; l < W; l++) r[l] = a[s->u[l]];  // (AVX2's gather is slower here: Zen 3, measured)
  return r;
}
VL void stu_k(double* a, vd v, const unit_slot* s, int contig) {
  if (contig > 0 || (contig < 0 && s->contig)) {
    memcpy(a + s->u[0], &v, sizeof v);
  } else if (s->all) {
    for (int l = 0; l < W; l++) a[s->u[l]] = v[l];
  } else {
    for (int l = 0; l < W; l++)
      if (s->has[l]) a[s->u[l]] = v[l];
  }
}
VL vd ldu(const double* a, const unit_slot* s) { return ldu_k(a, s, 0); }
VL void stu(double* a, vd v, const unit_slot* s) { stu_k(a, v, s, 0); }

// block bi of the muscles [m0, n)
static void block_constants(const vm_model* m, int m0, int n, int bi, double h, lane_block* b) {
  const vm_passive* p = &m->passive;
  b->h_const = h;
  b->first = m0 + bi * W;
  b->nreal = n - b->first < W ? n - b->first : W;
  b->ngroup = 0;
  b->continuous = 1;
  for (int l = 0; l < W; l++) {
    int i = l < b->nreal ? b->first + l : n - 1;
    b->continuous &= m->recruitment[i] == VM_RECRUIT_CONTINUOUS;
    b->continuous_lane[l] = l < b->nreal && m->recruitment[i] == VM_RECRUIT_CONTINUOUS ? -1 : 0;
    b->muscle[l] = i;
    b->real[l] = l < b->nreal ? -1 : 0;
    if (m->group_num[i] > b->ngroup) b->ngroup = m->group_num[i];
    b->l0[l] = m->l0[i];
    b->l0t[l] = m->l0t[i];
    b->cosa[l] = m->cos_penn[i];
    b->inv_l0[l] = 1.0 / b->l0[l];
    b->inv_lmax[l] = 1.0 / m->lmax[i];
    b->K[l] = m->f0[i] / (m->m_eff[i] * b->cosa[l] * b->l0[l]);
    b->se_scale[l] = 1.0 / (b->l0t[l] * p->kt);
    b->se_slope[l] = p->ct * b->l0[l] * b->cosa[l] / b->l0t[l];
    b->f0[l] = m->f0[i];
    b->l_limit[l] = m->l_limit[i];
  }
  for (int k = 0; k < VM_MAX_GROUPS; k++) {
    lane_group* g = &b->g[k];
    b->unit_max[k] = 0;
    g->all_present = 1;
    g->any_sag = g->any_yield = 0;
    for (int l = 0; l < W; l++) {
      int i = b->muscle[l];
      int present = k < m->group_num[i] && l < b->nreal;
      int gi = present ? m->group_adr[i] + k : m->group_adr[i];  // absent: any valid group's type
      int ti = m->group_type[gi];
      const vm_fibre_type* t = &m->type[ti];
      g->gi[l] = present ? gi : -1;
      g->all_present &= present;
      g->unit_adr[l] = m->group_unit_adr[gi];
      g->unit_num[l] = present ? m->group_unit_num[gi] : 0;
      if (g->unit_num[l] > b->unit_max[k]) b->unit_max[k] = g->unit_num[l];
      g->t[l] = t;
      g->fl_tab[l] = m->fl_table + (size_t)ti * VM_TABLE_NODES * 4;
      int has_yield = t->cy != 0.0, has_sag = t->as1 != 1.0 || t->as2 != 1.0;
      g->has_yield[l] = has_yield ? -1 : 0;
      g->has_sag[l] = has_sag ? -1 : 0;
      g->any_sag |= has_sag;
      g->any_yield |= has_yield;
      g->inv_vy[l] = has_yield ? 1.0 / t->vy : 0.0;
      g->y_decay[l] = has_yield ? vm_exp(-h / t->ty) : 1.0;
      g->s_decay[l] = has_sag ? vm_exp(-h / t->ts) : 1.0;
      g->tf1[l] = t->tf1;
      g->tf2[l] = t->tf2;
      g->tf3[l] = t->tf3;
      g->tf4[l] = t->tf4;
      g->nf0[l] = t->nf0;
      g->nf1[l] = t->nf1;
      g->af[l] = t->af;
      g->cy[l] = t->cy;
      g->as1[l] = t->as1;
      g->as2[l] = t->as2;
      g->ts[l] = t->ts;
      g->vmax[l] = t->vmax;
      g->cv0[l] = t->cv0;
      g->cv1[l] = t->cv1;
      g->av0[l] = t->av0;
      g->av1[l] = t->av1;
      g->av2[l] = t->av2;
      g->bv[l] = t->bv;
    }
  }
  // slots past the block's groups are never stepped: their force sums stay zero
  for (int k = b->ngroup; k < VM_MAX_GROUPS; k++) b->g[k].A = b->g[k].A_t = b->g[k].A_tt = b->g[k].A_L = vbc(0.0);
  for (int k = 0; k < VM_MAX_GROUPS; k++)
    for (int j = 0; j < VL_SLOTS; j++) {
      unit_slot_fill(b, k, j, &b->slot[k][j]);
      b->sc[k][j].th = ldu(m->unit_threshold, &b->slot[k][j]);
      b->sc[k][j].rate_slope = ldu(m->unit_rate_slope, &b->slot[k][j]);
    }
  b->contig_units = 1;
  for (int k = 0; k < b->ngroup; k++) b->contig_units &= b->unit_max[k] == 1 && b->slot[k][0].contig;
}

// ---------------------------------------------------------------------------
// phase 1: the block's fascicles, recruitment and mid-step factors (vm_reference.c: prepare)

// the cubic-Hermite table lookup of vm_internal.h per lane; lanes outside the table get
// ok = 0 and are left to the caller's exact form
VL vi table_eval(const double* const* tab, int nodes, double x0, double n, vd x, vd* f, vd* f_x) {
  vd u = (x - x0) * n;
  vi ok = (u >= 0.0) & (u < (double)(nodes - 1));
  vd c0, c1, c2, c3, t;
  vtable_row(tab, ok, u, &t, &c0, &c1, &c2, &c3);
  *f = c0 + t * (c1 + t * (c2 + t * c3));
  *f_x = (c1 + t * (2.0 * c2 + 3.0 * t * c3)) * n;
  return ok;
}

// U_eff filter of the continuous model, VMref §2.2, exact for U = u0 + ud t. T_U is 0.03 s
// while U >= U_eff and 0.15 s otherwise; with a linear U the error U - U_eff is monotone
// within a regime, so it crosses zero at most once, at a time known in closed form.
VL vd vueff_advance(vd ueff, vd u0, vd ud, double dt, const double* decay_u) {
  const vd e0 = u0 - ueff;
  const vi still = (e0 == 0.0) & (ud == 0.0);
  const vi rising = (e0 > 0.0) | ((e0 == 0.0) & (ud >= 0.0));
  const vd T = vsel(rising, vbc(VM_TU_RISE), vbc(VM_TU_FALL));
  const vd inv_T = vsel(rising, vbc(1.0 / VM_TU_RISE), vbc(1.0 / VM_TU_FALL));
  vd tc = vbc(dt);
  const vi turns = (e0 != 0.0) & ((e0 > 0.0) != (ud > 0.0)) & (ud != 0.0);
  if (vany(turns)) {
    vd E = ud * T / (ud * T - e0);  // e(t) = ud T + (e0 - ud T) exp(-t/T) = 0
    vi inside = turns & (E > 0.0) & (E < 1.0);
    if (vany(inside)) tc = vsel(inside, vclamp(-T * vlog(vsel(inside, E, vbc(1.0))), vbc(0.0), vbc(dt)), tc);
  }
  const vi whole = tc == dt;
  vd decay = vsel(rising, vbc(decay_u[1]), vbc(decay_u[2]));
  if (vany(~whole)) decay = vsel(whole, decay, vexp(-tc * inv_T));
  vd e = ud * T + (e0 - ud * T) * decay;
  const vi part = tc < dt;
  if (vany(part)) {
    // continue from U = U_eff in the other regime
    vd T2 = vsel(rising, vbc(VM_TU_FALL), vbc(VM_TU_RISE));
    e = vsel(part, ud * T2 * (1.0 - vexp(-(dt - tc) / T2)), e);
  }
  return vsel(still, ueff, u0 + ud * dt - e);
}

// Continuous-model weights U_eff W_i (VMref §2.2, §5) of the block's lumped units, one per
// group slot (slot 0 of each group)
VL void vcontinuous_weights(const lane_block* b, vd ueff, vd* w) {
  vd sum = vbc(0.0);
  for (int k = 0; k < b->ngroup; k++) {
    vd over = ueff - b->sc[k][0].th;
    w[k] = vsel(over >= 0.0, over, vbc(0.0));
    sum = vsel(b->slot[k][0].has, sum + w[k], sum);
  }
  vd scale = vsel(sum > 0.0, ueff / sum, vbc(0.0));
  for (int k = 0; k < b->ngroup; k++) w[k] *= scale;
}

// Recruitment over the step (VMref §2.2), for every lane: the continuous model's U_eff and
// force weights at the step's start (into w0) and end (into d->weight) on the lanes of
// continuous muscles driven by excitation, the units' fixed PCSA shares on the others.
// all: every lane is such a muscle (b->weights_cached), and the weights stay in the block's
// cache too; a constant in each caller below, so that each case is compiled for itself.
VL void recruit_lanes(const vm_model* m, vm_data* d, double h, lane_block* b, double* w0, const int all) {
  const vi cont = b->continuous_lane & b->excitation_lane;
  if (vany(cont)) {
    vd ueff = ld(d->u_eff, b);
    const vi same = ld(d->weight_ueff_, b) == ueff;  // the last step's end weights, unless U_eff was set since
    vd w[VM_MAX_GROUPS];
    vcontinuous_weights(b, ueff, w);
    for (int k = 0; k < b->ngroup; k++) {
      const unit_slot* us = &b->slot[k][0];
      const vd ws = vsel(same, ldu_k(d->weight, us, -1), w[k]);
      if (all) {
        b->sc[k][0].w_start = ws;
        stu_k(w0, ws, us, -1);
      } else {
        for (int l = 0; l < W; l++)
          if (cont[l] && us->has[l]) w0[us->u[l]] = ws[l];
      }
    }
    ueff = vueff_advance(ueff, b->x0, b->xd, h, d->decay_u_);
    vcontinuous_weights(b, ueff, w);
    for (int k = 0; k < b->ngroup; k++) {
      const unit_slot* us = &b->slot[k][0];
      if (all) {
        b->sc[k][0].w_end = w[k];
        stu_k(d->weight, w[k], us, -1);
      } else {
        for (int l = 0; l < W; l++)
          if (cont[l] && us->has[l]) d->weight[us->u[l]] = w[k][l];
      }
    }
    if (all) {
      st(d->u_eff, ueff, b);
      st(d->weight_ueff_, ueff, b);
    } else {
      for (int l = 0; l < b->nreal; l++)
        if (cont[l]) d->u_eff[b->muscle[l]] = d->weight_ueff_[b->muscle[l]] = ueff[l];
    }
  }
  if (all) return;
  for (int l = 0; l < b->nreal; l++) {
    if (cont[l]) continue;
    const int i = b->muscle[l], g0 = m->group_adr[i], g1 = g0 + m->group_num[i];
    for (int g = g0; g < g1; g++)
      for (int u = m->group_unit_adr[g]; u < m->group_unit_adr[g] + m->group_unit_num[g]; u++)
        w0[u] = d->weight[u] = m->unit_pcsa[u];
    d->weight_ueff_[i] = NAN;
  }
}
static void recruit_all(const vm_model* m, vm_data* d, double h, lane_block* b, double* w0) {
  recruit_lanes(m, d, h, b, w0, 1);
}
static void recruit_mixed(const vm_model* m, vm_data* d, double h, lane_block* b, double* w0) {
  recruit_lanes(m, d, h, b, w0, 0);
}

VL void prepare_block(const vm_model* m, vm_data* d, double h, lane_block* b, double* w0) {
  const vm_passive* p = &m->passive;
  const vd inv_l0 = b->inv_l0;
  b->L = ld(d->lce, b) * inv_l0;
  b->V = ld(d->vce, b) * inv_l0;
  vi clamped, excitation;
  b->plain_drive = 1;
  for (int l = 0; l < W; l++) {
    clamped[l] = d->clamped[b->muscle[l]] ? -1 : 0;
    excitation[l] = d->drive[b->muscle[l]] == VM_DRIVE_EXCITATION ? -1 : 0;
    b->plain_drive &= excitation[l] != 0;
  }
  b->excitation_lane = excitation;
  b->clamped = clamped;
  b->x0 = ld(d->excitation, b);
  b->xd = ld(d->excitation_rate, b);
  const vd L_mid = b->L + 0.5 * h * b->V;
  const vd V_mid = vsel(clamped, b->V, b->V + 0.5 * h * ld(d->ace, b) * inv_l0);
  b->L_mid = L_mid;
  b->weights_cached = b->continuous && b->plain_drive;
  if (b->weights_cached) recruit_all(m, d, h, b, w0);
  else recruit_mixed(m, d, h, b, w0);
  const vd inv_L = 1.0 / L_mid;
  for (int k = 0; k < b->ngroup; k++) {
    lane_group* g = &b->g[k];
    g->tf_rise_L = g->tf1 * L_mid * L_mid;
    g->inv_L = inv_L;
    vd nf = g->nf0 + g->nf1 * (inv_L - 1.0);
    nf = vsel(nf > VM_NF_FLOOR, nf, vbc(VM_NF_FLOOR));
    g->nf = nf;
    g->nf_L = vsel(nf > VM_NF_FLOOR, -g->nf1 * inv_L * inv_L, vbc(0.0));
    g->inv_af_nf = 1.0 / (g->af * nf);
    g->y_target = vbc(1.0);
    if (g->any_yield) g->y_target = vsel(g->has_yield, 1.0 - g->cy * (1.0 - vexp(-vabs(V_mid) * g->inv_vy)), vbc(1.0));
    vi ok = table_eval(g->fl_tab, VM_TABLE_NODES, VM_TABLE_L0, VM_TABLE_N, L_mid, &g->fl, &g->fl_L);
    if (vany(~ok)) {
      for (int l = 0; l < W; l++) {
        if (ok[l]) continue;
        double fl, fl_L;
        fl_and_slope(g->t[l], L_mid[l], vm_log(L_mid[l]), &fl, &fl_L);
        g->fl[l] = fl;
        g->fl_L[l] = fl_L;
      }
    }
    if (g->all_present) {
      for (int l = 0; l < W; l++) d->group_fl_[g->gi[l]] = g->fl[l];
    } else {
      for (int l = 0; l < W; l++)
        if (g->gi[l] >= 0) d->group_fl_[g->gi[l]] = g->fl[l];
    }
    g->A = g->A_t = g->A_tt = g->A_L = vbc(0.0);
  }
  // passive elements about mid-step length (VMref §4)
  const vd inv_lmax = b->inv_lmax;
  const double* pe1_tab[W];
  for (int l = 0; l < W; l++) pe1_tab[l] = m->pe1_table;
  vd pe1_x;
  vi ok = table_eval(pe1_tab, VM_TABLE_NODES, VM_TABLE_L0, VM_TABLE_N, L_mid * inv_lmax, &b->pe1, &pe1_x);
  b->pe1_L = pe1_x * inv_lmax;
  for (int l = 0; l < W; l++) {
    if (ok[l]) continue;
    double sig, lmax = m->lmax[b->muscle[l]];
    b->pe1[l] = p->c1 * p->k1 * softplus_slope((L_mid[l] / lmax - p->lr1) / p->k1, &sig);
    b->pe1_L[l] = p->c1 * sig / lmax;
  }
  const vi compressed = p->c2 * p->k2 * (L_mid - p->lr2) < 0.0;  // PE2 = min(0, ...) is non-zero only here
  b->pe2 = b->pe2_L = vbc(0.0);
  if (vany(compressed)) {
    vd e2 = vexp(p->k2 * (L_mid - p->lr2));
    b->pe2 = vsel(compressed, p->c2 * (e2 - 1.0), vbc(0.0));
    b->pe2_L = vsel(compressed, p->c2 * p->k2 * e2, vbc(0.0));
  }
  b->lmt0 = ld(d->lmt, b);
  b->vmt = ld(d->vmt, b);
  b->solved = clamped | ~b->real;
}

// ---------------------------------------------------------------------------
// phase 2: one unit slot of a group slot over the block: activation (VMref §3), then Af at
// the step's end and its share of the group's force factors (vm_reference.c: activate,
// af_all_units, accumulate_af)

// cascade of vm_reference.c: f_int and f_eff advanced exactly over dt for f_env = a + b t
VL void vcascade(vd* fi, vd* fe, vd a, vd b, vd T, vd dt) {
  vd dt_T = dt / T;
  vd E = vexp(-dt_T);
  vd c1 = *fi - a + b * T;
  vd c2 = *fe - (a - 2.0 * b * T);
  *fi = a + b * (dt - T) + c1 * E;
  *fe = a + b * (dt - 2.0 * T) + (c1 * dt_T + c2) * E;
}

// T_f of vm_reference.c's tf_of, both arms, rising lanes taking the first
VL vd vtf(const lane_group* g, vi rising, vd f_env, vd af) {
  return vsel(rising, g->tf_rise_L + g->tf2 * f_env, (g->tf3 + g->tf4 * af) * g->inv_L);
}

// rise_fall of vm_reference.c on the lanes of mask `on`
VL void vrise_fall(const lane_group* g, vi on, vd af, vd* fi, vd* fe, vd a, vd b, vd dt) {
  vd d0 = *fi - *fe;
  vi rising = (d0 > 0.0) | ((d0 == 0.0) & (a >= *fi));
  vd fi1 = *fi, fe1 = *fe;
  vcascade(&fi1, &fe1, a, b, vtf(g, rising, a + 0.5 * b * dt, af), dt);
  vd d1 = fi1 - fe1;
  const vi crossed = (rising & (d1 < 0.0)) | (~rising & (d1 > 0.0));
  const vi split = on & (d0 != 0.0) & crossed;
  if (vany(split)) {
    vd ts = dt * d0 / (d0 - d1);
    vd fi2 = *fi, fe2 = *fe;
    vcascade(&fi2, &fe2, a, b, vtf(g, rising, a + 0.5 * b * ts, af), ts);
    vd a2 = a + b * ts, rest = dt - ts;
    vcascade(&fi2, &fe2, a2, b, vtf(g, ~rising, a2 + 0.5 * b * rest, af), rest);
    fi1 = vsel(split, fi2, fi1);
    fe1 = vsel(split, fe2, fe1);
  }
  *fi = vsel(on, fi1, *fi);
  *fe = vsel(on, fe1, *fe);
}

VL void units_block_k(const vm_model* m, vm_data* d, double h, double inv_h, lane_block* b, int k, int j,
                      const double* w0, const unit_slot* u, int contig) {
  lane_group* g = &b->g[k];
  const vi has = u->has;
  const vd x0 = b->x0, xd = b->xd;
  // VMref §2.1 rate coding, f_min + (f_max - f_min)(U - U_th)/(1 - U_th); other drives per lane
  slot_cache* sc = j < VL_SLOTS ? &b->sc[k][j] : NULL;
  vd th = sc ? sc->th : ldu_k(m->unit_threshold, u, contig), c1 = sc ? sc->rate_slope : ldu_k(m->unit_rate_slope, u, contig);
  vd c0 = VM_FMIN - c1 * th;
  if (!b->plain_drive) {
    for (int l = 0; l < W; l++) {
      int i = b->muscle[l];
      if (!has[l] || d->drive[i] == VM_DRIVE_EXCITATION) continue;
      if (d->drive[i] == VM_DRIVE_FENV) {  // f_env given: every unit at it, no threshold
        th[l] = -INFINITY, c0[l] = 0.0, c1[l] = 1.0;
      } else {  // VMref §2.4 FES: every recruited unit fires at the stimulus rate, in f0.5 units
        c0[l] = d->fes_rate[i] / g->t[l]->f05, c1[l] = 0.0;
      }
    }
  }
  th = vsel(has, th, vbc(INFINITY));  // a lane without a unit is never recruited
  // activate: falling T_f from Af at mid-step, extrapolated from the last step's rate
  const vd af0 = ldu_k(d->af, u, contig);
  stu_k(d->af_start_, af0, u, contig);
  const vd af_mid = vclamp(af0 + 0.5 * h * ldu_k(d->af_rate_, u, contig), vbc(0.0), vbc(1.0));
  vd fi = ldu_k(d->f_int, u, contig), fe = ldu_k(d->f_eff, u, contig);
  const vd fe_start = fe;
  const vd dt = vbc(h);
  const vd x1 = x0 + xd * h;
  const vi on0 = x0 >= th, on1 = x1 >= th;
  // a unit at rest that stays unrecruited has nothing to integrate but Y and S
  const vi moving = has & (on0 | on1 | (fi != 0.0) | (fe != 0.0));
  if (vany(moving)) {
    const vi cross = on0 != on1;
    vd tc = dt;  // threshold crossing: f_env jumps there
    if (vany(cross & moving)) tc = vsel(cross, vclamp((th - x0) / xd, vbc(0.0), dt), dt);
    vd a = vsel(on0, c0 + c1 * x0, vbc(0.0)), bb = vsel(on0, c1 * xd, vbc(0.0));
    vrise_fall(g, moving & (tc > 0.0), af_mid, &fi, &fe, a, bb, tc);
    const vi second = moving & (tc < dt);
    if (vany(second)) {
      vd xc = x0 + xd * tc;
      a = vsel(on1, c0 + c1 * xc, vbc(0.0));
      bb = vsel(on1, c1 * xd, vbc(0.0));
      vrise_fall(g, second, af_mid, &fi, &fe, a, bb, dt - tc);
    }
  }
  stu_k(d->f_int, fi, u, contig);
  stu_k(d->f_eff, fe, u, contig);
  vd fenv_end = c0 + c1 * x1;
  fenv_end = vsel(on1, vclamp(fenv_end, vbc(0.0), vbc(INFINITY)), vbc(0.0));
  stu_k(d->f_env, fenv_end, u, contig);
  // sag (fast types), VMref §3: S -> a_S with T_S; a_S switches where f_eff crosses 0.1
  vd S = ldu_k(d->sag, u, contig);
  if (g->any_sag) {  // else S stays as loaded (and is not stored back)
    const vi hi0 = fe_start >= VM_SAG_SWITCH, hi1 = fe >= VM_SAG_SWITCH;
    vd target = vsel(hi0, g->as2, g->as1);
    vd S_same = target + (S - target) * g->s_decay;
    const vi sw = g->has_sag & has & (hi0 != hi1);
    if (vany(sw)) {
      vd ts = dt * (VM_SAG_SWITCH - fe_start) / (fe - fe_start);
      vd S2 = target + (S - target) * vexp(-ts / g->ts);
      vd target2 = vsel(hi1, g->as2, g->as1);
      S2 = target2 + (S2 - target2) * vexp(-(dt - ts) / g->ts);
      S_same = vsel(sw, S2, S_same);
    }
    S = vsel(g->has_sag, S_same, S);
    stu_k(d->sag, S, u, contig);
  }
  // yield (slow types), VMref §3, target from |V| predicted at mid-step
  vd Y = ldu_k(d->yield, u, contig);
  Y = g->y_target + (Y - g->y_target) * g->y_decay;
  stu_k(d->yield, Y, u, contig);

  // Af at the step's end with its length slope through n_f (VMref §3)
  const vd pY = Y * S * fe;
  const vi firing = pY > 0.0;  // no firing: Af = 0 (a lane at 1 keeps the logarithm finite)
  const vd lx = vlog(vsel(firing, pY, vbc(1.0)) * g->inv_af_nf);
  const vd z = vexp(g->nf * lx);
  const vd ez = vexp(-z);
  const vd af_L = vsel(firing, ez * z * (lx - 1.0) * g->nf_L, vbc(0.0));
  const vd af1 = vsel(firing, 1.0 - ez, vbc(0.0));
  if (sc) {  // the step's end writes d->af
    sc->af_start = af0;
    sc->af_end = af1;
    sc->af_L = af_L;
  } else {
    stu_k(d->af, af1, u, contig);
  }
  stu_k(d->af_slope_, af_L, u, contig);

  // across the step Af is interpolated between its start and end values, and w(t) Af(t)
  // expanded about mid-step (vm_reference.c: accumulate_af)
  const vd af_s = af0 + af_L * (b->L_mid - b->L);
  const int cached = b->weights_cached && j == 0;
  const vd wa = cached ? sc->w_start : ldu_k(w0, u, contig), wb = cached ? sc->w_end : ldu_k(d->weight, u, contig);
  const vd wm = 0.5 * (wa + wb), w_t = (wb - wa) * inv_h;
  const vd am = 0.5 * (af_s + af1), a_t = (af1 - af_s) * inv_h;
  g->A = vsel(has, g->A + wm * am, g->A);
  g->A_t = vsel(has, g->A_t + (w_t * am + wm * a_t), g->A_t);
  g->A_tt = vsel(has, g->A_tt + w_t * a_t, g->A_tt);
  g->A_L = vsel(has, g->A_L + wm * af_L, g->A_L);
}

// units_block_k lane by lane, and for the group slots of a block of continuous muscles whose
// units are consecutive (b->contig_units), one vector each: two functions, so that each is
// compiled for its own case (one with both branches inside costs discrete blocks 3 %)
VL void units_block(const vm_model* m, vm_data* d, double h, double inv_h, lane_block* b, int k, int j,
                    const double* w0) {
  unit_slot room;
  units_block_k(m, d, h, inv_h, b, k, j, w0, unit_slot_of(b, k, j, &room), 0);
}
static __attribute__((noinline)) void units_block_contig(const vm_model* m, vm_data* d, double h, double inv_h, lane_block* b, const double* w0) {
  for (int k = 0; k < b->ngroup; k++) units_block_k(m, d, h, inv_h, b, k, 0, w0, &b->slot[k][0], 1);
}

// ---------------------------------------------------------------------------
// phase 3: the mechanics (VMref §5, §6; vm_reference.c: fce_eval, accel, solve_stages)

VL vd vfce(const lane_block* b, vd L, vd V, double tt, vd* F_V, vd* F_L, double eta, double t_mid) {
  const vd dL = L - b->L_mid;
  const double dt = tt - t_mid;
  const vd pe2 = b->pe2 + b->pe2_L * dL;
  vd F = b->pe1 + b->pe1_L * dL + eta * V;
  vd fV = vbc(eta), fL = b->pe1_L;
  for (int k = 0; k < b->ngroup; k++) {
    const lane_group* g = &b->g[k];
    vd A = g->A + (g->A_t + g->A_tt * dt) * dt + g->A_L * dL;
    vi on = A != 0.0;
    if (!vany(on)) continue;
    vd fl = g->fl + g->fl_L * dL;
    // FV and dFV/dV (VMref §4): shortening and lengthening arms
    // (one division: each arm's denominator and numerators chosen per lane before it)
    const vi shortening = V <= 0.0;
    vd cv = g->cv0 + g->cv1 * L;
    vd av = g->av0 + g->av1 * L + g->av2 * L * L;
    vd inv = 1.0 / vsel(shortening, g->vmax + cv * V, g->bv + V);
    vd fv = vsel(shortening, g->vmax - V, g->bv - av * V) * inv;
    vd fv_V = vsel(shortening, -g->vmax * (1.0 + cv), -g->bv * (av + 1.0)) * inv * inv;
    vd shape = fl * fv + pe2;
    F = vsel(on, F + A * shape, F);
    fV = vsel(on, fV + A * fl * fv_V, fV);
    fL = vsel(on, fL + (g->A_L * shape + A * (g->fl_L * fv + b->pe2_L)), fL);
  }
  const vi none = F <= 0.0;  // VMref §5: max(0, ...)
  *F_V = vsel(none, vbc(0.0), fV);
  *F_L = vsel(none, vbc(0.0), fL);
  return vsel(none, vbc(0.0), F);
}

// the tendon's softplus from its table, the exact forms where a lane is outside it
VL vd vsoftplus(const vm_model* m, vd x, vd* slope) {
  const double* tab[W];
  for (int l = 0; l < W; l++) tab[l] = m->softplus_table;
  vd f;
  vi ok = table_eval(tab, VM_SP_NODES, -VM_SP_X, VM_SP_N, x, &f, slope);
  if (!vany(~ok)) return f;
  for (int l = 0; l < W; l++) {
    if (ok[l]) continue;
    (*slope)[l] = vm_sigmoid(x[l]);
    f[l] = vm_softplus(x[l]);
  }
  return f;
}

// One Newton update of the block's stage on its open lanes; 0 if none was open. vm_step
// sweeps the blocks in turn, as the scalar step sweeps muscles, so that independent
// blocks' chains of iterations overlap in the CPU.
VL int newton_update(const vm_model* m, lane_block* b, double gh, double tt, double t_mid, int* iters) {
  const vm_passive* p = &m->passive;
  const double se_shift = p->lrt / p->kt, ctkt = p->ct * p->kt;
  const vi open = ~b->solved;
  const int nopen = vcount(open);
  if (!nopen) return 0;
  *iters += nopen;
  const vd V = b->Vs, L = b->Lhat + gh * V;
  // accel of vm_reference.c: m_eff cos(a) d2l/dt2 = F_SE - cos(a) F_CE (VMref §6)
  vd x = (b->lmt0 + b->vmt * tt - L * b->l0 * b->cosa) * b->se_scale - se_shift;
  vd sig;
  vd fse = ctkt * vsoftplus(m, x, &sig);
  vd fse_L = -sig * b->se_slope;
  vd F_V, F_L;
  vd fce = vfce(b, L, V, tt, &F_V, &F_L, p->eta, t_mid);
  vd a_L = b->K * (fse_L - b->cosa * F_L);
  vd a_V = -b->K * b->cosa * F_V;
  vd a = b->K * (fse - b->cosa * fce);
  b->fse = vsel(open, fse, b->fse);
  b->fse_L = vsel(open, fse_L, b->fse_L);
  b->L_eval = vsel(open, L, b->L_eval);
  vd r = V - b->Vhat - gh * a;
  vd J = 1.0 - gh * (gh * a_L + a_V);
  vd step = r / J;
  b->Vs = vsel(open, V - step, V);
  b->solved |= open & (vabs(step) < NEWTON_TOL * (1.0 + vabs(V)));
  return 1;
}

// Newton on every block's current stage, one update per block per sweep, so that the
// blocks' updates are independent work (each lane updated until its own muscle is solved). A muscle is solved once its update is below
// NEWTON_TOL: Newton converges quadratically here, so the error left is of order the
// square of that update. Measured against a tolerance of 1e-8: on the planar arm's 3.5 s
// quick-start run, force within 2.1e-6 F0 and fascicle length within 8e-7 L0; on 1 s of
// the cat's walk, within 1.7e-5 F0 (sart). 1e-3 gave 2.8e-7 and 5.7e-7 F0 but needed a
// second update in half the limb's stages (3.1 updates per muscle-step against 2.0); the
// step-size error, 1.8e-4 F0 at 1 ms, is ten to a hundred times more.
VL void solve_blocks(const vm_model* m, lane_block* B, int nb, double gh, double tt, double t_mid, int* iters) {
  for (int sweep = 0; sweep < NEWTON_MAX; sweep++) {
    int open = 0;
    for (int bi = 0; bi < nb; bi++) open |= newton_update(m, &B[bi], gh, tt, t_mid, iters);
    if (!open) return;
  }
}

// a unit slot's Af at the step's end, moved to the solved length, and its rate
VL void end_slot(vm_data* d, const lane_block* b, const unit_slot* u, const slot_cache* sc, vd L1, double inv_h,
                 int contig) {
  vd af = (sc ? sc->af_end : ldu_k(d->af, u, contig)) + (sc ? sc->af_L : ldu_k(d->af_slope_, u, contig)) * (L1 - b->L_mid);
  af = vclamp(af, vbc(0.0), vbc(1.0));
  stu_k(d->af_rate_, (af - (sc ? sc->af_start : ldu_k(d->af_start_, u, contig))) * inv_h, u, contig);
  stu_k(d->af, af, u, contig);
}

// ---------------------------------------------------------------------------

// the blocks' scratch for n muscles, a multiple of 64 bytes
static size_t range_scratch(int n) { return ((size_t)nblocks(n) * sizeof(lane_block) + 63) / 64 * 64; }

// The step of muscles [m0, m0 + n) in blocks of W, adding to d->newton_iters: 1 + the first
// failing muscle, or 0.
#ifdef VL_RANGE  // exported: another lane step's tail (VL_TAIL_RANGE)
int VL_RANGE(const vm_model* m, vm_data* d, double h, void* scratch, int m0, int n) {
#else
#define VL_RANGE step_range
static int VL_RANGE(const vm_model* m, vm_data* d, double h, void* scratch, int m0, int n) {
#endif
  lane_block* B = scratch;
  double* w0 = d->weight_start_;
  const int nb = nblocks(n);
  const double inv_h = 1.0 / h, t_mid = 0.5 * h;
  if (d->decay_u_[0] != h) {  // U_eff's decays over a whole step, as ueff_advance computes them
    d->decay_u_[0] = h;
    d->decay_u_[1] = vm_exp(-h * (1.0 / VM_TU_RISE));
    d->decay_u_[2] = vm_exp(-h * (1.0 / VM_TU_FALL));
  }
  const double gh = SDIRK_GAMMA * h, inv_gh = 1.0 / gh;
  for (int bi = 0; bi < nb; bi++) {
    lane_block* b = &B[bi];
    if (b->h_const != h) block_constants(m, m0, m0 + n, bi, h, b);
    prepare_block(m, d, h, b, w0);
    if (b->contig_units) {
      units_block_contig(m, d, h, inv_h, b, w0);
    } else {
      for (int k = 0; k < b->ngroup; k++)
        for (int j = 0; j < b->unit_max[k]; j++) units_block(m, d, h, inv_h, b, k, j, w0);
    }
    // mechanics: stage 1 at t + gamma h, from the guess V + gamma h a_n
    b->Lhat = b->L;
    b->Vhat = b->V;
    b->Vs = b->V + gh * ld(d->ace, b) / b->l0;
  }
  solve_blocks(m, B, nb, gh, gh, t_mid, &d->newton_iters);
  // stage 2 at t + h (stiffly accurate: it is the step's result)
  for (int bi = 0; bi < nb; bi++) {
    lane_block* b = &B[bi];
    const vi moving = ~b->clamped;
    vd V1 = b->Vs, acc1 = (V1 - b->V) * inv_gh;
    b->Lhat = vsel(moving, b->L + (h - gh) * V1, b->Lhat);
    b->Vhat = vsel(moving, b->V + (h - gh) * acc1, b->Vhat);
    b->Vs = vsel(moving, V1 + (h - gh) * acc1, b->Vs);
    b->solved = b->clamped | ~b->real;
  }
  solve_blocks(m, B, nb, gh, h, t_mid, &d->newton_iters);

  int failed = 0;
  for (int bi = 0; bi < nb; bi++) {
    lane_block* b = &B[bi];
    // the step's end
    vd V1 = b->Vs, L1 = b->Lhat + gh * V1;
    vd force = b->f0 * (b->fse + b->fse_L * (L1 - b->L_eval));
    vd ace = (V1 - b->Vhat) * inv_gh * b->l0;
    const vd lmt = vsel(b->clamped, b->lmt0, b->lmt0 + b->vmt * h);  // the loads of prepare_block
    if (vany(b->clamped & b->real)) {
      // fascicle prescribed: L = L + V t (VMref §11 validation protocols)
      vd Lc = b->L + b->V * h, F_V, F_L;
      vd Fc = b->f0 * vfce(b, Lc, b->V, h, &F_V, &F_L, m->passive.eta, t_mid);
      L1 = vsel(b->clamped, Lc, L1);
      V1 = vsel(b->clamped, b->V, V1);
      force = vsel(b->clamped, Fc, force);
      ace = vsel(b->clamped, vbc(0.0), ace);
    }
    st(d->force, force, b);
    st(d->ace, ace, b);
    st(d->lmt, lmt, b);
    const vi slack = ~b->clamped & b->real & (L1 < VM_L_FLOOR);
    if (vany(slack)) {
      for (int l = 0; l < b->nreal; l++) {
        if (!slack[l]) continue;
        double Ll = L1[l], Vl = V1[l];
        slack_floor(m, d, b->muscle[l], &Ll, &Vl);
        L1[l] = Ll;
        V1[l] = Vl;
      }
    }
    if (b->contig_units) {
      for (int k = 0; k < b->ngroup; k++) end_slot(d, b, &b->slot[k][0], &b->sc[k][0], L1, inv_h, 1);
    } else {
      for (int k = 0; k < b->ngroup; k++) {
        for (int j = 0; j < b->unit_max[k]; j++) {
          unit_slot room;
          const unit_slot* u = unit_slot_of(b, k, j, &room);
          end_slot(d, b, u, j < VL_SLOTS ? &b->sc[k][j] : NULL, L1, inv_h, 0);
        }
      }
    }
    st(d->lce, L1 * b->l0, b);
    st(d->vce, V1 * b->l0, b);
    st(d->excitation, b->x0 + b->xd * h, b);
    if (!failed) {
      // the first muscle whose state is not finite or whose fascicle left (0.3, l_limit) L0
      const vd F = ld(d->force, b);
      const vi ok = (vabs(L1) < INFINITY) & (vabs(V1) < INFINITY) & (vabs(F) < INFINITY) & (L1 > VM_L_MIN) &
                    (L1 < b->l_limit);
      if (vany(~ok & b->real))
        for (int l = 0; l < b->nreal && !failed; l++)
          if (!ok[l]) failed = b->muscle[l] + 1;
    }
  }
  return failed;
}

#ifdef VL_TAIL_RANGE
// A last one or two muscles go to a narrower lane step of the same instruction set
// (VL_TAIL_RANGE), which costs less than a block of W with padding (the planar arm's 6
// muscles: callgrind, 2 650 instructions against 3 200 for a block of four holding two).
static int tail_of(int nmuscle) {
  const int r = nmuscle % W;
  return r == 1 || r == 2 ? r : 0;
}
size_t VL_SCRATCH(int nmuscle) {
  const int t = tail_of(nmuscle);
  return range_scratch(nmuscle - t) + (t ? VL_TAIL_SCRATCH(t) : 0);
}
int VL_STEP(const vm_model* m, vm_data* d, double h, void* scratch) {
  d->newton_iters = 0;
  const int t = tail_of(m->nmuscle), nw = m->nmuscle - t;
  int failed = nw ? VL_RANGE(m, d, h, scratch, 0, nw) : 0;
  if (t) {
    int f = VL_TAIL_RANGE(m, d, h, (char*)scratch + range_scratch(nw), nw, t);
    if (!failed) failed = f;
  }
  return failed;
}
#else
size_t VL_SCRATCH(int nmuscle) { return range_scratch(nmuscle); }
int VL_STEP(const vm_model* m, vm_data* d, double h, void* scratch) {
  d->newton_iters = 0;
  return VL_RANGE(m, d, h, scratch, 0, m->nmuscle);
}
#endif
