// pose.c - one pose without a data: drawn (sinew_still, `sinew still`) and its moment arms
// about one joint (sinew_moment_arms_about, `sinew moment-arms`), from the limb's forward
// kinematics and paths alone; and the small checks the commands share.
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "api_internal.h"
#include "csv.h"
#include "render.h"
#include "steps.h"

static diag* D(sinew_error* e) { return (diag*)e; }

// q finite and within each joint's range (1e-9 of slack, as sinew_data_new allows)
static int angles_ok(const limb_model* m, const double* q, sinew_error* err) {
  for (int j = 0; j < m->njoint; j++)
    if (!isfinite(q[j]) || !(q[j] >= m->joint_lo[j] - 1e-9 && q[j] <= m->joint_hi[j] + 1e-9))
      return diag_set(D(err), m->file, 0, "joint '%s': %.17g is %s", m->joint_name[j], q[j],
                      isfinite(q[j]) ? "outside its range" : "not finite");
  return 0;
}

int sinew_still(const sinew_model* model, const sinew_still_options* o, sinew_error* err) {
  if (!model || !o || !o->camera || !o->out)
    return diag_set(D(err), "", 0, "still: no %s given (NULL)",
                    !model ? "model" : !o ? "options" : !o->camera ? "camera file" : "output file"), 2;
  const limb_model* m = model->limb;
  const int w = o->width ? o->width : 640, h = o->height ? o->height : 480;
  if (w < 16 || h < 16 || w > 8192 || h > 8192)
    return diag_set(D(err), "", 0, "frame size %dx%d: each side must lie in [16, 8192] pixels", w, h), 2;
  if (o->q && angles_ok(m, o->q, err)) return 2;
  render_camera cam;
  if (render_camera_load(o->camera, &cam, D(err))) return 2;
  double* q = calloc((size_t)m->njoint + 1 + 2 * ((size_t)m->nmuscle + 1), sizeof *q);
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  render* r = NULL;
  int rc = 1;
  if (!q || !k || !p) {
    diag_set(D(err), "", 0, "out of memory");
    goto done;
  }
  double *act = q + m->njoint + 1, *fas = act + m->nmuscle + 1;
  for (int j = 0; j < m->njoint; j++) q[j] = o->q ? o->q[j] : m->joint_init[j];
  limb_forward(m, q, NULL, k);
  limb_path_eval(m, k, p);
  limb_rest_fascicles(m, p, fas);  // at rest: unexcited (act 0 from calloc), passive fascicles
  r = render_new(m, &cam, w, h, D(err));
  if (!r) goto done;
  render_scene sc = {.kin = k, .path = p, .activation = act, .fascicle = fas, .time = 0, .show_time = 0};
  const uint8_t* px = render_frame(r, &sc);
  int wrote = render_write_png(o->out, px, w, h, o->stop, o->user, D(err));
  // an output that cannot be created is bad usage, as in every other run; one that cannot
  // be written (a full disk) is a failed run
  rc = wrote == 2 ? 3 : wrote < 0 ? 2 : wrote;
done:
  render_free(r);
  limb_kin_free(k);
  limb_path_free(p);
  free(q);
  return rc;
}

int sinew_muscle_spans(const sinew_model* model, int i, int j) {
  if (!model) return -1;
  const limb_model* m = model->limb;
  if (i < 0 || i >= m->nmuscle || j < 0 || j >= m->njoint) return -1;
  return limb_spans(m, i, j) ? 1 : 0;
}

int sinew_moment_arms_about(const sinew_model* model, const double* q, int j, double* lmt, double* moment_arm,
                            sinew_error* err) {
  if (!model || !q) return diag_set(D(err), "", 0, "moment arms: no %s given (NULL)", model ? "angles" : "model");
  const limb_model* m = model->limb;
  if (j < 0 || j >= m->njoint) return diag_set(D(err), m->file, 0, "joint %d is out of range [0, %d)", j, m->njoint);
  for (int k = 0; k < m->njoint; k++)
    if (!isfinite(q[k])) return diag_set(D(err), m->file, 0, "joint '%s': the angle is not finite", m->joint_name[k]);
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double* qd = calloc((size_t)m->njoint + 1, sizeof *qd);
  int rc = -1;
  if (!k || !p || !qd) {
    diag_set(D(err), "", 0, "out of memory");
    goto done;
  }
  limb_eval_unit_rate(m, q, j, qd, k, p);  // the path velocity is dL/dq_j
  for (int i = 0; i < m->nmuscle; i++) {
    if (lmt) lmt[i] = p->lmt[i];
    if (moment_arm) moment_arm[i] = -p->vmt[i] + 0.0;  // + 0.0: no negative zero
  }
  rc = 0;
done:
  limb_kin_free(k);
  limb_path_free(p);
  free(qd);
  return rc;
}

int sinew_format_double(char* buf, size_t size, double x) { return csv_format_double(buf, size, x); }

int sinew_check_steps(double dt, double out_dt, double span, int any_out_dt, long* nsteps, long* out_every,
                      sinew_error* err) {
  return steps_check(dt, out_dt, span, any_out_dt, nsteps, out_every, D(err));
}

int sinew_have_ffmpeg(void) { return render_have_ffmpeg(); }

void sinew_print_error(const sinew_error* err) {
  if (err) diag_print((const diag*)err);
}
