// vm_curves.c - the static curves of Virtual Muscle, normalised (VMref §3, §4, §8).
#include <math.h>

#include "vm.h"
#include "vm_internal.h"

// "Set A" fibre types, VMref §8 (the set the §11 validation numbers use; NAG-PY, HBP, PORT2).
// Time constants are stored in seconds (the databases hold ms).
vm_fibre_type vm_fibre_type_set_a(int fast) {
  vm_fibre_type t = {0};
  if (!fast) {
    t = (vm_fibre_type){
        .name = "slow", .omega = 1.12, .beta = 2.30, .rho = 1.62,
        .vmax = -7.88, .cv0 = 5.88, .cv1 = 0.0,
        .av0 = -4.70, .av1 = 8.41, .av2 = -5.34, .bv = 0.35,
        .af = 0.56, .nf0 = 2.1, .nf1 = 5.0,
        .tf1 = 0.0343, .tf2 = 0.0227, .tf3 = 0.0470, .tf4 = 0.0252,
        .cy = 0.35, .vy = 0.1, .ty = 0.200,
        .as1 = 1.0, .as2 = 1.0, .ts = 0.043,
        // Brown & Loeb 2000 Table 2, as cited by NAG-M and PORT2 (MSMS-DB uses 20 pps)
        .f05 = 8.5, .rank = 2,
        // Tsianos et al. 2012 via HBP (virtual-muscle.md §9): 172 W/kg isometric
        .e1 = -76.6, .e2 = -792.0, .e3 = 124.0, .e4 = 0.72, .erec = 1.5};
  } else {
    t = (vm_fibre_type){
        .name = "fast", .omega = 0.75, .beta = 1.55, .rho = 2.12,
        .vmax = -9.15, .cv0 = -5.70, .cv1 = 9.18,
        .av0 = -1.53, .av1 = 0.0, .av2 = 0.0, .bv = 0.69,
        .af = 0.56, .nf0 = 2.1, .nf1 = 3.3,
        .tf1 = 0.0206, .tf2 = 0.0136, .tf3 = 0.0282, .tf4 = 0.0151,
        .cy = 0.0, .vy = 0.1, .ty = 0.200,
        .as1 = 1.76, .as2 = 0.96, .ts = 0.043,
        .f05 = 34.0, .rank = 3,
        .e1 = 145.0, .e2 = -3322.0, .e3 = 1530.0, .e4 = 1.45, .erec = 1.0};
  }
  return t;
}

// PE2 pair k2 = -21, L_r2 = 0.70 (NAG-PY, HBP, PORT2), the pair the VMref §11 numbers use;
// MSMS-DB and Brown 1999 print k2 = -18.7, L_r2 = 0.79. Both give 0 for L >= 0.8.
vm_passive vm_passive_default(void) {
  return (vm_passive){.c1 = 23.0, .k1 = 0.046, .lr1 = 1.17, .eta = 0.01,
                      .c2 = -0.02, .k2 = -21.0, .lr2 = 0.70,
                      .ct = 27.8, .kt = 0.0047, .lrt = 0.964};
}

// force-length, VMref §4: exp(-|(L^beta - 1)/omega|^rho)
double vm_fl(const vm_fibre_type* t, double L) {
  double s = (pow(L, t->beta) - 1.0) / t->omega;
  return exp(-pow(fabs(s), t->rho));
}

// force-velocity, VMref §4; shortening (V <= 0) and lengthening branches, both depend on L
double vm_fv(const vm_fibre_type* t, double L, double V) {
  if (V <= 0.0) return (t->vmax - V) / (t->vmax + (t->cv0 + t->cv1 * L) * V);
  double av = t->av0 + t->av1 * L + t->av2 * L * L;
  return (t->bv - av * V) / (t->bv + V);
}

// activation-frequency, VMref §3: 1 - exp(-(Y S f_eff / (a_f n_f))^n_f), n_f = n_f0 + n_f1 (1/L - 1)
double vm_af(const vm_fibre_type* t, double f_eff, double L, double Y, double S) {
  double nf = vm_nf(t->nf0, t->nf1, 1.0 / L);
  double x = Y * S * f_eff / (t->af * nf);
  if (x <= 0.0) return 0.0;
  return 1.0 - exp(-pow(x, nf));
}

double vm_pe1(const vm_passive* p, double L, double lmax, double V) {
  // PE1, VMref §4: c1 k1 ln(exp((L/L_max - L_r1)/k1) + 1) + eta V
  return p->c1 * p->k1 * vm_softplus((L / lmax - p->lr1) / p->k1) + p->eta * V;
}

double vm_pe2(const vm_passive* p, double L) {
  // PE2, VMref §4 (correct parenthesisation, see VMref §10.1): min(0, c2 (exp(k2 (L - L_r2)) - 1))
  double f = p->c2 * (exp(p->k2 * (L - p->lr2)) - 1.0);
  return f < 0.0 ? f : 0.0;
}

double vm_se(const vm_passive* p, double L_T) {
  // SE tendon, VMref §4: c_T k_T ln(exp((L_T - L_rT)/k_T) + 1)
  return p->ct * p->kt * vm_softplus((L_T - p->lrt) / p->kt);
}

double vm_tf(const vm_fibre_type* t, int rising, double L, double f_env, double Af) {
  // VMref §3: rising T_f1 L^2 + T_f2 f_env; falling (T_f3 + T_f4 Af) / L
  if (rising) return t->tf1 * L * L + t->tf2 * f_env;
  return (t->tf3 + t->tf4 * Af) / L;
}

double vm_yield_target(const vm_fibre_type* t, double V) {
  // steady yield, VMref §3: 1 - c_Y (1 - exp(-|V| / V_Y))
  if (t->cy == 0.0) return 1.0;
  return 1.0 - t->cy * (1.0 - exp(-fabs(V) / t->vy));
}

double vm_lmax(const vm_passive* p, double l0, double l0t, double lmt_max) {
  // VMref §4 (VM3-CSB, VM4-C, VM4-BM): the tendon length L_T* that carries PE1(L_max),
  // then L_max = (L_path,max - L0T L_T*) / L0
  double pe1_at_lmax = p->c1 * p->k1 * vm_softplus((1.0 - p->lr1) / p->k1);
  double lt_star = p->kt * log(expm1(pe1_at_lmax / (p->ct * p->kt))) + p->lrt;
  return (lmt_max - l0t * lt_star) / l0;
}
