// mujoco_arm26.c - a yardstick for `sinew bench arm`: MuJoCo stepping its own two-joint,
// six-muscle arm (model/tendon_arm/arm26.xml, from Debian's libmujoco-samples) at dt = 1 ms
// under a cyclic control like sinew's bench (a 1 Hz raised cosine per muscle, phases spread
// over the muscles), contacts off (sinew's limbs have no collisions either; the joint limits
// stay on). Prints "mujoco_arm26_sim_s_per_wall_s <v> sim-s/wall-s": repeats of about 0.15 s
// of wall time each (sized by a first 2000 steps), the best of five.
//
// Not part of the CMake build or the tests. Build and run (Debian 12):
//   apt-get install -y libmujoco-dev libmujoco-samples
//   cc -O2 tests/bench/mujoco_arm26.c -lmujoco -lm -o /tmp/mujoco_arm26
//   /tmp/mujoco_arm26 "$(dpkg -L libmujoco-samples | grep 'arm26.xml$')"
#include <math.h>
#include <stdio.h>
#include <time.h>

#include <mujoco/mujoco.h>

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

enum { CYCLE_MS = 1000 };

int main(int argc, char** argv) {
  const char* file = argc > 1 ? argv[1] : "/usr/share/mujoco/model/tendon_arm/arm26.xml";
  char err[1000] = "";
  mjModel* m = mj_loadXML(file, NULL, err, sizeof err);
  if (!m) {
    fprintf(stderr, "mujoco_arm26: %s: %s\n", file, err);
    return 2;
  }
  m->opt.timestep = 1e-3;
  m->opt.disableflags |= mjDSBL_CONTACT;  // no collision pipeline; limits and passive forces stay
  mjData* d = mj_makeData(m);
  // one 1 s cycle of the control, tabulated so that the timing measures MuJoCo, not cos()
  static double u[CYCLE_MS];
  for (int k = 0; k < CYCLE_MS; k++) u[k] = 0.5 - 0.5 * cos(2.0 * 3.14159265358979323846 * 1e-3 * k);
  int nu = m->nu;
  long n = 2000, done = 0;
  double best = INFINITY;
  for (int rep = -1; rep < 5; rep++) {
    double t0 = now();
    for (long k = 0; k < n; k++) {
      long j0 = (done + k) % CYCLE_MS;
      for (int i = 0; i < nu; i++) {
        long j = j0 + (long)i * CYCLE_MS / nu;
        d->ctrl[i] = u[j >= CYCLE_MS ? j - CYCLE_MS : j];
      }
      mj_step(m, d);
    }
    double per_step = (now() - t0) / (double)n;
    done += n;
    if (rep < 0) {
      n = (long)fmin(fmax(0.15 / per_step, 2000.0), 1e7);
      continue;
    }
    best = fmin(best, per_step);
  }
  for (int j = 0; j < m->nq; j++)
    if (!isfinite(d->qpos[j])) {
      fprintf(stderr, "mujoco_arm26: the state blew up\n");
      return 1;
    }
  printf("mujoco_arm26_sim_s_per_wall_s %.1f sim-s/wall-s (%d muscles, %d joints, dt = 1 ms, contacts off, "
         "%.0f ns/step; %ld steps, t = %.1f s, q = %.3f %.3f rad)\n",
         1.0 / (best / m->opt.timestep), nu, m->nq, best * 1e9, done, d->time, d->qpos[0],
         m->nq > 1 ? d->qpos[1] : 0.0);
  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}
