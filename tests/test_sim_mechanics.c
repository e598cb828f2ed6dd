// test_sim_mechanics.c - the ODE limb: energy with muscles off, muscles move the joints the
// way anatomy says, determinism.
#include <stdio.h>
#include <string.h>

#include "limb.h"
#include "sim.h"
#include <ode/ode.h>

#include "sinew/units.h"
#include "test_support.h"

#define DEG SINEW_DEG

static limb_model* load(const char* path) {
  diag err;
  limb_model* m = limb_load(path, &err);
  if (!m) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  return m;
}

static void energy_is_conserved_with_muscles_off(void** state) {
  (void)state;
  // arm26's segments with stops out of reach, no damping, no muscles; PE datum: arm26's world
  limb_model* m = load(TESTS_DATA "/arm_no_limits.xml");
  static const double poses[][2] = {{30, 0}, {45, 60}, {20, 40}};
  sim_options opt = {.dt = 1e-3, .muscles_off = 1, .no_damping = 1};
  for (int p = 0; p < 3; p++) {
    double q0[2] = {poses[p][0] * DEG, poses[p][1] * DEG}, rest[2] = {0, 0};
    diag err;
    sim* s0 = sim_new(m, rest, &opt, &err);
    double e_rest = sim_energy(s0);
    sim_free(s0);
    sim* s = sim_new(m, q0, &opt, &err);
    assert_non_null(s);
    double e0 = sim_energy(s), worst = 0, qmin = 1e9, qmax = -1e9;
    for (int k = 0; k < 2000; k++) {
      assert_int_equal(sim_step(s, &err), 0);
      worst = fmax(worst, fabs(sim_energy(s) - e0));
      double q[2];
      sim_coords(s, q, NULL);
      qmin = fmin(qmin, fmin(q[0], q[1]));
      qmax = fmax(qmax, fmax(q[0], q[1]));
    }
    printf("# swing from (%g, %g) deg, 2 s at 1 ms: |dE| max %.2e J = %.4f %% of E (%.3f %% of the swing's %.3f J)\n",
           poses[p][0], poses[p][1], worst, 100 * worst / fabs(e0), 100 * worst / (e0 - e_rest), e0 - e_rest);
    assert_true(worst <= 1e-3 * fabs(e0));
    assert_true(qmin > -169 * DEG && qmax < 169 * DEG);  // no stop was touched
    assert_true(qmax - qmin > 30 * DEG);                  // and it really swung
    sim_free(s);
  }
  limb_free(m);
}

// from the arm hanging (shoulder 0) with the elbow at 90 deg, the named muscles fully excited
// (others at 0) for 0.3 s: the elbow angle then, and when it first fell below 45 deg
static double elbow_run(const limb_model* m, const char* const* excite, int n, double* t45) {
  int elbow = limb_joint(m, "r_elbow_flex"), shoulder = limb_joint(m, "r_shoulder_elev");
  double q0[2];
  q0[shoulder] = 0.0;
  q0[elbow] = 90.0 * DEG;
  diag err;
  sim* s = sim_new(m, q0, NULL, &err);
  assert_non_null(s);
  double q[2];
  *t45 = INFINITY;
  for (int k = 0; k < 300; k++) {
    for (int i = 0; i < m->nmuscle; i++) sim_set_excitation(s, i, 0.0, 0.0);
    for (int e = 0; e < n; e++) sim_set_excitation(s, limb_muscle(m, excite[e]), 1.0, 0.0);
    if (sim_step(s, &err)) fail_msg("%s", err.msg);
    sim_coords(s, q, NULL);
    if (q[elbow] < 45.0 * DEG && !isfinite(*t45)) *t45 = sim_time(s);
  }
  sim_free(s);
  return q[elbow];
}

static void flexors_flex_and_triceps_extend(void** state) {
  (void)state;
  limb_model* m = load(SINEW_ROOT "/limbs/planar_arm.xml");
  static const char* const flexors[] = {"BIClong", "BICshort", "BRA"};
  static const char* const extensors[] = {"TRIlong", "TRIlat", "TRImed"};
  double tp, tf, te;
  double passive = elbow_run(m, NULL, 0, &tp), flexed = elbow_run(m, flexors, 3, &tf), extended = elbow_run(m, extensors, 3, &te);
  printf("# elbow from 90 deg, 0.3 s: passive %.1f deg (below 45 at %.3f s), BIC+BRA %.1f deg, TRI %.1f deg (below 45 at %.3f s)\n",
         passive / DEG, tp, flexed / DEG, extended / DEG, te);
  assert_true(flexed > 90.0 * DEG + 10.0 * DEG);  // the flexors flex, against gravity
  assert_true(!isfinite(tf));                      // and never let it fall
  assert_true(te < tp - 0.02);                     // the triceps extend faster than gravity alone
  limb_free(m);
}

// The elbow driven into both stops and out again: flexors for 0.6 s, then triceps for 0.6 s,
// then nothing. The stops hold (ODE's soft stop lets a little past), they release, and
// arming them only near a stop gives the same bytes as testing them at every step.
static void stops_hold_and_arming_changes_nothing(void** state) {
  (void)state;
  limb_model* m = load(SINEW_ROOT "/limbs/planar_arm.xml");
  int elbow = limb_joint(m, "r_elbow_flex");
  static const char* const flexors[] = {"BIClong", "BICshort", "BRA"};
  static const char* const extensors[] = {"TRIlong", "TRIlat", "TRImed"};
  enum { STEPS = 1500 };
  static double trace[2][STEPS][4];
  for (int always = 0; always < 2; always++) {
    diag err;
    sim_options opt = {.dt = 1e-3, .stops_always_armed = always};
    sim* s = sim_new(m, NULL, &opt, &err);
    assert_non_null(s);
    for (int k = 0; k < STEPS; k++) {
      for (int i = 0; i < m->nmuscle; i++) sim_set_excitation(s, i, 0.0, 0.0);
      for (int e = 0; e < 3 && k < 1200; e++)
        sim_set_excitation(s, limb_muscle(m, k < 600 ? flexors[e] : extensors[e]), 1.0, 0.0);
      if (sim_step(s, &err)) fail_msg("%s", err.msg);
      sim_coords(s, trace[always][k], trace[always][k] + 2);
    }
    sim_free(s);
  }
  double hi = m->joint_hi[elbow], lo = m->joint_lo[elbow], qmax = -INFINITY, qmin = INFINITY;
  for (int k = 0; k < STEPS; k++) {
    qmax = fmax(qmax, trace[0][k][elbow]);
    qmin = fmin(qmin, trace[0][k][elbow]);
  }
  double q_end = trace[0][STEPS - 1][elbow];
  printf("# elbow stops %.1f..%.1f deg: reached %.3f..%.3f deg; %.1f deg 0.3 s after release\n", lo / DEG, hi / DEG,
         qmin / DEG, qmax / DEG, q_end / DEG);
  assert_true(qmax > hi - 0.5 * DEG && qmax < hi + 1.0 * DEG);  // pressed into the upper stop, held there
  assert_true(qmin < lo + 0.5 * DEG && qmin > lo - 1.0 * DEG);  // and into the lower one
  assert_true(q_end > lo + 2.0 * DEG);                          // gravity and the flexors' passive pull take it off
  assert_memory_equal(trace[0], trace[1], sizeof trace[0]);
  limb_free(m);
}

// sim_options.bodies_only (sinew bench's yardstick): the bodies move exactly as with the
// muscles switched off (gravity, damping, stops), and the muscle core is not stepped
static void bodies_only_steps_the_bodies_alone(void** state) {
  (void)state;
  limb_model* m = load(SINEW_ROOT "/limbs/planar_arm.xml");
  int elbow = limb_joint(m, "r_elbow_flex");
  enum { STEPS = 1500 };
  static double trace[2][STEPS][4];
  double force0[16];
  for (int only = 0; only < 2; only++) {
    diag err;
    sim_options opt = {.dt = 1e-3, .muscles_off = !only, .bodies_only = only};
    sim* s = sim_new(m, NULL, &opt, &err);
    assert_non_null(s);
    memcpy(force0, sim_muscles(s)->force, sizeof(double) * (size_t)m->nmuscle);
    for (int k = 0; k < STEPS; k++) {
      for (int i = 0; i < m->nmuscle; i++) sim_set_excitation(s, i, 1.0, 0.0);
      assert_int_equal(sim_step(s, &err), 0);
      sim_coords(s, trace[only][k], trace[only][k] + 2);
    }
    if (only) assert_memory_equal(force0, sim_muscles(s)->force, sizeof(double) * (size_t)m->nmuscle);
    else assert_true(memcmp(force0, sim_muscles(s)->force, sizeof(double) * (size_t)m->nmuscle) != 0);
    sim_free(s);
  }
  printf("# bodies only, 1.5 s from elbow 90 deg: elbow %.3f deg, as with the muscles off\n",
         trace[1][STEPS - 1][elbow] / DEG);
  assert_true(trace[1][STEPS - 1][elbow] < 45.0 * DEG);  // the forearm fell
  assert_memory_equal(trace[0], trace[1], sizeof trace[0]);
  limb_free(m);
}

static void runs_are_deterministic(void** state) {
  (void)state;
  limb_model* m = load(SINEW_ROOT "/limbs/cat_hindlimb.xml");
  double a[64], b[64];
  for (int run = 0; run < 2; run++) {
    diag err;
    sim* s = sim_new(m, NULL, NULL, &err);
    assert_non_null(s);
    for (int k = 0; k < 500; k++) {
      for (int i = 0; i < m->nmuscle; i++) sim_set_excitation(s, i, 0.3 + 0.2 * sin(0.01 * k + i), 0.0);
      assert_int_equal(sim_step(s, &err), 0);
    }
    double* out = run ? b : a;
    sim_coords(s, out, out + 3);
    memcpy(out + 6, sim_muscles(s)->force, sizeof(double) * (size_t)m->nmuscle);
    sim_free(s);
  }
  assert_memory_equal(a, b, sizeof(double) * (size_t)(6 + m->nmuscle));
  limb_free(m);
}

// ODE's errors come back as sinew errors: the process goes on, and the host's handlers are
// ODE's own again afterwards
static void ode_errors_are_returned(void** state) {
  (void)state;
  limb_model* m = load(SINEW_ROOT "/limbs/planar_arm.xml");
  dMessageFunction* before = dGetErrorHandler();
  // an inertia ODE rejects (not positive definite), past the loader's checks
  double* I = &m->body_inertia[6 * 1];
  double saved = I[0];
  I[0] = -1.0;
  diag err = {0};
  sim* s = sim_new(m, NULL, NULL, &err);
  assert_null(s);
  print_message("# %s\n", err.msg);
  assert_non_null(strstr(err.msg, "ODE"));
  sim* other = sim_new(m, NULL, NULL, &err);
  assert_null(other);  // the same inertia: ODE refuses it again, and again it comes back
  I[0] = saved;
  // the host's handler is back once no sim is left
  assert_true(dGetErrorHandler() == before);
  // and the same model, mended, still runs in this process
  s = sim_new(m, NULL, NULL, &err);
  assert_non_null(s);
  for (int k = 0; k < 100; k++) assert_int_equal(sim_step(s, &err), 0);
  sim_free(s);
  // joint angles that are not finite are refused before ODE sees them
  double q[2] = {0.0, NAN};
  assert_null(sim_new(m, q, NULL, &err));
  if (!strstr(err.msg, "not finite")) fail_msg("'%s' lacks 'not finite'", err.msg);
  limb_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(energy_is_conserved_with_muscles_off),
      cmocka_unit_test(flexors_flex_and_triceps_extend),
      cmocka_unit_test(stops_hold_and_arming_changes_nothing),
      cmocka_unit_test(bodies_only_steps_the_bodies_alone),
      cmocka_unit_test(runs_are_deterministic),
      cmocka_unit_test(ode_errors_are_returned),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
