// limb.h - limb models: a tree of rigid bodies on hinges with a fixed root, and muscles
// whose musculotendon paths run through points on the bodies and wrap over cylinders.
// Everything here is kinematics and file loading; the dynamics (ODE) live in sim.h.
// Units: m, kg, s, rad; the named coordinates q are those of the model file.
#ifndef SINEW_LIMB_H_
#define SINEW_LIMB_H_

#include "diag.h"
#include "vm.h"

#define LIMB_NAME_MAX 64

typedef enum limb_shape { LIMB_SHAPE_NONE = 0, LIMB_SHAPE_CAPSULE, LIMB_SHAPE_BOX, LIMB_SHAPE_SPHERE } limb_shape;
// hinge: q an angle [rad] about the axis; slide: q a displacement [m] along it (the sled of a
// <support>, or a file's own type="slide")
typedef enum limb_joint_type { LIMB_HINGE = 0, LIMB_SLIDE = 1 } limb_joint_type;
// a wrap surface: a cylinder (or a planar model's circle), or an ellipsoid (limb_kin.c)
typedef enum limb_wrap_type { LIMB_WRAP_CYLINDER = 0, LIMB_WRAP_ELLIPSOID = 1 } limb_wrap_type;

// The compiled model: immutable after limb_load. Body 0 is the fixed root; body b > 0 hangs
// from body_parent[b] on joint b - 1, whose hinge (or slide) sits at body b's origin. A root
// on a <support> is the file's root body moved to body support_body: body 0 is then the
// world ("world"), and the sled's carriages and slides come between.
typedef struct limb_model {
  char name[LIMB_NAME_MAX];
  char file[SINEW_PATH_MAX];
  int planar;                   // 1: every hinge is about z and every body origin and COM at z = 0
  double gravity[3];            // [m/s^2]

  int nbody;
  char (*body_name)[LIMB_NAME_MAX];  //                                         (nbody)
  int* body_parent;             // -1 for the root                              (nbody)
  double* body_pos;             // origin in the parent frame at hinge angle 0  (nbody x 3)
  double* body_mass;            // [kg]; 0 for the root                         (nbody)
  double* body_com;             // centre of mass in the body frame             (nbody x 3)
  double* body_inertia;         // about the COM, body axes: xx yy zz xy xz yz  (nbody x 6)
  int* body_shape;              // limb_shape, for drawing                      (nbody)
  double* body_shape_size;      // capsule: radius, -, -; box: half sizes; sphere: radius (nbody x 3)
  double* body_shape_from;      // capsule axis start / box and sphere centre   (nbody x 3)
  double* body_shape_to;        // capsule axis end                             (nbody x 3)

  int njoint;                   // = nbody - 1; joint j moves body j + 1
  char (*joint_name)[LIMB_NAME_MAX];  //                                        (njoint)
  double* joint_axis;           // unit hinge axis, parent and child frames     (njoint x 3)
  double* joint_sign;           // hinge angle phi = sign q + offset            (njoint)
  double* joint_offset;         // [rad]                                        (njoint)
  double* joint_lo;             // range of q [rad]                             (njoint)
  double* joint_hi;             //                                              (njoint)
  double* joint_init;           // default initial q [rad]                      (njoint)
  double* joint_damping;        // viscous damping [N m s/rad; slides N s/m]    (njoint)
  int* joint_type;              // limb_joint_type                              (njoint)
  double* joint_stiffness;      // passive spring about joint_rest [N m/rad; N/m] (njoint)
  double* joint_rest;           // [rad; m]                                     (njoint)
  double* joint_force;          // constant generalized force along +q [N m; N]: a support's lift (njoint)
  int nslide;                   // joints of type LIMB_SLIDE
  int support_body;             // the supported root (0: the root is fixed)

  int nmuscle;
  char (*muscle_name)[LIMB_NAME_MAX];  //                                       (nmuscle)
  vm_model* vm;                 // the muscle core's model of every muscle
  int* point_adr;               // first path point of each muscle              (nmuscle)
  int* point_num;               //                                              (nmuscle)
  int npoint;
  int* point_body;              //                                              (npoint)
  double* point_pos;            // in the body frame                            (npoint x 3)
  int* point_wrap;              // wrap on the segment from this point to the next, or -1 (npoint)
  double* point_seg_len;        // that segment's fixed length if both ends are on one body
                                // and it does not wrap, else -1 (its forces then cancel) (npoint)
  int* point_moving;            // 1 if the point ends a segment whose length can change and
                                // that is no twin (below)                      (npoint)
  int* point_twin;              // the segment from this point is the same as the one from an
                                // earlier point (same bodies, points and wrap; the triceps
                                // heads share their path over the elbow): that point; else -1 (npoint)
  // what a step evaluates, listed once at load
  double* fixed_len;            // summed length of each muscle's fixed segments [m] (nmuscle)
  int* seg_adr;                 // first of each muscle's changing segments in seg_point (nmuscle)
  int* seg_num;                 //                                              (nmuscle)
  int* seg_point;               // the first point of each changing segment, muscle by muscle (npoint)
  int* moving_point;            // the points with point_moving set              (nmoving)
  int nmoving;
  double* gamma_dynamic;        // constant fusimotor drive [pps] (spindles)    (nmuscle)
  double* gamma_static;         //                                              (nmuscle)

  int nwrap;
  char (*wrap_name)[LIMB_NAME_MAX];  //                                         (nwrap)
  int* wrap_body;               //                                              (nwrap)
  double* wrap_center;          // a point on the cylinder axis, body frame     (nwrap x 3)
  double* wrap_axis;            // unit axis, body frame                        (nwrap x 3)
  double* wrap_e1;              // unit vectors normal to the axis, e1 x e2 = axis (nwrap x 3)
  double* wrap_e2;              //                                              (nwrap x 3)
  double* wrap_radius;          // [m]                                          (nwrap)
  double* wrap_half_len;        // half the cylinder's length [m], INFINITY for an unbounded one:
                                // the path does not wrap when both tangent points lie beyond
                                // the ends (OpenSim 4.0's WrapCylinder rule)      (nwrap)
  int* wrap_dir;                // cylinder: +1: the path turns counter-clockwise about the axis
                                // from origin to insertion; -1 clockwise. Ellipsoid: the side
                                // the path passes, +-1 +-x, +-2 +-y, +-3 +-z of its frame
                                // (e1, e2, axis); 0 the shorter way                (nwrap)
  int* wrap_type;               // limb_wrap_type                                (nwrap)
  double* wrap_radii;           // ellipsoid semi-axes along e1, e2, axis [m]   (nwrap x 3)
  int nsite;                    // named points fixed on bodies (<site>): the hand, the paw
  char (*site_name)[LIMB_NAME_MAX];  //                                         (nsite)
  int* site_body;               //                                              (nsite)
  double* site_pos;             // in the body frame [m]                        (nsite x 3)

  // ground contact: spheres on bodies against one static plane (sim.c: ODE contact joints)
  int ncontact;
  char (*contact_name)[LIMB_NAME_MAX];  //                                      (ncontact)
  int* contact_body;            //                                              (ncontact)
  int* body_ncontact;           // how many contacts each body has               (nbody)
  double* contact_pos;          // sphere centre in the body frame [m]          (ncontact x 3)
  double* contact_radius;       // [m]                                          (ncontact)
  double* contact_stiffness;    // normal spring [N/m]                          (ncontact)
  double* contact_damping;      // normal damper [N s/m]                        (ncontact)
  int has_ground;
  double ground_normal[3];      // unit, against gravity
  double ground_height;         // the plane's offset along the normal [m]: points p with normal . p = height
  double ground_mu;             // Coulomb friction coefficient
  double ground_belt;           // treadmill speed [m/s]: the surface moves along -ground_walk at this speed
  double ground_walk[3];        // the walking direction (unit, in the plane): +x

  // reflex parameter overrides, "reflex.<from>.<afferent>.<to>.<gain|delay|threshold>": kept
  // with the model and applied to every matching loop of the reflexes a data loads (reflex.h)
  int nreflex_override;
  struct limb_reflex_override* reflex_override;  //                             (nreflex_override)
  void* buffer_;
} limb_model;

typedef enum { LIMB_REFLEX_GAIN = 0, LIMB_REFLEX_DELAY, LIMB_REFLEX_THRESHOLD } limb_reflex_attr;
typedef struct limb_reflex_override {
  int from, to, afferent;       // muscles; afferent 0 ia, 1 ii, 2 ib
  int attr;                     // limb_reflex_attr
  double value;                 // range-checked at load as a reflex file's value
  char key[160];
} limb_reflex_override;

// A reflex override's value against its attribute's range (gain [-1, 1] per pps, delay
// [0, 1] s, threshold [0, 1000] pps): 0, or -1 with err naming where (file, line) and what.
int limb_reflex_value_check(int attr, double value, const char* file, int line, const char* what, diag* err);

// Load and compile a limb model file. Return the model, or NULL with *err naming the file,
// line and field; nothing stays allocated on failure. muscles_dir is where muscle files
// named by <muscle file="..."> are looked up when not found beside the limb file.
limb_model* limb_load(const char* path, diag* err);
// The same with n parameter overrides, set in the file's elements before they are read, so
// that each is checked as the file's own value would be: keys "<muscle>.<attr>",
// "<muscle>.fibers.<type>.<attr>", "<joint>.<attr>", "<body>.<attr>" for the attributes that
// hold one number (muscle mass l0 l0t lmt_max pennation ur gamma_dynamic gamma_static; fibers
// fraction units threshold; joint init damping sign offset stiffness rest; body mass), in the file's units,
// "ground.<height|mu|stiffness|damping|belt>" for the limb's <ground>,
// and "reflex.<from>.<afferent>.<to>.<gain|delay|threshold>" for the loops of any reflex file
// (or list) a data of this model loads: each sets that attribute of every loop from muscle
// <from>'s afferent (ia, ii, ib) to muscle <to>, and must match at least one loop there.
// An unknown key or a bad value is an error naming the key.
limb_model* limb_load_overrides(const char* path, const char* const* keys, const double* values, int n, diag* err);
// A limb document in memory (len bytes), as if it were the file at path: path names it in
// messages and is where its fiber_types path is taken from. A derived document (base=) is
// not supported here.
limb_model* limb_load_memory(const char* buf, size_t len, const char* path, diag* err);
void limb_free(limb_model* m);  // limb_free(NULL) is a no-op

// Index of the joint / muscle / body called name, or -1.
int limb_joint(const limb_model* m, const char* name);
int limb_muscle(const limb_model* m, const char* name);
int limb_body(const limb_model* m, const char* name);

// ---------------------------------------------------------------------------
// kinematics: body poses and velocities, from the model's own forward kinematics or from a
// simulator, in flat per-body arrays

typedef struct limb_kin {
  double* R;                    // body rotation, row-major, body -> world      (nbody x 9)
  double* x;                    // body origin in the world                     (nbody x 3)
  double* v;                    // velocity of the body origin                  (nbody x 3)
  double* w;                    // angular velocity                             (nbody x 3)
} limb_kin;

// Allocate kinematics for m (zeroed); NULL if out of memory.
limb_kin* limb_kin_new(const limb_model* m);
void limb_kin_free(limb_kin* k);

// Forward kinematics at coordinates q [rad] and rates qd [rad/s] (njoint each; qd may be NULL).
void limb_forward(const limb_model* m, const double* q, const double* qd, limb_kin* k);

// Does muscle i's path cross joint j (points on both sides of it)?
int limb_spans(const limb_model* m, int i, int j);

// ---------------------------------------------------------------------------
// musculotendon paths

// Per-step path geometry: lengths, lengthening velocities, and what force application needs.
typedef struct limb_path {
  double* lmt;                  // path length [m]                              (nmuscle)
  double* vmt;                  // lengthening velocity [m/s], analytic          (nmuscle)
  double* p;                    // path points in the world                     (npoint x 3)
  double* pv;                   // their velocities                             (npoint x 3)
  double* u;                    // -dL/d(point k): the unit vector from point k toward the
                                // next (straight) or toward the first tangent point
                                // (wrapped); not unit on a shrunk surface      (npoint x 3)
  double* u_end;                // wrapped segments: -dL/d(the next point): the unit vector
                                // from it back toward the second tangent point (npoint x 3)
  double* t1;                   // wrapped segments: tangent points in the world (npoint x 3)
  double* t2;                   //                                              (npoint x 3)
  int* wrapped;                 // segment k wrapped now: 0, 1, or LIMB_WRAP_SHRUNK (npoint)
  double* seg_len;              // length of each changing segment [m]          (npoint)
  double* seg_vel;              // its lengthening velocity [m/s]               (npoint)
} limb_path;

limb_path* limb_path_new(const limb_model* m);
void limb_path_free(limb_path* p);

// Path lengths and velocities of every muscle from body kinematics, with every path point
// placed in the world (for drawing). No allocation.
void limb_path_eval(const limb_model* m, const limb_kin* k, limb_path* p);

// The same at q with joint j moving at a unit rate (qd: njoint doubles of scratch, zeroed
// here but for qd[j] = 1): p->lmt the lengths, -p->vmt the moment arms r = -dL/dq_j [m], and
// k the kinematics, whose velocities are then d/dq_j.
void limb_eval_unit_rate(const limb_model* m, const double* q, int j, double* qd, limb_kin* k, limb_path* p);

// Each muscle's fascicle at rest on the evaluated path p, as a still draws it: its passive-
// equilibrium length (L0 where the path is too slack for one) along the path, times
// cos(pennation) [m] (nmuscle).
void limb_rest_fascicles(const limb_model* m, const limb_path* p, double* fascicle);

// The same for a simulation step: lengths, velocities, and the points and unit vectors that
// force application needs. Points inside a run fixed in one body are not placed (their
// p[] is left as it was), and a twin segment (point_twin) keeps its data at its twin's
// index only; planar models take a 2-D path for the points. No allocation.
void limb_path_update(const limb_model* m, const limb_kin* k, limb_path* p);

// Add each muscle's tendon force [N] along its path to the bodies' loads: load[6 b..6 b+2]
// += force [N], load[6 b+3..6 b+5] += torque about the world point ref[3 b..] [N m], for
// every attachment and tangent point on body b >= 1 (body 0 is fixed and takes nothing).
void limb_path_loads(const limb_model* m, const limb_path* p, const double* force, const double* ref, double* load);

// Length of the straight-or-wrapped segment from a to b (world), wrapping over wrap w whose
// body pose is (R, x); fills tangent points and the ends' -dL/d(end) (unit vectors toward the
// tangent points, but on a shrunk ellipsoid); returns 0 (straight), 1 (wrapped), or
// LIMB_WRAP_SHRUNK: wrapped over an ellipsoid shrunk for an end inside or near it, whose
// size depends on the ends (the reactions on the wrap body then act at the ends).
#define LIMB_WRAP_SHRUNK 2
int limb_wrap_segment(const limb_model* m, int w, const double* R, const double* x, const double* a,
                      const double* b, double* len, double* t1, double* t2, double* ua, double* ub);

#endif  // SINEW_LIMB_H_
