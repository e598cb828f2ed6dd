// cmd_run.c - sinew run: simulate a limb driven by its muscles and write the results.
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "csv.h"
#include "limb.h"
#include "limb_inputs.h"
#include "render.h"
#include "sim.h"
#include "spindle.h"
#include "stage.h"

static const char help[] =
    "usage: sinew run LIMB.xml [--duration S] [--dt S] [--out-dt S] [--excitation EXC.csv]\n"
    "                 [--init JOINT=DEG ...] [--out DIR] [--muscles-off] [--no-damping]\n"
    "\n"
    "Simulates the limb (ODE, gravity, joint limits) driven by its Virtual Muscle muscles and\n"
    "writes DIR/kinematics.csv, DIR/muscles.csv, DIR/afferents.csv, and the first two again as\n"
    "OpenSim .sto files.\n"
    "  --duration S     simulated time (default: the excitation file's span, else 1 s)\n"
    "  --dt S           step (default 0.001)\n"
    "  --out-dt S       output interval, a multiple of --dt (default: every step)\n"
    "  --excitation F   CSV: t, then one column per muscle with excitation 0..1 (others get 0)\n"
    "  --fusimotor F    CSV: t, then <muscle>.gamma_dynamic and <muscle>.gamma_static [pps]\n"
    "                   (muscles without columns keep the limb file's constant drive)\n"
    "  --init J=DEG     initial joint angle (repeatable; default: the model's init values)\n"
    "  --out DIR        output folder (default: out)\n"
    "  --muscles-off    apply no muscle forces (passive mechanics)\n"
    "  --no-damping     ignore the joints' damping\n"
    "  --movie          also write DIR/movie.mp4 (H.264, yuv420p) through ffmpeg\n"
    "  --frames         also write DIR/frames/000000.png, ...\n"
    "  --fps N          frames per second of simulated time (default 30); frame k shows t = k/N\n"
    "  --size WxH       frame size (default 640x480; even for movies)\n"
    "  --camera NAME    renders/NAME.cam, or a .cam file (default: the limb's name)\n";

// frames at t = k / fps: the state is interpolated linearly between the two steps around t
typedef struct {
  render* r;
  render_movie* movie;
  const char* frame_dir;        // the staged frames folder, or NULL
  int fps, w, h;
  long next, count;             // next frame index, frames in all
  limb_kin* kin;
  limb_path* path;
  double *q0, *q1, *a0, *a1, *f0, *f1, *q, *a, *f;  // previous/current step; interpolated
  double t0, t1;
} filming;

// the colour shows the neural activation: U_eff for continuous recruitment, else the
// recruited PCSA weighted by firing rate over f_max (VM's Af, the active state, also falls
// steeply at short fascicle lengths, which would hide what the muscle is being told to do)
static void film_state(const limb_model* m, const sim* s, double* q, double* act, double* fas) {
  const vm_data* d = sim_muscles(s);
  const vm_model* vm = m->vm;
  sim_coords(s, q, NULL);
  for (int i = 0; i < m->nmuscle; i++) {
    double a = 0;
    if (vm->recruitment[i] == VM_RECRUIT_CONTINUOUS) a = d->u_eff[i];
    else
      for (int u = vm->unit_adr[i]; u < vm->unit_adr[i] + vm->unit_num[i]; u++) a += vm->unit_pcsa[u] * fmin(1.0, d->f_env[u] / 2.0);
    act[i] = a;
    fas[i] = d->lce[i] * vm->cos_penn[i];
  }
}

// render every frame whose time lies in (t0, t1] (t0 included for the first)
static int film_until(filming* fm, const limb_model* m, diag* err) {
  while (fm->next < fm->count) {
    double t = (double)fm->next / fm->fps;
    if (t > fm->t1 + 1e-9) break;
    double w = fm->t1 > fm->t0 ? (t - fm->t0) / (fm->t1 - fm->t0) : 1.0;
    if (w < 0) w = 0;
    for (int j = 0; j < m->njoint; j++) fm->q[j] = fm->q0[j] + w * (fm->q1[j] - fm->q0[j]);
    for (int i = 0; i < m->nmuscle; i++) {
      fm->a[i] = fm->a0[i] + w * (fm->a1[i] - fm->a0[i]);
      fm->f[i] = fm->f0[i] + w * (fm->f1[i] - fm->f0[i]);
    }
    limb_forward(m, fm->q, NULL, fm->kin);
    limb_path_eval(m, fm->kin, fm->path);
    render_scene sc = {.kin = fm->kin, .path = fm->path, .activation = fm->a, .fascicle = fm->f, .time = t, .show_time = 1};
    const uint8_t* px = render_frame(fm->r, &sc);
    if (fm->frame_dir) {
      char name[32];
      snprintf(name, sizeof name, "%06ld.png", fm->next);
      char* p = path_join(fm->frame_dir, name);
      int rc = p ? render_write_png(p, px, fm->w, fm->h, err) : diag_set(err, fm->frame_dir, 0, "out of memory");
      free(p);
      if (rc) return -1;
    }
    if (fm->movie && render_movie_frame(fm->movie, px, err)) return -1;
    fm->next++;
  }
  return 0;
}

static void film_free(filming* fm) {
  render_movie_cancel(fm->movie);
  fm->movie = NULL;
  render_free(fm->r);
  limb_kin_free(fm->kin);
  limb_path_free(fm->path);
  free(fm->q0);
  memset(fm, 0, sizeof *fm);
}

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// set the fusimotor drives of the file's muscles for the step ending at tt
static void fusimotor_apply(limb_fusimotor* f, sim* s, const limb_model* m, double tt, double* gd, double* gs) {
  if (!f->loaded) return;
  const vm_afferents* a = sim_afferents(s);
  for (int i = 0; i < m->nmuscle; i++) {
    gd[i] = a->gamma_dynamic[i];
    gs[i] = a->gamma_static[i];
  }
  limb_fusimotor_at(f, tt, gd, gs);
  for (int i = 0; i < m->nmuscle; i++) sim_set_fusimotor(s, i, gd[i], gs[i]);
}

// the tables of a run or replay, all staged together in one folder
typedef struct {
  out_stage* st;
  csv_writer kin_csv, kin_sto, mus_csv, mus_sto, aff_csv;
} outputs;

// stage DIR/name and open a CSV (sto_name NULL) or .sto writer on it
static int output_open(outputs* o, csv_writer* w, const char* dir, const char* name, const char* sto_name, long nrows,
                       diag* err) {
  char* p = path_join(dir, name);
  if (!p) return diag_set(err, dir, 0, "out of memory");
  int rc = sto_name ? csv_writer_open_sto(w, o->st, p, sto_name, nrows, err) : csv_writer_open(w, o->st, p, err);
  free(p);
  return rc;
}

static int outputs_close(outputs* o, diag* err) {
  csv_writer* w[] = {&o->kin_csv, &o->kin_sto, &o->mus_csv, &o->mus_sto, &o->aff_csv};
  int rc = 0;
  for (size_t k = 0; k < sizeof w / sizeof w[0]; k++)
    if (csv_writer_close(w[k], err)) rc = -1;
  return rc;
}

static const char* const muscle_fields[] = {"excitation", "lmt", "vmt", "lce", "vce", "ace", "lce_norm",
                                            "vce_norm", "force", "force_norm", "u_eff", "activation",
                                            "power", "energy"};

static void write_kin_headers(const limb_model* m, outputs* o) {
  csv_writer* kw[2] = {&o->kin_csv, &o->kin_sto};
  char name[2 * LIMB_NAME_MAX + 16];
  for (int k = 0; k < 2; k++) {
    csv_header(kw[k], k ? "time" : "t");
    for (int j = 0; j < m->njoint; j++) {
      snprintf(name, sizeof name, "%s.q", m->joint_name[j]);
      csv_header(kw[k], name);
      snprintf(name, sizeof name, "%s.qd", m->joint_name[j]);
      csv_header(kw[k], name);
    }
    csv_end_row(kw[k]);
  }
}

// muscles.csv (and .sto when open) and afferents.csv
static void write_muscle_headers(const limb_model* m, outputs* o) {
  csv_writer* mw[2] = {&o->mus_csv, &o->mus_sto};
  char name[2 * LIMB_NAME_MAX + 16];
  for (int k = 0; k < 2; k++) {
    if (!mw[k]->fp) continue;
    csv_header(mw[k], k ? "time" : "t");
    for (int i = 0; i < m->nmuscle; i++) {
      for (size_t f = 0; f < sizeof muscle_fields / sizeof muscle_fields[0]; f++) {
        snprintf(name, sizeof name, "%s.%s", m->muscle_name[i], muscle_fields[f]);
        csv_header(mw[k], name);
      }
      for (int g = m->vm->group_adr[i]; g < m->vm->group_adr[i] + m->vm->group_num[i]; g++) {
        snprintf(name, sizeof name, "%s.af_%s", m->muscle_name[i], m->vm->type[m->vm->group_type[g]].name);
        csv_header(mw[k], name);
      }
    }
    csv_end_row(mw[k]);
  }
  csv_header(&o->aff_csv, "t");
  static const char* const aff[] = {"ia", "ii", "ib"};
  for (int i = 0; i < m->nmuscle; i++)
    for (int f = 0; f < 3; f++) {
      snprintf(name, sizeof name, "%s.%s", m->muscle_name[i], aff[f]);
      csv_header(&o->aff_csv, name);
    }
  csv_end_row(&o->aff_csv);
}

static void write_muscle_rows(const limb_model* m, const vm_data* d, const vm_afferents* a, const limb_path* p,
                              const double* exc, double t, outputs* o) {
  csv_writer* mw[2] = {&o->mus_csv, &o->mus_sto};
  const vm_model* vm = m->vm;
  for (int k = 0; k < 2; k++) {
    if (!mw[k]->fp) continue;
    csv_value(mw[k], t);
    for (int i = 0; i < m->nmuscle; i++) {
      double l0 = vm->l0[i], act = 0.0;
      for (int u = vm->unit_adr[i]; u < vm->unit_adr[i] + vm->unit_num[i]; u++) act += d->weight[u] * d->af[u];
      double row[] = {exc[i], p->lmt[i], p->vmt[i], d->lce[i], d->vce[i], d->ace[i], d->lce[i] / l0, d->vce[i] / l0,
                      d->force[i], d->force[i] / vm->f0[i], d->u_eff[i], act, a->power[i], a->energy[i]};
      for (size_t f = 0; f < sizeof row / sizeof row[0]; f++) csv_value(mw[k], row[f]);
      for (int g = vm->group_adr[i]; g < vm->group_adr[i] + vm->group_num[i]; g++) {
        double w = 0, af = 0;  // PCSA-weighted mean Af over the type's units
        for (int u = vm->group_unit_adr[g]; u < vm->group_unit_adr[g] + vm->group_unit_num[g]; u++) {
          w += vm->unit_pcsa[u];
          af += vm->unit_pcsa[u] * d->af[u];
        }
        csv_value(mw[k], af / w);
      }
    }
    csv_end_row(mw[k]);
  }
  csv_value(&o->aff_csv, t);
  for (int i = 0; i < m->nmuscle; i++) {
    csv_value(&o->aff_csv, a->ia[i]);
    csv_value(&o->aff_csv, a->ii[i]);
    csv_value(&o->aff_csv, a->ib[i]);
  }
  csv_end_row(&o->aff_csv);
}

static void write_rows(const limb_model* m, const sim* s, const double* exc, double t, double* q, double* qd,
                       outputs* o) {
  sim_coords(s, q, qd);
  csv_writer* kw[2] = {&o->kin_csv, &o->kin_sto};
  for (int k = 0; k < 2; k++) {
    csv_value(kw[k], t);
    for (int j = 0; j < m->njoint; j++) {
      csv_value(kw[k], q[j]);
      csv_value(kw[k], qd[j]);
    }
    csv_end_row(kw[k]);
  }
  write_muscle_rows(m, sim_muscles(s), sim_afferents(s), sim_path(s), exc, t, o);
}

int cmd_run(int argc, char** argv) {
  static const struct option opts[] = {
      {"duration", required_argument, 0, 'D'}, {"dt", required_argument, 0, 't'},
      {"out-dt", required_argument, 0, 'o'},   {"excitation", required_argument, 0, 'e'},
      {"init", required_argument, 0, 'i'},     {"out", required_argument, 0, 'O'},
      {"muscles-off", no_argument, 0, 'M'},    {"no-damping", no_argument, 0, 'N'},
      {"movie", no_argument, 0, 'V'},          {"frames", no_argument, 0, 'F'},
      {"fps", required_argument, 0, 'p'},      {"size", required_argument, 0, 'z'},
      {"camera", required_argument, 0, 'c'},   {"fusimotor", required_argument, 0, 'g'},
      {"help", no_argument, 0, 'h'},
      {0, 0, 0, 0}};
  double duration = -1, dt = 1e-3, out_dt = -1;
  const char *exc_path = NULL, *out_dir = "out", *fus_path = NULL;
  const char* inits[64];
  int ninit = 0, muscles_off = 0, no_damping = 0, want_movie = 0, want_frames = 0, fps = 30, fw = 640, fh = 480;
  const char* camera = NULL;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
      case 'D': if (cli_positive("--duration", optarg, &duration)) return EXIT_BAD_INPUT; break;
      case 't': if (cli_positive("--dt", optarg, &dt)) return EXIT_BAD_INPUT; break;
      case 'o': if (cli_positive("--out-dt", optarg, &out_dt)) return EXIT_BAD_INPUT; break;
      case 'e': exc_path = optarg; break;
      case 'i':
        if (ninit == 64) { fputs("sinew run: at most 64 --init\n", stderr); return EXIT_BAD_INPUT; }
        inits[ninit++] = optarg;
        break;
      case 'O': out_dir = optarg; break;
      case 'M': muscles_off = 1; break;
      case 'N': no_damping = 1; break;
      case 'V': want_movie = 1; break;
      case 'F': want_frames = 1; break;
      case 'p': {
        char* end;
        long v = strtol(optarg, &end, 10);
        if (end == optarg || *end || v < 1 || v > 1000) { fprintf(stderr, "sinew run: --fps takes 1..1000, got '%s'\n", optarg); return EXIT_BAD_INPUT; }
        fps = (int)v;
        break;
      }
      case 'z': if (cli_parse_size(optarg, &fw, &fh)) return EXIT_BAD_INPUT; break;
      case 'c': camera = optarg; break;
      case 'g': fus_path = optarg; break;
      case 'h': fputs(help, stdout); return 0;
      default: fputs(help, stderr); return EXIT_BAD_INPUT;
    }
  }
  if (optind != argc - 1) {
    fputs("sinew run: give one LIMB.xml\n", stderr);
    fputs(help, stderr);
    return EXIT_BAD_INPUT;
  }
  if (out_dt < 0) out_dt = dt;
  if (cli_check_steps("run", dt, out_dt, 0.0, 0, NULL, NULL)) return EXIT_BAD_INPUT;
  if (want_movie && (fw % 2 || fh % 2)) {
    fprintf(stderr, "sinew run: --movie needs an even --size (H.264, yuv420p), got %dx%d\n", fw, fh);
    return EXIT_BAD_INPUT;
  }
  diag err = {0};
  limb_model* m = cli_load_limb(argv[optind]);
  if (!m) return EXIT_BAD_INPUT;
  int status = 0;
  limb_excitation exc = {0};
  limb_fusimotor fus = {0};
  sim* s = NULL;
  outputs o = {0};
  filming fm = {0};
  int nj = m->njoint + 1, nm = m->nmuscle + 1;
  double* q = calloc((size_t)nj, sizeof *q);
  double* qd = calloc((size_t)nj, sizeof *qd);
  double* now = calloc((size_t)(4 * nm), sizeof *now);  // excitation, its rate, two fusimotor drives
  o.st = out_stage_new();
  if (!q || !qd || !now || !o.st) {
    fputs("sinew run: out of memory\n", stderr);
    status = EXIT_RUN_FAILED;
    goto done;
  }
  double *rate = now + nm, *gd = rate + nm, *gs = gd + nm;
  for (int j = 0; j < m->njoint; j++) q[j] = m->joint_init[j];
  for (int k = 0; k < ninit; k++)
    if (cli_joint_setting(m, "--init", inits[k], q)) {
      status = EXIT_BAD_INPUT;
      goto done;
    }
  if ((exc_path && limb_excitation_load(&exc, exc_path, m, &err)) || (fus_path && limb_fusimotor_load(&fus, fus_path, m, &err))) {
    diag_print(&err);
    status = EXIT_BAD_INPUT;
    goto done;
  }
  if (duration < 0) duration = exc.loaded ? limb_excitation_end(&exc) : 1.0;
  long nsteps, out_every;
  if (!(duration > 0)) {
    fputs("sinew run: the duration must be positive (the excitation file ends at t = 0)\n", stderr);
    status = EXIT_BAD_INPUT;
    goto done;
  }
  if (cli_check_steps("run", dt, out_dt, duration, 0, &nsteps, &out_every)) {
    status = EXIT_BAD_INPUT;
    goto done;
  }
  long nrows = nsteps / out_every + 1;
  if (make_dirs(out_dir) != 0) {
    fprintf(stderr, "sinew run: cannot create the output folder %s: %s\n", out_dir, strerror(errno));
    status = EXIT_BAD_INPUT;
    goto done;
  }
  sim_options opt = {.dt = dt, .muscles_off = muscles_off, .no_damping = no_damping};
  s = sim_new(m, q, &opt, &err);
  if (!s) {
    diag_print(&err);
    status = EXIT_BAD_INPUT;
    goto done;
  }
  if (output_open(&o, &o.kin_csv, out_dir, "kinematics.csv", NULL, 0, &err) ||
      output_open(&o, &o.mus_csv, out_dir, "muscles.csv", NULL, 0, &err) ||
      output_open(&o, &o.kin_sto, out_dir, "kinematics.sto", "kinematics", nrows, &err) ||
      output_open(&o, &o.mus_sto, out_dir, "muscles.sto", "muscles", nrows, &err) ||
      output_open(&o, &o.aff_csv, out_dir, "afferents.csv", NULL, 0, &err)) {
    diag_print(&err);
    status = EXIT_BAD_INPUT;
    goto done;
  }
  write_kin_headers(m, &o);
  write_muscle_headers(m, &o);
  render_camera cam;
  if (want_movie && !render_have_ffmpeg()) {
    fprintf(stderr, "sinew run: ffmpeg not found, so no movie: install it (apt-get install ffmpeg); writing %s/frames/ instead\n", out_dir);
    want_movie = 0;
    want_frames = 1;
  }
  if (want_movie || want_frames) {
    if (cli_load_camera(m, camera, &cam)) {
      status = EXIT_BAD_INPUT;
      goto done;
    }
    fm.r = render_new(m, &cam, fw, fh, &err);
    fm.kin = limb_kin_new(m);
    fm.path = limb_path_new(m);
    fm.q0 = calloc((size_t)(3 * nj + 6 * nm), sizeof(double));
    if (!fm.r || !fm.kin || !fm.path || !fm.q0) {
      if (!fm.r) diag_print(&err);
      else fputs("sinew run: out of memory\n", stderr);
      status = EXIT_RUN_FAILED;
      goto done;
    }
    fm.fps = fps;
    fm.w = fw;
    fm.h = fh;
    fm.count = (long)floor(duration * fps + 1e-9) + 1;
    fm.q1 = fm.q0 + nj;
    fm.q = fm.q1 + nj;
    fm.a0 = fm.q + nj;
    fm.a1 = fm.a0 + nm;
    fm.a = fm.a1 + nm;
    fm.f0 = fm.a + nm;
    fm.f1 = fm.f0 + nm;
    fm.f = fm.f1 + nm;
    char* p = NULL;
    if (want_frames) {
      p = path_join(out_dir, "frames");
      fm.frame_dir = p ? out_stage_dir(o.st, p, &err) : NULL;
      if (!fm.frame_dir) status = EXIT_BAD_INPUT;
      free(p);
    }
    if (status == 0 && want_movie) {
      p = path_join(out_dir, "movie.mp4");
      const char* tmp = p ? out_stage_external(o.st, p, &err) : NULL;
      fm.movie = tmp ? render_movie_open(tmp, fw, fh, fps, &err) : NULL;
      if (!fm.movie) status = tmp ? EXIT_RUN_FAILED : EXIT_BAD_INPUT;
      free(p);
    }
    if (status == 0) {
      film_state(m, s, fm.q1, fm.a1, fm.f1);
      fm.t0 = fm.t1 = 0.0;
      memcpy(fm.q0, fm.q1, sizeof(double) * (size_t)nj);
      memcpy(fm.a0, fm.a1, sizeof(double) * (size_t)nm);
      memcpy(fm.f0, fm.f1, sizeof(double) * (size_t)nm);
      if (film_until(&fm, m, &err)) status = EXIT_RUN_FAILED;
    }
    if (status) {
      diag_print(&err);
      goto done;
    }
  }
  int tty = isatty(STDERR_FILENO);
  double w0 = wall(), last_report = w0;
  limb_excitation_at(&exc, 0.0, now, NULL, m->nmuscle);
  if (fus.loaded) {
    // the spindles start at equilibrium with the drive of the file's first row
    fusimotor_apply(&fus, s, m, 0.0, gd, gs);
    sim_reset_afferents(s);
  }
  write_rows(m, s, now, 0.0, q, qd, &o);
  for (long k = 0; k < nsteps; k++) {
    if (cli_interrupted()) break;
    // the excitation over the step is its value and rate at the step's start
    limb_excitation_at(&exc, (double)k * dt, now, rate, m->nmuscle);
    for (int i = 0; i < m->nmuscle; i++) sim_set_excitation(s, i, now[i], rate[i]);
    fusimotor_apply(&fus, s, m, (double)(k + 1) * dt, gd, gs);
    if (sim_step(s, &err)) {
      if (tty) fputc('\n', stderr);
      diag_print(&err);
      status = EXIT_RUN_FAILED;
      break;
    }
    if (fm.r) {
      // only when a frame falls in this step is the state copied and drawn
      double t1 = (double)(k + 1) * dt;
      if ((double)fm.next / fm.fps <= t1 + 1e-9) {
        memcpy(fm.q0, fm.q1, sizeof(double) * (size_t)nj);
        memcpy(fm.a0, fm.a1, sizeof(double) * (size_t)nm);
        memcpy(fm.f0, fm.f1, sizeof(double) * (size_t)nm);
        film_state(m, s, fm.q1, fm.a1, fm.f1);
        fm.t0 = fm.t1;
        fm.t1 = t1;
        if (film_until(&fm, m, &err)) {
          if (!cli_interrupted()) diag_print(&err);
          status = EXIT_RUN_FAILED;
          break;
        }
      } else if ((double)(fm.next) / fm.fps <= t1 + dt + 1e-9) {
        // the next step holds a frame: keep this step's state as its start
        film_state(m, s, fm.q1, fm.a1, fm.f1);
        fm.t1 = t1;
      }
    }
    if ((k + 1) % out_every == 0) {
      double t = (double)(k + 1) * dt;
      limb_excitation_at(&exc, t, now, NULL, m->nmuscle);  // the excitation used from the row's time
      write_rows(m, s, now, t, q, qd, &o);
    }
    if (tty && ((k & 1023) == 0)) {
      double w = wall();
      if (w - last_report > 0.25) {
        fprintf(stderr, "\rsinew run: %s: t = %.3f / %.3f s (%3.0f%%)", m->name, (double)k * dt, duration,
                100.0 * (double)k / (double)nsteps);
        last_report = w;
      }
    }
  }
  if (cli_interrupted()) {
    status = cli_interrupted_exit("run");
    goto done;
  }
  if (status) goto done;
  if (fm.movie) {
    render_movie* mv = fm.movie;
    fm.movie = NULL;
    if (render_movie_finish(mv, &err)) {
      diag_print(&err);
      status = EXIT_RUN_FAILED;
      goto done;
    }
  }
  // everything written: now, and only now, every output moves into place
  if (cli_interrupted()) {
    status = cli_interrupted_exit("run");
    goto done;
  }
  if (outputs_close(&o, &err) || out_stage_commit(o.st, &err)) {
    diag_print(&err);
    status = EXIT_RUN_FAILED;
    goto done;
  }
  double elapsed = wall() - w0;
  if (tty) fputs("\r\033[K", stderr);
  fprintf(stderr, "sinew run: %s: %.4g s simulated in %.3g s (%.0f sim-s/wall-s), %d muscles, %ld rows", m->name,
          duration, elapsed, duration / (elapsed > 0 ? elapsed : 1e-9), m->nmuscle, nrows);
  if (fm.r) fprintf(stderr, ", %ld frames%s%s", fm.next, fm.frame_dir ? " (frames/)" : "", want_movie ? " (movie.mp4)" : "");
  fprintf(stderr, " -> %s/\n", out_dir);
done:
  {
    diag ignore;
    outputs_close(&o, &ignore);
  }
  film_free(&fm);           // stops ffmpeg first if the run did not finish
  out_stage_free(o.st);     // removes every temporary that was not committed
  free(q);
  free(qd);
  free(now);
  limb_excitation_free(&exc);
  limb_fusimotor_free(&fus);
  sim_free(s);
  limb_free(m);
  return status;
}

// ---------------------------------------------------------------------------
// sinew replay: prescribed joint angles -> paths -> musculotendon dynamics and afferents

static const char replay_help[] =
    "usage: sinew replay LIMB.xml --kinematics JOINTS.csv [--excitation EXC.csv] [--fusimotor F.csv]\n"
    "                    [--dt S] [--out-dt S] [--out DIR]\n"
    "\n"
    "JOINTS.csv: t [s], then one column per joint [deg, the model's named coordinates],\n"
    "linearly interpolated. sinew computes every path's length and velocity from them, runs each\n"
    "muscle's musculotendon dynamics with the given excitations (0 when none) and its spindle and\n"
    "tendon organ, and writes DIR/muscles.csv, DIR/afferents.csv and DIR/fascicles.png\n"
    "(path and fascicle lengths of sol and mg, or of the first two muscles, with Ia below).\n";

typedef struct {
  double* t;
  double* v[6];                 // lmt, lce of two muscles [mm]; Ia of both [pps]
  long n, cap;
} trace;

static int trace_push(trace* tr, double t, const double* v) {
  if (tr->n == tr->cap) {
    long cap = tr->cap ? 2 * tr->cap : 1024;
    double* nt = realloc(tr->t, sizeof(double) * (size_t)cap);
    if (!nt) return -1;
    tr->t = nt;
    for (int k = 0; k < 6; k++) {
      double* nv = realloc(tr->v[k], sizeof(double) * (size_t)cap);
      if (!nv) return -1;
      tr->v[k] = nv;
    }
    tr->cap = cap;
  }
  tr->t[tr->n] = t;
  for (int k = 0; k < 6; k++) tr->v[k][tr->n] = v[k];
  tr->n++;
  return 0;
}

static void trace_free(trace* tr) {
  free(tr->t);
  for (int k = 0; k < 6; k++) free(tr->v[k]);
}

// the plot: path and fascicle lengths [mm] of the two muscles, Ia below, into DIR/fascicles.png
static int replay_plot(const limb_model* m, const trace* tr, const int* pm, outputs* o, const char* out_dir, diag* err) {
  char la[2][96], lb[2][96], lc[2][96];
  plot_series top[4], low[2];
  static const uint8_t col[2][3] = {{30, 90, 200}, {230, 110, 20}};
  for (int c2 = 0; c2 < 2; c2++) {
    snprintf(la[c2], sizeof la[c2], "%s path", m->muscle_name[pm[c2]]);
    snprintf(lb[c2], sizeof lb[c2], "%s fascicle", m->muscle_name[pm[c2]]);
    snprintf(lc[c2], sizeof lc[c2], "%s Ia", m->muscle_name[pm[c2]]);
    top[2 * c2] = (plot_series){tr->t, tr->v[2 * c2], (int)tr->n, {col[c2][0], col[c2][1], col[c2][2]}, 1, la[c2]};
    top[2 * c2 + 1] = (plot_series){tr->t, tr->v[2 * c2 + 1], (int)tr->n, {col[c2][0], col[c2][1], col[c2][2]}, 3, lb[c2]};
    low[c2] = (plot_series){tr->t, tr->v[4 + c2], (int)tr->n, {col[c2][0], col[c2][1], col[c2][2]}, 2, lc[c2]};
  }
  const plot_series* panels[2] = {top, low};
  const int counts[2] = {4, 2};
  const char* ylab[2] = {"length (mm)", "Ia (pps)"};
  char* p = path_join(out_dir, "fascicles.png");
  FILE* fp = p ? out_stage_file(o->st, p, err) : NULL;
  int rc = fp ? plot_write_png(fp, p, 900, 640, 2, panels, counts, ylab, "t (s)", err) : -1;
  if (!p) diag_set(err, out_dir, 0, "out of memory");
  free(p);
  return rc;
}

int cmd_replay(int argc, char** argv) {
  static const struct option opts[] = {
      {"kinematics", required_argument, 0, 'k'}, {"excitation", required_argument, 0, 'e'},
      {"fusimotor", required_argument, 0, 'g'},  {"dt", required_argument, 0, 't'},
      {"out-dt", required_argument, 0, 'o'},     {"out", required_argument, 0, 'O'},
      {"help", no_argument, 0, 'h'},             {0, 0, 0, 0}};
  const char *kin_path = NULL, *exc_path = NULL, *fus_path = NULL, *out_dir = "out";
  double dt = 1e-3, out_dt = -1;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
      case 'k': kin_path = optarg; break;
      case 'e': exc_path = optarg; break;
      case 'g': fus_path = optarg; break;
      case 't': if (cli_positive("--dt", optarg, &dt)) return EXIT_BAD_INPUT; break;
      case 'o': if (cli_positive("--out-dt", optarg, &out_dt)) return EXIT_BAD_INPUT; break;
      case 'O': out_dir = optarg; break;
      case 'h': fputs(replay_help, stdout); return 0;
      default: fputs(replay_help, stderr); return EXIT_BAD_INPUT;
    }
  }
  if (optind != argc - 1 || !kin_path) {
    fputs(!kin_path ? "sinew replay: missing --kinematics\n" : "sinew replay: give one LIMB.xml\n", stderr);
    fputs(replay_help, stderr);
    return EXIT_BAD_INPUT;
  }
  if (out_dt < 0) out_dt = dt;
  if (cli_check_steps("replay", dt, out_dt, 0.0, 0, NULL, NULL)) return EXIT_BAD_INPUT;
  diag err = {0};
  limb_model* m = cli_load_limb(argv[optind]);
  if (!m) return EXIT_BAD_INPUT;
  if (m->nmuscle == 0) {
    fprintf(stderr, "sinew replay: %s has no muscles: there is nothing to replay\n", m->file);
    limb_free(m);
    return EXIT_BAD_INPUT;
  }
  int status = 0;
  limb_kinematics kin = {0};
  limb_excitation exc = {0};
  limb_fusimotor fus = {0};
  outputs o = {0};
  trace tr = {0};
  vm_data* d = NULL;
  vm_afferents* aff = NULL;
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  int nj = m->njoint + 1, nm = m->nmuscle + 1;
  double* q = calloc((size_t)nj, sizeof(double));
  double* qd = calloc((size_t)nj, sizeof(double));
  double* now = calloc((size_t)nm, sizeof(double));
  o.st = out_stage_new();
  if (!k || !p || !q || !qd || !now || !o.st) {
    status = EXIT_RUN_FAILED;
    diag_set(&err, "", 0, "out of memory");
    goto fail;
  }
  if (limb_kinematics_load(&kin, kin_path, m, &err) || (exc_path && limb_excitation_load(&exc, exc_path, m, &err)) ||
      (fus_path && limb_fusimotor_load(&fus, fus_path, m, &err))) {
    status = EXIT_BAD_INPUT;
    goto fail;
  }
  const double t0 = csv_at(&kin.t, 0, 0), t_end = csv_at(&kin.t, kin.t.nrow - 1, 0);
  long nsteps, out_every;
  if (cli_check_steps("replay", dt, out_dt, t_end - t0, 0, &nsteps, &out_every)) {
    status = EXIT_BAD_INPUT;
    goto done_replay;
  }
  if (make_dirs(out_dir) != 0) {
    status = EXIT_BAD_INPUT;
    diag_set(&err, out_dir, 0, "cannot create the output folder: %s", strerror(errno));
    goto fail;
  }
  d = vm_data_new(m->vm);
  aff = vm_afferents_new(m->vm);
  if (!d || !aff) {
    status = EXIT_RUN_FAILED;
    diag_set(&err, "", 0, "out of memory");
    goto fail;
  }
  // the two muscles of the plot
  int pm[2] = {limb_muscle(m, "sol"), limb_muscle(m, "mg")};
  if (pm[0] < 0 || pm[1] < 0) {
    pm[0] = 0;
    pm[1] = m->nmuscle > 1 ? 1 : 0;
  }
  limb_kinematics_at(&kin, m, t0, q, qd);
  limb_forward(m, q, qd, k);
  limb_path_eval(m, k, p);
  limb_path_update(m, k, p);  // the summation order of every later instant
  for (int i = 0; i < m->nmuscle; i++) {
    d->lmt[i] = p->lmt[i];
    if (vm_equilibrate(m->vm, d, i)) {
      status = EXIT_RUN_FAILED;
      diag_set(&err, kin_path, kin.t.line[0], "t=%.15g s: muscle '%s': path length %.6g m has no passive equilibrium", t0,
               m->muscle_name[i], p->lmt[i]);
      goto fail;
    }
    aff->gamma_dynamic[i] = m->gamma_dynamic[i];
    aff->gamma_static[i] = m->gamma_static[i];
  }
  limb_fusimotor_at(&fus, t0, aff->gamma_dynamic, aff->gamma_static);
  vm_afferents_init(aff, m->vm, d);
  if (output_open(&o, &o.mus_csv, out_dir, "muscles.csv", NULL, 0, &err) ||
      output_open(&o, &o.aff_csv, out_dir, "afferents.csv", NULL, 0, &err)) {
    status = EXIT_BAD_INPUT;
    goto fail;
  }
  write_muscle_headers(m, &o);
  double rigid_max[2] = {0, 0}, rigid_sum[2] = {0, 0};
  long rigid_n = 0;
  for (long s = 0; s <= nsteps; s++) {
    // p holds the path of this instant, tt, from the prescribed q(tt) and the rate of the
    // segment that starts there
    double tt = t0 + (double)s * dt;
    if (s % out_every == 0) {
      limb_excitation_at(&exc, tt, now, NULL, m->nmuscle);  // at the row's own time
      write_muscle_rows(m, d, aff, p, now, tt, &o);
      double v[6];
      for (int c2 = 0; c2 < 2; c2++) {
        int i = pm[c2];
        v[2 * c2] = 1e3 * p->lmt[i];
        v[2 * c2 + 1] = 1e3 * d->lce[i];
        v[4 + c2] = aff->ia[i];
        // the fascicle a rigid tendon would give: the path less the tendon at L0T
        double rigid = (p->lmt[i] - m->vm->l0t[i]) / m->vm->cos_penn[i];
        double diff = fabs(d->lce[i] - rigid);
        rigid_max[c2] = fmax(rigid_max[c2], diff);
        rigid_sum[c2] += diff;
      }
      rigid_n++;
      if (trace_push(&tr, tt, v)) {
        status = EXIT_RUN_FAILED;
        diag_set(&err, "", 0, "out of memory");
        goto fail;
      }
    }
    if (s == nsteps) break;
    if (cli_interrupted()) {
      status = cli_interrupted_exit("replay");
      goto done_replay;
    }
    for (int i = 0; i < m->nmuscle; i++) {
      d->lmt[i] = p->lmt[i];
      d->vmt[i] = p->vmt[i];
    }
    // value and rate over the step, as sinew run gives them
    limb_excitation_at(&exc, tt, d->excitation, d->excitation_rate, m->nmuscle);
    limb_fusimotor_at(&fus, tt + dt, aff->gamma_dynamic, aff->gamma_static);
    int fail_i = vm_step(m->vm, d, dt);
    if (fail_i) {
      int i = fail_i - 1;
      status = EXIT_RUN_FAILED;
      diag_set(&err, kin_path, limb_kinematics_line(&kin),
               "t=%.15g s: muscle '%s': numerical failure or runaway: fascicle %.4g L0, path %.6g m", tt + dt,
               m->muscle_name[i], d->lce[i] / m->vm->l0[i], p->lmt[i]);
      goto fail;
    }
    vm_afferents_step(aff, m->vm, d, dt);
    // the next instant
    limb_kinematics_at(&kin, m, t0 + (double)(s + 1) * dt, q, qd);
    limb_forward(m, q, qd, k);
    limb_path_update(m, k, p);
  }
  if (replay_plot(m, &tr, pm, &o, out_dir, &err)) {
    status = EXIT_RUN_FAILED;
    goto fail;
  }
  if (cli_interrupted()) {
    status = cli_interrupted_exit("replay");
    goto done_replay;
  }
  if (outputs_close(&o, &err) || out_stage_commit(o.st, &err)) {
    status = EXIT_RUN_FAILED;
    goto fail;
  }
  for (int c2 = 0; c2 < 2; c2++) {
    int i = pm[c2];
    fprintf(stderr, "sinew replay: %s: fascicle vs rigid tendon (lmt - l0t): mean |diff| %.2f mm, max %.2f mm (%.1f %% of L0)\n",
            m->muscle_name[i], 1e3 * rigid_sum[c2] / (double)rigid_n, 1e3 * rigid_max[c2], 100 * rigid_max[c2] / m->vm->l0[i]);
  }
  fprintf(stderr, "sinew replay: %s: %.4g s replayed, %d muscles -> %s/ (muscles.csv, afferents.csv, fascicles.png)\n", m->name,
          t_end - t0, m->nmuscle, out_dir);
  goto done_replay;
fail:
  diag_print(&err);
done_replay:
  {
    diag ignore;
    outputs_close(&o, &ignore);
  }
  out_stage_free(o.st);
  trace_free(&tr);
  limb_kinematics_free(&kin);
  limb_excitation_free(&exc);
  limb_fusimotor_free(&fus);
  vm_data_free(d);
  vm_afferents_free(aff);
  limb_kin_free(k);
  limb_path_free(p);
  free(q);
  free(qd);
  free(now);
  limb_free(m);
  return status;
}
