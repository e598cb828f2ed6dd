// sim.c - the ODE bridge: bodies, hinges with limits and damping, muscle forces along paths.
#include "sinew/units.h"
#include "sim.h"

#include "spindle.h"

#include <math.h>
#include <ode/ode.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct sim {
  const limb_model* m;
  dWorldID world;
  dBodyID* body;                // ODE body per limb body; NULL for the fixed root   (nbody)
  dJointID* joint;              //                                                   (njoint)
  // ODE's own state of each body, where ODE keeps it (fixed for the body's life; NULL for the
  // root): orientation quaternion, rotation (3 x 4 rows), angular velocity, position  (nbody each)
  const dReal **body_q, **body_R, **body_w, **body_x;
  double* hinge;                // per hinge, copies of what ODE keeps in the joint: the axis in
                                // body 1's frame, 1 if the next is the identity (else 0), the
                                // initial relative rotation                        (njoint x 8)
  int hinge_inline;             // 1: read_kin computes the hinge angles from hinge (the copies
                                // checked against dJointGetHingeAngle at build); 0: asks ODE
  vm_data* vm;
  vm_afferents* aff;            // spindles, tendon organs, energetics
  limb_kin* kin;
  limb_path* path;
  double* com;                  // COM of each body in the world, this step         (nbody x 3)
  double *q, *qd;               // joint coordinates and rates of this instant      (njoint each)
  double* torque;               // input: external torque about each hinge [N m]    (njoint)
  int kinematic;                // 1: q, qd prescribed (sim_set_kinematics), no dynamics
  int* aff_some;                // with no_afferents: the muscles whose spindles, then those
  int n_spindle_some, n_organ_some;  // whose tendon organs, are still needed (reflex sources)
  double* load;                 // muscle force and torque about the COM, per body  (nbody x 6)
  double* stop;                 // per hinge: phi at the low and high stops, and the cosines
                                // and sines of both                               (njoint x 6)
  int* stop_armed;              // > 0 while ODE holds the hinge's stops (arm_stops)  (njoint)
  double t, dt;
  long steps;
  int failed;                   // a step failed: the state is no longer meaningful
  int muscles_off, no_damping, no_afferents, stops_always_armed, bodies_only;
  int acquired;                 // holds a share of ODE's process-wide set-up (ode_acquire)
  dThreadingImplementationID threading;  // the world's own (ODE's default is shared)
  // ground contact (limb.h): a sphere geom per contact, the ground plane, the contact joints
  // of this step and their feedback, and what the instant reports
  dGeomID* contact_geom;        //                                                   (ncontact)
  dGeomID ground;
  dJointGroupID contact_group;
  dJointFeedback* feedback;     //                                                   (ncontact)
  int* contact_joined;          // 1 if the step made the contact's joint            (ncontact)
  sim_contacts_out contacts;
  double* contact_buf;          // the contacts' outputs, then read_contacts' scratch cop_acc
  double* cop_acc;              //                                                   (nbody x 4)
  // joints whose spring (and damper) ODE integrates implicitly (joint_spring_mode): a slide's own
  // stops, or a hinge's angular motor
  unsigned char* spring_mode;   // 0 explicit (or none), 1 a slide's stops, 2 a hinge's AMotor (njoint)
  dJointID* amotor;             //                                                   (njoint)
  // a <support>'s sled (joints 0 .. support_body - 1, the root at body support_body): ODE's
  // planar joint on the root, not a chain of carriages and slides (see sled_joint)
  dJointID plane;
  double sled_base[3];          // the root's origin with every sled coordinate at 0 [m]
};

// The sled of a <support> in a planar limb: the carriages of the model's chain (world ->
// x -> y -> pitch) are massless and have no ODE body; the root gets ODE's planar joint
// (dJointCreatePlane2D: z, and the rotations about x and y, held), its pitch held by the
// joint's angular velocity motor when the support does not free it. 3 or 4 constraint rows
// where two slides and a carriage were 10 and a body: the LCP, cubic in its rows, was most
// of a standing cat's step. The sled's coordinates are read off the root's pose, and its
// springs, dampers, lift and external forces act at the root's origin (explicit: the sled's
// spring-mass frequencies are ~10 rad/s, h omega = 0.01; no ODE stops hold its range).
static int sled_joint(const limb_model* m, int j) { return j < m->support_body; }

// Contacts are found CONTACT_MARGIN before they touch (a sphere that much larger meets the
// plane) and joined with their gap as an approach speed allowed, no force while it stays open: a
// sphere that would close the gap within the step lands on the plane instead of inside it,
// so the contact spring's work starts exactly at touch and the stored energy ½ k depth²
// never appears from nowhere (sim_energy). 5 mm covers 5 m/s at the 1 ms step.
#define CONTACT_MARGIN 5e-3
#define CONTACT_FORCE_MAX 1e6   // [N]: a larger contact force is a runaway
#define CONTACT_DEPTH_MAX 0.2   // [m]: a deeper contact is a runaway (the limb went through the ground)

static int read_contacts(sim* s, diag* err);

// ODE reports a broken contract through dError (then exit) or dDebug (then abort), with no
// user pointer, and its handlers are process-wide. While any sim exists, sinew's handlers are
// installed (the first sim saves the host's, the last one freed puts them back, under a
// lock); a handler called inside a sim's call into ODE jumps back to that call, whose thread
// set the jump target, so an ODE error becomes a returned error naming the sim, not the end
// of the process. A call from elsewhere (the host's own use of ODE) goes to the host's
// handler as before. ODE's per-thread data is allocated in each thread that steps a sim.
static pthread_mutex_t ode_lock = PTHREAD_MUTEX_INITIALIZER;
static int ode_users;                               // live sims, under ode_lock
static dMessageFunction *host_error, *host_debug;   // the host's handlers, under ode_lock
static _Thread_local sigjmp_buf* ode_jump;
static _Thread_local char ode_text[240];
static _Thread_local int ode_thread_ready;

static void ode_catch(int num, const char* fmt, va_list ap, dMessageFunction* host, const char* what) {
  if (ode_jump) {
    int n = snprintf(ode_text, sizeof ode_text, "ODE %s %d: ", what, num);
    if (n > 0 && (size_t)n < sizeof ode_text) vsnprintf(ode_text + n, sizeof ode_text - (size_t)n, fmt, ap);
    siglongjmp(*ode_jump, 1);
  }
  if (host) {
    host(num, fmt, ap);
  } else {
    fprintf(stderr, "ODE %s %d: ", what, num);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
  }
}

static void ode_error(int num, const char* fmt, va_list ap) { ode_catch(num, fmt, ap, host_error, "error"); }
static void ode_debug(int num, const char* fmt, va_list ap) { ode_catch(num, fmt, ap, host_debug, "internal error"); }

static void ode_acquire(void) {
  pthread_mutex_lock(&ode_lock);
  if (ode_users++ == 0) {
    dInitODE2(0);
    host_error = dGetErrorHandler();
    host_debug = dGetDebugHandler();
    dSetErrorHandler(ode_error);
    dSetDebugHandler(ode_debug);
  }
  pthread_mutex_unlock(&ode_lock);
}

static void ode_release(dWorldID world, dThreadingImplementationID threading) {
  pthread_mutex_lock(&ode_lock);
  if (world) dWorldDestroy(world);  // destroys its bodies and joints
  if (threading) dThreadingFreeImplementation(threading);
  if (--ode_users == 0) {
    dSetErrorHandler(host_error);
    dSetDebugHandler(host_debug);
    dCloseODE();
  }
  pthread_mutex_unlock(&ode_lock);
}

typedef struct {
  sigjmp_buf* outer;
} ode_saved;

static void ode_guard_enter(ode_saved* sv, sigjmp_buf* jb) {
  if (!ode_thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    ode_thread_ready = 1;
  }
  sv->outer = ode_jump;
  ode_jump = jb;
}

static void ode_guard_leave(const ode_saved* sv) { ode_jump = sv->outer; }

static void to_ode_rotation(const double* R, dMatrix3 out) {
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) out[4 * i + j] = R[3 * i + j];
    out[4 * i + 3] = 0.0;
  }
}

// a joint's stops (ODE keeps lo <= hi: callers widen low first, narrow high last)
static void set_stops(sim* s, int j, double lo, double hi) {
  if (s->m->joint_type[j] == LIMB_SLIDE) {
    dJointSetSliderParam(s->joint[j], dParamLoStop, lo);
    dJointSetSliderParam(s->joint[j], dParamHiStop, hi);
  } else {
    dJointSetHingeParam(s->joint[j], dParamLoStop, lo);
    dJointSetHingeParam(s->joint[j], dParamHiStop, hi);
  }
}

// place every ODE body where the limb's forward kinematics puts it (COM = ODE body origin)
static void place_bodies(sim* s, const limb_kin* k) {
  const limb_model* m = s->m;
  for (int b = 1; b < m->nbody; b++) {
    if (!s->body[b]) continue;  // a sled's carriage
    double c[3];
    const double* R = &k->R[9 * b];
    const double* com = &m->body_com[3 * b];
    for (int i = 0; i < 3; i++) c[i] = k->x[3 * b + i] + R[3 * i] * com[0] + R[3 * i + 1] * com[1] + R[3 * i + 2] * com[2];
    dMatrix3 Ro;
    to_ode_rotation(R, Ro);
    dBodySetPosition(s->body[b], c[0], c[1], c[2]);
    dBodySetRotation(s->body[b], Ro);
    dBodySetLinearVel(s->body[b], 0, 0, 0);
    dBodySetAngularVel(s->body[b], 0, 0, 0);
  }
}

// The hinge angle and rate as dJointGetHingeAngle and dJointGetHingeAngleRate compute them
// (ODE 0.16: getHingeAngle, getHingeAngleFromRelativeQuat, dQMultiply1/2/3), operation for
// operation and so bit for bit, from the bodies' own state and the joint's copied axis and
// initial rotation: the calls' type checks, asserts and nesting were ~300 instructions of an
// arm step. Joint j joins body j + 1 (ODE's body 1) to its parent (body 2, or the world).
// ODE's dQMultiply1: r = conj(qa) qb, in its order of operations
static inline void q_multiply1(double* r, const double* qa, const double* qb) {
  r[0] = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3];
  r[1] = qa[0] * qb[1] - qa[1] * qb[0] - qa[2] * qb[3] + qa[3] * qb[2];
  r[2] = qa[0] * qb[2] - qa[2] * qb[0] - qa[3] * qb[1] + qa[1] * qb[3];
  r[3] = qa[0] * qb[3] - qa[3] * qb[0] - qa[1] * qb[2] + qa[2] * qb[1];
}

static double hinge_angle(const sim* s, int j) {
  const int b = j + 1, p = s->m->body_parent[b];
  const double *a = &s->hinge[8 * j], *qi = a + 4, *q1 = s->body_q[b];
  double r[4];
  if (a[3] != 0.0) {
    // qi is (1, +-0, +-0, +-0) (sim_build sets every axis at hinge angle 0, all bodies
    // unturned): its product is the identity but for the signs of zero components, which
    // reach theta through nothing but squares, a test >= 0 and atan2(|v|, +-w) with |v| > 0
    // when w is 0 (a unit quaternion), so the same theta with one product fewer
    if (p > 0) {
      q_multiply1(r, q1, s->body_q[p]);
    } else {
      r[0] = q1[0];
      r[1] = -q1[1];
      r[2] = -q1[2];
      r[3] = -q1[3];
    }
  } else if (p > 0) {
    double qq[4];
    q_multiply1(qq, q1, s->body_q[p]);
    r[0] = qq[0] * qi[0] + qq[1] * qi[1] + qq[2] * qi[2] + qq[3] * qi[3];
    r[1] = qq[1] * qi[0] - qq[0] * qi[1] - qq[2] * qi[3] + qq[3] * qi[2];
    r[2] = qq[2] * qi[0] - qq[0] * qi[2] - qq[3] * qi[1] + qq[1] * qi[3];
    r[3] = qq[3] * qi[0] - qq[0] * qi[3] - qq[1] * qi[2] + qq[2] * qi[1];
  } else {
    r[0] = q1[0] * qi[0] - q1[1] * qi[1] - q1[2] * qi[2] - q1[3] * qi[3];
    r[1] = -q1[0] * qi[1] - q1[1] * qi[0] + q1[2] * qi[3] - q1[3] * qi[2];
    r[2] = -q1[0] * qi[2] - q1[2] * qi[0] + q1[3] * qi[1] - q1[1] * qi[3];
    r[3] = -q1[0] * qi[3] - q1[3] * qi[0] + q1[1] * qi[2] - q1[2] * qi[1];
  }
  double sint2 = sqrt(r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
  double theta = r[1] * a[0] + r[2] * a[1] + r[3] * a[2] >= 0 ? 2 * atan2(sint2, r[0]) : 2 * atan2(sint2, -r[0]);
  const double pi = SINEW_PI;  // ODE's M_PI
  if (theta > pi) theta -= 2 * pi;
  return -theta;
}

static double hinge_rate(const sim* s, int j) {
  const int b = j + 1, p = s->m->body_parent[b];
  const double *a = &s->hinge[8 * j], *R = s->body_R[b], *w = s->body_w[b];
  double ax0 = R[0] * a[0] + R[1] * a[1] + R[2] * a[2];
  double ax1 = R[4] * a[0] + R[5] * a[1] + R[6] * a[2];
  double ax2 = R[8] * a[0] + R[9] * a[1] + R[10] * a[2];
  double rate = ax0 * w[0] + ax1 * w[1] + ax2 * w[2];
  if (p > 0) {
    const double* w2 = s->body_w[p];
    rate -= ax0 * w2[0] + ax1 * w2[1] + ax2 * w2[2];
  }
  return rate;
}

// What dJointSetHingeAxis(joint j, axis) keeps (ODE 0.16 setAxes and
// dxJointHinge::computeInitialRelativeRotation), computed the same way from the same bodies:
// call right after it, before the bodies move.
static void hinge_copy(sim* s, int j, const double* axis) {
  const int b = j + 1, p = s->m->body_parent[b];
  double* h = &s->hinge[8 * j];
  dVector3 n = {axis[0], axis[1], axis[2], 0};
  dNormalize3(n);
  dMultiply1_331(h, dBodyGetRotation(s->body[b]), n);
  const dReal* q1 = dBodyGetQuaternion(s->body[b]);
  if (p > 0) {
    dQMultiply1(h + 4, q1, dBodyGetQuaternion(s->body[p]));
  } else {
    h[4] = q1[0];
    h[5] = -q1[1];
    h[6] = -q1[2];
    h[7] = -q1[3];
  }
  h[3] = h[4] == 1.0 && h[5] == 0.0 && h[6] == 0.0 && h[7] == 0.0;  // hinge_angle's shortcut
}

// Use the copies only if they give ODE's own angles and rates, bit for bit, at this instant
// (ODE flags a joint attached to the world first as reversed; sim_build never does that).
static void hinge_check(sim* s) {
  s->hinge_inline = 0;
  for (int j = 0; j < s->m->njoint; j++) {
    if (s->m->joint_type[j] == LIMB_SLIDE || sled_joint(s->m, j)) continue;  // read from ODE in any case
    double mine[2] = {hinge_angle(s, j), hinge_rate(s, j)};
    double ode[2] = {dJointGetHingeAngle(s->joint[j]), dJointGetHingeAngleRate(s->joint[j])};
    if (memcmp(mine, ode, sizeof mine)) return;
  }
  s->hinge_inline = 1;
}

// The instant's kinematics. The joint coordinates are read from ODE's hinges, and the bodies
// placed from them by the limb's own forward kinematics: the paths (and so lmt, vmt and the
// muscles' input) are then exactly those of q and qd, as sinew moment-arms computes them.
// ODE's maximal coordinates drift off the hinges by ~1e-5 m at speed, and its error
// correction adds velocities of ERP * drift / dt (~1e-2 m/s), which would otherwise reach
// vmt. The COMs, about which the loads act, stay ODE's own.
// the sled's coordinates from the root's pose: its origin (COM less R com) from the base along
// each slide's axis, its pitch the turn about z; rates from the origin's velocity and omega
static void read_sled(sim* s) {
  const limb_model* m = s->m;
  const int r = m->support_body;
  const dReal *R = s->body_R[r], *x = s->body_x[r], *w = s->body_w[r], *v = dBodyGetLinearVel(s->body[r]);
  const double* com = &m->body_com[3 * r];
  double rc[3], o[3], vo[3];
  for (int i = 0; i < 3; i++) rc[i] = R[4 * i] * com[0] + R[4 * i + 1] * com[1] + R[4 * i + 2] * com[2];
  for (int i = 0; i < 3; i++) o[i] = x[i] - rc[i];
  // v_origin = v_com + omega x (origin - com) = v_com - omega x rc
  vo[0] = v[0] - (w[1] * rc[2] - w[2] * rc[1]);
  vo[1] = v[1] - (w[2] * rc[0] - w[0] * rc[2]);
  vo[2] = v[2] - (w[0] * rc[1] - w[1] * rc[0]);
  for (int j = 0; j < r; j++) {
    const double* a = &m->joint_axis[3 * j];
    if (m->joint_type[j] == LIMB_SLIDE) {
      s->q[j] = (o[0] - s->sled_base[0]) * a[0] + (o[1] - s->sled_base[1]) * a[1] + (o[2] - s->sled_base[2]) * a[2];
      s->qd[j] = vo[0] * a[0] + vo[1] * a[1] + vo[2] * a[2];
    } else {  // the pitch: the root's turn about z (the sled's rotation is the pitch alone)
      s->q[j] = atan2(R[4], R[0]);
      s->qd[j] = w[2];
    }
  }
}

static void read_kin(sim* s) {
  const limb_model* m = s->m;
  if (m->support_body > 0) read_sled(s);
  for (int j = m->support_body; j < m->njoint; j++) {
    if (m->joint_type[j] == LIMB_SLIDE) {
      s->q[j] = dJointGetSliderPosition(s->joint[j]) / m->joint_sign[j];
      s->qd[j] = dJointGetSliderPositionRate(s->joint[j]) / m->joint_sign[j];
    } else if (s->hinge_inline) {
      s->q[j] = (hinge_angle(s, j) - m->joint_offset[j]) / m->joint_sign[j];
      s->qd[j] = hinge_rate(s, j) / m->joint_sign[j];
    } else {
      s->q[j] = (dJointGetHingeAngle(s->joint[j]) - m->joint_offset[j]) / m->joint_sign[j];
      s->qd[j] = dJointGetHingeAngleRate(s->joint[j]) / m->joint_sign[j];
    }
  }
  limb_forward(m, s->q, s->qd, s->kin);
  for (int b = 1; b < m->nbody; b++) {
    if (!s->body[b]) continue;
    const dReal* p = s->body_x[b];
    for (int i = 0; i < 3; i++) s->com[3 * b + i] = p[i];
  }
}

// The posture q0 (NULL: the model's init) at rest, at t = 0: bodies placed, every stop armed,
// muscles at rest and at passive equilibrium, spindles at static equilibrium for the limb
// file's drives, energy 0. What sim_new and sim_reset share.
static int sim_posture(sim* s, const double* q0, diag* err) {
  const limb_model* m = s->m;
  double* q = s->q;
  for (int j = 0; j < m->njoint; j++) q[j] = q0 ? q0[j] : m->joint_init[j];
  limb_forward(m, q, NULL, s->kin);
  place_bodies(s, s->kin);
  for (int j = 0; j < m->njoint; j++) {
    const double* st = &s->stop[6 * j];
    if (!sled_joint(m, j)) set_stops(s, j, st[0], st[1]);
    s->stop_armed[j] = 1;
    s->torque[j] = 0.0;
  }
  s->t = 0.0;
  s->steps = 0;
  s->failed = 0;
  s->kinematic = 0;
  read_kin(s);
  if (m->ncontact > 0) {
    for (int c = 0; c < m->ncontact; c++) s->contact_joined[c] = 0;
    if (read_contacts(s, err)) return -1;
  }
  // the full evaluation (every point, for drawing), then the step's own, whose summation
  // order every later instant has
  limb_path_eval(m, s->kin, s->path);
  limb_path_update(m, s->kin, s->path);
  if (m->nmuscle == 0) return 0;
  vm_data_init(m->vm, s->vm);
  for (int i = 0; i < m->nmuscle; i++) {
    s->vm->drive[i] = VM_DRIVE_EXCITATION;
    s->vm->lmt[i] = s->path->lmt[i];
    s->vm->vmt[i] = 0.0;
    if (vm_equilibrate(m->vm, s->vm, i)) {
      return diag_set(err, m->file, 0, "muscle '%s': path length %.6g m at the initial posture has no passive equilibrium",
                      m->muscle_name[i], s->path->lmt[i]);
    }
  }
  for (int i = 0; i < m->nmuscle; i++) {
    s->aff->gamma_dynamic[i] = m->gamma_dynamic[i];
    s->aff->gamma_static[i] = m->gamma_static[i];
  }
  vm_afferents_init(s->aff, m->vm, s->vm);
  return 0;
}

// everything of sim_new that calls ODE; -1 with err (the caller frees s)
static int sim_build(sim* s, const limb_model* m, const double* q0, const sim_options* opt, diag* err) {
  s->m = m;
  s->dt = opt && opt->dt > 0 ? opt->dt : 1e-3;
  s->muscles_off = opt ? opt->muscles_off : 0;
  s->no_damping = opt ? opt->no_damping : 0;
  s->no_afferents = opt ? opt->no_afferents : 0;
  s->stops_always_armed = opt ? opt->stops_always_armed : 0;
  s->bodies_only = opt ? opt->bodies_only : 0;
  s->world = dWorldCreate();
  // a threading implementation of the world's own: ODE's default one is process-wide and
  // unlocked, so two worlds stepped at once from two threads would share its job lists
  s->threading = dThreadingAllocateSelfThreadedImplementation();
  if (!s->threading) return diag_set(err, m->file, 0, "out of memory");
  dWorldSetStepThreadingImplementation(s->world, dThreadingImplementationGetFunctions(s->threading), s->threading);
  dWorldSetGravity(s->world, m->gravity[0], m->gravity[1], m->gravity[2]);
  s->body = calloc((size_t)m->nbody, sizeof *s->body);
  s->joint = calloc((size_t)(m->njoint > 0 ? m->njoint : 1), sizeof *s->joint);
  s->kin = limb_kin_new(m);
  s->path = limb_path_new(m);
  s->vm = m->nmuscle > 0 ? vm_data_new(m->vm) : NULL;
  s->aff = m->nmuscle > 0 ? vm_afferents_new(m->vm) : NULL;
  s->com = calloc((size_t)m->nbody * 9, sizeof(double));
  s->load = s->com ? s->com + 3 * m->nbody : NULL;
  s->stop = calloc((size_t)(m->njoint > 0 ? m->njoint : 1) * 6, sizeof(double));
  s->stop_armed = calloc((size_t)(m->njoint > 0 ? m->njoint : 1), sizeof(int));
  s->body_q = calloc((size_t)m->nbody * 4, sizeof *s->body_q);
  s->body_R = s->body_q ? s->body_q + m->nbody : NULL;
  s->body_w = s->body_q ? s->body_R + m->nbody : NULL;
  s->body_x = s->body_q ? s->body_w + m->nbody : NULL;
  s->hinge = calloc((size_t)(m->njoint > 0 ? m->njoint : 1) * 8, sizeof(double));
  s->q = calloc((size_t)(3 * m->njoint + 3), sizeof(double));
  s->qd = s->q ? s->q + m->njoint + 1 : NULL;
  s->torque = s->q ? s->qd + m->njoint + 1 : NULL;
  double* q = s->q;  // scratch until read_kin fills it (no local allocation: an ODE error jumps out)
  if (!s->body || !s->joint || !s->kin || !s->path || (m->nmuscle > 0 && (!s->vm || !s->aff)) || !s->com || !s->stop ||
      !s->stop_armed || !s->q || !s->body_q || !s->hinge) {
    return diag_set(err, m->file, 0, "out of memory");
  }
  // Joint springs (a support's, an MTP's) go to ODE as soft constraints, integrated
  // implicitly with the rest of the step: an explicit spring on a light segment (the digits:
  // 0.01 N m/rad on 2.6e-7 kg m^2, h omega = 0.2 at 1 ms) gains and loses energy each step, and
  // stiffer ones would not be stable. Explicit stay the joints without a spring (their viscous
  // damping, as before) and every constant force.
  s->spring_mode = calloc((size_t)(m->njoint > 0 ? m->njoint : 1), 1);
  s->amotor = calloc((size_t)(m->njoint > 0 ? m->njoint : 1), sizeof *s->amotor);
  if (!s->spring_mode || !s->amotor) return diag_set(err, m->file, 0, "out of memory");
  for (int j = m->support_body; j < m->njoint; j++) {
    const int slide = m->joint_type[j] == LIMB_SLIDE;
    if (m->joint_stiffness[j] > 0.0) s->spring_mode[j] = slide ? 1 : 2;
    else if (slide && m->joint_damping[j] > 0.0 && !s->no_damping) s->spring_mode[j] = 1;
  }
  // build at hinge angle 0 everywhere, so that ODE's hinge angles are the model's phi
  for (int j = 0; j < m->njoint; j++) q[j] = -m->joint_offset[j] / m->joint_sign[j];
  limb_forward(m, q, NULL, s->kin);
  for (int b = 1; b < m->nbody; b++) {
    if (b < m->support_body) continue;  // a sled's carriage: massless, no ODE body
    s->body[b] = dBodyCreate(s->world);
    const double* I = &m->body_inertia[6 * b];
    dMass mass;
    dMassSetParameters(&mass, m->body_mass[b], 0, 0, 0, I[0], I[1], I[2], I[3], I[4], I[5]);
    dBodySetMass(s->body[b], &mass);
    // in a planar limb omega stays along z, so the gyroscopic torque omega x I omega has no
    // component in the plane (it is zero for a principal z): the hinges carry all of it,
    // and ODE's implicit gyroscopic term is a cost with no effect on the motion
    if (m->planar) dBodySetGyroscopicMode(s->body[b], 0);
    s->body_q[b] = dBodyGetQuaternion(s->body[b]);
    s->body_R[b] = dBodyGetRotation(s->body[b]);
    s->body_w[b] = dBodyGetAngularVel(s->body[b]);
    s->body_x[b] = dBodyGetPosition(s->body[b]);
  }
  place_bodies(s, s->kin);
  if (m->support_body > 0) {
    const int r = m->support_body;
    s->plane = dJointCreatePlane2D(s->world, 0);
    dJointAttach(s->plane, s->body[r], 0);
    int pitch_free = 0;
    for (int j = 0; j < r; j++) pitch_free |= m->joint_type[j] == LIMB_HINGE;
    if (!pitch_free) {  // the pitch held: the planar joint's angular motor at zero speed, unbounded
      dJointSetPlane2DAngleParam(s->plane, dParamVel, 0.0);
      dJointSetPlane2DAngleParam(s->plane, dParamFMax, dInfinity);
    }
    // the base: the root's origin with the sled at 0 (its carriages never turn)
    for (int i = 0; i < 3; i++) s->sled_base[i] = 0.0;
    for (int b = 0; b <= r; b++)
      for (int i = 0; i < 3; i++) s->sled_base[i] += m->body_pos[3 * b + i];
  }
  for (int j = m->support_body; j < m->njoint; j++) {
    int b = j + 1, p = m->body_parent[b];
    const double* x = &s->kin->x[3 * b];
    double a[3];
    const double* R = &s->kin->R[9 * p];
    const double* ax = &m->joint_axis[3 * j];
    for (int i = 0; i < 3; i++) a[i] = R[3 * i] * ax[0] + R[3 * i + 1] * ax[1] + R[3 * i + 2] * ax[2];
    if (m->joint_type[j] == LIMB_SLIDE) {
      // ODE's slider position is (x_1 - x_2) . axis less its value when the axis is set: the
      // bodies sit at q = 0 now, so it is sign q
      s->joint[j] = dJointCreateSlider(s->world, 0);
      dJointAttach(s->joint[j], s->body[b], p > 0 ? s->body[p] : 0);
      dJointSetSliderAxis(s->joint[j], a[0], a[1], a[2]);
      double lo = m->joint_sign[j] > 0 ? m->joint_lo[j] : -m->joint_hi[j];
      double hi = m->joint_sign[j] > 0 ? m->joint_hi[j] : -m->joint_lo[j];
      double* st = &s->stop[6 * j];
      dJointSetSliderParam(s->joint[j], dParamBounce, 0.0);
      if (s->spring_mode[j]) {
        // the spring and damper as a soft constraint at the rest position (both stops there):
        // ERP = h k / (h k + c), CFM = 1 / (h k + c), ODE's implicit spring-damper (the
        // contacts' mapping); the range is then the spring's to keep, not a stop's
        lo = hi = m->joint_sign[j] * m->joint_rest[j];
        double kh = s->dt * m->joint_stiffness[j], c = s->no_damping ? 0.0 : m->joint_damping[j];
        dJointSetSliderParam(s->joint[j], dParamStopERP, kh / (kh + c));
        dJointSetSliderParam(s->joint[j], dParamStopCFM, 1.0 / (kh + c));
      }
      st[0] = lo, st[1] = hi;
      set_stops(s, j, lo, hi);
      s->stop_armed[j] = 1;
      continue;
    }
    s->joint[j] = dJointCreateHinge(s->world, 0);
    // child first: ODE measures the angle of body 1 relative to body 2
    dJointAttach(s->joint[j], s->body[b], p > 0 ? s->body[p] : 0);
    dJointSetHingeAnchor(s->joint[j], x[0], x[1], x[2]);
    dJointSetHingeAxis(s->joint[j], a[0], a[1], a[2]);
    hinge_copy(s, j, a);
    // limits on phi = sign q + offset
    double lo = m->joint_sign[j] > 0 ? m->joint_lo[j] : -m->joint_hi[j];
    double hi = m->joint_sign[j] > 0 ? m->joint_hi[j] : -m->joint_lo[j];
    double* st = &s->stop[6 * j];
    st[0] = lo + m->joint_offset[j];
    st[1] = hi + m->joint_offset[j];
    st[2] = cos(st[0]), st[3] = sin(st[0]), st[4] = cos(st[1]), st[5] = sin(st[1]);
    dJointSetHingeParam(s->joint[j], dParamLoStop, st[0]);
    dJointSetHingeParam(s->joint[j], dParamHiStop, st[1]);
    dJointSetHingeParam(s->joint[j], dParamBounce, 0.0);
    s->stop_armed[j] = 1;
    if (s->spring_mode[j] == 2) {
      // the hinge's spring and damper as an angular motor's soft stop at the rest angle (both
      // stops there), ERP and CFM as for a slide; the motor is told the hinge angle at every
      // step (dAMotorUser), and the hinge keeps its own stops for the range
      dJointID am = dJointCreateAMotor(s->world, 0);
      dJointAttach(am, s->body[b], p > 0 ? s->body[p] : 0);
      dJointSetAMotorMode(am, dAMotorUser);
      dJointSetAMotorNumAxes(am, 1);
      dJointSetAMotorAxis(am, 0, 1, a[0], a[1], a[2]);
      double rest = m->joint_sign[j] * m->joint_rest[j] + m->joint_offset[j];
      double kh = s->dt * m->joint_stiffness[j], c = s->no_damping ? 0.0 : m->joint_damping[j];
      dJointSetAMotorParam(am, dParamLoStop, rest);
      dJointSetAMotorParam(am, dParamHiStop, rest);
      dJointSetAMotorParam(am, dParamStopERP, kh / (kh + c));
      dJointSetAMotorParam(am, dParamStopCFM, 1.0 / (kh + c));
      dJointSetAMotorParam(am, dParamBounce, 0.0);
      s->amotor[j] = am;
    }
  }
  {  // the outputs exist (zeros) without contacts too, as every output does
    const int nc = m->ncontact;
    s->contact_buf = calloc((size_t)(5 * nc + 10 * m->nbody), sizeof(double));
    if (!s->contact_buf) return diag_set(err, m->file, 0, "out of memory");
    s->contacts.force = s->contact_buf;
    s->contacts.depth = s->contacts.force + 3 * nc;
    s->contacts.on = s->contacts.depth + nc;
    s->contacts.grf = s->contacts.on + nc;
    s->contacts.cop = s->contacts.grf + 3 * m->nbody;
    s->cop_acc = s->contacts.cop + 3 * m->nbody;  // scratch of read_contacts, not saved in states
  }
  if (m->ncontact > 0) {
    const int nc = m->ncontact;
    s->contact_geom = calloc((size_t)nc, sizeof *s->contact_geom);
    s->feedback = calloc((size_t)nc, sizeof *s->feedback);
    s->contact_joined = calloc((size_t)nc, sizeof *s->contact_joined);
    if (!s->contact_geom || !s->feedback || !s->contact_joined) return diag_set(err, m->file, 0, "out of memory");
    const double* gn = m->ground_normal;
    s->ground = dCreatePlane(0, gn[0], gn[1], gn[2], m->ground_height);
    s->contact_group = dJointGroupCreate(0);
    for (int c = 0; c < nc; c++) {
      const int b = m->contact_body[c];
      s->contact_geom[c] = dCreateSphere(0, m->contact_radius[c] + CONTACT_MARGIN);
      dGeomSetBody(s->contact_geom[c], s->body[b]);
      // ODE's body frame is the limb body's, with its origin at the COM
      const double *p = &m->contact_pos[3 * c], *com = &m->body_com[3 * b];
      dGeomSetOffsetPosition(s->contact_geom[c], p[0] - com[0], p[1] - com[1], p[2] - com[2]);
    }
  }
  if (sim_posture(s, q0, err)) return -1;
  hinge_check(s);
  return 0;
}

// sim_build with ODE's errors coming back as -1
static int sim_build_guarded(sim* s, const limb_model* m, const double* q0, const sim_options* opt, diag* err) {
  sigjmp_buf jb;
  ode_saved sv;
  ode_guard_enter(&sv, &jb);
  if (sigsetjmp(jb, 0)) {
    ode_guard_leave(&sv);
    return diag_set(err, m->file, 0, "%s", ode_text);
  }
  int rc = sim_build(s, m, q0, opt, err);
  ode_guard_leave(&sv);
  return rc;
}

// how far past its range a given angle may be [rad]: a joint-angle table's range check
// allows 1e-9 deg, which the conversion to radians rounds
#define RANGE_TOL 1e-9

static int in_range(const limb_model* m, int j, double q) {
  return q >= m->joint_lo[j] - RANGE_TOL && q <= m->joint_hi[j] + RANGE_TOL;
}

// given angles, finite and within their joints' ranges (ODE's hinge reads an angle out of
// range back as another one)
static int check_angles(const limb_model* m, const double* q, diag* err) {
  for (int j = 0; q && j < m->njoint; j++) {
    if (!isfinite(q[j])) return diag_set(err, m->file, 0, "joint '%s': the angle is not finite", m->joint_name[j]);
    if (!in_range(m, j, q[j]))
      return diag_set(err, m->file, 0, "joint '%s': the angle %.17g rad is outside the joint's range [%.17g, %.17g] rad",
                      m->joint_name[j], q[j], m->joint_lo[j], m->joint_hi[j]);
  }
  return 0;
}

int sim_reset(sim* s, const double* q0, diag* err) {
  if (check_angles(s->m, q0, err)) return -1;
  sigjmp_buf jb;
  ode_saved sv;
  ode_guard_enter(&sv, &jb);
  if (sigsetjmp(jb, 0)) {
    ode_guard_leave(&sv);
    s->failed = 1;
    return diag_set(err, s->m->file, 0, "%s", ode_text);
  }
  int rc = sim_posture(s, q0, err);
  ode_guard_leave(&sv);
  if (rc) s->failed = 1;
  return rc;
}

sim* sim_new(const limb_model* m, const double* q0, const sim_options* opt, diag* err) {
  sim* s = calloc(1, sizeof *s);
  if (!s) {
    diag_set(err, m->file, 0, "out of memory");
    return NULL;
  }
  if (check_angles(m, q0, err)) {
    free(s);
    return NULL;
  }
  ode_acquire();
  s->acquired = 1;
  if (sim_build_guarded(s, m, q0, opt, err)) {
    sim_free(s);
    return NULL;
  }
  return s;
}

void sim_free(sim* s) {
  if (!s) return;
  if (s->acquired) {
    // the contacts' geoms and joints go before the world that their bodies belong to
    for (int c = 0; s->contact_geom && c < s->m->ncontact; c++)
      if (s->contact_geom[c]) dGeomDestroy(s->contact_geom[c]);
    if (s->ground) dGeomDestroy(s->ground);
    if (s->contact_group) dJointGroupDestroy(s->contact_group);
    ode_release(s->world, s->threading);
  }
  free(s->spring_mode);
  free(s->amotor);
  free(s->contact_geom);
  free(s->feedback);
  free(s->contact_joined);
  free(s->contact_buf);
  free(s->body);
  free(s->joint);
  free(s->com);
  free(s->stop);
  free(s->stop_armed);
  free(s->body_q);
  free(s->hinge);
  free(s->q);
  free(s->aff_some);
  vm_data_free(s->vm);
  vm_afferents_free(s->aff);
  limb_kin_free(s->kin);
  limb_path_free(s->path);
  free(s);
}

void sim_set_excitation(sim* s, int i, double u, double rate) {
  s->vm->excitation[i] = u;
  s->vm->excitation_rate[i] = rate;
}

// Arm ODE's stops on a hinge only while its angle is at or near one. ODE tests an armed
// hinge's angle at the start of every step and adds a constraint row only if it is at or
// past a stop; the test alone is 9 % of a bare dWorldStep here. Disarming a hinge whose
// angle is inside its range (by more than STOP_MARGIN) therefore changes nothing: the row
// would not be added. (ODE keeps the result of its last test in the joint, and a hinge
// that is not tested keeps adding the row of a limit flag left set; so a hinge is disarmed
// only after one armed step inside its range has cleared that flag.)
// The angle comes from the rotations already read, without trigonometry: R_rel =
// R_parent^T R_child turns by phi about the axis, so cos phi = (tr R_rel - 1)/2 and
// sin phi = axis . vee(R_rel - R_rel^T)/2; phi is inside (lo, hi) iff sin(phi - lo) > 0 and
// sin(hi - phi) > 0, which holds for ranges under pi (wider ranges stay armed).
#define STOP_MARGIN 1e-6
static void arm_stops(sim* s) {
  const limb_model* m = s->m;
  const limb_kin* k = s->kin;
  for (int j = 0; j < m->njoint; j++) {
    const double* st = &s->stop[6 * j];
    if (m->joint_type[j] == LIMB_SLIDE || sled_joint(m, j)) continue;  // slides stay armed
    if (!(st[1] - st[0] < SINEW_PI - 0.1)) continue;  // wide: always armed
    int b = j + 1, par = m->body_parent[b];
    const double *Rp = &k->R[9 * par], *Rc = &k->R[9 * b], *n = &m->joint_axis[3 * j];
    double cphi, sphi;
    if (m->planar) {  // both turn about z (n = +-z): the first columns' dot and cross products
      cphi = Rp[0] * Rc[0] + Rp[3] * Rc[3];
      sphi = n[2] * (Rp[0] * Rc[3] - Rp[3] * Rc[0]);
    } else {
      // R_rel[r][c] = column r of Rp . column c of Rc
#define REL(r, c) (Rp[(r)] * Rc[(c)] + Rp[3 + (r)] * Rc[3 + (c)] + Rp[6 + (r)] * Rc[6 + (c)])
      cphi = 0.5 * (REL(0, 0) + REL(1, 1) + REL(2, 2) - 1.0);
      sphi = 0.5 * (n[0] * (REL(2, 1) - REL(1, 2)) + n[1] * (REL(0, 2) - REL(2, 0)) + n[2] * (REL(1, 0) - REL(0, 1)));
#undef REL
    }
    double above_lo = sphi * st[2] - cphi * st[3];  // sin(phi - lo)
    double below_hi = st[5] * cphi - st[4] * sphi;  // sin(hi - phi)
    int inside = above_lo > STOP_MARGIN && below_hi > STOP_MARGIN;
    // stop_armed: 0 disarmed; 1 armed; 2 armed, and inside at the last step's test
    int state = s->stop_armed[j];
    if (state == 0 && inside) continue;
    if (state > 0 && !inside) {
      s->stop_armed[j] = 1;
      continue;
    }
    if (state == 1) {
      // ODE's test at this step will clear the hinge's limit flag; a disarmed hinge is not
      // tested, and ODE would go on adding the row of a flag left set, so disarm next step
      s->stop_armed[j] = 2;
      continue;
    }
    s->stop_armed[j] = inside ? 0 : 1;
    // ODE keeps lo <= hi: widen low first, narrow high last
    if (inside) {
      set_stops(s, j, -dInfinity, dInfinity);
    } else {
      set_stops(s, j, st[0], st[1]);
    }
  }
}

// This step's contact joints, in the model's contact order (ODE's dCollide of each sphere
// against the plane: no space, so no hashing order). Each contact is a spring k and damper c
// on the normal through ODE's soft constraint, ERP = h k / (h k + c), CFM = 1 / (h k + c)
// (the ODE manual's "How to use ERP and CFM"; limbs.md F.1), which ODE's step integrates
// implicitly: stable at any stiffness, and at rest the normal force is exactly k depth.
// Friction is Coulomb's with dContactApprox1 (|f_t| <= mu f_n, mu a coefficient), along one
// direction, the walking axis, in a planar limb (dContactMu2 with mu2 = 0 adds no row), two
// in 3-D; the treadmill is the contact's surface velocity along it (dContactMotion1), so the
// ground stays one static plane.
static int join_contacts(sim* s, diag* err) {
  const limb_model* m = s->m;
  sigjmp_buf jb;
  ode_saved sv;
  ode_guard_enter(&sv, &jb);
  if (sigsetjmp(jb, 0)) {
    ode_guard_leave(&sv);
    return diag_set(err, m->file, 0, "t=%.15g s: %s", s->t, ode_text);
  }
  dJointGroupEmpty(s->contact_group);
  const double h = s->dt;
  for (int c = 0; c < m->ncontact; c++) {
    s->contact_joined[c] = 0;
    dContact ct;
    memset(&ct, 0, sizeof ct);
    if (dCollide(s->contact_geom[c], s->ground, 1, &ct.geom, sizeof ct.geom) < 1) continue;
    // the enlarged sphere's deepest point and depth, back to the sphere's own
    ct.geom.depth -= CONTACT_MARGIN;
    for (int i = 0; i < 3; i++) ct.geom.pos[i] += CONTACT_MARGIN * m->ground_normal[i];
    const double kc = m->contact_stiffness[c], cc = s->no_damping ? 0.0 : m->contact_damping[c];
    ct.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM | dContactFDir1;
    ct.surface.mu = m->ground_mu;
    if (m->planar) {
      ct.surface.mode |= dContactMu2;
      ct.surface.mu2 = 0.0;
    }
    // a gap (negative depth): ODE clamps a contact's depth at 0 (contact.cpp, getInfo2), so the
    // gap goes in as a normal surface velocity instead, motionN = depth / h: the row lets the
    // sphere close the gap within the step and pushes only for what would go past the plane
    ct.surface.soft_erp = h * kc / (h * kc + cc);
    ct.surface.soft_cfm = 1.0 / (h * kc + cc);
    if (ct.geom.depth < 0.0) {
      ct.surface.mode |= dContactMotionN;
      ct.surface.motionN = ct.geom.depth / h;
      ct.geom.depth = 0.0;
    }
    for (int i = 0; i < 3; i++) ct.fdir1[i] = m->ground_walk[i];
    if (m->ground_belt != 0.0) {
      // the belt's surface runs backwards, against the walking direction
      ct.surface.mode |= dContactMotion1;
      ct.surface.motion1 = -m->ground_belt;
    }
    dJointID jc = dJointCreateContact(s->world, s->contact_group, &ct);
    dJointAttach(jc, s->body[m->contact_body[c]], 0);
    dJointSetFeedback(jc, &s->feedback[c]);
    s->contact_joined[c] = 1;
  }
  ode_guard_leave(&sv);
  return 0;
}

// what the contacts report for the instant the step reached: each joined contact's force
// (ODE's feedback), every sphere's depth from its geom's pose, and the bodies' sums
static int read_contacts(sim* s, diag* err) {
  const limb_model* m = s->m;
  sim_contacts_out* o = &s->contacts;
  const double* n = m->ground_normal;
  // per body: the summed force (grf), the contact points weighted by normal force (cop, then
  // divided), and in the scratch their plain sum and the summed normal force
  memset(o->grf, 0, sizeof(double) * 3 * (size_t)m->nbody);
  memset(o->cop, 0, sizeof(double) * 3 * (size_t)m->nbody);
  memset(s->cop_acc, 0, sizeof(double) * 4 * (size_t)m->nbody);
  for (int c = 0; c < m->ncontact; c++) {
    const dReal* p = dGeomGetPosition(s->contact_geom[c]);
    const double r = m->contact_radius[c];
    double pen = m->ground_height - (n[0] * p[0] + n[1] * p[1] + n[2] * p[2] - r);
    double* f = &o->force[3 * c];
    if (s->contact_joined[c]) {
      for (int i = 0; i < 3; i++) f[i] = s->feedback[c].f1[i];
    } else {
      f[0] = f[1] = f[2] = 0.0;
    }
    double fn = n[0] * f[0] + n[1] * f[1] + n[2] * f[2];
    if (!isfinite(pen) || !isfinite(f[0] + f[1] + f[2]) || !(fabs(fn) < CONTACT_FORCE_MAX) || !(pen < CONTACT_DEPTH_MAX))
      return diag_set(err, m->file, 0,
                      "t=%.15g s: contact '%s': runaway: depth %.4g m, normal force %.4g N (the limb is driven through "
                      "the ground)",
                      s->t, m->contact_name[c], pen, fn);
    o->depth[c] = pen > 0.0 ? pen : 0.0;
    o->on[c] = pen > 0.0;
    const int b = m->contact_body[c];
    double* acc = &s->cop_acc[4 * b];
    for (int i = 0; i < 3; i++) {
      const double pt = p[i] - r * n[i];  // the sphere's lowest point
      o->grf[3 * b + i] += f[i];
      if (fn > 0.0) o->cop[3 * b + i] += fn * pt;
      acc[i] += pt;
    }
    if (fn > 0.0) acc[3] += fn;
  }
  // centre of pressure of each body with contacts: the contact points weighted by normal
  // force, or their plain mean while unloaded; its x (walking axis) is what a force plate
  // reports in a planar limb
  for (int b = 0; b < m->nbody; b++) {
    const double* acc = &s->cop_acc[4 * b];
    if (!m->body_ncontact[b]) continue;
    for (int i = 0; i < 3; i++)
      o->cop[3 * b + i] = acc[3] > 0.0 ? o->cop[3 * b + i] / acc[3] : acc[i] / m->body_ncontact[b];
  }
  return 0;
}

// ODE's step, guarded: an ODE error comes back as -1 with err filled.
// Its cost (callgrind, the planar arm: 14 460 instructions, 56 % of a step) is ODE's own.
// ODE 0.16's step.cpp hands dxSolveLCP the number of purely unbounded *joints* as nub (2
// for the arm's two hinges) where the solver means rows (10), so an all-unbounded system
// takes the general Dantzig path (dLCP: about 1 600 instructions more than the
// factor-and-solve shortcut would take, by the profile) for the same answer. No API
// setting reaches this (dWorldSetStepIslandsProcessingMaxThreadCount(world, 1): +6).
static int world_step(sim* s, diag* err) {
  sigjmp_buf jb;
  ode_saved sv;
  ode_guard_enter(&sv, &jb);
  if (sigsetjmp(jb, 0)) {
    ode_guard_leave(&sv);
    return diag_set(err, s->m->file, 0, "t=%.15g s: %s", s->t, ode_text);
  }
  dWorldStep(s->world, s->dt);
  ode_guard_leave(&sv);
  return 0;
}

int sim_step(sim* s, diag* err) {
  const limb_model* m = s->m;
  if (s->failed) return diag_set(err, m->file, 0, "t=%.15g s: the simulation failed earlier; reset it", s->t);
  // s->kin and s->path hold this instant (t): sim_new leaves them so, and so does the end of
  // every step, so that what is read after a step (q, lmt, lce, force) is one instant
  if (m->nmuscle > 0 && !s->bodies_only) {
    for (int i = 0; i < m->nmuscle; i++) {
      s->vm->lmt[i] = s->path->lmt[i];
      s->vm->vmt[i] = s->path->vmt[i];
    }
    int bad = vm_step(m->vm, s->vm, s->dt);
    if (bad < 0) {  // sim_new and sinew_data_new check dt: not reached
      s->failed = 1;
      return diag_set(err, m->file, 0, "t=%.15g s: the muscle core refused the step dt = %.17g s", s->t, s->dt);
    }
    if (bad) {
      int i = bad - 1;
      s->failed = 1;
      return diag_set(err, m->file, 0,
                      "t=%.15g s: muscle '%s': numerical failure or runaway: fascicle %.4g L0, path %.6g m, force %.6g N",
                      s->t + s->dt, m->muscle_name[i], s->vm->lce[i] / m->vm->l0[i], s->path->lmt[i], s->vm->force[i]);
    }
    if (!s->no_afferents) vm_afferents_step(s->aff, m->vm, s->vm, s->dt);
    else if (s->n_spindle_some + s->n_organ_some)
      vm_afferents_step_some(s->aff, m->vm, s->vm, s->dt, s->aff_some, s->n_spindle_some, s->aff_some + s->n_spindle_some,
                             s->n_organ_some);
  }
  if (s->kinematic) {
    // prescribed motion: the bodies stay where sim_set_kinematics put them
    s->t = (double)(++s->steps) * s->dt;
    return 0;
  }
  // every load goes to ODE as one force and one torque about the COM per body
  memset(s->load, 0, sizeof(double) * 6 * (size_t)m->nbody);
  // the tendon force at the end of the muscle's step acts over the limb's step
  if (m->nmuscle > 0 && !s->muscles_off && !s->bodies_only) limb_path_loads(m, s->path, s->vm->force, s->com, s->load);
  // hinge damping from the bodies' angular velocities read above (the hinge axis is fixed in
  // the parent, and in the child): torque -c qdot_phi on the child, +c qdot_phi on the parent;
  // an external torque tau about the hinge, positive along increasing q: sign tau on the
  // child about the axis (phi = sign q + offset), its reaction on the parent
  const limb_kin* k = s->kin;
  if (m->support_body > 0) {
    // the sled's generalized forces (external, spring, damper, lift) on the root at its origin
    const int r = m->support_body;
    const double* x0 = &k->x[3 * r];
    const double* cm = &s->com[3 * r];
    double* L = &s->load[6 * r];
    for (int j = 0; j < r; j++) {
      const double c = s->no_damping ? 0.0 : m->joint_damping[j];
      const double Q = s->torque[j] + m->joint_force[j] - m->joint_stiffness[j] * (s->q[j] - m->joint_rest[j]) -
                       c * s->qd[j];
      if (Q == 0.0) continue;
      const double* a = &m->joint_axis[3 * j];
      if (m->joint_type[j] == LIMB_SLIDE) {
        double f[3] = {Q * a[0], Q * a[1], Q * a[2]}, d[3] = {x0[0] - cm[0], x0[1] - cm[1], x0[2] - cm[2]};
        for (int i = 0; i < 3; i++) L[i] += f[i];
        L[3] += d[1] * f[2] - d[2] * f[1];
        L[4] += d[2] * f[0] - d[0] * f[2];
        L[5] += d[0] * f[1] - d[1] * f[0];
      } else {
        L[5] += Q;  // the pitch, about z
      }
    }
  }
  // A joint's spring -k (q - rest) and constant force (a support's lift) are generalized
  // forces along q, like tau; a slide's forces act along its axis on the two bodies' COMs
  // (the slide takes up the couple).
  for (int j = m->support_body; j < m->njoint; j++) {
    double c = s->no_damping ? 0.0 : m->joint_damping[j];
    double tau = s->torque[j];
    const double f0 = m->joint_force[j];
    double kq = m->joint_stiffness[j];
    if (s->spring_mode[j]) {  // ODE holds the spring and damper (sim_build); the motor needs the angle
      c = 0.0;
      kq = 0.0;
      if (s->spring_mode[j] == 2) dJointSetAMotorAngle(s->amotor[j], 0, m->joint_sign[j] * s->q[j] + m->joint_offset[j]);
    }
    if (!(c > 0.0) && tau == 0.0 && kq == 0.0 && f0 == 0.0) continue;
    int b = j + 1, par = m->body_parent[b];
    const double* R = &k->R[9 * par];
    const double* ax = &m->joint_axis[3 * j];
    const double spring = kq != 0.0 || f0 != 0.0 ? f0 - kq * (s->q[j] - m->joint_rest[j]) : 0.0;
    if (m->joint_type[j] == LIMB_SLIDE) {
      double a[3];
      for (int i = 0; i < 3; i++) a[i] = R[3 * i] * ax[0] + R[3 * i + 1] * ax[1] + R[3 * i + 2] * ax[2];
      const double rate = m->joint_sign[j] * s->qd[j];
      const double f = (c > 0.0 ? -c * rate : 0.0) + m->joint_sign[j] * (tau + spring);
      for (int i = 0; i < 3; i++) {
        s->load[6 * b + i] += f * a[i];
        if (par > 0) s->load[6 * par + i] -= f * a[i];
      }
      continue;
    }
    double a[3], rate = 0.0;
    for (int i = 0; i < 3; i++) {
      a[i] = R[3 * i] * ax[0] + R[3 * i + 1] * ax[1] + R[3 * i + 2] * ax[2];
      rate += a[i] * (k->w[3 * b + i] - k->w[3 * par + i]);
    }
    double tq = c > 0.0 ? -c * rate : 0.0;
    if (tau != 0.0) tq += m->joint_sign[j] * tau;
    if (spring != 0.0) tq += m->joint_sign[j] * spring;
    for (int i = 0; i < 3; i++) {
      s->load[6 * b + 3 + i] += tq * a[i];
      if (par > 0) s->load[6 * par + 3 + i] -= tq * a[i];
    }
  }
  for (int b = 1; b < m->nbody; b++) {
    if (!s->body[b]) continue;
    const double* L = &s->load[6 * b];
    dBodyAddForce(s->body[b], L[0], L[1], L[2]);
    dBodyAddTorque(s->body[b], L[3], L[4], L[5]);
  }
  if (!s->stops_always_armed) arm_stops(s);
  if (m->ncontact > 0 && join_contacts(s, err)) {
    s->failed = 1;
    return -1;
  }
  if (world_step(s, err)) {
    s->failed = 1;
    return -1;
  }
  s->t = (double)(++s->steps) * s->dt;
  if (m->ncontact > 0 && read_contacts(s, err)) {
    s->failed = 1;
    return -1;
  }
  for (int b = 1; b < m->nbody; b++) {
    if (!s->body[b]) continue;
    const dReal *p = s->body_x[b], *w = s->body_w[b];
    double wn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (!isfinite(p[0] + p[1] + p[2]) || !(wn < 1e4)) {
      s->failed = 1;
      return diag_set(err, m->file, 0, "t=%.15g s: body '%s': state is not finite or runs away (|omega| = %.3g rad/s)",
                      s->t, m->body_name[b], wn);
    }
  }
  // the new instant: bodies, then the paths from them (the next step's muscle input)
  read_kin(s);
  if (!s->bodies_only) limb_path_update(m, s->kin, s->path);
  return 0;
}

double sim_time(const sim* s) { return s->t; }

void sim_coords(const sim* s, double* q, double* qd) {
  const limb_model* m = s->m;
  memcpy(q, s->q, sizeof(double) * (size_t)m->njoint);
  if (qd) memcpy(qd, s->qd, sizeof(double) * (size_t)m->njoint);
}

const vm_data* sim_muscles(const sim* s) { return s->vm; }
const vm_afferents* sim_afferents(const sim* s) { return s->aff; }

void sim_reset_afferents(sim* s) {
  if (s->aff) vm_afferents_init(s->aff, s->m->vm, s->vm);
}

void sim_set_fusimotor(sim* s, int i, double gamma_dynamic, double gamma_static) {
  s->aff->gamma_dynamic[i] = gamma_dynamic;
  s->aff->gamma_static[i] = gamma_static;
}
const limb_path* sim_path(const sim* s) { return s->path; }
const limb_kin* sim_kin(const sim* s) { return s->kin; }

double sim_energy(const sim* s) {
  const limb_model* m = s->m;
  double e = 0.0;
  for (int b = 1; b < m->nbody; b++) {
    if (!s->body[b]) continue;  // a sled's massless carriage
    const dReal* p = dBodyGetPosition(s->body[b]);
    const dReal* v = dBodyGetLinearVel(s->body[b]);
    const dReal* w = dBodyGetAngularVel(s->body[b]);
    const dReal* Ro = dBodyGetRotation(s->body[b]);
    const double* I = &m->body_inertia[6 * b];
    double Ib[9] = {I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2]};
    // omega in body axes: R^T w
    double wb[3];
    for (int i = 0; i < 3; i++) wb[i] = Ro[i] * w[0] + Ro[4 + i] * w[1] + Ro[8 + i] * w[2];
    double Iw[3];
    for (int i = 0; i < 3; i++) Iw[i] = Ib[3 * i] * wb[0] + Ib[3 * i + 1] * wb[1] + Ib[3 * i + 2] * wb[2];
    double mass = m->body_mass[b];
    e += 0.5 * mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * (wb[0] * Iw[0] + wb[1] * Iw[1] + wb[2] * Iw[2]);
    e -= mass * (m->gravity[0] * p[0] + m->gravity[1] * p[1] + m->gravity[2] * p[2]);
  }
  for (int j = 0; j < m->njoint; j++) {
    const double d = s->q[j] - m->joint_rest[j];
    if (m->joint_stiffness[j] != 0.0) e += 0.5 * m->joint_stiffness[j] * d * d;
    if (m->joint_force[j] != 0.0) e -= m->joint_force[j] * s->q[j];
  }
  for (int c = 0; c < m->ncontact; c++) {
    const double dpt = s->contacts.depth[c];
    e += 0.5 * m->contact_stiffness[c] * dpt * dpt;
  }
  return e;
}

const sim_contacts_out* sim_contacts(const sim* s) { return &s->contacts; }

double* sim_joint_torque(sim* s) { return s->torque; }
const double* sim_q(const sim* s) { return s->q; }
const double* sim_qd(const sim* s) { return s->qd; }
int sim_failed(const sim* s) { return s->failed; }
double sim_dt(const sim* s) { return s->dt; }
vm_data* sim_muscles_mut(sim* s) { return s->vm; }
vm_afferents* sim_afferents_mut(sim* s) { return s->aff; }

int sim_set_kinematics(sim* s, const double* q, const double* qd, diag* err) {
  const limb_model* m = s->m;
  for (int j = 0; j < m->njoint; j++) {
    if (!isfinite(q[j]) || (qd && !isfinite(qd[j])))
      return diag_set(err, m->file, 0, "t=%.15g s: joint '%s': the prescribed angle or rate is not finite", s->t,
                      m->joint_name[j]);
    if (!in_range(m, j, q[j]))
      return diag_set(err, m->file, 0,
                      "t=%.15g s: joint '%s': the prescribed angle %.17g rad is outside the joint's range [%.17g, %.17g] rad",
                      s->t, m->joint_name[j], q[j], m->joint_lo[j], m->joint_hi[j]);
  }
  for (int j = 0; j < m->njoint; j++) {
    s->q[j] = q[j];
    s->qd[j] = qd ? qd[j] : 0.0;
  }
  s->kinematic = 1;
  limb_forward(m, s->q, s->qd, s->kin);
  limb_path_update(m, s->kin, s->path);
  return 0;
}

// the snapshot: a header, the sim's own fields, ODE's bodies, the muscles and afferents
typedef struct {
  double t;
  long steps;
  int failed, kinematic;
} sim_head;

static size_t contact_doubles(const limb_model* m) { return (size_t)(5 * m->ncontact + 6 * m->nbody); }

// 13 per ODE body: every body but the root and a sled's carriages
static size_t body_doubles(const limb_model* m) {
  int n = m->nbody - 1 - (m->support_body > 0 ? m->support_body - 1 : 0);
  return (size_t)(n > 0 ? n : 0) * 13;
}

size_t sim_state_size(const sim* s) {
  const limb_model* m = s->m;
  size_t n = sizeof(sim_head) + sizeof(double) * (3 * (size_t)m->njoint + body_doubles(m)) +
             sizeof(int) * (size_t)m->njoint;
  if (m->nmuscle > 0) n += vm_data_state_size(m->vm) + vm_afferents_state_size(s->aff);
  if (m->ncontact > 0) n += sizeof(double) * contact_doubles(m);  // the instant's contact outputs
  return n;
}

void sim_save(sim* s, void* out) {
  const limb_model* m = s->m;
  char* p = out;
  sim_head h = {s->t, s->steps, s->failed, s->kinematic};
  memcpy(p, &h, sizeof h);
  p += sizeof h;
  size_t nj = (size_t)m->njoint;
  memcpy(p, s->q, sizeof(double) * nj), p += sizeof(double) * nj;
  memcpy(p, s->qd, sizeof(double) * nj), p += sizeof(double) * nj;
  memcpy(p, s->torque, sizeof(double) * nj), p += sizeof(double) * nj;
  memcpy(p, s->stop_armed, sizeof(int) * nj), p += sizeof(int) * nj;
  for (int b = 1; b < m->nbody; b++) {
    if (!s->body[b]) continue;
    double v[13];
    const dReal *x = dBodyGetPosition(s->body[b]), *qt = dBodyGetQuaternion(s->body[b]);
    const dReal *lv = dBodyGetLinearVel(s->body[b]), *av = dBodyGetAngularVel(s->body[b]);
    for (int i = 0; i < 3; i++) v[i] = x[i], v[7 + i] = lv[i], v[10 + i] = av[i];
    for (int i = 0; i < 4; i++) v[3 + i] = qt[i];
    memcpy(p, v, sizeof v);
    p += sizeof v;
  }
  if (m->nmuscle > 0) {
    vm_data_save(m->vm, s->vm, p);
    p += vm_data_state_size(m->vm);
    vm_afferents_save(s->aff, p);
    p += vm_afferents_state_size(s->aff);
  }
  if (m->ncontact > 0) memcpy(p, s->contact_buf, sizeof(double) * contact_doubles(m));
  // read-only: a restore puts these exact bits back (state_apply), so the data saved and its
  // copies go on alike without the save touching the data
}

long sim_state_steps(const void* in) {
  sim_head h;
  memcpy(&h, in, sizeof h);
  return h.steps;
}

// a state's orientation quaternion has norm 1 within this (ODE renormalises what it is
// given, and asserts on a zero or non-finite one; its own are unit to an ulp or two)
#define QUAT_TOL 1e-9
#define SIM_MAX_X 1e4  // [m], from the world's origin
#define SIM_MAX_V 1e5  // [m/s]

// every value of a state before any reaches ODE or the muscle core: finite, flags 0 or 1,
// the time that of its step count, unit quaternions, rates short of a runaway
static int state_check(const sim* s, const char* p, diag* err) {
  const limb_model* m = s->m;
  sim_head h;
  memcpy(&h, p, sizeof h);
  p += sizeof h;
  if (h.steps < 0 || h.failed != 0 || (h.kinematic != 0 && h.kinematic != 1) || !(h.t == (double)h.steps * s->dt))
    return diag_set(err, "", 0, "the state's header is inconsistent (steps %ld, t %.17g s, dt %.17g s, flags %d %d)",
                    h.steps, h.t, s->dt, h.failed, h.kinematic);
  size_t nj = (size_t)m->njoint;
  const char* q = p;
  for (int k = 0; k < 3; k++)
    for (size_t j = 0; j < nj; j++) {
      double v;
      memcpy(&v, p, sizeof v);
      p += sizeof v;
      if (!isfinite(v) || (k == 2 && !(fabs(v) <= SIM_MAX_TORQUE)))
        return diag_set(err, "", 0, "joint '%s': the state's %s is not finite%s", m->joint_name[j],
                        k == 0 ? "angle" : k == 1 ? "rate" : "torque", k == 2 ? " or outside [-1e4, 1e4] N m" : "");
    }
  if (h.kinematic)  // prescribed angles: within the range, as sim_set_kinematics takes them
    for (size_t j = 0; j < nj; j++) {
      double v;
      memcpy(&v, q + sizeof(double) * j, sizeof v);
      if (!in_range(m, (int)j, v))
        return diag_set(err, "", 0, "joint '%s': the state's angle %.17g rad is outside its range", m->joint_name[j], v);
    }
  p += sizeof(int) * nj;
  for (int b = 1; b < m->nbody; b++) {
    if (!s->body[b]) continue;
    double v[13];
    memcpy(v, p, sizeof v);
    p += sizeof v;
    int finite = 1;
    for (int i = 0; i < 13; i++) finite &= isfinite(v[i]) != 0;
    double qn = sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
    double wn = sqrt(v[10] * v[10] + v[11] * v[11] + v[12] * v[12]);
    double xn = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), vn = sqrt(v[7] * v[7] + v[8] * v[8] + v[9] * v[9]);
    // ODE asserts (and its threading cannot be freed after) on the NaN that an overflow in its
    // step makes: positions and speeds far beyond any limb's are refused with the runaways
    if (!finite || !(fabs(qn - 1.0) <= QUAT_TOL) || !(wn < 1e4) || !(xn < SIM_MAX_X) || !(vn < SIM_MAX_V))
      return diag_set(err, "", 0, "body '%s': the state's pose or velocity is not finite, not a unit rotation or runs away",
                      m->body_name[b]);
  }
  if (m->nmuscle > 0) {
    int bad = vm_data_state_check(m->vm, p);
    if (bad) return diag_set(err, "", 0, "muscle '%s': the state's muscle values are not finite or out of range", m->muscle_name[bad - 1]);
    p += vm_data_state_size(m->vm);
    bad = vm_afferents_state_check(s->aff, p);
    if (bad) return diag_set(err, "", 0, "muscle '%s': the state's spindle or tendon organ values are not finite", m->muscle_name[bad - 1]);
    p += vm_afferents_state_size(s->aff);
  }
  for (size_t k = 0; m->ncontact > 0 && k < contact_doubles(m); k++) {
    double v;
    memcpy(&v, p + sizeof(double) * k, sizeof v);
    if (!isfinite(v)) return diag_set(err, "", 0, "the state's contact outputs are not finite");
  }
  return 0;
}

static void state_apply(sim* s, const char* p) {
  const limb_model* m = s->m;
  sim_head h;
  memcpy(&h, p, sizeof h);
  p += sizeof h;
  s->t = h.t;
  s->steps = h.steps;
  s->failed = h.failed;
  s->kinematic = h.kinematic;
  size_t nj = (size_t)m->njoint;
  memcpy(s->q, p, sizeof(double) * nj), p += sizeof(double) * nj;
  memcpy(s->qd, p, sizeof(double) * nj), p += sizeof(double) * nj;
  memcpy(s->torque, p, sizeof(double) * nj), p += sizeof(double) * nj;
  p += sizeof(int) * nj;  // stop_armed: re-armed below
  for (int b = 1; b < m->nbody; b++) {
    if (!s->body[b]) continue;
    double v[13];
    memcpy(v, p, sizeof v);
    p += sizeof v;
    dQuaternion qt = {v[3], v[4], v[5], v[6]};
    dBodySetPosition(s->body[b], v[0], v[1], v[2]);
    dBodySetQuaternion(s->body[b], qt);
    // dBodySetQuaternion renormalises, which can move the last bit of an orientation ODE's
    // own step had already normalised: the saved bits go back in ODE's storage (the pointers
    // its getters return; state_check passed them as unit within 1e-9), with the rotation
    // matrix ODE's step derives from them (dRfromQ, as dxStepBody's dQtoR), so that a restored
    // copy is the saved data bit for bit and saving need not touch the data
    dReal* q_ode = (dReal*)dBodyGetQuaternion(s->body[b]);
    for (int i = 0; i < 4; i++) q_ode[i] = qt[i];
    dRfromQ((dReal*)dBodyGetRotation(s->body[b]), qt);
    dBodySetLinearVel(s->body[b], v[7], v[8], v[9]);
    dBodySetAngularVel(s->body[b], v[10], v[11], v[12]);
  }
  // every stop armed: ODE tests each hinge afresh at the next step (and adds a row only at
  // or past a stop, as it would have), so no limit flag of this data's past survives
  for (int j = m->support_body; j < m->njoint; j++) {
    const double* st = &s->stop[6 * j];
    set_stops(s, j, st[0], st[1]);
    s->stop_armed[j] = 1;
  }
  if (m->nmuscle > 0) {
    vm_data_restore(m->vm, s->vm, p);
    p += vm_data_state_size(m->vm);
    vm_afferents_restore(s->aff, p);
    p += vm_afferents_state_size(s->aff);
  }
  if (m->ncontact > 0) memcpy(s->contact_buf, p, sizeof(double) * contact_doubles(m));
  // the instant's kinematics and paths, exactly as the saved data had them
  if (s->kinematic) {
    limb_forward(m, s->q, s->qd, s->kin);
  } else {
    read_kin(s);
  }
  if (!s->bodies_only) limb_path_update(m, s->kin, s->path);
}

int sim_restore(sim* s, const void* in, diag* err) {
  if (state_check(s, in, err)) return -1;
  sigjmp_buf jb;
  ode_saved sv;
  ode_guard_enter(&sv, &jb);
  if (sigsetjmp(jb, 0)) {  // not expected after the checks; the sim is then unusable
    ode_guard_leave(&sv);
    s->failed = 1;
    return diag_set(err, s->m->file, 0, "%s", ode_text);
  }
  state_apply(s, in);
  ode_guard_leave(&sv);
  return 0;
}

int sim_need_afferents(sim* s, const int* spindles, int nspindle, const int* organs, int norgan) {
  free(s->aff_some);
  s->aff_some = NULL;
  s->n_spindle_some = s->n_organ_some = 0;
  if (nspindle + norgan <= 0) return 0;
  s->aff_some = malloc(sizeof(int) * (size_t)(nspindle + norgan));
  if (!s->aff_some) return -1;
  // each muscle once per list, in model order: the spindles' list, then the organs'
  for (int i = 0; i < s->m->nmuscle; i++)
    for (int k = 0; k < nspindle; k++)
      if (spindles[k] == i) {
        s->aff_some[s->n_spindle_some++] = i;
        break;
      }
  for (int i = 0; i < s->m->nmuscle; i++)
    for (int k = 0; k < norgan; k++)
      if (organs[k] == i) {
        s->aff_some[s->n_spindle_some + s->n_organ_some++] = i;
        break;
      }
  return 0;
}

// A held posture's muscles: the bodies stay where they are (at rest), and the muscle core
// alone steps at this instant's path lengths, with vmt = 0, under constant excitations, until
// the fibres' slowest state has settled (sinew_hold's steady state: VM's own force-length,
// activation, sag and yield at that length, not a separate steady-state formula). Then the
// spindles and tendon organs are put at their static equilibrium for the settled fascicle
// and tendon force, with the energy at 0. Time and step count are untouched.
int sim_settle_muscles(sim* s, const double* excitation, long nsteps, diag* err) {
  const limb_model* m = s->m;
  if (m->nmuscle == 0) return 0;
  for (int i = 0; i < m->nmuscle; i++) {
    s->vm->excitation[i] = excitation[i];
    s->vm->excitation_rate[i] = 0.0;
  }
  for (long k = 0; k < nsteps; k++) {
    for (int i = 0; i < m->nmuscle; i++) {
      s->vm->lmt[i] = s->path->lmt[i];
      s->vm->vmt[i] = 0.0;
    }
    int bad = vm_step(m->vm, s->vm, s->dt);
    if (bad) {
      s->failed = 1;
      int i = bad > 0 ? bad - 1 : 0;
      return diag_set(err, m->file, 0, "holding the posture: muscle '%s': numerical failure while settling (path %.6g m)",
                      m->muscle_name[i], s->path->lmt[i]);
    }
  }
  if (s->aff) vm_afferents_init(s->aff, m->vm, s->vm);
  return 0;
}
