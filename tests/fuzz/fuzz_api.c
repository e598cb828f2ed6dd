// fuzz_api.c - libFuzzer target: the public C API (sinew/sinew.h) driven by random call
// sequences, as a careless or hostile caller would drive it. Each input is a program of
// one-byte opcodes with their operands: make and free data of the shipped planar arm and a
// one-hinge limb without muscles and a block on the ground on a sled, a belt under it (and load and free models), step, take states and restore
// them with bytes mutated, set inputs to hostile values, reset, drive kinematically, load
// reflexes, set controllers (one that writes hostile inputs, one that steps its own data,
// one that frees it), read outputs. Every call must return or fail with a message; a
// successful step must leave every excitation used within [0, 1].
#include <math.h>

#include "fuzz_common.h"
#include "sinew/sinew.h"

#define NSLOT 3
#define NBUF 2
#define MAX_STEPS 300           // per input: an execution stays well under a second
#define MAX_OPS 64

static const char* const limb_files[] = {SINEW_ROOT "/limbs/planar_arm.xml",
                                         SINEW_ROOT "/tests/data/one_hinge_no_muscle.xml",
                                         SINEW_ROOT "/tests/data/ground_block.xml"};
#define NMODEL 3
static sinew_model* models[NMODEL];  // loaded once: a limb's load sweeps every path

typedef struct {
  const uint8_t* p;
  size_t n;
} reader;

static int more(const reader* r) { return r->n > 0; }
static unsigned byte(reader* r) {
  if (!r->n) return 0;
  r->n--;
  return *r->p++;
}

static const double hostile[] = {0.0, 0.5, 1.0, -1.0, 2.0, 1e3, -1e3, 1e308, -1e308, 1e-300, NAN, INFINITY, -INFINITY,
                                 0.9, 1e6, 3.14159, -0.5, 1e-9};
#define NHOSTILE (sizeof hostile / sizeof hostile[0])

// a value: one of the hostile table, or 8 raw bytes
static double value(reader* r) {
  unsigned b = byte(r);
  if (b < 0xf0) return hostile[b % NHOSTILE];
  double v = 0;
  unsigned char raw[8];
  for (int k = 0; k < 8; k++) raw[k] = (unsigned char)byte(r);
  memcpy(&v, raw, sizeof v);
  return v;
}

typedef struct {
  sinew_data* d[NSLOT];
  int model_of[NSLOT];
  void* buf[NBUF];
  size_t size[NBUF];
  double hostile_in[4];
  int freed[NSLOT];             // set by the freeing controller
  long steps;
} world;

typedef struct {
  world* w;
  int slot;
  int kind;
} ctl_user;

static ctl_user users[NSLOT];

// the controllers: 0 writes hostile inputs, 1 steps its own data (refused: busy), 2 frees it
static int controller(sinew_data* d, void* user) {
  ctl_user* u = user;
  const sinew_model* m = sinew_data_model(d);
  sinew_error err;
  switch (u->kind) {
    case 0: {
      int nm = sinew_model_count(m, SINEW_MUSCLE);
      double* e = sinew_inputs(d, SINEW_EXCITATION);
      double* r = sinew_inputs(d, SINEW_EXCITATION_RATE);
      for (int i = 0; i < nm; i++) {
        e[i] = u->w->hostile_in[i % 4];
        r[i] = u->w->hostile_in[(i + 1) % 4];
      }
      return 0;
    }
    case 1:
      if (sinew_step(d, 1, &err) == 0 || sinew_reset(d, NULL, &err) == 0) abort();  // busy: must fail
      return 0;
    default:
      u->w->freed[u->slot] = 1;
      sinew_data_free(d);
      return 0;
  }
}

static void check_failed_call(int rc, const sinew_error* err) {
  if (rc && !err->msg[0]) abort();  // an error without a message
}

static void check_excitation(const sinew_data* d) {
  int nm = sinew_model_count(sinew_data_model(d), SINEW_MUSCLE);
  const double* u = sinew_outputs(d, SINEW_EXCITATION_USED);
  for (int i = 0; i < nm; i++)
    if (!(u[i] >= -2e-12 && u[i] <= 1.0 + 2e-12)) abort();  // the rule's 1e-12, and rounding
}

static void drop(world* w, int s) {
  if (!w->freed[s]) sinew_data_free(w->d[s]);
  w->d[s] = NULL;
  w->freed[s] = 0;
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (!models[0]) {
    for (int k = 0; k < NMODEL; k++) {
      sinew_error err;
      models[k] = sinew_load(limb_files[k], &err);
      if (!models[k]) abort();
    }
  }
  static int trace = -1;  // FUZZ_API_TRACE=1: each call and its error, for a reproducer
  if (trace < 0) trace = getenv("FUZZ_API_TRACE") != NULL;
  reader rd = {data, size};
  world w;
  memset(&w, 0, sizeof w);
  sinew_error err;
  double q[8], qd[8];
  for (int op = 0; op < MAX_OPS && more(&rd); op++) {
    unsigned code = byte(&rd) % 16, s = byte(&rd) % NSLOT;
    sinew_data* d = w.d[s];
    err.msg[0] = 0;
    int rc = 0;
    switch (code) {
      case 0: {  // data_new: the model, hostile q0 or none, options
        if (d) drop(&w, s);
        int mi = (int)(byte(&rd) % NMODEL);
        unsigned f = byte(&rd);
        const sinew_model* m = models[mi];
        int nj = sinew_model_count(m, SINEW_JOINT);
        for (int j = 0; j < nj; j++) q[j] = (f & 1) ? value(&rd) : 0.1 * j;
        static const double dts[] = {0, 1e-3, 5e-4, 2e-3, NAN, -1, 1e-7, 0.5};
        sinew_options opt = {.dt = dts[(f >> 1) & 7], .muscles_off = (f >> 4) & 1, .no_damping = (f >> 5) & 1,
                             .no_afferents = (f >> 6) & 1};
        w.d[s] = sinew_data_new(m, (f & 0x81) ? q : NULL, (f & 0x80) ? NULL : &opt, &err);
        w.model_of[s] = mi;
        if (!w.d[s]) check_failed_call(-1, &err);
        break;
      }
      case 1:  // free
        if (d) drop(&w, s);
        break;
      case 2: {  // step
        int n = (int)(byte(&rd) % 24) - 2;  // a few negative counts too
        if (w.steps + (n > 0 ? n : 0) > MAX_STEPS) n = 0;
        if (n > 0) w.steps += n;
        rc = sinew_step(d, n, &err);
        check_failed_call(rc, &err);
        if (w.freed[s]) {  // the controller freed it: the step says so, the data is gone
          if (!rc) abort();
          w.d[s] = NULL;
          w.freed[s] = 0;
        } else if (d && !rc && n > 0) {
          check_excitation(d);
        }
        break;
      }
      case 3: {  // get_state into a buffer (sometimes too small)
        unsigned b = byte(&rd) % NBUF, f = byte(&rd);
        size_t need = sinew_state_size(d);
        free(w.buf[b]);
        w.size[b] = need > 0 && (f & 7) == 0 ? need - 1 : need;
        w.buf[b] = w.size[b] ? malloc(w.size[b]) : NULL;
        rc = sinew_get_state(d, w.buf[b], w.size[b], &err);
        check_failed_call(rc, &err);
        if (rc) {
          free(w.buf[b]);
          w.buf[b] = NULL;
          w.size[b] = 0;
        }
        break;
      }
      case 4: {  // set_state from a buffer, with mutated bytes and sizes
        unsigned b = byte(&rd) % NBUF, nmut = byte(&rd) % 5;
        if (!w.buf[b]) break;
        unsigned char* copy = malloc(w.size[b]);
        memcpy(copy, w.buf[b], w.size[b]);
        for (unsigned k = 0; k < nmut; k++) {
          size_t at = ((size_t)byte(&rd) << 8 | byte(&rd)) % w.size[b];
          unsigned how = byte(&rd);
          if (how < 0x80) {
            copy[at] ^= (unsigned char)(1u << (how & 7));
          } else if (at + 8 <= w.size[b]) {  // a whole double (or two ints) hostile
            double v = value(&rd);
            memcpy(copy + at - at % 8, &v, sizeof v);
          }
        }
        size_t sz = w.size[b];
        unsigned f = byte(&rd);
        if (f == 1 && sz) sz--;
        rc = sinew_set_state(d, copy, sz, &err);
        check_failed_call(rc, &err);
        free(copy);
        break;
      }
      case 5: {  // an input set to a hostile value
        int which = (int)(byte(&rd) % 7) - 1;  // -1 and SINEW_NINPUT: no such input
        unsigned i = byte(&rd);
        double v = value(&rd);
        double* in = sinew_inputs(d, (sinew_input)which);
        if (which < 0 || which >= SINEW_NINPUT) {
          if (in) abort();
          break;
        }
        if (!in) break;
        const sinew_model* m = sinew_data_model(d);
        int n = which == SINEW_JOINT_TORQUE ? sinew_model_count(m, SINEW_JOINT) : sinew_model_count(m, SINEW_MUSCLE);
        if (n > 0) in[i % (unsigned)n] = v;
        break;
      }
      case 6: {  // reset, at hostile angles or the init
        unsigned f = byte(&rd);
        int nj = d ? sinew_model_count(sinew_data_model(d), SINEW_JOINT) : 0;
        for (int j = 0; j < nj; j++) q[j] = value(&rd);
        rc = sinew_reset(d, (f & 1) ? q : NULL, &err);
        check_failed_call(rc, &err);
        break;
      }
      case 7: {  // the kinematic drive
        unsigned f = byte(&rd);
        int nj = d ? sinew_model_count(sinew_data_model(d), SINEW_JOINT) : 0;
        for (int j = 0; j < nj; j++) {
          q[j] = (f & 2) ? value(&rd) : 0.2 * j;
          qd[j] = (f & 4) ? value(&rd) : 0.0;
        }
        rc = sinew_set_kinematics(d, (f & 1) ? NULL : q, (f & 8) ? NULL : qd, &err);
        check_failed_call(rc, &err);
        break;
      }
      case 8: {  // load and free a model: the small limb, with an override of a hostile value
        const char* key = byte(&rd) & 1 ? "hinge.damping" : "rod.mass";
        double v = value(&rd);
        sinew_model* m = sinew_load_overrides(limb_files[1], &key, &v, 1, &err);
        if (!m) check_failed_call(-1, &err);
        sinew_model_free(m);
        break;
      }
      case 9: {  // the muscle core's path
        int k = (int)(byte(&rd) % 8) - 1;
        const char* name = k < 0 ? "bogus" : sinew_path_name(k);
        rc = sinew_set_path(d, name, &err);
        check_failed_call(rc, &err);
        break;
      }
      case 10: {  // read an output (out-of-range kinds: NULL)
        int which = (int)(byte(&rd) % (SINEW_NOUTPUT + 2)) - 1;
        const double* out = sinew_outputs(d, (sinew_output)which);
        if (which < 0 || which >= SINEW_NOUTPUT) {
          if (out) abort();
          break;
        }
        if (!d) break;
        const sinew_model* m = sinew_data_model(d);
        int n = which <= SINEW_QD ? sinew_model_count(m, SINEW_JOINT) : sinew_model_count(m, SINEW_MUSCLE);
        volatile double sum = 0;
        for (int i = 0; i < n; i++) sum += out[i];
        (void)sum;
        (void)sinew_time(d), (void)sinew_steps(d), (void)sinew_failed(d), (void)sinew_data_path(d);
        break;
      }
      case 11: {  // the model's accessors, indices out of range
        const sinew_model* m = models[byte(&rd) % NMODEL];
        int j = (int)(signed char)byte(&rd);
        double lo, hi, init;
        sinew_joint_range(m, j, &lo, &hi, &init);
        (void)sinew_model_name(m, (sinew_kind)(byte(&rd) % 4), j);
        break;
      }
      case 12: {  // reflexes: the arm's file, or none
        unsigned f = byte(&rd);
        rc = sinew_load_reflexes(d, (f & 1) ? SINEW_ROOT "/limbs/planar_arm_reflex.xml" : NULL, &err);
        check_failed_call(rc, &err);
        break;
      }
      case 13: {  // a controller, or none
        unsigned f = byte(&rd);
        for (int k = 0; k < 4; k++) w.hostile_in[k] = value(&rd);
        if (!d) break;
        users[s] = (ctl_user){&w, (int)s, (int)(f % 3)};
        sinew_set_controller(d, (f & 4) ? NULL : controller, &users[s]);
        break;
      }
      case 14: {  // the fusimotor and perturbation tables: shipped, missing, none
        unsigned f = byte(&rd);
        const char* path = (f & 3) == 0   ? SINEW_ROOT "/limbs/planar_arm_perturb.csv"
                           : (f & 3) == 1 ? SINEW_ROOT "/limbs/planar_arm_excitation.csv"
                           : (f & 3) == 2 ? SINEW_ROOT "/no/such.csv"
                                          : NULL;
        rc = (f & 4) ? sinew_load_perturbation(d, path, &err) : sinew_load_excitation(d, path, &err);
        check_failed_call(rc, &err);
        break;
      }
      default:  // NULL everywhere a pointer is wanted
        rc = 0;
        if (sinew_step(NULL, 1, &err) != -1 || sinew_get_state(NULL, q, 8, &err) != -1 ||
            sinew_set_state(NULL, q, 8, &err) != -1 || sinew_data_new(NULL, NULL, NULL, &err) ||
            sinew_load(NULL, &err) || sinew_set_kinematics(d, NULL, NULL, &err) != -1)
          abort();
        break;
    }
    if (trace) fprintf(stderr, "op %u slot %u: %s\n", code, s, err.msg[0] ? err.msg : "ok");
  }
  for (int s = 0; s < NSLOT; s++)
    if (w.d[s]) drop(&w, s);
  for (int b = 0; b < NBUF; b++) free(w.buf[b]);
  return 0;
}
