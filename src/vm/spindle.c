// spindle.c - Mileusnic 2006 spindle (massless implicit variant), Lin & Crago 2002 tendon
// organ, Tsianos 2012 energy rate. No allocation, no I/O.
#include "spindle.h"

#include <math.h>

#include "vm_fastmath.h"
#include "vm_internal.h"

spindle_params spindle_params_default(void) {
  // SPref §6 (Table 1 of Mileusnic et al. 2006, reconstructed from eight implementations)
  return (spindle_params){
      .k_sr = 10.4649, .k_pr = 0.15, .m = 0.0002,
      .beta0 = {0.0605, 0.0822, 0.0822}, .beta_act = {0.2592, -0.046, -0.069}, .gamma_act = {0.0289, 0.0636, 0.0954},
      .c_l = 1.0, .c_s = 0.42, .r = 0.46, .a = 0.3,
      .l0_sr = 0.04, .l0_pr = 0.76, .ln_sr = 0.0423, .ln_pr = 0.89,
      .g_pri = {20000, 10000, 10000}, .g_sec = {0, 7250, 7250},
      .x_sec = 0.7, .l_sec = 0.04,
      .freq = {60, 60, 90}, .p = 2.0, .tau = {0.149, 0.205, 0.0},
      .occlusion = 0.156};
}

// Eq. 1: gamma^p / (gamma^p + freq^p)
static double drive_to_activation(double gamma, double freq, double p) {
  if (!(gamma > 0.0)) return 0.0;
  double g = p == 2.0 ? gamma * gamma : pow(gamma, p), f = p == 2.0 ? freq * freq : pow(freq, p);
  return g / (g + f);
}

// potentials of fibre k at length L with polar-region length x (SPref §5, Eq. 7, 8), each
// clipped at 0 (the ceinms2/MyoGen/bc choice; SPref recommends it)
static void potentials(const spindle_params* p, int k, double L, double x, spindle_out* out) {
  double sr_stretch = L - p->l0_sr - x - (p->ln_sr - p->l0_sr);  // T/K_SR - (LNSR - L0SR)
  out->tension[k] = p->k_sr * (L - p->l0_sr - x);
  double pri = p->g_pri[k] * sr_stretch;
  out->ap_pri[k] = pri > 0.0 ? pri : 0.0;
  out->ap_sec[k] = 0.0;
  if (k != SPINDLE_BAG1) {
    double sec = p->g_sec[k] * (p->x_sec * (p->l_sec / p->l0_sr) * sr_stretch +
                                (1.0 - p->x_sec) * (p->l_sec / p->l0_pr) * (x - p->ln_pr));
    out->ap_sec[k] = sec > 0.0 ? sec : 0.0;
  }
}

// Ia with partial occlusion, II as the plain sum (SPref §5)
static void rates(const spindle_params* p, spindle_out* out) {
  double b1 = out->ap_pri[SPINDLE_BAG1], st = out->ap_pri[SPINDLE_BAG2] + out->ap_pri[SPINDLE_CHAIN];
  double hi = b1 > st ? b1 : st, lo = b1 > st ? st : b1;
  out->ia = hi + p->occlusion * lo;
  out->ii = out->ap_sec[SPINDLE_BAG2] + out->ap_sec[SPINDLE_CHAIN];
}

static void fibre_activations(const spindle_params* p, const spindle_state* s, double gs, double* f) {
  f[SPINDLE_BAG1] = s->f_dyn;
  f[SPINDLE_BAG2] = s->f_stat;
  f[SPINDLE_CHAIN] = drive_to_activation(gs, p->freq[SPINDLE_CHAIN], p->p);  // no low-pass
}

void spindle_equilibrium(const spindle_params* p, double L, double gd, double gs, spindle_state* s, spindle_out* out) {
  s->f_dyn = drive_to_activation(gd, p->freq[SPINDLE_BAG1], p->p);
  s->f_stat = drive_to_activation(gs, p->freq[SPINDLE_BAG2], p->p);
  s->decay_dt = 0.0;
  double f[SPINDLE_NFIBRE];
  fibre_activations(p, s, gs, f);
  for (int k = 0; k < SPINDLE_NFIBRE; k++) {
    // SPref §7: T* = (K_PR (L - L0SR - L0PR) + Gamma) / (1 + K_PR/K_SR)
    double T = (p->k_pr * (L - p->l0_sr - p->l0_pr) + p->gamma_act[k] * f[k]) / (1.0 + p->k_pr / p->k_sr);
    s->x[k] = L - p->l0_sr - T / p->k_sr;
    s->v[k] = 0.0;
    s->z[k] = 0.0;
    out->act[k] = f[k];
    potentials(p, k, L, s->x[k], out);
  }
  rates(p, out);
}

// w^(1/a) for w >= 0
static inline double upow(double w, double inv_a) { return w > 0.0 ? vm_exp(inv_a * vm_log(w)) : 0.0; }

void spindle_step(const spindle_params* p, spindle_state* s, double L, double gd, double gs, double dt, spindle_out* out) {
  // Eq. 1 low-passes, advanced exactly for the step's drive
  double fd = drive_to_activation(gd, p->freq[SPINDLE_BAG1], p->p);
  double fs = drive_to_activation(gs, p->freq[SPINDLE_BAG2], p->p);
  if (dt != s->decay_dt) {  // the decays depend on dt alone: computed when it changes
    s->decay_dt = dt;
    s->decay_dyn = vm_exp(-dt / p->tau[SPINDLE_BAG1]);
    s->decay_stat = vm_exp(-dt / p->tau[SPINDLE_BAG2]);
  }
  s->f_dyn = fd + (s->f_dyn - fd) * s->decay_dyn;
  s->f_stat = fs + (s->f_stat - fs) * s->decay_stat;
  double f[SPINDLE_NFIBRE];
  fibre_activations(p, s, gs, f);
  const double inv_a = 1.0 / p->a, ksum = p->k_sr + p->k_pr;
  for (int k = 0; k < SPINDLE_NFIBRE; k++) {
    double beta = p->beta0[k] + p->beta_act[k] * f[k], Gam = p->gamma_act[k] * f[k];
    double x0 = s->x[k];
    // massless force balance at the step's end (SPref §4, x-form with M = 0; §8):
    //   K_SR (L - L0SR - x) - K_PR (x - L0PR) - Gamma = C beta sgn(v) |v|^a (x - R),
    //   x = x0 + dt v. Its sign is that of the net force at v = 0; C from the polar-region
    //   velocity (SPref §4 FLAG: the paper's Fig. 3E-F support it)
    double F0 = p->k_sr * (L - p->l0_sr - x0) - p->k_pr * (x0 - p->l0_pr) - Gam;
    double v = 0.0;
    if (F0 != 0.0) {
      double sg = F0 > 0.0 ? 1.0 : -1.0, C = F0 > 0.0 ? p->c_l : p->c_s, A = fabs(F0);
      double Cb = C * beta, lever = x0 - p->r;
      if (p->a == 0.3) {
        // Table 1's a = 0.3: with z = |v|^(1/10) the balance is a polynomial,
        //   H(z) = A - (K_SR + K_PR) dt z^10 - C beta z^3 (x0 - R + dt sg z^10) = 0,
        // decreasing in z >= 0: Newton from the last step's z, no transcendental functions
        // start from the last step's z if it moved the same way; else from the smaller of
        // the two single-term solutions, an upper bound (both terms are positive). H is
        // concave and decreasing, so Newton then converges monotonically.
        double z;
        if (s->v[k] * sg > 0.0 && s->z[k] > 0.0) {
          z = s->z[k];
        } else {
          double z_visc = vm_exp(vm_log(A / (Cb * lever)) / 3.0);
          double z_el = vm_exp(0.1 * vm_log(A / (ksum * dt)));
          z = z_visc < z_el ? z_visc : z_el;
        }
        for (int it = 0; it < 30; it++) {
          double z2 = z * z, z3 = z2 * z, z9 = z3 * z3 * z3, z10 = z9 * z;
          double H = A - ksum * dt * z10 - Cb * z3 * (lever + dt * sg * z10);
          double dH = -10.0 * ksum * dt * z9 - Cb * (3.0 * z2 * (lever + dt * sg * z10) + 10.0 * dt * sg * z3 * z9);
          double zn = z - H / dH;
          if (!(zn > 0.0)) zn = 0.5 * z;
          double dz = fabs(zn - z);
          z = zn;
          if (dz < 1e-6 * (1.0 + z)) break;  // quadratic: what is left is ~1e-12, i.e. ~1e-13 pps
        }
        s->z[k] = z;
        double z2 = z * z, z5 = z2 * z2 * z;
        v = sg * z5 * z5;
      } else {
        // general a: unknown w = |v|^a, so that the viscous term is smooth in it
        double w_hi = vm_exp(p->a * vm_log(A / (ksum * dt)));  // the elastic terms alone balance F0
        double w_lo = 0.0;
        double w = s->v[k] * sg > 0.0 ? vm_exp(p->a * vm_log(fabs(s->v[k]))) : 0.5 * w_hi;
        if (!(w < w_hi)) w = 0.5 * w_hi;
        for (int it = 0; it < 60; it++) {
          double u = upow(w, inv_a);
          double H = A - ksum * dt * u - Cb * w * (lever + dt * sg * u);
          if (H > 0.0) w_lo = w; else w_hi = w;
          double du = w > 0.0 ? inv_a * u / w : 0.0;
          double dH = -ksum * dt * du - Cb * (lever + dt * sg * u) - Cb * w * dt * sg * du;
          double wn = dH < 0.0 ? w - H / dH : 0.5 * (w_lo + w_hi);
          if (!(wn > w_lo && wn < w_hi)) wn = 0.5 * (w_lo + w_hi);  // keep Newton in the bracket
          double dw = fabs(wn - w);
          w = wn;
          if (dw < 1e-10 * (1.0 + w)) break;
        }
        v = sg * upow(w, inv_a);
      }
    }
    s->v[k] = v;
    s->x[k] = x0 + dt * v;
    out->act[k] = f[k];
    potentials(p, k, L, s->x[k], out);
  }
  rates(p, out);
}

// ---------------------------------------------------------------------------
// Golgi tendon organ

static double gto_static(double force) {
  // Lin & Crago 2002: r = G1 ln(F/G2 + 1), G1 = 60 pps, G2 = 4 N (SPref §12)
  return force > 0.0 ? 60.0 * vm_log1p(force / 4.0) : 0.0;
}

// the Tustin (bilinear) discretisation of H(s) = (1.7 s^2 + 2.58 s + 0.4)/(s^2 + 2.2 s + 0.4)
static void gto_coefficients(gto_state* g, double dt) {
  const double b2 = 1.7, b1 = 2.58, b0 = 0.4, a1 = 2.2, a0 = 0.4;
  double K = 2.0 / dt, K2 = K * K;
  double D0 = K2 + a1 * K + a0;
  g->n0 = (b2 * K2 + b1 * K + b0) / D0;
  g->n1 = (-2.0 * b2 * K2 + 2.0 * b0) / D0;
  g->n2 = (b2 * K2 - b1 * K + b0) / D0;
  g->d1 = (-2.0 * K2 + 2.0 * a0) / D0;
  g->d2 = (K2 - a1 * K + a0) / D0;
  g->dt = dt;
}

void gto_init(gto_state* g, double force) {
  double x = gto_static(force);
  gto_coefficients(g, 1e-3);
  // steady state of the transposed direct form II for a constant input (DC gain 1)
  g->y = x;
  g->z2 = (g->n2 - g->d2) * x;
  g->z1 = (1.0 - g->n0) * x;
}

double gto_step(gto_state* g, double force, double dt) {
  if (dt != g->dt) gto_coefficients(g, dt);
  double x = gto_static(force);
  double y = g->n0 * x + g->z1;
  g->z1 = g->n1 * x - g->d1 * y + g->z2;
  g->z2 = g->n2 * x - g->d2 * y;
  g->y = y;
  return y > 0.0 ? y : 0.0;
}

// ---------------------------------------------------------------------------
// energetics

void vm_energy_rate_per_kg(const vm_fibre_type* t, double af, double fl, double V, double* initial, double* total) {
  // virtual-muscle.md §9 (Tsianos et al. 2012, via HBP): E_init,tet(V) = (e1 V^2 + e2 V + e3)
  // / (e4 - V) for V <= 0, extended linearly with its slope at V = 0 for V > 0
  const double a = 0.33;  // activation share of the isometric initial rate
  double e0 = t->e3 / t->e4;
  double e_init = V <= 0.0 ? (t->e1 * V * V + t->e2 * V + t->e3) / (t->e4 - V)
                           : e0 + V * (t->e2 * t->e4 + t->e3) / (t->e4 * t->e4);
  double e_xb = af * fl * (e_init - a * e0);
  if (e_xb < 0.0) e_xb = 0.0;  // fast lengthening: no negative cross-bridge heat
  double e_a = a * af * e0;    // = a/(1 - a) E_xb(L = 1, V = 0)
  *initial = e_xb + e_a;
  *total = (1.0 + t->erec) * (e_xb + e_a);
}

double vm_energy_rate(const vm_model* m, const vm_data* d, int i) {
  double V = d->vce[i] / m->l0[i], rate = 0.0;
  for (int g = m->group_adr[i]; g < m->group_adr[i] + m->group_num[i]; g++) {
    const vm_fibre_type* t = &m->type[m->group_type[g]];
    if (t->e4 <= 0.0) continue;
    double fl = d->group_fl_[g];  // FL as the last vm_step had it (VMref §4)
    for (int u = m->group_unit_adr[g]; u < m->group_unit_adr[g] + m->group_unit_num[g]; u++) {
      double init, total;
      vm_energy_rate_per_kg(t, d->af[u], fl, V, &init, &total);
      rate += d->weight[u] * total;  // the unit's recruited share of the muscle
    }
  }
  return m->mass[i] * rate;
}

// ---------------------------------------------------------------------------
// every muscle's afferents and energetics

#include <stdlib.h>

vm_afferents* vm_afferents_new(const vm_model* m) {
  size_t n = (size_t)m->nmuscle;
  vm_afferents* a = calloc(1, sizeof *a);
  char* buf = calloc(1, n * (sizeof(spindle_state) + sizeof(gto_state) + 7 * sizeof(double)) + 64);
  if (!a || !buf) {
    free(a);
    free(buf);
    return NULL;
  }
  a->buffer_ = buf;
  a->n = m->nmuscle;
  a->params = spindle_params_default();
  a->spindle = (spindle_state*)buf;
  a->gto = (gto_state*)(a->spindle + n);
  double* p = (double*)(a->gto + n);
  a->gamma_dynamic = p; p += n;
  a->gamma_static = p; p += n;
  a->ia = p; p += n;
  a->ii = p; p += n;
  a->ib = p; p += n;
  a->power = p; p += n;
  a->energy = p;
  return a;
}

void vm_afferents_free(vm_afferents* a) {
  if (!a) return;
  free(a->buffer_);
  free(a);
}

void vm_afferents_init(vm_afferents* a, const vm_model* m, const vm_data* d) {
  for (int i = 0; i < a->n; i++) {
    spindle_out o;
    spindle_equilibrium(&a->params, d->lce[i] / m->l0[i], a->gamma_dynamic[i], a->gamma_static[i], &a->spindle[i], &o);
    a->ia[i] = o.ia;
    a->ii[i] = o.ii;
    gto_init(&a->gto[i], d->force[i]);
    a->ib[i] = a->gto[i].y > 0 ? a->gto[i].y : 0.0;
    a->power[i] = vm_energy_rate(m, d, i);
    a->energy[i] = 0.0;
  }
}

void vm_afferents_step(vm_afferents* a, const vm_model* m, const vm_data* d, double dt) {
  for (int i = 0; i < a->n; i++) {
    spindle_out o;
    spindle_step(&a->params, &a->spindle[i], d->lce[i] / m->l0[i], a->gamma_dynamic[i], a->gamma_static[i], dt, &o);
    a->ia[i] = o.ia;
    a->ii[i] = o.ii;
    a->ib[i] = gto_step(&a->gto[i], d->force[i], dt);
    double p = vm_energy_rate(m, d, i);
    a->energy[i] += 0.5 * (a->power[i] + p) * dt;  // trapezoid; the rate is never negative
    a->power[i] = p;
  }
}
