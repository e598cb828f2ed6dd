// recorder.c - the tables of a run (kinematics, muscles, afferents; CSV and OpenSim .sto),
// staged together so that they appear complete or not at all.
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "api_internal.h"
#include "csv.h"
#include "stage.h"

struct sinew_recorder {
  out_stage* st;
  char* dir;
  int what;
  csv_writer kin_csv, kin_sto, mus_csv, mus_sto, aff_csv;
  double *exc, *rate;           // the excitation the next step will use, per muscle
};

static const char* const muscle_fields[] = {"excitation", "lmt", "vmt", "lce", "vce", "ace", "lce_norm",
                                            "vce_norm", "force", "force_norm", "u_eff", "activation",
                                            "power", "energy"};

static int open_one(sinew_recorder* r, csv_writer* w, const char* name, const char* sto_name, long nrows, diag* err) {
  char* p = path_join(r->dir, name);
  if (!p) return diag_set(err, r->dir, 0, "out of memory");
  int rc = sto_name ? csv_writer_open_sto(w, r->st, p, sto_name, nrows, err) : csv_writer_open(w, r->st, p, err);
  free(p);
  return rc;
}

static void headers(sinew_recorder* r, const limb_model* m) {
  char name[2 * LIMB_NAME_MAX + 16];
  csv_writer* kw[2] = {&r->kin_csv, &r->kin_sto};
  for (int k = 0; k < 2; k++) {
    if (!kw[k]->fp) continue;
    csv_header(kw[k], k ? "time" : "t");
    for (int j = 0; j < m->njoint; j++) {
      snprintf(name, sizeof name, "%s.q", m->joint_name[j]);
      csv_header(kw[k], name);
      snprintf(name, sizeof name, "%s.qd", m->joint_name[j]);
      csv_header(kw[k], name);
    }
    csv_end_row(kw[k]);
  }
  csv_writer* mw[2] = {&r->mus_csv, &r->mus_sto};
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
  if (r->aff_csv.fp) {
    static const char* const aff[] = {"ia", "ii", "ib"};
    csv_header(&r->aff_csv, "t");
    for (int i = 0; i < m->nmuscle; i++)
      for (int f = 0; f < 3; f++) {
        snprintf(name, sizeof name, "%s.%s", m->muscle_name[i], aff[f]);
        csv_header(&r->aff_csv, name);
      }
    csv_end_row(&r->aff_csv);
  }
}

sinew_recorder* sinew_recorder_open(const sinew_data* d, const char* dir, int what, long nrows, sinew_error* e) {
  diag* err = (diag*)e;
  const limb_model* m = d->m;
  sinew_recorder* r = calloc(1, sizeof *r);
  size_t nm = (size_t)(m->nmuscle > 0 ? m->nmuscle : 1);
  if (r) {
    r->st = out_stage_new();
    r->dir = strdup(dir);
    r->exc = calloc(2 * nm, sizeof(double));
  }
  if (!r || !r->st || !r->dir || !r->exc) {
    diag_set(err, dir, 0, "out of memory");
    sinew_recorder_free(r);
    return NULL;
  }
  r->rate = r->exc + nm;
  r->what = what;
  if (out_stage_make_dirs(r->st, dir) != 0) {
    diag_set(err, dir, 0, "cannot create the output folder: %s", strerror(errno));
    sinew_recorder_free(r);
    return NULL;
  }
  int sto = what & SINEW_RECORD_STO;
  if (((what & SINEW_RECORD_KINEMATICS) &&
       (open_one(r, &r->kin_csv, "kinematics.csv", NULL, 0, err) ||
        (sto && open_one(r, &r->kin_sto, "kinematics.sto", "kinematics", nrows, err)))) ||
      ((what & SINEW_RECORD_MUSCLES) && (open_one(r, &r->mus_csv, "muscles.csv", NULL, 0, err) ||
                                         (sto && open_one(r, &r->mus_sto, "muscles.sto", "muscles", nrows, err)))) ||
      ((what & SINEW_RECORD_AFFERENTS) && open_one(r, &r->aff_csv, "afferents.csv", NULL, 0, err))) {
    sinew_recorder_free(r);
    return NULL;
  }
  headers(r, m);
  return r;
}

void sinew_recorder_row(sinew_recorder* r, const sinew_data* d) {
  const limb_model* m = d->m;
  double t = sim_time(d->s);
  const double *q = sim_q(d->s), *qd = sim_qd(d->s);
  csv_writer* kw[2] = {&r->kin_csv, &r->kin_sto};
  for (int k = 0; k < 2; k++) {
    if (!kw[k]->fp) continue;
    csv_value(kw[k], t);
    for (int j = 0; j < m->njoint; j++) {
      csv_value(kw[k], q[j]);
      csv_value(kw[k], qd[j]);
    }
    csv_end_row(kw[k]);
  }
  const vm_model* vm = m->vm;
  const vm_data* v = sim_muscles(d->s);
  const vm_afferents* a = sim_afferents(d->s);
  const limb_path* p = sim_path(d->s);
  csv_writer* mw[2] = {&r->mus_csv, &r->mus_sto};
  if (mw[0]->fp || mw[1]->fp) data_excitation_for_step(d, r->exc, r->rate);  // used from this row's time
  for (int k = 0; k < 2; k++) {
    if (!mw[k]->fp) continue;
    csv_value(mw[k], t);
    for (int i = 0; i < m->nmuscle; i++) {
      double l0 = vm->l0[i];
      double row[] = {r->exc[i],   p->lmt[i],        p->vmt[i],        v->lce[i],  v->vce[i],
                      v->ace[i],   v->lce[i] / l0,   v->vce[i] / l0,   v->force[i], v->force[i] / vm->f0[i],
                      v->u_eff[i], d->activation[i], a->power[i],      a->energy[i]};
      for (size_t f = 0; f < sizeof row / sizeof row[0]; f++) csv_value(mw[k], row[f]);
      for (int g = vm->group_adr[i]; g < vm->group_adr[i] + vm->group_num[i]; g++) {
        double w = 0, af = 0;  // PCSA-weighted mean Af over the type's units
        for (int u = vm->group_unit_adr[g]; u < vm->group_unit_adr[g] + vm->group_unit_num[g]; u++) {
          w += vm->unit_pcsa[u];
          af += vm->unit_pcsa[u] * v->af[u];
        }
        csv_value(mw[k], af / w);
      }
    }
    csv_end_row(mw[k]);
  }
  if (r->aff_csv.fp) {
    csv_value(&r->aff_csv, t);
    for (int i = 0; i < m->nmuscle; i++) {
      csv_value(&r->aff_csv, a->ia[i]);
      csv_value(&r->aff_csv, a->ii[i]);
      csv_value(&r->aff_csv, a->ib[i]);
    }
    csv_end_row(&r->aff_csv);
  }
}

FILE* sinew_recorder_extra(sinew_recorder* r, const char* name, sinew_error* e) {
  char* p = path_join(r->dir, name);
  if (!p) {
    diag_set((diag*)e, r->dir, 0, "out of memory");
    return NULL;
  }
  FILE* fp = out_stage_file(r->st, p, (diag*)e);
  free(p);
  return fp;
}

// the staged files of a run that also films: frames and the movie join the same commit
out_stage* recorder_stage(sinew_recorder* r) { return r->st; }

static int close_all(sinew_recorder* r, diag* err) {
  csv_writer* w[] = {&r->kin_csv, &r->kin_sto, &r->mus_csv, &r->mus_sto, &r->aff_csv};
  int rc = 0;
  for (size_t k = 0; k < sizeof w / sizeof w[0]; k++)
    if (csv_writer_close(w[k], err)) rc = -1;
  return rc;
}

int sinew_recorder_commit(sinew_recorder* r, sinew_error* e) {
  diag* err = (diag*)e;
  if (close_all(r, err)) {
    out_stage_abort(r->st);
    return -1;
  }
  return out_stage_commit(r->st, err);
}

void sinew_recorder_free(sinew_recorder* r) {
  if (!r) return;
  diag ignore;
  close_all(r, &ignore);
  out_stage_free(r->st);
  free(r->dir);
  free(r->exc);
  free(r);
}
