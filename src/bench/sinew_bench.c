// sinew_bench.c - sinew-bench, the program behind `sinew bench`: throughput figures as
// lines "name value unit". A benchmark, not a test: run it on an idle machine and read the
// numbers. Its own program because it times the internal layers (the muscle core's paths,
// sim steps, the renderer) that the public API does not show.
#include "sinew/units.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"  // cli_find_data (src/cli/cli_data.c)
#include "csv.h"
#include "sinew/sinew.h"
#include "limb.h"
#include "muscle_load.h"
#include "render.h"
#include "sim.h"
#include "spindle.h"
#include "stage.h"
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

// SINEW_VM_PATH, read once at the start as the sinew command reads it (the library reads no
// environment): its path index and name, or -1 and NULL for each data's own choice. Set in
// main before any benchmark runs, then only read.
static int bench_vm_path = -1;
static const char* bench_vm_path_name;

// the limb's camera preset renders/NAME.cam
static int load_camera(const limb_model* m, render_camera* cam) {
  char rel[LIMB_NAME_MAX + 16], path[4200];
  snprintf(rel, sizeof rel, "renders/%s.cam", m->name);
  cli_find_data(rel, path, sizeof path);
  diag err;
  if (render_camera_load(path, cam, &err)) {
    diag_print(&err);
    return -1;
  }
  return 0;
}


static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// ns per muscle-step in musculotendon mode at dt = 1 ms, with a cyclic excitation and path
// so that every switch (recruitment, rise/fall, sag, T_U) is crossed again and again. nbatch
// copies of the muscle are stepped together, each with its own phase, as a limb steps its
// muscles: vm_step runs each phase over all muscles, so independent muscles overlap.
static double bench_muscle(const fibre_table* table, vm_muscle_spec spec, vm_recruitment rec, int units,
                           int nbatch, int vm_path, double* iters_per_step, const char** path_used) {
  *path_used = "?";
  spec.recruitment = rec;
  for (int g = 0; g < spec.ngroup; g++) {
    spec.group[g].units = rec == VM_RECRUIT_CONTINUOUS ? 0 : units;
    if (rec != VM_RECRUIT_CONTINUOUS) spec.group[g].threshold = -1;
  }
  vm_muscle_spec specs[16];
  for (int i = 0; i < nbatch; i++) specs[i] = spec;
  vm_error ve;
  vm_model* m = vm_model_new(table->type, table->ntype, &table->passive, specs, nbatch, &ve);
  if (!m) return NAN;
  vm_data* d = vm_data_new(m);
  if (vm_path < 0) vm_path = bench_vm_path;           // SINEW_VM_PATH, if set
  if (vm_path >= 0) vm_data_set_path(m, d, vm_path);  // else the data's own choice
  *path_used = vm_path_name(vm_data_path(d));
  double lmt_mid = vm_passive_lmt(m, 0, m->l0[0]), amp = 0.05 * m->l0[0];
  const double dt = 1e-3, w = 2.0 * SINEW_PI;
  const long n = 400000 / nbatch;
  // one 1 s cycle of the drive, tabulated so that the timing measures the muscles only
  enum { CYCLE = 1000 };
  double exc[CYCLE], exc_rate[CYCLE], path[CYCLE], path_rate[CYCLE];  // 32 kB of stack
  for (int k = 0; k < CYCLE; k++) {
    // excitation: a 1 Hz raised cosine 0..1; path: a 1 Hz sine of +-0.05 L0
    double ph = w * (double)k * dt;
    exc[k] = 0.5 - 0.5 * cos(ph);
    exc_rate[k] = 0.5 * w * sin(ph);
    path[k] = lmt_mid + amp * sin(ph);
    path_rate[k] = amp * w * cos(ph);
  }
  for (int i = 0; i < nbatch; i++) {
    d->lmt[i] = lmt_mid;
    vm_equilibrate(m, d, i);
  }
  long iters = 0;
  double best = INFINITY;
  for (int rep = 0; rep < 3; rep++) {
    double t0 = now();
    for (long k = 0; k < n; k++) {
      for (int i = 0; i < nbatch; i++) {  // phases spread over the cycle
        int j = (int)((k + (long)i * CYCLE / nbatch) % CYCLE);
        d->excitation[i] = exc[j];
        d->excitation_rate[i] = exc_rate[j];
        d->lmt[i] = path[j];
        d->vmt[i] = path_rate[j];
      }
      vm_step(m, d, dt);
      iters += d->newton_iters;
    }
    best = fmin(best, (now() - t0) / (double)(n * nbatch));
  }
  *iters_per_step = (double)iters / (3.0 * (double)(n * nbatch));
  vm_data_free(d);
  vm_model_free(m);
  return best * 1e9;
}

// a cyclic excitation: a 1 Hz raised cosine per muscle, phases spread over the muscles,
// tabulated at 1 ms so that the timing measures the simulator, not the driver's cos/sin
enum { CYCLE_MS = 1000 };
enum { CYCLE_MAX_MUSCLES = 256 };
typedef struct {
  double u[CYCLE_MS], rate[CYCLE_MS];
  long offset[CYCLE_MAX_MUSCLES];  // each muscle's phase, in table rows
} cycle_table;

static void cycle_fill(cycle_table* c, int nmuscle) {
  const double w = 2.0 * SINEW_PI;
  for (int i = 0; i < CYCLE_MAX_MUSCLES; i++) c->offset[i] = (long)(i % nmuscle) * CYCLE_MS / nmuscle;
  for (int k = 0; k < CYCLE_MS; k++) {
    c->u[k] = 0.5 - 0.5 * cos(w * 1e-3 * k);
    c->rate[k] = 0.5 * w * sin(w * 1e-3 * k);
  }
}

// the table row of muscle i at a step whose own row is j0 = step % CYCLE_MS (one integer
// division per step, not one per muscle: the driver should cost next to nothing)
static inline long cycle_row(const cycle_table* c, long j0, int i) {
  long j = j0 + c->offset[i % CYCLE_MAX_MUSCLES];
  return j >= CYCLE_MS ? j - CYCLE_MS : j;
}

static void cyclic_excitation(sim* s, const limb_model* m, const cycle_table* c, long step) {
  long j0 = step % CYCLE_MS;
  for (int i = 0; i < m->nmuscle; i++) {
    long j = cycle_row(c, j0, i);
    sim_set_excitation(s, i, c->u[j], c->rate[j]);
  }
}

// the best time per step of a stepper (steps k .. k+n-1; nonzero on failure): repeats of
// about 0.15 s each (sized by a first 2000 steps), the best of five, since a shared machine's
// noise only ever slows a repeat down; NAN on failure
typedef int (*stepper)(void* ctx, long k);

static double best_per_step(stepper step, void* ctx) {
  long n = 2000, done = 0;
  double best = INFINITY;
  for (int rep = -1; rep < 5; rep++) {
    double t0 = now();
    for (long k = 0; k < n; k++)
      if (step(ctx, done + k)) return NAN;
    double per_step = (now() - t0) / (double)n;
    done += n;
    if (rep < 0) {
      n = (long)fmin(fmax(0.15 / per_step, 2000.0), 1e6);
      continue;
    }
    best = fmin(best, per_step);
  }
  return best;
}

typedef struct {
  sim* s;
  const limb_model* m;
  const cycle_table* cyc;
} sim_ctx;

static int sim_stepper(void* ctx, long k) {
  sim_ctx* c = ctx;
  diag err;
  cyclic_excitation(c->s, c->m, c->cyc, k);
  if (!sim_step(c->s, &err)) return 0;
  diag_print(&err);
  return -1;
}

// a bench sim on SINEW_VM_PATH's path, if set (the library reads no environment)
static sim* bench_sim_new(const limb_model* m, const sim_options* opt, diag* err) {
  sim* s = sim_new(m, NULL, opt, err);
  if (s && bench_vm_path >= 0) {
    if (sim_muscles_mut(s)) vm_data_set_path(m->vm, sim_muscles_mut(s), bench_vm_path);
    if (sim_afferents_mut(s)) vm_afferents_set_path(sim_afferents_mut(s), bench_vm_path);
  }
  return s;
}

// simulated seconds per wall second for a limb at dt = 1 ms, no output; and the split of a
// step's time between the muscle core, the paths and the rest (ODE, force application)
// what: 0 the limb, 1 with afferents and energetics, 2 its bodies alone (bare ODE)
static double limb_rate(const limb_model* m, const cycle_table* cyc, int what, int* failed) {
  diag err;
  sim_options opt = {.dt = 1e-3, .no_afferents = what != 1, .bodies_only = what == 2};
  sim_ctx c = {bench_sim_new(m, &opt, &err), m, cyc};
  if (!c.s) {
    diag_print(&err);
    *failed = 1;
    return NAN;
  }
  double best = best_per_step(sim_stepper, &c);
  if (best != best) *failed = 1;
  sim_free(c.s);
  return best;
}

typedef struct {
  sinew_data* d;
  const cycle_table* cyc;
  int nm;
  double *u, *rate;
} api_ctx;

static int api_stepper(void* ctx, long k) {
  api_ctx* c = ctx;
  long j0 = k % CYCLE_MS;
  for (int i = 0; i < c->nm; i++) {
    long j = cycle_row(c->cyc, j0, i);
    c->u[i] = c->cyc->u[j];
    c->rate[i] = c->cyc->rate[j];
  }
  sinew_error err;
  if (!sinew_step(c->d, 1, &err)) return 0;
  diag_print((diag*)&err);
  return -1;
}

// the same through the public API (sinew_step: inputs, schedules, reflexes, then the step),
// with the reflex file on when given
static double api_rate(const char* limb_path_name, const cycle_table* cyc, const char* reflex, int* failed) {
  sinew_error err;
  sinew_model* model = sinew_load(limb_path_name, &err);
  // afferents only where the reflexes read them, as the arm_sim line runs without any
  sinew_options opt = {.dt = 1e-3, .no_afferents = 1, .path = bench_vm_path_name};
  sinew_data* d = model ? sinew_data_new(model, NULL, &opt, &err) : NULL;
  double best = NAN;
  if (!d || (reflex && sinew_load_reflexes(d, reflex, &err))) {
    diag_print((diag*)&err);
  } else {
    api_ctx c = {d, cyc, sinew_model_count(model, SINEW_MUSCLE), sinew_inputs(d, SINEW_EXCITATION),
                 sinew_inputs(d, SINEW_EXCITATION_RATE)};
    best = best_per_step(api_stepper, &c);
  }
  if (best != best) *failed = 1;
  sinew_data_free(d);
  sinew_model_free(model);
  return best;
}

// ms to load and compile the limb file (limb_load alone: parse, checks, the lmt_max sweeps,
// the muscle core's tables), best of five; NAN if it fails
static double load_ms(const char* path) {
  double best = INFINITY;
  for (int rep = 0; rep < 5; rep++) {
    diag err;
    double t0 = now();
    limb_model* m = limb_load(path, &err);
    double t = now() - t0;
    if (!m) return NAN;
    limb_free(m);
    best = fmin(best, t);
  }
  return best * 1e3;
}

static int ground_stepper(void* d, long k) {
  (void)k;
  sinew_error err;
  if (!sinew_step(d, 1, &err)) return 0;
  diag_print((diag*)&err);
  return -1;
}

// A limb of the README through sinew_step, with its tables, reflexes or controller (NULL:
// none; paths relative to the data folder), from settle steps in: the best seconds per step
// in *best. 0, or the exit status.
static int bench_data(const char* limb_rel, const char* exc_rel, const char* reflex_rel, const char* ctl_rel,
                      int settle, const char* what, double* best) {
  const char* rel[4] = {limb_rel, exc_rel, reflex_rel, ctl_rel};
  char path[4][1024] = {{0}};
  for (int k = 0; k < 4; k++)
    if (rel[k] && cli_find_data(rel[k], path[k], sizeof path[k])) {
      fprintf(stderr, "sinew bench: %s's files are not found (%s)\n", what, rel[k]);
      return EXIT_BAD_INPUT;
    }
  sinew_error err;
  sinew_model* model = sinew_load(path[0], &err);
  const sinew_options opt = {.path = bench_vm_path_name};
  sinew_data* d = model ? sinew_data_new(model, NULL, &opt, &err) : NULL;
  int rc = 0;
  if (!d || (exc_rel && sinew_load_excitation(d, path[1], &err)) || (reflex_rel && sinew_load_reflexes(d, path[2], &err)) ||
      (ctl_rel && sinew_load_controller(d, path[3], &err)) || sinew_step(d, settle, &err)) {
    diag_print((diag*)&err);
    rc = EXIT_RUN_FAILED;
  } else {
    *best = best_per_step(ground_stepper, d);
    if (*best != *best) rc = EXIT_RUN_FAILED;
  }
  sinew_data_free(d);
  sinew_model_free(model);
  return rc;
}

// The standing cat of the README (limbs/cat_hindlimb_ground.xml with cat_stand.csv and
// cat_stand_reflex.xml: contacts, sled, reflexes, every afferent), from a moment the limb
// stands (1 s in), against the fixed-pelvis cat with afferents.
static int bench_cat_ground(double cat_afferents_rate) {
  double best;
  int rc = bench_data("limbs/cat_hindlimb_ground.xml", "limbs/cat_stand.csv", "limbs/cat_stand_reflex.xml", NULL, 1000,
                      "the standing cat", &best);
  if (!rc)
    printf("cat_ground_sim_s_per_wall_s %.1f sim-s/wall-s (the standing cat on the ground: 2 contacts, the sled, "
           "cat_stand_reflex.xml, every afferent; %.2f of cat_sim_afferents_s_per_wall_s)\n",
           1.0 / (best / 1e-3), (1.0 / (best / 1e-3)) / cat_afferents_rate);
  return rc;
}

// The stepping cat of the README (limbs/cat_treadmill.xml under limbs/cat_stepping.xml: the
// belt, contacts, sled, the locomotor controller's rules and loops, every afferent), from 2 s
// in (the walk periodic), over whole strides' worth of steps.
static int bench_cat_walk(void) {
  double best;
  int rc = bench_data("limbs/cat_treadmill.xml", NULL, NULL, "limbs/cat_stepping.xml", 2000, "the stepping cat", &best);
  if (!rc)
    printf("cat_walk_sim_s_per_wall_s %.1f sim-s/wall-s (the stepping cat on the treadmill: cat_stepping.xml's "
           "phases, rules and loops, 2 contacts, the sled, every afferent)\n",
           1.0 / (best / 1e-3));
  return rc;
}

static int bench_limb(const char* prefix, const char* file, double* afferents_rate) {
  char path[1024];
  cli_find_data(file, path, sizeof path);
  diag err;
  double t_first = now();
  limb_model* m = limb_load(path, &err);
  t_first = now() - t_first;  // with the process's one-off costs (symbol binding, first page faults)
  if (!m) {
    diag_print(&err);
    return EXIT_BAD_INPUT;
  }
  double load = load_ms(path);
  sim* s = bench_sim_new(m, NULL, &err);
  if (!s) {
    diag_print(&err);
    limb_free(m);
    return EXIT_RUN_FAILED;
  }
  const double dt = 1e-3;
  const long n = 20000;  // for the component timings below
  int failed = 0;
  // the mechanics as the limb issue budgets them (muscle core, paths, forces, ODE), then
  // with every muscle's spindle, tendon organ and energy rate as well
  cycle_table* cyc = malloc(sizeof *cyc);
  if (!cyc) {
    sim_free(s);
    limb_free(m);
    return EXIT_RUN_FAILED;
  }
  cycle_fill(cyc, m->nmuscle > 0 ? m->nmuscle : 1);
  double best = limb_rate(m, cyc, 0, &failed), best_aff = limb_rate(m, cyc, 1, &failed);
  double best_bodies = limb_rate(m, cyc, 2, &failed);
  // the arm's shipped stretch reflex, through the public API
  double best_reflex = NAN;
  char reflex[1024];
  if (!strcmp(prefix, "arm") && cli_find_data("limbs/planar_arm_reflex.xml", reflex, sizeof reflex) == 0)
    best_reflex = api_rate(path, cyc, reflex, &failed);
  if (failed) {
    free(cyc);
    sim_free(s);
    limb_free(m);
    return EXIT_RUN_FAILED;
  }
  for (long k = 0; k < 2000; k++) {  // a moving state for the component timings below
    cyclic_excitation(s, m, cyc, k);
    if (sim_step(s, &err)) break;
  }
  // the muscle core alone, from the state the run left, with the last paths held moving and
  // the same tabulated excitations; best of five repeats
  vm_data* d = vm_data_new(m->vm);
  if (bench_vm_path >= 0) vm_data_set_path(m->vm, d, bench_vm_path);  // SINEW_VM_PATH, if set
  const vm_data* live = sim_muscles(s);
  for (int i = 0; i < m->nmuscle; i++) {
    d->lmt[i] = live->lmt[i];
    vm_equilibrate(m->vm, d, i);
  }
  // on the data's path (SINEW_VM_PATH or the CPU's best), then on the scalar step
  double vm_ns = INFINITY, vm_scalar_ns = INFINITY;
  const int own_path = vm_data_path(d);
  for (int rep = 0; rep < 10; rep++) {
    vm_data_set_path(m->vm, d, rep % 2 ? 0 : own_path);
    double t0 = now();
    for (long k = 0; k < n; k++) {
      long j0 = (rep / 2 * n + k) % CYCLE_MS;
      for (int i = 0; i < m->nmuscle; i++) {
        long j = cycle_row(cyc, j0, i);
        d->excitation[i] = cyc->u[j];
        d->excitation_rate[i] = cyc->rate[j];
        d->vmt[i] = 0.0;
      }
      vm_step(m->vm, d, dt);
    }
    double ns = (now() - t0) / (double)n * 1e9;
    if (rep % 2) {
      vm_scalar_ns = fmin(vm_scalar_ns, ns);
    } else {
      vm_ns = fmin(vm_ns, ns);
    }
  }
  const char* vm_path = vm_path_name(own_path);
  vm_data_free(d);
  free(cyc);
  // the paths alone, as a step evaluates them, on the model's own kinematics of a moving posture
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double q[64], qd[64];
  for (int j = 0; j < m->njoint; j++) {
    q[j] = m->joint_init[j];
    qd[j] = 1.0;
  }
  limb_forward(m, q, qd, k);
  double path_ns = INFINITY;
  for (int rep = 0; rep < 5; rep++) {
    double t0 = now();
    for (long r = 0; r < n; r++) {
      limb_path_update(m, k, p);
      k->w[5] += 1e-9;  // keep the evaluation from being hoisted
    }
    path_ns = fmin(path_ns, (now() - t0) / (double)n * 1e9);
  }
  limb_kin_free(k);
  limb_path_free(p);
  printf("%s_sim_s_per_wall_s %.1f sim-s/wall-s\n", prefix, 1.0 / (best / dt));
  printf("%s_sim_afferents_s_per_wall_s %.1f sim-s/wall-s (with spindles, tendon organs, energetics)\n", prefix,
         1.0 / (best_aff / dt));
  if (afferents_rate) *afferents_rate = 1.0 / (best_aff / dt);
  printf("%s_bodies_only_sim_s_per_wall_s %.1f sim-s/wall-s (the bodies alone: ODE's share, a yardstick for "
         "the machine's load)\n",
         prefix, 1.0 / (best_bodies / dt));
  if (best_reflex == best_reflex)
    printf("%s_reflex_sim_s_per_wall_s %.1f sim-s/wall-s (limbs/planar_arm_reflex.xml on, through sinew_step; %.2f "
           "of %s_sim_s_per_wall_s)\n",
           prefix, 1.0 / (best_reflex / dt), best / best_reflex, prefix);
  printf("%s_step_ns %.0f ns\n", prefix, best * 1e9);
  printf("%s_load_ms %.2f ms (limb_load alone, best of 5: parse, checks, lmt_max sweeps, muscle tables; the "
         "process's first load %.2f ms)\n",
         prefix, load, t_first * 1e3);
  printf("%s_muscle_core_ns %.0f ns (%d muscles, path %s)\n", prefix, vm_ns, m->nmuscle, vm_path);
  printf("%s_muscle_core_scalar_ns %.0f ns (the scalar path: %.2fx)\n", prefix, vm_scalar_ns, vm_scalar_ns / vm_ns);
  printf("%s_path_eval_ns %.0f ns\n", prefix, path_ns);
  printf("%s_ode_and_rest_ns %.0f ns\n", prefix, best * 1e9 - vm_ns - path_ns);
  sim_free(s);
  limb_free(m);
  return 0;
}

// frames per second of the planar arm at 640x480: rasterising only, with PNG encoding to a
// file, and into an ffmpeg pipe; the pose changes every frame
static int bench_render(void) {
  char path[1024];
  cli_find_data("limbs/planar_arm.xml", path, sizeof path);
  diag err;
  limb_model* m = limb_load(path, &err);
  if (!m) {
    diag_print(&err);
    return EXIT_BAD_INPUT;
  }
  render_camera cam;
  if (load_camera(m, &cam)) {
    limb_free(m);
    return EXIT_BAD_INPUT;
  }
  const int w = 640, h = 480, n = 120;
  render* r = render_new(m, &cam, w, h, &err);
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double act[16], fas[16], q[2];
  if (!r || !k || !p) {
    diag_print(&err);
    render_free(r);
    limb_kin_free(k);
    limb_path_free(p);
    limb_free(m);
    return EXIT_RUN_FAILED;
  }
  char png[64];
  snprintf(png, sizeof png, "/tmp/sinew-bench-%d.png", (int)getpid());
  double fps[3] = {0, 0, 0};
  render_movie* mv = NULL;
  char movie[64];
  snprintf(movie, sizeof movie, "/tmp/sinew-bench-%d.mp4", (int)getpid());
  for (int mode = 0; mode < 3; mode++) {
    if (mode == 2) {
      if (!render_have_ffmpeg()) break;
      FILE* mf = fopen(movie, "w");  // render_movie_open takes an existing (staged) file
      if (mf) fclose(mf);
      mv = render_movie_open(movie, w, h, 30, &err);
      if (!mv) break;
    }
    double t0 = now();
    for (int f = 0; f < n; f++) {
      q[0] = (20.0 * sin(0.1 * f)) * CLI_DEG;
      q[1] = (65.0 + 60.0 * sin(0.07 * f)) * CLI_DEG;
      limb_forward(m, q, NULL, k);
      limb_path_eval(m, k, p);
      limb_rest_fascicles(m, p, fas);  // as a still draws them
      for (int i = 0; i < m->nmuscle; i++) act[i] = 0.5 + 0.5 * sin(0.2 * f + i);
      render_scene sc = {.kin = k, .path = p, .activation = act, .fascicle = fas, .time = f / 30.0, .show_time = 1};
      const uint8_t* px = render_frame(r, &sc);
      if (mode == 1 && render_write_png(png, px, w, h, NULL, NULL, &err)) break;
      if (mode == 2 && render_movie_frame(mv, px, &err)) break;
    }
    if (mode == 2) render_movie_finish(mv, &err);
    fps[mode] = n / (now() - t0);
  }
  remove(png);
  remove(movie);
  printf("render_raster_fps %.1f fps (640x480, no encoding)\n", fps[0]);
  printf("render_fps %.1f fps (640x480, planar arm, PNG zlib level 1)\n", fps[1]);
  if (fps[2] > 0) printf("movie_fps %.1f fps (640x480, into ffmpeg libx264)\n", fps[2]);
  render_free(r);
  limb_kin_free(k);
  limb_path_free(p);
  limb_free(m);
  return 0;
}

// ns per spindle step at dt = 1 ms on a 1 Hz sinusoid with both fusimotor drives on
static void bench_spindle(void) {
  spindle_params p = spindle_params_default();
  spindle_state s;
  spindle_out o;
  spindle_equilibrium(&p, 1.0, 0, 0, &s, &o);
  const long n = 400000;
  double L[1000];
  for (int k = 0; k < 1000; k++) L[k] = 1.0 + 0.05 * sin(2 * SINEW_PI * 1e-3 * k);
  double best = INFINITY, sink = 0;
  for (int rep = 0; rep < 3; rep++) {
    double t0 = now();
    for (long k = 0; k < n; k++) {
      spindle_step(&p, &s, L[k % 1000], 50.0, 50.0, 1e-3, &o);
      sink += o.ia;
    }
    best = fmin(best, (now() - t0) / (double)n);
  }
  printf("spindle_step_ns %.1f ns (mean Ia %.1f pps)\n", best * 1e9, sink / (3.0 * n));
}

// writing results: one CSV value (shortest round-trip text, rows formatted in memory) into
// /dev/null, and the quick start's run (no movie) with every file it writes, into a
// temporary folder that is removed after
// the files of dir (a run's outputs: no subfolders), their bytes summed, and dir removed
static double remove_outputs(const char* dir) {
  double bytes = 0;
  DIR* dp = opendir(dir);
  if (!dp) return 0;
  struct dirent* de;
  while ((de = readdir(dp))) {
    if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, "..")) continue;
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, de->d_name);
    struct stat st;
    if (stat(p, &st) == 0) bytes += (double)st.st_size;
    remove(p);
  }
  closedir(dp);
  rmdir(dir);
  return bytes;
}

// the cat's 60 s at every step, whole sinew_run calls: the CSV files (and .sto twins, as the
// default writes them), run.h5, and the run writing only t (the simulation's own cost)
static int bench_cat_formats(const char* dir) {
  sinew_error err;
  sinew_model* m = sinew_load("limbs/cat_hindlimb.xml", &err);
  if (!m) {
    diag_print((const diag*)&err);
    return EXIT_BAD_INPUT;
  }
  struct {
    int format, compress;
    const char* outputs;
    double wall_s, bytes;
  } runs[] = {{SINEW_FORMAT_CSV, 0, NULL, 0, 0}, {SINEW_FORMAT_H5, 0, NULL, 0, 0}, {SINEW_FORMAT_H5, 1, NULL, 0, 0},
              {SINEW_FORMAT_CSV, 0, "t", 0, 0}};
  // the best of 3 in turn (the gzip run, 3 times the others' length, once): a single run of
  // each moved the writing's share by 40 % from one bench to the next on this 2-core machine
  for (size_t n = 0; n < 3 * (sizeof runs / sizeof runs[0]); n++) {
    size_t k = n % (sizeof runs / sizeof runs[0]);
    if (runs[k].compress && n >= sizeof runs / sizeof runs[0]) continue;
    sinew_run_options o = {.duration = 60.0, .excitation = "limbs/cat_walk_excitation.csv", .out_dir = dir,
                           .path = bench_vm_path_name,
                           .format = runs[k].format, .compress = runs[k].compress, .outputs = runs[k].outputs,
                           .sto = runs[k].outputs ? -1 : 0};
    sinew_run_result res;
    double t0 = now();
    int rc = sinew_run(m, &o, &res, &err);
    double wall_s = now() - t0;
    runs[k].wall_s = n < sizeof runs / sizeof runs[0] ? wall_s : fmin(runs[k].wall_s, wall_s);
    runs[k].bytes = remove_outputs(dir);
    if (rc) {
      diag_print((const diag*)&err);
      sinew_model_free(m);
      return EXIT_RUN_FAILED;
    }
  }
  sinew_model_free(m);
  // the writing's share: the wall time a run takes beyond the same run writing nothing but
  // t (no table is then written: the steps alone); with the writer threads it is what the
  // writing adds to the run, not the threads' own time
  double sim_s = runs[3].wall_s, csv_w = runs[0].wall_s - sim_s, h5_w = runs[1].wall_s - sim_s;
  printf("csv_cat_write_s %.2f s (the cat's 60 s run at every step, the whole sinew_run: 3 CSV files and 2 .sto, "
         "%.0f MB; the writing's share %.2f s over the %.2f s of the run writing only t)\n",
         runs[0].wall_s, runs[0].bytes / 1e6, csv_w, sim_s);
  printf("h5_cat_write_s %.2f s (the same run into run.h5: %.0f MB, %.2fx the CSV run's bytes; the writing's share "
         "%.2f s, %.1fx less than the CSV's)\n",
         runs[1].wall_s, runs[1].bytes / 1e6, runs[1].bytes / runs[0].bytes, h5_w, csv_w / fmax(h5_w, 1e-3));
  printf("h5_gzip_cat_write_s %.2f s (the same with --compress: %.0f MB, %.2fx the CSV run's bytes)\n",
         runs[2].wall_s, runs[2].bytes / 1e6, runs[2].bytes / runs[0].bytes);
  return 0;
}

static int bench_output(void) {
  // into /dev/null, a device: formatted on this thread (csv.h), so that the line is the
  // formatting's cost per value, not the part of it a writer thread hides
  const long rows = 20000, cols = 100;
  double best = INFINITY, x = 0.0;
  for (int rep = 0; rep < 5; rep++) {
    diag err;
    out_stage* st = out_stage_new();
    csv_writer w;
    if (!st || csv_writer_open(&w, st, "/dev/null", &err)) {
      out_stage_free(st);
      return EXIT_RUN_FAILED;
    }
    double t0 = now();
    for (long r = 0; r < rows; r++) {
      for (long c = 0; c < cols; c++) {
        x += 1e-3;
        csv_value(&w, sin(x) * (double)(c + 1));  // values of a run's spread of sizes and digits
      }
      csv_end_row(&w);
    }
    int rc = csv_writer_close(&w, &err);
    best = fmin(best, (now() - t0) / (double)(rows * cols));
    out_stage_free(st);
    if (rc) {
      diag_print(&err);
      return EXIT_RUN_FAILED;
    }
  }
  // the sines' cost, so that the line is the writer's alone
  double sines = INFINITY, sink = 0.0;
  for (int rep = 0; rep < 5; rep++) {
    double t0 = now();
    for (long k = 0; k < rows * cols; k++) {
      x += 1e-3;
      sink += sin(x) * (double)(k % cols + 1);
    }
    sines = fmin(sines, (now() - t0) / (double)(rows * cols));
  }
  volatile double keep = sink;  // the sines' loop is not optimised away
  (void)keep;
  printf("csv_value_ns %.1f ns (per value written: shortest round-trip text, formatted on the calling thread into "
         "/dev/null)\n",
         (best - sines) * 1e9);
  sinew_error err;
  sinew_model* m = sinew_load("limbs/planar_arm.xml", &err);
  if (!m) {
    diag_print((const diag*)&err);
    return EXIT_BAD_INPUT;
  }
  char dir[64];
  snprintf(dir, sizeof dir, "/tmp/sinew-bench-out-%d", (int)getpid());
  double best_rate = 0.0;
  // a run is 20-40 ms, and its writer threads need the second core: the best of ten
  for (int rep = 0; rep < 10; rep++) {
    sinew_run_options o = {.excitation = "limbs/planar_arm_excitation.csv", .out_dir = dir, .path = bench_vm_path_name};
    sinew_run_result res;
    double t0 = now();
    int rc = sinew_run(m, &o, &res, &err);
    double wall_s = now() - t0;
    if (rc) {
      diag_print((const diag*)&err);
      sinew_model_free(m);
      return EXIT_RUN_FAILED;
    }
    best_rate = fmax(best_rate, (double)res.steps * 1e-3 / wall_s);
    static const char* const files[] = {"kinematics.csv", "muscles.csv", "afferents.csv", "kinematics.sto",
                                        "muscles.sto"};
    for (int k = 0; k < 5; k++) {
      char p[128];
      snprintf(p, sizeof p, "%s/%s", dir, files[k]);
      remove(p);
    }
    rmdir(dir);
  }
  sinew_model_free(m);
  printf("quickstart_run_sim_s_per_wall_s %.1f sim-s/wall-s (the quick start without its movie: every step "
         "written, 5 files, formatted and written on the writers' threads; best of 10)\n",
         best_rate);
  return bench_cat_formats(dir);
}

static int bench_muscles(void);

int main(int argc, char** argv) {
  // the benchmarks named (all of them without a name), run in this order
  static const char* const known[] = {"arm", "cat", "spindle", "render", "muscle", "output"};
  enum { NBENCH = 6 };
  int want[NBENCH] = {0}, named = 0;
  for (int k = 1; k < argc; k++) {
    const char* which = argv[k];
    if (!strcmp(which, "--help") || !strcmp(which, "-h")) {
      puts("usage: sinew bench [muscle|arm|cat|render|spindle|output ...]\n"
           "prints 'name value unit' lines, one core, the best of several repeats; several names run each");
      return 0;
    }
    int b = 0;
    while (b < NBENCH && strcmp(which, known[b])) b++;
    if (b == NBENCH && strcmp(which, "all")) {
      fprintf(stderr, "sinew bench: unknown benchmark '%s' (known: all, muscle, arm, cat, render, spindle, output)\n", which);
      return EXIT_BAD_INPUT;
    }
    for (int j = 0; j < NBENCH; j++)
      if (j == b || b == NBENCH) want[j] = 1;
    named = 1;
  }
  for (int j = 0; j < NBENCH && !named; j++) want[j] = 1;
  const char* forced = getenv("SINEW_VM_PATH");
  if (forced && *forced) {
    int k = vm_path_find(forced);
    if (k < 0 || !vm_path_available(k)) {
      fprintf(stderr, "sinew bench: SINEW_VM_PATH: path '%s' is %s (see 'sinew paths')\n", forced,
              k < 0 ? "unknown" : "not available on this CPU");
      return EXIT_BAD_INPUT;
    }
    bench_vm_path = k;
    bench_vm_path_name = forced;
  }
  if (want[0]) {
    int rc = bench_limb("arm", "limbs/planar_arm.xml", NULL);
    // the same arm imported from OpenSim in 3-D (sinew import-osim): general 3-D kinematics,
    // finite cylinders (arm3d_sim_s_per_wall_s against arm_sim_s_per_wall_s)
    if (!rc) rc = bench_limb("arm3d", "limbs/arm26_3d.xml", NULL);
    if (rc) return rc;
  }
  if (want[1]) {
    double cat_aff = NAN;
    int rc = bench_limb("cat", "limbs/cat_hindlimb.xml", &cat_aff);
    if (!rc) rc = bench_cat_ground(cat_aff);
    if (!rc) rc = bench_cat_walk();
    if (rc) return rc;
  }
  if (want[2]) bench_spindle();
  if (want[3]) {
    int rc = bench_render();
    if (rc) return rc;
  }
  if (want[4]) {
    int rc = bench_muscles();
    if (rc) return rc;
  }
  return want[5] ? bench_output() : 0;
}

// the muscle core alone: the example muscle in every recruitment mode and on every path
static int bench_muscles(void) {
  char path[1024];
  cli_find_data("muscles/vm4_example.xml", path, sizeof path);
  fibre_table table;  // a few kB, on the stack: no state outlives the command
  vm_muscle_spec spec;
  char name[MUSCLE_NAME_MAX];
  diag err;
  if (muscle_file_load(path, &table, &spec, name, &err)) {
    diag_print(&err);
    return EXIT_BAD_INPUT;
  }
  double it_c, it_d, it;
  // the headline figures: 8 copies of the example muscle stepped together, on the path a data
  // picks (SINEW_VM_PATH or the CPU's best), then on the scalar step for the ratio
  const char *path_name = "?", *used = "?";  // the path a data of these muscles steps on
  double ns_c = bench_muscle(&table, spec, VM_RECRUIT_CONTINUOUS, 1, 8, -1, &it_c, &path_name);
  double ns_d = bench_muscle(&table, spec, VM_RECRUIT_DISCRETE, 10, 8, -1, &it_d, &used);
  double ns_c0 = bench_muscle(&table, spec, VM_RECRUIT_CONTINUOUS, 1, 8, 0, &it, &used);
  double ns_d0 = bench_muscle(&table, spec, VM_RECRUIT_DISCRETE, 10, 8, 0, &it, &used);
  double ns_c1 = bench_muscle(&table, spec, VM_RECRUIT_CONTINUOUS, 1, 1, -1, &it, &used);
  double ns_d1 = bench_muscle(&table, spec, VM_RECRUIT_DISCRETE, 10, 1, -1, &it, &used);
  printf("muscle_step_continuous_ns %.1f ns (8 muscles stepped together, path %s)\n", ns_c, path_name);
  printf("muscle_step_discrete_ns %.1f ns (8 muscles of 10 + 10 units, path %s)\n", ns_d, path_name);
  printf("muscle_step_continuous_scalar_ns %.1f ns (the same on the scalar path: %.2fx)\n", ns_c0, ns_c0 / ns_c);
  printf("muscle_step_discrete_scalar_ns %.1f ns (the same on the scalar path: %.2fx)\n", ns_d0, ns_d0 / ns_d);
  printf("muscle_step_continuous_single_ns %.1f ns\n", ns_c1);
  printf("muscle_step_discrete_single_ns %.1f ns\n", ns_d1);
  printf("muscle_newton_iters_continuous %.2f iters/step\n", it_c);
  printf("muscle_newton_iters_discrete %.2f iters/step\n", it_d);
  return 0;
}
