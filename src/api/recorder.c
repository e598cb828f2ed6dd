// recorder.c - the tables of a run (kinematics, muscles, afferents; CSV and OpenSim .sto, or
// one HDF5 file run.h5), of all their columns or of those chosen,
// staged together so that they appear complete or not at all. Written against <sinew/sinew.h>
// alone for the model and the data; the files through the output layer's writers (src/out:
// csv.h, h5_write.h, stage.h), which sit below the api layer.
#include <errno.h>
#include <fnmatch.h>
#include <stdlib.h>
#include <string.h>

#include "sinew/sinew.h"
#include "csv.h"
#include "experiments.h"
#include "h5_write.h"
#include "recorder_stage.h"
#include "stage.h"

// one table of the run (kinematics, muscles or afferents): its columns after t, which of them
// are written (--outputs), and the row of the instant being recorded
typedef struct {
  const char* name;             // "kinematics": the file's stem and the HDF5 group
  int ncol, nkeep;
  char** col;                   // column names                                (ncol)
  const char** unit;            // their units                                 (ncol)
  unsigned char* keep;          //                                             (ncol)
  double* row;                  // t, then every column                        (1 + ncol)
  int h5;                       // its group in run.h5, -1 when none
} rec_table;

struct sinew_recorder {
  out_stage* st;
  char* dir;
  int what;
  csv_writer kin_csv, kin_sto, mus_csv, mus_sto, aff_csv, con_csv, ctl_csv;
  rec_table tab[5];             // kinematics, muscles, afferents, contacts, controller
  h5_out* h5;                   // DIR/run.h5 (SINEW_RECORD_H5), or NULL
  double *exc, *rate;           // the excitation the next step will use, per muscle
  double *l0, *f0;              // each muscle's L0 [m] and F0 [N], for the normalised columns
  double* af;                   // Af per fibre group (sinew_fibre_activation)      (ngroup)
  int* group_adr;               // each muscle's first group in af                  (nmuscle)
  unsigned char* body_on;       // 1 for a body with ground contacts                 (nbody)
  int njoint, nmuscle, ncontact, nbody, ngroup, dims;
  unsigned long long model;     // the model's hash: rows only of its data (same layout)
  long nrows, rows;             // the rows the .sto headers announce, and those written
  int bad;                      // a row refused (another model's data): commit fails
};

enum { TAB_KIN, TAB_MUS, TAB_AFF, TAB_CON, TAB_CTL, NTAB };
static const int table_flag[NTAB] = {SINEW_RECORD_KINEMATICS, SINEW_RECORD_MUSCLES, SINEW_RECORD_AFFERENTS,
                                     SINEW_RECORD_CONTACTS, SINEW_RECORD_CONTROLLER};

// muscles.csv's columns per muscle, in order: outputs (named and in units as sinew.h's table
// gives them), the excitation the step from the row's instant uses (the input's column), and
// three normalised by L0 or F0, then the af_<type> of each fibre group
enum { COL_OUT, COL_IN, COL_NORM };
static const struct {
  int src, which;               // COL_OUT, COL_IN: the output or input; COL_NORM: the one normalised
  const char *column, *unit;    // COL_NORM's own
} muscle_cols[] = {
    {COL_IN, SINEW_EXCITATION, NULL, NULL},  {COL_OUT, SINEW_LMT, NULL, NULL},
    {COL_OUT, SINEW_VMT, NULL, NULL},        {COL_OUT, SINEW_LCE, NULL, NULL},
    {COL_OUT, SINEW_VCE, NULL, NULL},        {COL_OUT, SINEW_ACE, NULL, NULL},
    {COL_NORM, SINEW_LCE, "lce_norm", "1"},  {COL_NORM, SINEW_VCE, "vce_norm", "1/s"},
    {COL_OUT, SINEW_FORCE, NULL, NULL},      {COL_NORM, SINEW_FORCE, "force_norm", "1"},
    {COL_OUT, SINEW_U_EFF, NULL, NULL},      {COL_OUT, SINEW_ACTIVATION, NULL, NULL},
    {COL_OUT, SINEW_POWER, NULL, NULL},      {COL_OUT, SINEW_ENERGY, NULL, NULL},
};
#define NFIELD ((int)(sizeof muscle_cols / sizeof muscle_cols[0]))

static const char* out_column(sinew_output w) {
  const char* c = "";
  sinew_output_info(w, NULL, &c, NULL, NULL, NULL, NULL);
  return c;
}

static const char* muscle_column(int f) {
  const char* c = muscle_cols[f].column;
  if (muscle_cols[f].src == COL_IN) sinew_input_info(muscle_cols[f].which, NULL, &c, NULL, NULL, NULL, NULL);
  else if (muscle_cols[f].src == COL_OUT) c = out_column(muscle_cols[f].which);
  return c;
}

static const char* muscle_unit(int f) {
  return muscle_cols[f].src == COL_IN    ? sinew_input_unit(muscle_cols[f].which)
         : muscle_cols[f].src == COL_OUT ? sinew_output_unit(muscle_cols[f].which)
                                         : muscle_cols[f].unit;
}

// item k of a table's comma list of columns ("fx,fy,fz": one per axis) into buf
static const char* column_part(const char* list, int k, char* buf, size_t n) {
  for (; k > 0 && list; k--) {
    list = strchr(list, ',');
    if (list) list++;
  }
  size_t len = list ? strcspn(list, ",") : 0;
  if (len >= n) len = n - 1;
  memcpy(buf, list ? list : "", len);
  buf[len] = '\0';
  return buf;
}

static void table_free(rec_table* t) {
  for (int c = 0; c < t->ncol && t->col; c++) free(t->col[c]);
  free(t->col);
  free(t->unit);
  free(t->keep);
  free(t->row);
  memset(t, 0, sizeof *t);
}

static int table_add(rec_table* t, int c, const char* a, const char* b, const char* unit) {
  size_t n = strlen(a) + strlen(b) + 2;
  t->col[c] = malloc(n);
  if (!t->col[c]) return -1;
  snprintf(t->col[c], n, "%s.%s", a, b);
  t->unit[c] = unit;
  return 0;
}

// the model's counts and the per-muscle and per-body values the rows need; 0 or -1 (memory)
static int model_take(sinew_recorder* r, const sinew_model* m) {
  r->njoint = sinew_model_count(m, SINEW_JOINT);
  r->nmuscle = sinew_model_count(m, SINEW_MUSCLE);
  r->ncontact = sinew_model_count(m, SINEW_CONTACT);
  r->nbody = sinew_model_count(m, SINEW_BODY);
  // contacts.csv's planar limbs: the walking axis and the vertical
  r->dims = sinew_model_planar(m) ? 2 : 3;
  size_t nm = (size_t)(r->nmuscle > 0 ? r->nmuscle : 1);
  r->exc = calloc(4 * nm, sizeof(double));
  r->group_adr = calloc(nm, sizeof *r->group_adr);
  r->body_on = calloc((size_t)r->nbody + 1, 1);
  if (!r->exc || !r->group_adr || !r->body_on) return -1;
  r->rate = r->exc + nm;
  r->l0 = r->rate + nm;
  r->f0 = r->l0 + nm;
  for (int i = 0; i < r->nmuscle; i++) {
    sinew_muscle_params p;
    sinew_muscle_get_params(m, i, &p);
    r->l0[i] = p.l0;
    r->f0[i] = p.f0;
    r->group_adr[i] = r->ngroup;
    r->ngroup += sinew_muscle_fibre_count(m, i);
  }
  r->af = calloc((size_t)r->ngroup + 1, sizeof(double));
  if (!r->af) return -1;
  for (int k = 0; k < r->ncontact; k++) r->body_on[sinew_contact_body(m, k)] = 1;
  return 0;
}

// every column of the tables, in the CSV files' order (the controller's only for a data with one)
static int tables_make(sinew_recorder* r, const sinew_model* m, int controller) {
  // contacts.csv: per contact fx fy [fz] depth on, then per body with contacts grf_x grf_y
  // [grf_z] cop_x [cop_z] (planar limbs: the walking axis and the vertical)
  const int dims = r->dims;
  int ncon = r->ncontact * (dims + 2);
  for (int b = 0; b < r->nbody; b++)
    if (r->body_on[b]) ncon += dims + dims - 1;
  int n[NTAB] = {2 * r->njoint, NFIELD * r->nmuscle + r->ngroup, 3 * r->nmuscle, ncon, controller ? 2 : 0};
  static const char* const names[NTAB] = {"kinematics", "muscles", "afferents", "contacts", "controller"};
  for (int k = 0; k < NTAB; k++) {
    rec_table* t = &r->tab[k];
    t->name = names[k];
    t->h5 = -1;
    t->col = calloc((size_t)n[k] + 1, sizeof *t->col);
    t->unit = calloc((size_t)n[k] + 1, sizeof *t->unit);
    t->keep = malloc((size_t)n[k] + 1);
    t->row = calloc((size_t)n[k] + 1, sizeof *t->row);
    if (!t->col || !t->unit || !t->keep || !t->row) return -1;
    t->ncol = n[k];
    t->nkeep = n[k];
    memset(t->keep, 1, (size_t)n[k] + 1);
  }
  int c = 0;
  for (int j = 0; j < r->njoint; j++) {
    const int slide = sinew_joint_is_slide(m, j) == 1;  // a slide's q is metres
    const char* name = sinew_model_name(m, SINEW_JOINT, j);
    if (table_add(&r->tab[TAB_KIN], c++, name, out_column(SINEW_Q), slide ? "m" : sinew_output_unit(SINEW_Q)) ||
        table_add(&r->tab[TAB_KIN], c++, name, out_column(SINEW_QD), slide ? "m/s" : sinew_output_unit(SINEW_QD)))
      return -1;
  }
  c = 0;
  char af[128];
  for (int i = 0; i < r->nmuscle; i++) {
    const char* name = sinew_model_name(m, SINEW_MUSCLE, i);
    for (int f = 0; f < NFIELD; f++)
      if (table_add(&r->tab[TAB_MUS], c++, name, muscle_column(f), muscle_unit(f))) return -1;
    for (int g = 0; g < sinew_muscle_fibre_count(m, i); g++) {
      const char* type = NULL;
      sinew_muscle_fibre(m, i, g, &type, NULL);
      snprintf(af, sizeof af, "af_%s", type);
      if (table_add(&r->tab[TAB_MUS], c++, name, af, "1")) return -1;
    }
  }
  c = 0;
  for (int i = 0; i < r->nmuscle; i++)
    for (int f = 0; f < 3; f++)
      if (table_add(&r->tab[TAB_AFF], c++, sinew_model_name(m, SINEW_MUSCLE, i), out_column(SINEW_IA + f),
                    sinew_output_unit(SINEW_IA + f)))
        return -1;
  c = 0;
  char part[32];
  for (int k = 0; k < r->ncontact; k++) {
    const char* name = sinew_model_name(m, SINEW_CONTACT, k);
    for (int i = 0; i < dims; i++)
      if (table_add(&r->tab[TAB_CON], c++, name, column_part(out_column(SINEW_CONTACT_FORCE), i, part, sizeof part),
                    sinew_output_unit(SINEW_CONTACT_FORCE)))
        return -1;
    if (table_add(&r->tab[TAB_CON], c++, name, out_column(SINEW_CONTACT_DEPTH),
                  sinew_output_unit(SINEW_CONTACT_DEPTH)) ||
        table_add(&r->tab[TAB_CON], c++, name, out_column(SINEW_CONTACT_ON), sinew_output_unit(SINEW_CONTACT_ON)))
      return -1;
  }
  for (int b = 0; b < r->nbody; b++) {
    if (!r->body_on[b]) continue;
    const char* name = sinew_model_name(m, SINEW_BODY, b);
    for (int i = 0; i < dims; i++)
      if (table_add(&r->tab[TAB_CON], c++, name, column_part(out_column(SINEW_GRF), i, part, sizeof part),
                    sinew_output_unit(SINEW_GRF)))
        return -1;
    // the centre of pressure lies on the ground: its position along the ground's axes
    for (int i = 0; i < 3; i++)
      if (i != 1 && (i == 0 || dims == 3) &&
          table_add(&r->tab[TAB_CON], c++, name, column_part(out_column(SINEW_COP), i, part, sizeof part),
                    sinew_output_unit(SINEW_COP)))
        return -1;
  }
  if (controller) {  // controller.csv: the phase (its index) and the time in it
    rec_table* t = &r->tab[TAB_CTL];
    t->col[0] = strdup("phase");
    t->col[1] = strdup("phase_time");
    t->unit[0] = "1";
    t->unit[1] = "s";
    if (!t->col[0] || !t->col[1]) return -1;
  }
  return 0;
}

// the field of a column: what follows the name of its joint or muscle
static const char* column_field(const char* col) {
  const char* dot = strrchr(col, '.');
  return dot ? dot + 1 : col;
}

// --outputs: a comma-separated list of fields ("q", "force", "ia": that column of every joint
// or muscle), column names ("r_elbow_flex.q") or patterns with '*' ("BIClong.*"). Every item
// must match a column of a recorded table; t is always written. 0, or -1 with err naming it.
static int tables_select(sinew_recorder* r, const char* outputs, diag* err) {
  for (int k = 0; k < NTAB; k++) memset(r->tab[k].keep, 0, (size_t)r->tab[k].ncol + 1);
  int tabs[NTAB];
  for (int k = 0; k < NTAB; k++) tabs[k] = r->what & table_flag[k];
  const char* p = outputs;
  char item[256];
  for (;;) {
    const char* e = strchr(p, ',');
    size_t n = e ? (size_t)(e - p) : strlen(p);
    while (n > 0 && (*p == ' ')) p++, n--;
    while (n > 0 && p[n - 1] == ' ') n--;
    if (n == 0 || n >= sizeof item)
      return diag_set(err, "--outputs", 0, n ? "'%.40s...' is too long" : "an empty name in '%s'", n ? p : outputs);
    memcpy(item, p, n);
    item[n] = '\0';
    int bare = !strchr(item, '.') && !strchr(item, '*'), hits = 0;
    for (int k = 0; k < NTAB; k++) {
      if (!tabs[k]) continue;
      rec_table* t = &r->tab[k];
      for (int c = 0; c < t->ncol; c++) {
        int hit = bare ? !strcmp(column_field(t->col[c]), item) : !fnmatch(item, t->col[c], 0);
        if (hit) {
          t->keep[c] = 1;
          hits++;
        }
      }
    }
    if (!strcmp(item, "t")) hits = 1;
    if (!hits)
      return diag_set(err, "--outputs", 0,
                      bare ? "unknown output '%s' (a field such as q, qd, force, lce, ia, ib, a column such as "
                             "<muscle>.force, or a pattern such as <muscle>.*)"
                           : "'%s' matches no column of the recorded tables",
                      item);
    if (!e) break;
    p = e + 1;
  }
  for (int k = 0; k < NTAB; k++) {
    rec_table* t = &r->tab[k];
    t->nkeep = 0;
    for (int c = 0; c < t->ncol; c++) t->nkeep += t->keep[c];
  }
  return 0;
}

// a table none of whose columns was chosen is not written
static int table_on(const sinew_recorder* r, int k, int flag) {
  // a limb without contacts has no contacts table, a data without a controller no controller table
  if ((k == TAB_CON || k == TAB_CTL) && r->tab[k].ncol == 0) return 0;
  return (r->what & flag) && (r->tab[k].nkeep > 0 || r->tab[k].ncol == 0);
}

static int open_one(sinew_recorder* r, csv_writer* w, const char* name, const char* sto_name, long nrows, diag* err) {
  char* p = path_join(r->dir, name);
  if (!p) return diag_set(err, r->dir, 0, "out of memory");
  int rc = sto_name ? csv_writer_open_sto(w, r->st, p, sto_name, nrows, err) : csv_writer_open(w, r->st, p, err);
  free(p);
  return rc;
}

static void headers(sinew_recorder* r) {
  csv_writer* w[NTAB][2] = {{&r->kin_csv, &r->kin_sto}, {&r->mus_csv, &r->mus_sto}, {&r->aff_csv, NULL},
                            {&r->con_csv, NULL}, {&r->ctl_csv, NULL}};
  for (int t = 0; t < NTAB; t++)
    for (int k = 0; k < 2; k++) {
      if (!w[t][k] || !w[t][k]->fp) continue;
      csv_header(w[t][k], k ? "time" : "t");
      for (int c = 0; c < r->tab[t].ncol; c++)
        if (r->tab[t].keep[c]) csv_header(w[t][k], r->tab[t].col[c]);
      csv_end_row(w[t][k]);
    }
}

// run.h5's groups: t and the kept columns of each table written
static int h5_groups(sinew_recorder* r, diag* err) {
  for (int k = 0; k < NTAB; k++) {
    rec_table* t = &r->tab[k];
    if (!table_on(r, k, table_flag[k])) continue;
    const char** names = malloc(sizeof *names * ((size_t)t->nkeep + 1));
    const char** units = malloc(sizeof *units * ((size_t)t->nkeep + 1));
    int rc = -1;
    if (names && units) {
      names[0] = "t";
      units[0] = "s";
      int n = 1;
      for (int c = 0; c < t->ncol; c++)
        if (t->keep[c]) {
          names[n] = t->col[c];
          units[n++] = t->unit[c];
        }
      t->h5 = h5_out_group(r->h5, t->name, n, names, units, err);
      rc = t->h5 < 0 ? -1 : 0;
    } else {
      diag_set(err, r->dir, 0, "out of memory");
    }
    free(names);
    free(units);
    if (rc) return -1;
  }
  return 0;
}

sinew_recorder* sinew_recorder_open(const sinew_data* d, const char* dir, int what, long nrows, sinew_error* e) {
  return sinew_recorder_open_outputs(d, dir, what, nrows, NULL, e);
}

sinew_recorder* sinew_recorder_open_outputs(const sinew_data* d, const char* dir, int what, long nrows,
                                            const char* outputs, sinew_error* e) {
  diag* err = (diag*)e;
  if (!d || !dir) return diag_set(err, dir ? dir : "", 0, "no %s given (NULL)", d ? "folder" : "data"), NULL;
  // the .sto headers announce the rows before any is written: a count is needed
  if ((what & SINEW_RECORD_STO) && nrows < 1)
    return diag_set(err, dir, 0, ".sto files need the number of rows they will hold (nrows %ld)", nrows), NULL;
  const sinew_model* m = sinew_data_model(d);
  const int nphase = sinew_controller_phase_count(d);
  sinew_recorder* r = calloc(1, sizeof *r);
  if (r) {
    r->st = out_stage_new();
    r->dir = strdup(dir);
    r->what = what;
  }
  if (!r || !r->st || !r->dir || model_take(r, m) || tables_make(r, m, nphase > 0)) {
    diag_set(err, dir, 0, "out of memory");
    sinew_recorder_free(r);
    return NULL;
  }
  // the choice is checked before anything is made: a bad name leaves no folder behind
  if (outputs && tables_select(r, outputs, err)) {
    sinew_recorder_free(r);
    return NULL;
  }
  r->model = sinew_model_hash(m);
  r->nrows = nrows;
  if (out_stage_make_dirs(r->st, dir) != 0) {
    diag_set(err, dir, 0, "cannot create the output folder: %s", strerror(errno));
    sinew_recorder_free(r);
    return NULL;
  }
  int sto = what & SINEW_RECORD_STO, csv = !(what & SINEW_RECORD_H5);
  int kin = table_on(r, TAB_KIN, SINEW_RECORD_KINEMATICS), mus = table_on(r, TAB_MUS, SINEW_RECORD_MUSCLES),
      aff = table_on(r, TAB_AFF, SINEW_RECORD_AFFERENTS), con = table_on(r, TAB_CON, SINEW_RECORD_CONTACTS),
      ctl = table_on(r, TAB_CTL, SINEW_RECORD_CONTROLLER);
  if ((kin && ((csv && open_one(r, &r->kin_csv, "kinematics.csv", NULL, 0, err)) ||
               (sto && open_one(r, &r->kin_sto, "kinematics.sto", "kinematics", nrows, err)))) ||
      (mus && ((csv && open_one(r, &r->mus_csv, "muscles.csv", NULL, 0, err)) ||
               (sto && open_one(r, &r->mus_sto, "muscles.sto", "muscles", nrows, err)))) ||
      (aff && csv && open_one(r, &r->aff_csv, "afferents.csv", NULL, 0, err)) ||
      (con && csv && open_one(r, &r->con_csv, "contacts.csv", NULL, 0, err)) ||
      (ctl && csv && open_one(r, &r->ctl_csv, "controller.csv", NULL, 0, err))) {
    sinew_recorder_free(r);
    return NULL;
  }
  if (!csv) {
    char* p = path_join(dir, "run.h5");
    // gzip level 1 after a byte shuffle: the shuffle gives most of the gain on doubles, and
    // higher levels cost several times the time for a few per cent more
    r->h5 = p ? h5_out_open(r->st, p, (what & SINEW_RECORD_COMPRESS) ? 1 : 0, nrows, err) : NULL;
    if (!p) diag_set(err, dir, 0, "out of memory");
    free(p);
    if (!r->h5 || h5_groups(r, err)) {
      sinew_recorder_free(r);
      return NULL;
    }
    h5_out_attr(r->h5, "sinew_version", sinew_version());
    h5_out_attr(r->h5, "limb", sinew_model_file(m));
    h5_out_attr(r->h5, "outputs", outputs ? outputs : "");
    if (ctl) {  // the controller group's phase indices, named
      size_t len = 1;
      for (int k = 0; k < nphase; k++) len += strlen(sinew_controller_phase_name(d, k)) + 1;
      char* names = malloc(len);
      if (names) {
        names[0] = '\0';
        for (int k = 0; k < nphase; k++) {
          if (k) strcat(names, ",");
          strcat(names, sinew_controller_phase_name(d, k));
        }
        h5_out_attr(r->h5, "controller_phases", names);
      }
      free(names);
    }
  }
  headers(r);
  return r;
}

int sinew_recorder_attr(sinew_recorder* r, const char* key, const char* value, sinew_error* e) {
  if (!r || !key) return diag_set((diag*)e, "", 0, "no %s given (NULL)", r ? "key" : "recorder");
  if (r->h5) h5_out_attr(r->h5, key, value ? value : "");
  return 0;
}

int sinew_recorder_attr_num(sinew_recorder* r, const char* key, double value, sinew_error* e) {
  if (!r || !key) return diag_set((diag*)e, "", 0, "no %s given (NULL)", r ? "key" : "recorder");
  if (r->h5) h5_out_attr_num(r->h5, key, value);
  return 0;
}

// where table k's row is gathered: straight into its block of run.h5 when every column goes
// there (the row is not copied: for the cat's 60 s, 290 MB), else the table's own row
static double* row_of(sinew_recorder* r, int k) {
  rec_table* t = &r->tab[k];
  double* p = t->h5 >= 0 && t->nkeep == t->ncol ? h5_out_row_begin(r->h5, t->h5) : NULL;
  return p ? p : t->row;
}

// t and the kept values of table k's row (row_of) to its files
static void table_write(sinew_recorder* r, int k, const double* row, csv_writer* a, csv_writer* b) {
  rec_table* t = &r->tab[k];
  int csv = a && a->fp, sto = b && b->fp;
  csv_writer* first = csv ? a : sto ? b : NULL;
  if (first) {
    csv_value(first, row[0]);
    for (int c = 0; c < t->ncol; c++)
      if (t->keep[c]) csv_value(first, row[1 + c]);
  }
  // the .sto row is the CSV row's text with tabs: each value formatted once
  if (csv && sto) csv_copy_row(b, a);
  if (sto) csv_end_row(b);
  if (csv) csv_end_row(a);
  if (t->h5 < 0) return;
  if (row != t->row) {  // gathered in the block itself
    h5_out_row_done(r->h5, t->h5);
    return;
  }
  double* out = h5_out_row_begin(r->h5, t->h5);  // t, then the kept columns
  if (!out) return;
  int n = 1;
  out[0] = row[0];
  for (int c = 0; c < t->ncol; c++)
    if (t->keep[c]) out[n++] = row[1 + c];
  h5_out_row_done(r->h5, t->h5);
}

static int table_live(const sinew_recorder* r, int k, const csv_writer* a, const csv_writer* b) {
  return (a && a->fp) || (b && b->fp) || r->tab[k].h5 >= 0;
}

void sinew_recorder_row(sinew_recorder* r, const sinew_data* d) {
  if (!r) return;
  if (!d || sinew_model_hash(sinew_data_model(d)) != r->model) {  // another model's arrays have other lengths
    r->bad = 1;
    return;
  }
  r->rows++;
  double t = sinew_time(d);
  if (table_live(r, TAB_KIN, &r->kin_csv, &r->kin_sto)) {
    const double *q = sinew_outputs(d, SINEW_Q), *qd = sinew_outputs(d, SINEW_QD);
    double* row = row_of(r, TAB_KIN);
    row[0] = t;
    for (int j = 0; j < r->njoint; j++) {
      row[1 + 2 * j] = q[j];
      row[2 + 2 * j] = qd[j];
    }
    table_write(r, TAB_KIN, row, &r->kin_csv, &r->kin_sto);
  }
  if (table_live(r, TAB_MUS, &r->mus_csv, &r->mus_sto)) {
    sinew_excitation_for_step(d, r->exc, r->rate);  // used from this row's time
    sinew_fibre_activation(d, r->af);
    const double *lmt = sinew_outputs(d, SINEW_LMT), *vmt = sinew_outputs(d, SINEW_VMT),
                 *lce = sinew_outputs(d, SINEW_LCE), *vce = sinew_outputs(d, SINEW_VCE),
                 *ace = sinew_outputs(d, SINEW_ACE), *force = sinew_outputs(d, SINEW_FORCE),
                 *u_eff = sinew_outputs(d, SINEW_U_EFF), *act = sinew_outputs(d, SINEW_ACTIVATION),
                 *power = sinew_outputs(d, SINEW_POWER), *energy = sinew_outputs(d, SINEW_ENERGY);
    double* row = row_of(r, TAB_MUS);
    int c = 0;
    row[c++] = t;
    for (int i = 0; i < r->nmuscle; i++) {
      double l0 = r->l0[i];
      double f[] = {r->exc[i],  lmt[i],          vmt[i],          lce[i],   vce[i],
                    ace[i],     lce[i] / l0,     vce[i] / l0,     force[i], force[i] / r->f0[i],
                    u_eff[i],   act[i],          power[i],        energy[i]};
      for (int k = 0; k < NFIELD; k++) row[c++] = f[k];
      int g1 = i + 1 < r->nmuscle ? r->group_adr[i + 1] : r->ngroup;
      for (int g = r->group_adr[i]; g < g1; g++) row[c++] = r->af[g];
    }
    table_write(r, TAB_MUS, row, &r->mus_csv, &r->mus_sto);
  }
  if (table_live(r, TAB_AFF, &r->aff_csv, NULL)) {
    const double *ia = sinew_outputs(d, SINEW_IA), *ii = sinew_outputs(d, SINEW_II), *ib = sinew_outputs(d, SINEW_IB);
    double* row = row_of(r, TAB_AFF);
    row[0] = t;
    for (int i = 0; i < r->nmuscle; i++) {
      row[1 + 3 * i] = ia[i];
      row[2 + 3 * i] = ii[i];
      row[3 + 3 * i] = ib[i];
    }
    table_write(r, TAB_AFF, row, &r->aff_csv, NULL);
  }
  if (table_live(r, TAB_CON, &r->con_csv, NULL)) {
    const double *force = sinew_outputs(d, SINEW_CONTACT_FORCE), *depth = sinew_outputs(d, SINEW_CONTACT_DEPTH),
                 *on = sinew_outputs(d, SINEW_CONTACT_ON), *grf = sinew_outputs(d, SINEW_GRF),
                 *cop = sinew_outputs(d, SINEW_COP);
    const int dims = r->dims;
    double* row = row_of(r, TAB_CON);
    int c = 0;
    row[c++] = t;
    for (int k = 0; k < r->ncontact; k++) {
      for (int i = 0; i < dims; i++) row[c++] = force[3 * k + i];
      row[c++] = depth[k];
      row[c++] = on[k];
    }
    for (int b = 0; b < r->nbody; b++) {
      if (!r->body_on[b]) continue;
      for (int i = 0; i < dims; i++) row[c++] = grf[3 * b + i];
      row[c++] = cop[3 * b];
      if (dims == 3) row[c++] = cop[3 * b + 2];
    }
    table_write(r, TAB_CON, row, &r->con_csv, NULL);
  }
  if (table_live(r, TAB_CTL, &r->ctl_csv, NULL)) {
    double* row = row_of(r, TAB_CTL);
    row[0] = t;
    row[1] = sinew_controller_now(d, &row[2]);
    table_write(r, TAB_CTL, row, &r->ctl_csv, NULL);
  }
}

FILE* sinew_recorder_extra(sinew_recorder* r, const char* name, sinew_error* e) {
  if (!r || !name) return diag_set((diag*)e, "", 0, "no %s given (NULL)", r ? "file name" : "recorder"), NULL;
  // a file of the recorder's folder, not of another
  if (!name[0] || strchr(name, '/') || !strcmp(name, ".") || !strcmp(name, ".."))
    return diag_set((diag*)e, r->dir, 0, "'%s' is not a file name in the recorder's folder (no '/', '.' or '..')", name),
           NULL;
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
const char* recorder_dir(const sinew_recorder* r) { return r->dir; }

static int close_all(sinew_recorder* r, diag* err) {
  csv_writer* w[] = {&r->kin_csv, &r->kin_sto, &r->mus_csv, &r->mus_sto, &r->aff_csv, &r->con_csv, &r->ctl_csv};
  int rc = 0;
  for (size_t k = 0; k < sizeof w / sizeof w[0]; k++)
    if (csv_writer_close(w[k], err)) rc = -1;
  if (r->h5 && h5_out_close(r->h5, err)) rc = -1;
  r->h5 = NULL;
  return rc;
}

int sinew_recorder_commit(sinew_recorder* r, sinew_error* e) {
  diag* err = (diag*)e;
  if (!r) return diag_set(err, "", 0, "no recorder given (NULL)");
  int sto_off = (r->what & SINEW_RECORD_STO) && r->rows != r->nrows;
  if (r->bad || sto_off) {
    diag ignore;
    close_all(r, &ignore);
    out_stage_abort(r->st);
    if (r->bad) return diag_set(err, r->dir, 0, "a row was given no data or the data of another model: nothing written");
    return diag_set(err, r->dir, 0, "the .sto headers announce %ld rows, %ld were written: nothing written", r->nrows,
                    r->rows);
  }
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
  h5_out_free(r->h5);
  for (int k = 0; k < NTAB; k++) table_free(&r->tab[k]);
  free(r->dir);
  free(r->exc);
  free(r->af);
  free(r->group_adr);
  free(r->body_on);
  free(r);
}
