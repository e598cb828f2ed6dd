// geometry.c - where the bodies and points of a data are, and the Jacobian of a body point,
// from the limb's own forward kinematics (the same kinematics the paths and the renderer use).
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "api_internal.h"

static diag* D(sinew_error* e) { return (diag*)e; }

static int body_ok(const limb_model* m, int b, sinew_error* err) {
  if (b < 0 || b >= m->nbody)
    return diag_set(D(err), m->file, 0, "body %d is out of range [0, %d)", b, m->nbody);
  return 0;
}

// p = x + R local, v = xdot + w x (R local)
static void point_of(const limb_kin* k, int b, const double* local, double* pos, double* vel) {
  const double* R = &k->R[9 * b];
  double r[3];
  for (int i = 0; i < 3; i++) r[i] = R[3 * i] * local[0] + R[3 * i + 1] * local[1] + R[3 * i + 2] * local[2];
  if (pos)
    for (int i = 0; i < 3; i++) pos[i] = k->x[3 * b + i] + r[i];
  if (vel) {
    const double* w = &k->w[3 * b];
    const double* v = &k->v[3 * b];
    vel[0] = v[0] + w[1] * r[2] - w[2] * r[1];
    vel[1] = v[1] + w[2] * r[0] - w[0] * r[2];
    vel[2] = v[2] + w[0] * r[1] - w[1] * r[0];
  }
}

// Moment arms r_mj = -dl_mt/dq_j [m] and the gravity torque tau_g,j = sum_b m_b g . dc_b/dq_j
// [N m] at q, both from the limb's forward kinematics with a unit rate of joint j: the path
// velocity is then dl/dq and a COM's velocity dc/dq (c = x + R com, so dc = v + w x R com).
int sinew_pose_geometry(const sinew_model* model, const double* q, double* lmt, double* moment_arm,
                        double* gravity_torque, sinew_error* err) {
  if (!model || !q) return diag_set(D(err), "", 0, "pose geometry: no %s given (NULL)", model ? "angles" : "model");
  const limb_model* m = model->limb;
  for (int j = 0; j < m->njoint; j++)
    if (!isfinite(q[j])) return diag_set(D(err), m->file, 0, "joint '%s': the angle is not finite", m->joint_name[j]);
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double* qd = calloc((size_t)m->njoint + 1, sizeof(double));
  int rc = -1;
  if (!k || !p || !qd) {
    diag_set(D(err), m->file, 0, "out of memory");
    goto done;
  }
  if (lmt) {
    limb_forward(m, q, NULL, k);
    limb_path_eval(m, k, p);
    memcpy(lmt, p->lmt, sizeof(double) * (size_t)m->nmuscle);
  }
  for (int j = 0; j < m->njoint && (moment_arm || gravity_torque); j++) {
    limb_eval_unit_rate(m, q, j, qd, k, p);
    for (int i = 0; moment_arm && i < m->nmuscle; i++)
      moment_arm[(size_t)i * (size_t)m->njoint + (size_t)j] = -p->vmt[i] + 0.0;
    if (!gravity_torque) continue;
    double g = 0.0;
    for (int b = 1; b < m->nbody; b++) {
      double v[3];
      point_of(k, b, &m->body_com[3 * b], NULL, v);  // the COM's velocity, dc/dq_j
      g += m->body_mass[b] * (m->gravity[0] * v[0] + m->gravity[1] * v[1] + m->gravity[2] * v[2]);
    }
    gravity_torque[j] = g;
  }
  rc = 0;
done:
  limb_kin_free(k);
  limb_path_free(p);
  free(qd);
  return rc;
}

int sinew_body_pose(const sinew_data* d, int b, double* pos, double* R, sinew_error* err) {
  if (!d) return diag_set(D(err), "", 0, "no data given (NULL)");
  const limb_model* m = d->m;
  if (body_ok(m, b, err)) return -1;
  const limb_kin* k = sim_kin(d->s);
  if (pos) memcpy(pos, &k->x[3 * b], 3 * sizeof(double));
  if (R) memcpy(R, &k->R[9 * b], 9 * sizeof(double));
  return 0;
}

int sinew_point(const sinew_data* d, int b, const double* local, double* pos, double* vel, sinew_error* err) {
  if (!d || !local) return diag_set(D(err), "", 0, "no %s given (NULL)", d ? "point" : "data");
  if (body_ok(d->m, b, err)) return -1;
  point_of(sim_kin(d->s), b, local, pos, vel);
  return 0;
}

int sinew_point_jacobian(const sinew_model* model, const double* q, int b, const double* local, double* jac,
                         sinew_error* err) {
  if (!model || !q || !local || !jac) return diag_set(D(err), "", 0, "point_jacobian: a NULL argument");
  const limb_model* m = model->limb;
  if (body_ok(m, b, err)) return -1;
  for (int j = 0; j < m->njoint; j++)
    if (!isfinite(q[j])) return diag_set(D(err), m->file, 0, "joint '%s': the angle is not finite", m->joint_name[j]);
  limb_kin* k = limb_kin_new(m);
  double* qd = calloc((size_t)m->njoint + 1, sizeof(double));
  int rc = -1;
  if (!k || !qd) {
    diag_set(D(err), m->file, 0, "out of memory");
    goto done;
  }
  // column j: the point's velocity at a unit rate of joint j alone (exact: the velocity is
  // linear in qd)
  for (int j = 0; j < m->njoint; j++) {
    memset(qd, 0, sizeof(double) * (size_t)m->njoint);
    qd[j] = 1.0;
    limb_forward(m, q, qd, k);
    double v[3];
    point_of(k, b, local, NULL, v);
    for (int i = 0; i < 3; i++) jac[i * m->njoint + j] = v[i] + 0.0;
  }
  rc = 0;
done:
  limb_kin_free(k);
  free(qd);
  return rc;
}

int sinew_moment_arms(const sinew_data* d, double* moment_arm, sinew_error* err) {
  if (!d) return diag_set(D(err), "", 0, "no data given (NULL)");
  return sinew_pose_geometry(d->model, sinew_outputs(d, SINEW_Q), NULL, moment_arm, NULL, err);
}

int sinew_site_frame(const sinew_model* model, int s, int* body, double* local) {
  if (!model) return -1;
  const limb_model* m = model->limb;
  if (s < 0 || s >= m->nsite) return -1;
  if (body) *body = m->site_body[s];
  if (local) memcpy(local, &m->site_pos[3 * s], 3 * sizeof(double));
  return 0;
}

static int site_ok(const limb_model* m, int s, sinew_error* err) {
  if (s < 0 || s >= m->nsite) return diag_set(D(err), m->file, 0, "site %d is out of range [0, %d)", s, m->nsite);
  return 0;
}

int sinew_site(const sinew_data* d, int s, double* pos, double* vel, sinew_error* err) {
  if (!d) return diag_set(D(err), "", 0, "no data given (NULL)");
  const limb_model* m = d->m;
  if (site_ok(m, s, err)) return -1;
  point_of(sim_kin(d->s), m->site_body[s], &m->site_pos[3 * s], pos, vel);
  return 0;
}

int sinew_site_jacobian(const sinew_model* model, const double* q, int s, double* jac, sinew_error* err) {
  if (!model || !q || !jac) return diag_set(D(err), "", 0, "site_jacobian: a NULL argument");
  const limb_model* m = model->limb;
  if (site_ok(m, s, err)) return -1;
  return sinew_point_jacobian(model, q, m->site_body[s], &m->site_pos[3 * s], jac, err);
}
