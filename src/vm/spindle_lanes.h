// spindle_lanes.h - the spindle step over SL_W spindles at once, one muscle's spindle per
// vector lane: the one source of the step's equations (spindle_step is this at one lane).
//
// Included by spindle_lanes_*.c, each compiled for one instruction set, with SL_W (lanes: 1,
// 2, 4 or 8) and SL_STEP (the function's name) defined, SL_OUTPUTS to export the potentials
// and rates for one spindle (spindle_equilibrium): GCC/Clang vector-extension C, the same
// source for every width, as vm_lanes.h is for the muscle core.
//
// Why lanes over muscles: every spindle runs the same equations with the same parameters
// (one spindle_params per vm_afferents), so a block of W spindles is one vector in every
// phase: Eq. 1's activations, each fibre's force balance (SPref §4, §8) and its potentials
// and rates (SPref §5). Padding lanes repeat the block's last spindle and are never stored.
//
// Bit for bit: every lane performs the same operations in the same order whatever the width
// (the build forbids FMA contraction; exp is vm_exp, the roots the same integer divisions).
// Branches become both arms and a select. The safeguarded Newton of each fibre updates only
// the lanes still iterating, so each spindle takes the iterations it takes alone, whatever
// shares its block. Lanes outside the a = 0.3 solve's range (a force that is tiny or huge
// for the step, dt <= 0) and Eq. 1 for p != 2 run spindle.c's scalar code (the general
// solve, fibre_velocity). tests/test_spindle_paths.c holds every path to the bytes of the
// plain reference step (tests/reference/spindle_reference.c).
#include <stdint.h>
#include <string.h>

#include "spindle.h"
#include "spindle_lanes_api.h"
#include "vm_fastmath.h"

#define VL_W SL_W
#define W SL_W
typedef double vd __attribute__((vector_size(8 * W)));
typedef int64_t vi __attribute__((vector_size(8 * W)));
typedef uint64_t vu __attribute__((vector_size(8 * W)));
#define VL static inline __attribute__((always_inline))

#include "vm_lanes_math.h"  // vsel, vany, sany, vmax_gt, vbc, vabs

// spindle.c's lever_min: the floor of the viscous lever (x - R) [L0]
static const double sl_lever_min = 0.01;

// Masks as values: x where m, else +0.0 (all bits zero), one AND instead of a select
VL vd vand(vi m, vd x) { return (vd)(m & (vi)x); }

// Eq. 1, gamma^p / (gamma^p + freq^p), for p = 2; other powers per lane by spindle.c's
VL vd vdrive(vd gamma, double freq, double pw) {
  if (pw != 2.0) {
    vd r;
    for (int l = 0; l < W; l++) r[l] = spindle_drive_to_activation(gamma[l], freq, pw);
    return r;
  }
  vd g = gamma * gamma;
  double f = freq * freq;
  return vand(gamma > 0.0, g / (g + f));
}

// x^(1/n) for a positive normal x to within a factor 2^(+-0.0861), without log or exp: a
// double's bit pattern read as an integer is 2^52 (log2 x + 1023) less at most 2^52 0.0861
// (log2(1 + m) - m on the mantissa), so dividing it by n (and rebiasing) divides log2 x by
// n to within that. Hence x^(1/n) lies in [0.9420, 2^(0.0861/n)] times the result.
// (the reference step's root10_bits and root3_bits)
VL vd vroot10(vd x) { return (vd)((vu)x / 10 + ((uint64_t)1023 << 52) / 10 * 9); }
VL vd vroot3(vd x) { return (vd)((vu)x / 3 + ((uint64_t)682 << 52)); }

// vmax_gt(x, lo) is !(x > lo) ? lo : x, the lever floor (lanes_ops.h)

// fibre_velocity for Table 1's a = 0.3, where z = u^(1/10) (u = z^10, u^a = z^3): the same
// bracket, bounds, safeguarded Newton and stopping rule, but the bounds come from
// root10_bits/root3_bits widened by their error instead of exp(log) (1.3 % to 6 % looser,
// still bounds; exp(log) was more than half of the step), and Newton in the form
// dz = z h/D, D = -z dh/dz, without z^9. For A > 1e-280, dt > 0 and q = A/kd, q/(Cb lever0)
// normal (the caller checks q).
// One fibre's solve for a = 0.3 over the lanes in act (SPref §8 massless implicit solve): its inputs, bracket and iterate. The three fibres of a block are
// iterated together (more independent work in flight: the Newton step is a chain of
// dependent operations with a division), each lane for exactly its own iterations.
typedef struct {
  vi act, stretch;
  vd A, Cb, c0, sdt, lo, hi, z, step;
} a03_solve;

// the bracket and the start (lam = c0 + sdt u, c0 = x0 - R)
VL void a03_start(a03_solve* f, vi act, vd A, vi stretch, vd Cb, vd c0, vd q, double inv_ksum, double dt, vd v_prev,
                  vd y_prev) {
  f->act = act, f->stretch = stretch, f->A = A, f->Cb = Cb, f->c0 = c0;
  const vd sdt = vsel(stretch, vbc(dt), vbc(-dt));
  const vd t10 = vroot10(q), ye_lo = 0.8789 * t10;
  vd hi = 1.0060 * t10, lo = vbc(0.0);
  const vd lever0 = vmax_gt(c0, vbc(sl_lever_min)), qv = A / (Cb * lever0);
  {
    // the viscous bounds where qv is normal (Cb > 0): both arms, selected
    const vi qok = (qv > 1e-300) & (qv < 1e300);
    vd t3 = vroot3(qv), hv = 1.0201 * t3;
    hi = vsel(qok & stretch & (hv < hi), hv, hi);
    vd e = vand(stretch, qv * Cb * inv_ksum);
    vd yv_lo = 0.7477 * (1.0 - e / 3.0) * t3;
    vd l1 = vsel(yv_lo < ye_lo, yv_lo, ye_lo);
    l1 = vand((l1 > 0.0) & (l1 < hi), l1);
    lo = vsel(qok, l1, lo);
  }
  f->sdt = sdt, f->lo = lo, f->hi = hi;
  f->z = vsel((v_prev * sdt > 0.0) & (y_prev > lo) & (y_prev < hi), y_prev, hi);
  f->step = hi - lo;
}

// One iteration of the lanes still in act; a lane leaves where its scalar loop breaks, and
// from then on its z stays. lo, hi and step of a lane that has left are never used again,
// so they are updated without its mask.
VL void a03_iterate(a03_solve* f, double kd) {
  const vd z = f->z, z2 = z * z, w = z2 * z, z5 = w * z2, u = z5 * z5;
  vd lam = f->c0 + f->sdt * u, zdlam = 10.0 * f->sdt * u;
  zdlam = vand(lam > sl_lever_min, zdlam);
  lam = vmax_gt(lam, vbc(sl_lever_min));
  vd Cw = f->Cb * w;
  vd h = f->A - kd * u - Cw * lam;
  vd D = 10.0 * kd * u + Cw * (3.0 * lam + zdlam);
  const vi pos = h > 0.0, neg = h < 0.0;
  vd lo = vsel(pos, z, f->lo), hi = vsel(neg, z, f->hi);
  vi act = f->act & (pos | neg);  // h == 0 (or NaN): the scalar loop breaks before moving z
  vd dz = z * (h / D), zn = z + dz, adz = vabs(dz);
  const vi newton = (D > 0.0) & (zn >= lo) & (zn <= hi) & (adz <= 0.5 * f->step);
  vd zb = 0.5 * (lo + hi), sb = 0.5 * (hi - lo);
  const vi stop = (newton & (adz <= 1e-6 * zn)) | (~newton & (hi - lo <= 1e-13 * hi));
  f->z = vsel(act, vsel(newton, zn, zb), z);
  f->step = vsel(newton, adz, sb);
  f->lo = lo, f->hi = hi;
  f->act = act & ~stop;
}

// v of the solved lanes, y = z
VL vd a03_velocity(const a03_solve* f) {
  vd z = f->z, z2 = z * z, z4 = z2 * z2, u = z4 * z4 * z2;
  return vsel(f->stretch, u, -u);
}

typedef struct {
  vd ap_pri[SPINDLE_NFIBRE], ap_sec[SPINDLE_NFIBRE], tension[SPINDLE_NFIBRE], act[SPINDLE_NFIBRE];
  vd ia, ii;
} lane_out;

// Each fibre's potentials at polar-region length x[k] (SPref §5, Eq. 7, 8), each clipped at
// 0 (the ceinms2/MyoGen/bc choice; SPref recommends it), and the rates: Ia with partial
// occlusion, II as the plain sum. Ll = L - L0SR; f: the fibres' activations.
VL void block_outputs(const spindle_params* p, vd Ll, const vd* x, const vd* f, lane_out* o) {
  // the secondary ending's weights on the SR stretch and on the PR length (Eq. 8)
  const double w_sr = p->x_sec * (p->l_sec / p->l0_sr), w_pr = (1.0 - p->x_sec) * (p->l_sec / p->l0_pr);
  for (int k = 0; k < SPINDLE_NFIBRE; k++) {
    o->act[k] = f[k];
    vd sr_stretch = Ll - x[k] - (p->ln_sr - p->l0_sr);  // T/K_SR - (LNSR - L0SR)
    o->tension[k] = p->k_sr * (Ll - x[k]);
    vd pri = p->g_pri[k] * sr_stretch;
    o->ap_pri[k] = vand(pri > 0.0, pri);
    o->ap_sec[k] = vbc(0.0);
    if (k != SPINDLE_BAG1) {
      vd sec = p->g_sec[k] * (w_sr * sr_stretch + w_pr * (x[k] - p->ln_pr));
      o->ap_sec[k] = vand(sec > 0.0, sec);
    }
  }
  vd b1 = o->ap_pri[SPINDLE_BAG1], st = o->ap_pri[SPINDLE_BAG2] + o->ap_pri[SPINDLE_CHAIN];
  const vi gt = b1 > st;
  o->ia = vsel(gt, b1, st) + p->occlusion * vsel(gt, st, b1);
  o->ii = o->ap_sec[SPINDLE_BAG2] + o->ap_sec[SPINDLE_CHAIN];
}

// lane l of o into out
VL void out_store(const lane_out* o, int l, spindle_out* so) {
  so->ia = o->ia[l];
  so->ii = o->ii[l];
  for (int k = 0; k < SPINDLE_NFIBRE; k++) {
    so->tension[k] = o->tension[k][l];
    so->ap_pri[k] = o->ap_pri[k][l];
    so->ap_sec[k] = o->ap_sec[k][l];
    so->act[k] = o->act[k][l];
  }
}

// spindle_step for the block's spindles mus[0..W) (lanes from nreal on repeat the last)
VL void block_step(const spindle_lane_args* a, const int* mus, int nreal) {
  const spindle_params* p = a->p;
  const double dt = a->dt;
  vd L, gd, gs, f_dyn, f_stat, decay_dt, decay_dyn, decay_stat, x[SPINDLE_NFIBRE], v[SPINDLE_NFIBRE],
      z[SPINDLE_NFIBRE];
  for (int l = 0; l < W; l++) {
    const int i = mus[l];
    const spindle_state* s = &a->s[i];
    L[l] = a->lce[i];
    gd[l] = a->gd[i];
    gs[l] = a->gs[i];
    f_dyn[l] = s->f_dyn;
    f_stat[l] = s->f_stat;
    decay_dt[l] = s->decay_dt;
    decay_dyn[l] = s->decay_dyn;
    decay_stat[l] = s->decay_stat;
    for (int k = 0; k < SPINDLE_NFIBRE; k++) {
      x[k][l] = s->x[k];
      v[k][l] = s->v[k];
      z[k][l] = s->z[k];
    }
  }
  if (a->l0) {
    vd l0;
    for (int l = 0; l < W; l++) l0[l] = a->l0[mus[l]];
    L = L / l0;
  }
  // Eq. 1 low-passes (SPref §3), advanced exactly for the step's drive
  vd fd = vdrive(gd, p->freq[SPINDLE_BAG1], p->p);
  vd fs = vdrive(gs, p->freq[SPINDLE_BAG2], p->p);
  const vi renew = decay_dt != dt;  // the decays depend on dt alone: computed when it changes
  if (vany(renew)) {
    decay_dt = vsel(renew, vbc(dt), decay_dt);
    decay_dyn = vsel(renew, vbc(vm_exp(-dt / p->tau[SPINDLE_BAG1])), decay_dyn);
    decay_stat = vsel(renew, vbc(vm_exp(-dt / p->tau[SPINDLE_BAG2])), decay_stat);
  }
  f_dyn = fd + (f_dyn - fd) * decay_dyn;
  f_stat = fs + (f_stat - fs) * decay_stat;
  const vd f[SPINDLE_NFIBRE] = {f_dyn, f_stat, vdrive(gs, p->freq[SPINDLE_CHAIN], p->p)};  // chain: no low-pass
  // the step's constants
  const vd Ll = L - p->l0_sr;
  const double k_sr = p->k_sr, k_pr = p->k_pr, l0_pr = p->l0_pr, r = p->r;
  const double c_l = p->c_l, c_s = p->c_s, kd = (k_sr + k_pr) * dt, inv_kd = 1.0 / kd, inv_ksum = 1.0 / (k_sr + k_pr);
  const int fast = p->a == 0.3;
  lane_out o;
  vd F0[SPINDLE_NFIBRE], beta[SPINDLE_NFIBRE];
  vi in_a03[SPINDLE_NFIBRE];
  a03_solve sv[SPINDLE_NFIBRE];
  int any = 0;
  for (int k = 0; k < SPINDLE_NFIBRE; k++) {
    beta[k] = p->beta0[k] + p->beta_act[k] * f[k];
    vd Gam = p->gamma_act[k] * f[k], x0 = x[k];
    // net elastic and active force on the polar region at x0 (SPref §4 x-form)
    F0[k] = k_sr * (Ll - x0) - k_pr * (x0 - l0_pr) - Gam;
    vd A = vabs(F0[k]), q = A * inv_kd;
    const vi stretch = F0[k] > 0.0;
    in_a03[k] = (A > 1e-280) & (q > 1e-300) & (q < 1e300);
    if (!fast) in_a03[k] = (vi){0};
    a03_start(&sv[k], in_a03[k], A, stretch, vsel(stretch, vbc(c_l), vbc(c_s)) * beta[k], x0 - r, q, inv_ksum, dt, v[k],
              z[k]);
    any |= sany(in_a03[k]);
  }
  for (int it = 0; it < 100 && any; it++) {
    // a fibre whose lanes have all left is skipped; the others iterate side by side
    any = 0;
    for (int k = 0; k < SPINDLE_NFIBRE; k++) {
      if (!sany(sv[k].act)) continue;
      a03_iterate(&sv[k], kd);
      any = 1;
    }
  }
  for (int k = 0; k < SPINDLE_NFIBRE; k++) {
    vd x0 = x[k], vel = a03_velocity(&sv[k]), y = vsel(in_a03[k], sv[k].z, z[k]);
    for (int l = 0; l < nreal; l++) {  // the general solve, lane by lane (rare: see the header)
      if (in_a03[k][l]) continue;
      double yl = z[k][l];
      vel[l] = spindle_fibre_velocity_general(p, F0[k][l], beta[k][l], x0[l], dt, v[k][l], &yl);
      y[l] = yl;
    }
    z[k] = y;
    v[k] = vel;
    x[k] = x0 + dt * vel;
  }
  block_outputs(p, Ll, x, f, &o);
  for (int l = 0; l < nreal; l++) {
    const int i = mus[l];
    spindle_state* s = &a->s[i];
    s->f_dyn = f_dyn[l];
    s->f_stat = f_stat[l];
    s->decay_dt = decay_dt[l];
    s->decay_dyn = decay_dyn[l];
    s->decay_stat = decay_stat[l];
    for (int k = 0; k < SPINDLE_NFIBRE; k++) {
      s->x[k] = x[k][l];
      s->v[k] = v[k][l];
      s->z[k] = z[k][l];
    }
    if (a->out) out_store(&o, l, &a->out[i]);
    if (a->ia) a->ia[i] = o.ia[l];
    if (a->ii) a->ii[i] = o.ii[l];
  }
}

void SL_STEP(const spindle_lane_args* a) {
  for (int first = 0; first < a->n; first += W) {
    int mus[W], nreal = a->n - first < W ? a->n - first : W;
    for (int l = 0; l < W; l++) {
      int j = first + (l < nreal ? l : nreal - 1);
      mus[l] = a->idx ? a->idx[j] : j;
    }
    block_step(a, mus, nreal);
  }
}

#ifdef SL_OUTPUTS
// block_outputs for one spindle (spindle_equilibrium): L [L0], x and f per fibre
void SL_OUTPUTS(const spindle_params* p, double L, const double* x, const double* f, spindle_out* out) {
  vd xv[SPINDLE_NFIBRE], fv[SPINDLE_NFIBRE];
  for (int k = 0; k < SPINDLE_NFIBRE; k++) xv[k] = vbc(x[k]), fv[k] = vbc(f[k]);
  lane_out o;
  block_outputs(p, vbc(L) - p->l0_sr, xv, fv, &o);
  out_store(&o, 0, out);
}
#endif
