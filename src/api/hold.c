// hold.c - held postures: static optimisation of constant excitations with Virtual Muscle's
// own steady state (sinew_hold). See sinew.h for the problem it solves.
//
// Why exact steady states and not a curve: VM's steady force at a path length depends on
// recruitment, rate coding, Af's length dependence, sag, the fascicle-tendon balance and the
// passive elements together; settling the muscle core itself (sinew_reset_held) is the only
// form that is certain to be what a run starting there sees, so the residual reported is the
// run's own initial net joint torque. Muscles are independent at a fixed posture, so one
// settle of every muscle at once gives all forces, and one more at u + h all the slopes.
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "api_internal.h"
#include "csv.h"
#include "stage.h"

#define HOLD_MAX_OUTER 40       // linearised solves
#define HOLD_MAX_INNER 200      // semismooth Newton iterations of one QP
#define HOLD_SLOPE_STEP 1e-4
#define HOLD_START 0.1        // the first linearisation's excitation (or the co-contraction)    // finite-difference step in excitation for dF/du, dA/du

static diag* D(sinew_error* e) { return (diag*)e; }

// steady-state tendon forces and activations of every muscle at constant excitations u
static int hold_eval(sinew_data* d, const double* q, const double* u, double* force, double* act, sinew_error* err) {
  if (sinew_reset_held(d, q, u, err)) return -1;
  int nm = d->m->nmuscle;
  memcpy(force, sinew_outputs(d, SINEW_FORCE), sizeof(double) * (size_t)nm);
  memcpy(act, sinew_outputs(d, SINEW_ACTIVATION), sizeof(double) * (size_t)nm);
  return 0;
}

static double residuals(const limb_model* m, const double* r, const double* force, const double* grav,
                        const double* ext, double* res, int* worst) {
  double mx = 0.0;
  *worst = 0;
  for (int j = 0; j < m->njoint; j++) {
    double t = grav[j] + (ext ? ext[j] : 0.0);
    for (int i = 0; i < m->nmuscle; i++) t += r[(size_t)i * (size_t)m->njoint + (size_t)j] * force[i];
    res[j] = t;
    if (fabs(t) > mx || !isfinite(t)) {
      mx = isfinite(t) ? fabs(t) : INFINITY;
      *worst = j;
    }
  }
  return mx;
}

// Solve njoint x njoint A x = b in place (Gaussian elimination, partial pivoting); -1 if singular.
static int solve_dense(int n, double* A, double* b) {
  for (int c = 0; c < n; c++) {
    int p = c;
    for (int i = c + 1; i < n; i++)
      if (fabs(A[i * n + c]) > fabs(A[p * n + c])) p = i;
    if (!(fabs(A[p * n + c]) > 0.0)) return -1;
    if (p != c) {
      for (int k = 0; k < n; k++) {
        double t = A[c * n + k];
        A[c * n + k] = A[p * n + k];
        A[p * n + k] = t;
      }
      double t = b[c];
      b[c] = b[p];
      b[p] = t;
    }
    for (int i = c + 1; i < n; i++) {
      double f = A[i * n + c] / A[c * n + c];
      for (int k = c; k < n; k++) A[i * n + k] -= f * A[c * n + k];
      b[i] -= f * b[c];
    }
  }
  for (int c = n - 1; c >= 0; c--) {
    for (int k = c + 1; k < n; k++) b[c] -= A[c * n + k] * b[k];
    b[c] /= A[c * n + c];
  }
  return 0;
}

// The linearised QP of one outer iteration, in the step y from the current excitations:
//   min sum_m (A_m + beta_m y_m)^2 + rho y_m^2   s.t.  M y = -R,  lo_m <= y_m <= hi_m,
// with M_jm = r_mj dF_m/du. The proximal term rho keeps the step within the linearisation
// and vanishes at the fixed point (y = 0), so it does not change the optimum. Its KKT
// conditions give y(lambda) = clamp((M^T lambda / 2 - beta A) / (beta^2 + rho), lo, hi);
// M y(lambda) + R = 0 is piecewise linear and monotone in lambda: semismooth Newton with a
// Levenberg term (a joint whose muscles are all at a bound has no curvature) and a
// backtracking line search on |M y + R|^2.
typedef struct {
  int nj, nm;
  const double *M, *R, *A, *beta, *lo, *hi;
  double rho;
  double *lam, *y, *g, *J, *dl, *ltry, *ytry;
} qp;

static void qp_y(const qp* p, const double* lam, double* y, double* h) {
  for (int i = 0; i < p->nm; i++) {
    double s = 0.0;
    for (int j = 0; j < p->nj; j++) s += p->M[j * p->nm + i] * lam[j];
    double v = (0.5 * s - p->beta[i] * p->A[i]) / (p->beta[i] * p->beta[i] + p->rho);
    y[i] = v < p->lo[i] ? p->lo[i] : v > p->hi[i] ? p->hi[i] : v;
  }
  for (int j = 0; j < p->nj; j++) {
    double s = p->R[j];
    for (int i = 0; i < p->nm; i++) s += p->M[j * p->nm + i] * y[i];
    h[j] = s;
  }
}

static double norm2(const double* v, int n) {
  double s = 0.0;
  for (int i = 0; i < n; i++) s += v[i] * v[i];
  return s;
}

static void qp_solve(qp* p) {
  int nj = p->nj, nm = p->nm;
  memset(p->lam, 0, sizeof(double) * (size_t)nj);
  qp_y(p, p->lam, p->y, p->g);
  double f = norm2(p->g, nj);
  double scale = 0.0;  // the Levenberg term's size: a small share of J's diagonal
  for (int i = 0; i < nj * nm; i++) scale += p->M[i] * p->M[i];
  scale = 1e-12 * (scale > 0 ? scale : 1.0);
  for (int it = 0; it < HOLD_MAX_INNER && f > 0.0; it++) {
    // J = M D M^T / 2, D_m = 1 / (beta_m^2 + rho) where y_m is inside its bounds, else 0
    // (ytry holds the weights here; it is overwritten by the line search below)
    for (int i = 0; i < nm; i++) {
      int inside = p->y[i] > p->lo[i] && p->y[i] < p->hi[i];
      p->ytry[i] = inside ? 0.5 / (p->beta[i] * p->beta[i] + p->rho) : 0.0;
    }
    for (int a = 0; a < nj; a++)
      for (int b = 0; b < nj; b++) {
        double s = 0.0;
        for (int i = 0; i < nm; i++) s += p->M[a * nm + i] * p->M[b * nm + i] * p->ytry[i];
        p->J[a * nj + b] = s + (a == b ? scale : 0.0);
      }
    for (int j = 0; j < nj; j++) p->dl[j] = -p->g[j];
    if (solve_dense(nj, p->J, p->dl)) break;
    double step = 1.0, ftry = f;
    for (int ls = 0; ls < 40; ls++, step *= 0.5) {
      for (int j = 0; j < nj; j++) p->ltry[j] = p->lam[j] + step * p->dl[j];
      qp_y(p, p->ltry, p->ytry, p->g);
      ftry = norm2(p->g, nj);
      if (ftry < f) break;
    }
    if (!(ftry < f)) {
      qp_y(p, p->lam, p->y, p->g);  // no descent: keep the best multipliers
      break;
    }
    memcpy(p->lam, p->ltry, sizeof(double) * (size_t)nj);
    memcpy(p->y, p->ytry, sizeof(double) * (size_t)nm);
    f = ftry;
  }
}

int sinew_hold(const sinew_model* model, const double* q, const sinew_hold_options* opt, double* excitation,
               double* residual, sinew_hold_result* res, sinew_error* err) {
  if (!model || !q || !excitation) {
    diag_set(D(err), "", 0, "hold: no %s given (NULL)", !model ? "model" : !q ? "pose" : "excitation array");
    return -1;
  }
  const limb_model* m = model->limb;
  int nj = m->njoint, nm = m->nmuscle;
  double c = opt ? opt->cocontraction : 0.0;
  double tol = opt && opt->tolerance > 0 ? opt->tolerance : 1e-6;
  const double* ext = opt ? opt->joint_torque : NULL;
  if (!(c >= 0.0 && c < 1.0)) {
    diag_set(D(err), m->file, 0, "hold: co-contraction %.17g is outside [0, 1)", c);
    return -1;
  }
  if (opt && !(opt->tolerance >= 0.0 && isfinite(opt->tolerance))) {
    diag_set(D(err), m->file, 0, "hold: tolerance %.17g N m is not a finite value >= 0", opt->tolerance);
    return -1;
  }
  for (int j = 0; j < nj; j++) {
    if (!(q[j] >= m->joint_lo[j] && q[j] <= m->joint_hi[j])) {
      diag_set(D(err), m->file, 0, "hold: joint '%s': angle %.17g rad is outside its range [%.17g, %.17g] rad",
               m->joint_name[j], q[j], m->joint_lo[j], m->joint_hi[j]);
      return -1;
    }
    if (ext && !isfinite(ext[j])) {
      diag_set(D(err), m->file, 0, "hold: joint '%s': the external torque is not finite", m->joint_name[j]);
      return -1;
    }
  }
  sinew_options so = {.dt = opt ? opt->dt : 0.0, .no_afferents = 1, .path = opt ? opt->path : NULL};
  sinew_data* d = sinew_data_new(model, q, &so, err);
  if (!d) return -1;
  size_t snm = (size_t)(nm > 0 ? nm : 1), snj = (size_t)(nj > 0 ? nj : 1);
  // one block: r (nm x nj), grav, res (nj); u, F, A, u2, F2, A2, dF, beta, lo, hi, ubest (nm);
  // M (nj x nm); QP: lam, g, dl, ltry (nj), J (nj x nj), y, ytry (nm)
  size_t need = snm * snj * 2 + snj * 7 + snm * 13 + snj * snj;
  double* blk = calloc(need, sizeof(double));
  int status = -1;
  if (!blk) {
    diag_set(D(err), m->file, 0, "out of memory");
    goto done;
  }
  double *r = blk, *M = r + snm * snj, *grav = M + snm * snj, *rs = grav + snj, *lam = rs + snj, *g = lam + snj,
         *dl = g + snj, *ltry = dl + snj, *rbest = ltry + snj, *J = rbest + snj, *u = J + snj * snj, *F = u + snm,
         *A = F + snm, *u2 = A + snm, *F2 = u2 + snm, *A2 = F2 + snm, *dF = A2 + snm, *beta = dF + snm,
         *lo = beta + snm, *hi = lo + snm, *ubest = hi + snm, *y = ubest + snm, *ytry = y + snm;
  if (sinew_pose_geometry(model, q, NULL, r, grav, err)) goto done;
  // the joints' own static loads join gravity's: a spring about its rest, a constant force
  // (a support's lift)
  for (int j = 0; j < nj; j++) grav[j] += m->joint_force[j] - m->joint_stiffness[j] * (q[j] - m->joint_rest[j]);
  // from a moderate drive: at u = 0 a muscle's recruitment gives no slope to follow
  for (int i = 0; i < nm; i++) u[i] = c > HOLD_START ? c : HOLD_START;
  double best = INFINITY;
  int worst = 0, it = 0;
  for (;; it++) {
    if (nm > 0 && hold_eval(d, q, u, F, A, err)) goto done;
    int w;
    double mx = residuals(m, r, F, grav, ext, rs, &w);
    if (mx < best) {
      best = mx;
      worst = w;
      memcpy(ubest, u, sizeof(double) * snm);
      memcpy(rbest, rs, sizeof(double) * snj);
    }
    if (mx <= tol || it >= HOLD_MAX_OUTER || nm == 0) break;
    // slopes, every muscle at once (they do not interact at a fixed posture)
    for (int i = 0; i < nm; i++) u2[i] = u[i] + HOLD_SLOPE_STEP <= 1.0 ? u[i] + HOLD_SLOPE_STEP : u[i] - HOLD_SLOPE_STEP;
    if (hold_eval(d, q, u2, F2, A2, err)) goto done;
    double bsum = 0.0;
    for (int i = 0; i < nm; i++) {
      double du = u2[i] - u[i];
      dF[i] = (F2[i] - F[i]) / du;
      beta[i] = fmax((A2[i] - A[i]) / du, 1e-6);  // the active state rises with excitation
      bsum += beta[i] * beta[i];
      lo[i] = c - u[i];
      hi[i] = 1.0 - u[i];
    }
    for (int j = 0; j < nj; j++)
      for (int i = 0; i < nm; i++) M[j * nm + i] = r[(size_t)i * (size_t)nj + (size_t)j] * dF[i];
    qp p = {.nj = nj, .nm = nm, .M = M, .R = rs, .A = A, .beta = beta, .lo = lo, .hi = hi,
            .rho = 1e-3 * bsum / nm, .lam = lam, .y = y, .g = g, .J = J, .dl = dl, .ltry = ltry, .ytry = ytry};
    qp_solve(&p);
    // the step (kept in [c, 1] against rounding)
    for (int i = 0; i < nm; i++) {
      double v = u[i] + y[i];
      u[i] = v < c ? c : v > 1.0 ? 1.0 : v;
    }
  }
  memcpy(excitation, ubest, sizeof(double) * (size_t)nm);
  if (residual) memcpy(residual, rbest, sizeof(double) * (size_t)nj);
  if (res) {
    res->max_residual = best;
    res->worst_joint = worst;
    res->iterations = it;
  }
  if (best <= tol) status = 0;
  else {
    status = 1;
    // a joint no muscle crosses (a support's slide, say) cannot be balanced by excitations:
    // its load (the ground's reaction on a standing limb) has to come as an external torque
    int crossed = 0;
    for (int i = 0; nj && i < nm && !crossed; i++) crossed = limb_spans(m, i, worst);
    diag_set(D(err), m->file, 0,
             "hold: the pose cannot be held with excitations in [%.17g, 1]: joint '%s' keeps a residual %s of %.6g %s%s",
             c, nj ? m->joint_name[worst] : "-", nj && m->joint_type[worst] == LIMB_SLIDE ? "force" : "torque",
             nj ? rbest[worst] : 0.0, nj && m->joint_type[worst] == LIMB_SLIDE ? "N" : "N m",
             nj && !crossed ? " (no muscle crosses it: its load, such as the ground's reaction on a standing limb, "
                              "must be given as an external torque)"
                            : "");
  }
done:
  free(blk);
  sinew_data_free(d);
  return status;
}

int sinew_write_excitation(const sinew_model* model, const double* excitation, const char* path, sinew_error* err) {
  if (!model || !excitation || !path) return diag_set(D(err), "", 0, "write_excitation: a NULL argument");
  const limb_model* m = model->limb;
  for (int i = 0; i < m->nmuscle; i++)
    if (!(excitation[i] >= 0.0 && excitation[i] <= 1.0))
      return diag_set(D(err), path, 0, "muscle '%s': excitation %.17g is outside [0, 1]", m->muscle_name[i],
                      excitation[i]);
  out_stage* st = out_stage_new();
  if (!st) return diag_set(D(err), path, 0, "out of memory");
  FILE* f = out_stage_file(st, path, D(err));
  int rc = -1;
  if (f) {
    fputs("t", f);
    for (int i = 0; i < m->nmuscle; i++) fprintf(f, ",%s", m->muscle_name[i]);
    fputs("\n0", f);
    char b[40];
    for (int i = 0; i < m->nmuscle; i++) {
      csv_format_double(b, sizeof b, excitation[i]);
      fprintf(f, ",%s", b);
    }
    fputc('\n', f);
    rc = out_stage_commit(st, D(err));
  }
  out_stage_free(st);
  return rc;
}

int sinew_muscle_get_params(const sinew_model* model, int i, sinew_muscle_params* p) {
  if (!model) return -1;
  const limb_model* m = model->limb;
  if (i < 0 || i >= m->nmuscle || !p) return -1;
  const vm_model* vm = m->vm;
  *p = (sinew_muscle_params){.l0 = vm->l0[i], .f0 = vm->f0[i], .l0t = vm->l0t[i], .lmt_max = vm->lmt_max[i],
                             .pennation = acos(vm->cos_penn[i]), .mass = vm->mass[i]};
  return 0;
}

int sinew_muscle_fibre_count(const sinew_model* model, int i) {
  if (!model) return -1;
  const limb_model* m = model->limb;
  return i >= 0 && i < m->nmuscle ? m->vm->group_num[i] : -1;
}

int sinew_muscle_fibre(const sinew_model* model, int i, int k, const char** type, double* fraction) {
  if (sinew_muscle_fibre_count(model, i) <= k || k < 0) return -1;
  const vm_model* vm = model->limb->vm;
  int g = vm->group_adr[i] + k;
  if (type) *type = vm->type[vm->group_type[g]].name;
  if (fraction) *fraction = vm->group_fraction[g];
  return 0;
}
