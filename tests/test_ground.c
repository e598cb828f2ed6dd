// test_ground.c - ground contact, the sled, the treadmill (issue 20): the contact law against
// m g / k, Coulomb's mu g and the belt's speed; energy never gained in a drop onto the
// ground; the limb file's faults named by file and line; a limb driven through the ground.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "limb.h"
#include "sim.h"
#include "sinew/units.h"
#include "test_support.h"

#define G 9.8066

// one rigid block on a sled (x and y slides with a carriage of 1e-5 kg), resting on one sphere
static const char* const block_xml =
    "<limb name=\"block\" planar=\"true\" gravity=\"0 -9.8066 0\" fiber_types=\"%s/muscles/fiber_types.xml\">\n"
    "  <body name=\"block\" mass=\"%g\" com=\"0 0 0\" inertia=\"1e-4 1e-4 1e-4\">\n"
    "    <support axes=\"x y\" x_range=\"-10 10\" y_range=\"-1 1\" y_init=\"%g\"/>\n"
    "    <geom type=\"sphere\" radius=\"0.02\"/>\n"
    "  </body>\n"
    "  <ground height=\"-0.02\" mu=\"%g\" stiffness=\"%g\" damping=\"15\" belt=\"%g\"/>\n"
    "  <contact name=\"pad\" body=\"block\" pos=\"0 0 0\" radius=\"0.02\"/>\n"
    "</limb>\n";

static limb_model* load_text(const char* name, const char* text) {
  char path[256];
  snprintf(path, sizeof path, "%s/%s", scratch_dir, name);
  FILE* f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  diag err;
  limb_model* m = limb_load(path, &err);
  if (!m) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  return m;
}

static limb_model* block(double mass, double y0, double mu, double k, double belt) {
  char text[2048];
  snprintf(text, sizeof text, block_xml, SINEW_ROOT, mass, y0, mu, k, belt);
  return load_text("block.xml", text);
}

static sim* start(const limb_model* m, const sim_options* opt) {
  diag err;
  sim* s = sim_new(m, NULL, opt, &err);
  if (!s) fail_msg("%s", err.msg);
  return s;
}

static void steps(sim* s, int n) {
  diag err;
  for (int k = 0; k < n; k++)
    if (sim_step(s, &err)) fail_msg("%s", err.msg);
}

// at rest on one sphere: depth m g / k (within 2 %), the contact's vertical force m g (1e-6)
static void rests_at_mg_over_k(void** state) {
  (void)state;
  static const double masses[] = {0.5, 2.0}, ks[] = {2500.0, 20000.0};
  for (int c = 0; c < 2; c++) {
    limb_model* m = block(masses[c], 0.0, 0.8, ks[c], 0.0);
    sim* s = start(m, NULL);
    steps(s, 3000);
    const sim_contacts_out* o = sim_contacts(s);
    double mg = masses[c] * G, want = mg / ks[c];
    printf("# block %.1f kg on k = %.0f N/m: depth %.6g m (m g/k %.6g m, %.2e off), fy %.9g N (m g %.9g N, %.1e off)\n",
           masses[c], ks[c], o->depth[0], want, o->depth[0] / want - 1, o->force[1], mg, o->force[1] / mg - 1);
    assert_true(fabs(o->depth[0] / want - 1) < 0.02);
    assert_true(fabs(o->force[1] / mg - 1) < 1e-6);
    assert_true(o->on[0] == 1.0);
    // the body's ground reaction is its one contact's, centred under it
    int b = limb_body(m, "block");
    assert_near(o->grf[3 * b + 1], o->force[1], 1e-12);
    assert_near(o->cop[3 * b], sim_kin(s)->x[3 * b], 1e-9);
    sim_free(s);
    limb_free(m);
  }
}

// sliding on the ground: it decelerates at mu g (within 1 %), mu a coefficient (Approx1)
static void slides_at_mu_g(void** state) {
  (void)state;
  const double mu = 0.5;
  limb_model* m = block(0.5, 0.0, mu, 2500.0, 0.0);
  sim* s = start(m, NULL);
  steps(s, 1000);
  int jx = limb_joint(m, "block_x");
  sim_joint_torque(s)[jx] = 10.0;  // a push along the slide [N], then let it slide
  steps(s, 200);
  sim_joint_torque(s)[jx] = 0.0;
  steps(s, 20);
  double v0 = sim_qd(s)[jx];
  steps(s, 100);
  double v1 = sim_qd(s)[jx];
  double decel = (v0 - v1) / 0.1;
  printf("# sliding at %.3f m/s with mu %.1f: deceleration %.6g m/s^2 (mu g %.6g, %.1e off)\n", v0, mu, decel, mu * G,
         decel / (mu * G) - 1);
  assert_true(v1 > 0.5);  // still sliding
  assert_true(fabs(decel / (mu * G) - 1) < 0.01);
  sim_free(s);
  limb_free(m);
}

// on a belt at v, a resting body is carried at v (backwards, against the walking direction)
static void belt_carries_at_its_speed(void** state) {
  (void)state;
  static const double belts[] = {0.5, 1.2};
  for (int c = 0; c < 2; c++) {
    limb_model* m = block(0.5, 0.0, 0.8, 2500.0, belts[c]);
    sim* s = start(m, NULL);
    steps(s, 1000);
    double v = sim_qd(s)[limb_joint(m, "block_x")];
    printf("# belt %.2f m/s: the block moves at %.9f m/s\n", belts[c], v);
    assert_true(fabs(v + belts[c]) < 1e-6);
    sim_free(s);
    limb_free(m);
  }
}

// The sled and the cat's limb dropped from 2 cm onto the ground, muscles and damping off, the
// belt still: kinetic + gravitational + the contact springs' 1/2 k depth^2 + the joint
// springs' (the sled's x and y, the MTP's) never rises by more than 1e-6 J in a step, and
// falls over every step in which a pad lands. The hip, knee and ankle get springs of
// 1 N m/rad about their initial angles (overrides), so that the passive limb bounces on them
// instead of folding onto its stops: ODE corrects a stop's overshoot with ERP, which does add
// energy (up to 2e-4 J in a step here), and stops are not what this test measures.
static void drop_never_gains_energy(void** state) {
  (void)state;
  const char* keys[] = {"hip_flexion.stiffness", "knee_extension.stiffness", "ankle_extension.stiffness"};
  const double values[] = {1.0, 1.0, 1.0};
  diag err;
  limb_model* m = limb_load_overrides(SINEW_ROOT "/limbs/cat_hindlimb_ground.xml", keys, values, 3, &err);
  if (!m) fail_msg("%s", err.msg);
  assert_true(m->ground_belt == 0.0);
  double q0[16];
  for (int j = 0; j < m->njoint; j++) q0[j] = m->joint_init[j];
  q0[limb_joint(m, "pelvis_y")] = 0.02;  // the pads 2 cm above the ground (they touch at 0)
  sim_options opt = {.dt = 1e-3, .muscles_off = 1, .no_damping = 1};
  sim* s = sim_new(m, q0, &opt, &err);
  if (!s) fail_msg("%s", err.msg);
  const sim_contacts_out* o = sim_contacts(s);
  double worst = -INFINITY, e_start = sim_energy(s);
  int landings = 0, was_on[2] = {0, 0};
  for (int k = 0; k < 2000; k++) {
    double e = sim_energy(s);
    if (sim_step(s, &err)) fail_msg("%s", err.msg);
    double de = sim_energy(s) - e;
    worst = fmax(worst, de);
    for (int c = 0; c < m->ncontact; c++) {
      int on = o->on[c] != 0.0;
      if (on && !was_on[c]) {
        landings++;
        if (!(de < 0.0)) fail_msg("t=%.3f s: contact '%s' landed and the energy rose by %.3g J", sim_time(s), m->contact_name[c], de);
      }
      was_on[c] = on;
    }
  }
  printf("# drop from 2 cm, 2 s: %d landings, the largest rise in a step %.3g J, energy %.6f -> %.6f J\n", landings,
         worst, e_start, sim_energy(s));
  assert_true(landings >= 2);
  assert_true(worst <= 1e-6);
  assert_true(sim_energy(s) < e_start);
  sim_free(s);
  limb_free(m);
}

// a state taken mid-stance restores into another sim, which then goes on bit for bit
static void ground_state_restores(void** state) {
  (void)state;
  diag err;
  limb_model* m = limb_load(SINEW_ROOT "/limbs/cat_hindlimb_ground.xml", &err);
  assert_non_null(m);
  sim *a = start(m, NULL), *b = start(m, NULL);
  steps(a, 300);
  void* buf = malloc(sim_state_size(a));
  sim_save(a, buf);
  assert_int_equal(sim_restore(b, buf, &err), 0);
  free(buf);
  const sim_contacts_out *oa = sim_contacts(a), *ob = sim_contacts(b);
  size_t n = sizeof(double) * (size_t)(5 * m->ncontact + 6 * m->nbody);
  assert_memory_equal(oa->force, ob->force, n);
  for (int k = 0; k < 300; k++) {
    steps(a, 1);
    steps(b, 1);
    assert_memory_equal(sim_q(a), sim_q(b), sizeof(double) * (size_t)m->njoint);
    assert_memory_equal(oa->force, ob->force, n);
  }
  sim_free(a);
  sim_free(b);
  limb_free(m);
}

// a limb file whose line 5 holds in_leg (inside the leg body) and whose line 8 on holds top
static void bad_ground(const char* in_leg, const char* top, int line, const char* what) {
  char text[4096];
  snprintf(text, sizeof text,
           "<limb name=\"bad\" planar=\"true\" fiber_types=\"%s/muscles/fiber_types.xml\">\n"  // 1
           "  <body name=\"base\">\n"                                                          // 2
           "    <body name=\"leg\" mass=\"0.5\" com=\"0 -0.1 0\" inertia=\"1e-3 1e-3 1e-3\">\n"  // 3
           "      <joint name=\"hip\" axis=\"0 0 1\" range=\"-90 90\"/>\n"                      // 4
           "%s\n"                                                                               // 5
           "    </body>\n"                                                                      // 6
           "  </body>\n"                                                                        // 7
           "%s\n"                                                                               // 8
           "</limb>\n",
           SINEW_ROOT, in_leg, top);
  char path[256];
  snprintf(path, sizeof path, "%s/bad_ground.xml", scratch_dir);
  FILE* f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  diag err = {0};
  limb_model* m = limb_load(path, &err);
  if (m) fail_msg("no error for %s%s", in_leg, top);
  assert_string_equal(err.file, path);
  if (err.line != line) fail_msg("line %d, want %d (%s)", err.line, line, err.msg);
  if (!strstr(err.msg, what)) fail_msg("'%s' lacks '%s'", err.msg, what);
  // and from the command line: exit 2, the file and line named, nothing written
  char args[512];
  snprintf(args, sizeof args, "run %s --duration 0.01 --out %s/out_bad", path, scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  char want[300];
  snprintf(want, sizeof want, "%s:%d: ", path, line);
  assert_stderr_has(want);
  char out[300];
  snprintf(out, sizeof out, "%s/out_bad", scratch_dir);
  FILE* fo = fopen(out, "r");
  if (fo) fclose(fo);
  assert_null(fo);
}

// contact values out of range, a contact on an unknown body, a support on a non-root body
static void ground_faults_name_file_and_line(void** state) {
  (void)state;
  bad_ground("      <support axes=\"x y\"/>", "", 5, "body 'leg': a <support> goes on the root body");
  bad_ground("", "  <ground mu=\"-0.5\"/>", 8, "<ground>: field 'mu' must be in [0, 10]");
  bad_ground("", "  <ground stiffness=\"0\"/>", 8, "<ground>: field 'stiffness' must be in [1, 1e+07] N/m");
  bad_ground("", "  <ground damping=\"-1\"/>", 8, "<ground>: field 'damping' must be in [0, 100000] N s/m");
  bad_ground("", "  <ground belt=\"50\"/>", 8, "<ground>: field 'belt' must be in [-20, 20] m/s");
  bad_ground("", "  <ground/><contact name=\"pad\" body=\"foot\" pos=\"0 0 0\" radius=\"0.01\"/>", 8,
             "contact 'pad': field 'body': unknown body 'foot'");
  bad_ground("", "  <ground/><contact name=\"pad\" body=\"leg\" pos=\"0 0 0\" radius=\"2\"/>", 8,
             "contact 'pad': field 'radius' must be in [0.0001, 1] m, got 2 m");
  bad_ground("", "  <ground/><contact name=\"pad\" body=\"leg\" pos=\"0 0 0\" radius=\"0.01\" stiffness=\"1e9\"/>", 8,
             "contact 'pad': field 'stiffness' must be in [1, 1e+07] N/m");
  bad_ground("", "  <contact name=\"pad\" body=\"leg\" pos=\"0 0 0\" radius=\"0.01\"/>", 8,
             "contact 'pad': contacts need a <ground>");
  bad_ground("", "  <ground/><contact name=\"pad\" body=\"base\" pos=\"0 0 0\" radius=\"0.01\"/>", 8,
             "contact 'pad': the body 'base' is fixed");
}

// Driven into the ground at speed (a 1e4 N push down the block's slide): the run either goes
// on with finite forces or stops with a runaway error naming the contact, never writing a
// value that is not finite.
static void driven_through_the_ground(void** state) {
  (void)state;
  limb_model* m = block(0.5, 0.05, 0.8, 2500.0, 0.0);
  sim* s = start(m, NULL);
  const sim_contacts_out* o = sim_contacts(s);
  sim_joint_torque(s)[limb_joint(m, "block_y")] = -1e4;
  diag err;
  int failed = 0;
  for (int k = 0; k < 2000 && !failed; k++) {
    if (sim_step(s, &err)) {
      failed = 1;
      break;
    }
    for (int i = 0; i < 3; i++) assert_true(isfinite(o->force[i]));
    assert_true(isfinite(o->depth[0]));
  }
  printf("# pushed down with 1e4 N: %s\n", failed ? err.msg : "finite throughout");
  if (failed) assert_non_null(strstr(err.msg, "contact 'pad': runaway"));
  sim_free(s);
  limb_free(m);
  // the same through sinew run and a perturbation table: exit 1, the time and the contact
  // named, nothing written
  char table[256], args[768];
  snprintf(table, sizeof table, "%s/push.csv", scratch_dir);
  FILE* f = fopen(table, "w");
  assert_non_null(f);
  fputs("t,block_y.torque\n0,-10000\n1,-10000\n", f);
  fclose(f);
  snprintf(args, sizeof args, "run %s/block.xml --perturb %s --duration 1 --out %s/out_push", scratch_dir, table,
           scratch_dir);
  assert_int_equal(run_sinew(args), 1);
  assert_stderr_has("contact 'pad': runaway");
  assert_stderr_has("t=0.00");
  char out[300];
  snprintf(out, sizeof out, "%s/out_push", scratch_dir);
  FILE* fo = fopen(out, "r");
  if (fo) fclose(fo);
  assert_null(fo);
}

// A 3-D limb on the ground: a rod on a hinge about x, leaning so that its tip rests on the
// plane, held by the contact's normal force and its friction (two directions in 3-D: the
// walking axis and the one across it). At rest the contact's moment about the hinge balances
// gravity's, and the friction stays within mu times the normal force.
static void three_d_contact_holds_a_leaning_rod(void** state) {
  (void)state;
  char text[2048];
  snprintf(text, sizeof text,
           "<limb name=\"rod3d\" planar=\"false\" gravity=\"0 -9.8066 0\" fiber_types=\"%s/muscles/fiber_types.xml\">\n"
           "  <body name=\"base\" pos=\"0 0.2 0\">\n"
           "    <body name=\"rod\" mass=\"0.4\" com=\"0 -0.1 0\" inertia=\"1.4e-3 1e-5 1.4e-3\">\n"
           "      <joint name=\"lean\" axis=\"1 0 0\" range=\"-80 80\" init=\"30\"/>\n"
           "    </body>\n"
           "  </body>\n"
           "  <ground height=\"0.02\" stiffness=\"20000\" damping=\"40\"/>\n"
           "  <contact name=\"tip\" body=\"rod\" pos=\"0 -0.2 0\" radius=\"0.005\"/>\n"
           "</limb>\n",
           SINEW_ROOT);
  limb_model* m = load_text("rod3d.xml", text);
  sim* s = start(m, NULL);
  steps(s, 3000);
  const sim_contacts_out* o = sim_contacts(s);
  const double mg = 0.4 * G;
  const limb_kin* k = sim_kin(s);
  int b = limb_body(m, "rod");
  const double* R = &k->R[9 * b];  // the hinge is the rod's origin
  // the tip's point on the ground (the sphere's lowest) and the COM, from the hinge
  double tip[3] = {R[1] * -0.2, R[4] * -0.2, R[7] * -0.2}, com[3] = {R[1] * -0.1, R[4] * -0.1, R[7] * -0.1};
  tip[1] -= 0.005;
  const double* f = o->force;
  double moment = tip[1] * f[2] - tip[2] * f[1] + com[2] * mg;  // about x: contact + gravity
  printf("# 3-D rod leaning on its tip at %.2f deg: f = (%.2e, %.5f, %.5f) N; moment about the hinge %.2e N m "
         "(gravity's %.4f)\n",
         sim_q(s)[0] / SINEW_DEG, f[0], f[1], f[2], moment, com[2] * mg);
  assert_true(o->on[0] == 1.0);
  assert_true(fabs(moment) < 1e-4 * fabs(com[2] * mg));
  assert_true(fabs(f[0]) < 1e-6);
  assert_true(fabs(o->force[2]) <= m->ground_mu * o->force[1] + 1e-9);  // friction within the cone's bound
  assert_true(fabs(sim_qd(s)[0]) < 1e-6);
  sim_free(s);
  limb_free(m);
}

// A file's own slide with a spring (type="slide", stiffness, damping: ODE's soft stop at its
// rest position): a block hanging from it settles m g / k below the rest, the spring's law.
static void slide_spring_settles_at_mg_over_k(void** state) {
  (void)state;
  char text[2048];
  snprintf(text, sizeof text,
           "<limb name=\"hang\" planar=\"true\" fiber_types=\"%s/muscles/fiber_types.xml\">\n"
           "  <body name=\"base\">\n"
           "    <body name=\"block\" mass=\"0.3\" com=\"0 0 0\" inertia=\"1e-4 1e-4 1e-4\">\n"
           "      <joint name=\"drop\" type=\"slide\" axis=\"0 1 0\" range=\"-0.5 0.5\" init=\"0\" rest=\"0.1\"\n"
           "             stiffness=\"400\" damping=\"3\"/>\n"
           "    </body>\n"
           "  </body>\n"
           "</limb>\n",
           SINEW_ROOT);
  limb_model* m = load_text("hang.xml", text);
  assert_true(m->joint_type[0] == LIMB_SLIDE);
  sim* s = start(m, NULL);
  steps(s, 5000);
  const double want = 0.1 - 0.3 * G / 400.0;
  printf("# a 0.3 kg block on a 400 N/m slide spring: q %.12f m (rest - m g / k = %.12f m), qd %.1e m/s\n", sim_q(s)[0],
         want, sim_qd(s)[0]);
  assert_near(sim_q(s)[0], want, 1e-9);
  assert_true(fabs(sim_qd(s)[0]) < 1e-9);
  sim_free(s);
  limb_free(m);
}

int main(void) {
  if (scratch_dir_make("ground")) return 1;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(rests_at_mg_over_k),
      cmocka_unit_test(slides_at_mu_g),
      cmocka_unit_test(belt_carries_at_its_speed),
      cmocka_unit_test(drop_never_gains_energy),
      cmocka_unit_test(ground_state_restores),
      cmocka_unit_test(ground_faults_name_file_and_line),
      cmocka_unit_test(driven_through_the_ground),
      cmocka_unit_test(three_d_contact_holds_a_leaning_rod),
      cmocka_unit_test(slide_spring_settles_at_mg_over_k),
  };
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  scratch_dir_remove();
  return rc;
}
