// phase_ctl.c - reading a locomotor controller file (libxml2) and its per-step rules.
#include "sinew/units.h"
#include "phase_ctl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xml_util.h"

#define PC_DEG SINEW_DEG

void phase_ctl_free(phase_ctl* c) {
  free(c->name);
  free(c->drive_first);
  free(c->drive_n);
  free(c->rule_first);
  free(c->rule_n);
  free(c->drive);
  free(c->t);
  free(c->u);
  free(c->rule);
  free(c->cond);
  free(c->item);
  free(c->driven);
  free(c->loop_phase);
  reflex_free(&c->rx);
  memset(c, 0, sizeof *c);
}

// growing arrays while the file is read (load time only)
static int grow(void* arrp, int n, size_t size) {
  void** arr = arrp;
  if (n % 16) return 0;
  void* p = realloc(*arr, size * (size_t)(n + 16));
  if (!p) return -1;
  *arr = p;
  return 0;
}

// the attribute's whitespace-separated words into out (at most PC_LIST_MAX): their count, or -1
static int words(const xmlNode* e, const char* attr, char out[][LIMB_NAME_MAX], const char* path, diag* err) {
  xmlChar* v = xmlGetProp(e, (const xmlChar*)attr);
  if (!v) return diag_set(err, path, xml_line(e), "<%s> field '%s' is missing", (const char*)e->name, attr);
  int n = 0, rc = 0;
  const char* s = (const char*)v;
  while (*s && !rc) {
    while (*s == ' ' || *s == '\t' || *s == '\n' || *s == ',') s++;
    if (!*s) break;
    size_t len = strcspn(s, " \t\n,");
    int printable = 1;
    for (size_t q = 0; q < len; q++) printable &= (unsigned char)s[q] >= 0x20 && (unsigned char)s[q] < 0x7f;
    if (!printable) rc = diag_set(err, path, xml_line(e), "<%s> field '%s': an item holds a control or non-ASCII character",
                                  (const char*)e->name, attr);
    else if (n == PC_LIST_MAX) rc = diag_set(err, path, xml_line(e), "<%s> field '%s': more than %d items", (const char*)e->name, attr, PC_LIST_MAX);
    else if (len >= LIMB_NAME_MAX) rc = diag_set(err, path, xml_line(e), "<%s> field '%s': '%.*s' is too long", (const char*)e->name, attr, (int)len, s);
    else {
      memcpy(out[n], s, len);
      out[n++][len] = '\0';
    }
    s += len;
  }
  xmlFree(v);
  if (!rc && n == 0) rc = diag_set(err, path, xml_line(e), "<%s> field '%s' is empty", (const char*)e->name, attr);
  return rc ? -1 : n;
}

// a list of numbers: their count, or -1
static int numbers(const xmlNode* e, const char* attr, double* out, const char* path, diag* err) {
  char w[PC_LIST_MAX][LIMB_NAME_MAX];
  int n = words(e, attr, w, path, err);
  for (int k = 0; k < n; k++) {
    char* end;
    out[k] = strtod(w[k], &end);
    if (*end || end == w[k] || !isfinite(out[k]))
      return diag_set(err, path, xml_line(e), "<%s> field '%s': '%s' is not a finite number", (const char*)e->name, attr, w[k]);
  }
  return n;
}

typedef struct {
  phase_ctl* c;
  const limb_model* m;
  const char* path;
  diag* err;
  reflex_spec* spec;            // the loops read so far
  int nspec;
} reader;

static int add_item(reader* r, int v) {
  phase_ctl* c = r->c;
  if (grow(&c->item, c->nitem, sizeof *c->item)) return diag_set(r->err, r->path, 0, "out of memory");
  c->item[c->nitem++] = v;
  return 0;
}

static int add_spec(reader* r, reflex_spec s, int phase) {
  phase_ctl* c = r->c;
  if (grow(&r->spec, r->nspec, sizeof *r->spec) || grow(&c->loop_phase, r->nspec, sizeof *c->loop_phase))
    return diag_set(r->err, r->path, 0, "out of memory");
  c->loop_phase[r->nspec] = phase;
  r->spec[r->nspec++] = s;
  return 0;
}

static int muscle_list(reader* r, const xmlNode* e, int* idx) {
  char w[PC_LIST_MAX][LIMB_NAME_MAX];
  int n = words(e, "muscles", w, r->path, r->err);
  for (int k = 0; k < n; k++) {
    idx[k] = limb_muscle(r->m, w[k]);
    if (idx[k] < 0)
      return diag_set(r->err, r->path, xml_line(e), "<%s> field 'muscles': %s has no muscle '%s'", (const char*)e->name,
                      r->m->file, w[k]);
  }
  return n;
}

// <drive muscles level> or <drive muscles t u>
static int read_drive(reader* r, const xmlNode* e, int phase) {
  static const char* const allowed[] = {"muscles", "level", "t", "u", NULL};
  phase_ctl* c = r->c;
  if (xml_check_attrs(e, allowed, r->path, r->err)) return -1;
  int mus[PC_LIST_MAX];
  int nm = muscle_list(r, e, mus);
  if (nm < 0) return -1;
  double t[PC_LIST_MAX], u[PC_LIST_MAX];
  int np;
  int has_level = xmlHasProp(e, (const xmlChar*)"level") != NULL;
  int has_t = xmlHasProp(e, (const xmlChar*)"t") != NULL, has_u = xmlHasProp(e, (const xmlChar*)"u") != NULL;
  if (has_level == (has_t || has_u))
    return diag_set(r->err, r->path, xml_line(e), "<drive> takes either 'level' or both 't' and 'u'");
  if (has_level) {
    if (xml_double(e, "level", 1, &u[0], r->path, r->err) < 0) return -1;
    t[0] = 0.0;
    np = 1;
  } else {
    if (!has_t || !has_u) return diag_set(r->err, r->path, xml_line(e), "<drive> field '%s' is missing", has_t ? "u" : "t");
    np = numbers(e, "t", t, r->path, r->err);
    if (np < 0) return -1;
    int nu = numbers(e, "u", u, r->path, r->err);
    if (nu < 0) return -1;
    if (nu != np) return diag_set(r->err, r->path, xml_line(e), "<drive> field 'u': %d values for %d times", nu, np);
    for (int k = 0; k < np; k++) {
      if (t[k] < 0.0 || t[k] > 1e3) return diag_set(r->err, r->path, xml_line(e), "<drive> field 't': %g s is not within [0, 1000] s", t[k]);
      if (k > 0 && !(t[k] > t[k - 1]))
        return diag_set(r->err, r->path, xml_line(e), "<drive> field 't': the times must increase (%g after %g)", t[k], t[k - 1]);
    }
  }
  for (int k = 0; k < np; k++)
    if (!(u[k] >= 0.0 && u[k] <= 1.0))
      return diag_set(r->err, r->path, xml_line(e), "<drive> field '%s': %g is not an excitation within [0, 1]",
                      has_level ? "level" : "u", u[k]);
  for (int k = 0; k < nm; k++) {
    for (int d = c->drive_first[phase]; d < c->ndrive; d++)
      if (c->drive[d].muscle == mus[k])
        return diag_set(r->err, r->path, xml_line(e), "<drive> field 'muscles': phase '%s' drives '%s' twice", c->name[phase],
                        r->m->muscle_name[mus[k]]);
    if (grow(&c->drive, c->ndrive, sizeof *c->drive)) return diag_set(r->err, r->path, 0, "out of memory");
    c->drive[c->ndrive++] = (pc_drive){mus[k], c->npoint, np};
    c->driven[mus[k]] = 1;
    for (int j = 0; j < np; j++) {
      if (grow(&c->t, c->npoint, sizeof *c->t) || grow(&c->u, c->npoint, sizeof *c->u))
        return diag_set(r->err, r->path, 0, "out of memory");
      c->t[c->npoint] = t[j];
      c->u[c->npoint++] = u[j];
    }
  }
  c->drive_n[phase] = c->ndrive - c->drive_first[phase];
  return 0;
}

static int read_reflex(reader* r, const xmlNode* e, int phase) {
  static const char* const allowed[] = {"from", "afferent", "to", "gain", "delay", "threshold", NULL};
  if (xml_check_attrs(e, allowed, r->path, r->err)) return -1;
  reflex_spec s = {.line = xml_line(e)};
  char from[LIMB_NAME_MAX], to[LIMB_NAME_MAX], aff[8];
  if (xml_string(e, "from", 1, from, sizeof from, r->path, r->err) < 0 ||
      xml_string(e, "to", 1, to, sizeof to, r->path, r->err) < 0 ||
      xml_string(e, "afferent", 1, aff, sizeof aff, r->path, r->err) < 0 ||
      xml_double(e, "gain", 1, &s.gain, r->path, r->err) < 0 || xml_double(e, "delay", 1, &s.delay, r->path, r->err) < 0 ||
      xml_double(e, "threshold", 0, &s.threshold, r->path, r->err) < 0)
    return -1;
  s.from = limb_muscle(r->m, from);
  s.to = limb_muscle(r->m, to);
  s.afferent = reflex_afferent_of(aff);
  if (s.from < 0 || s.to < 0)
    return diag_set(r->err, r->path, s.line, "<reflex> field '%s': %s has no muscle '%s'", s.from < 0 ? "from" : "to",
                    r->m->file, s.from < 0 ? from : to);
  if (s.afferent < 0) return diag_set(r->err, r->path, s.line, "<reflex> field 'afferent': '%s' is not ia, ii or ib", aff);
  return add_spec(r, s, phase);
}

// above="X" or below="X", exactly one; scale takes the file's unit to SI
static int threshold(reader* r, const xmlNode* e, pc_cond* cd, double scale) {
  int a = xml_double(e, "above", 0, &cd->threshold, r->path, r->err);
  if (a < 0) return -1;
  double b;
  int bl = xml_double(e, "below", 0, &b, r->path, r->err);
  if (bl < 0) return -1;
  if (a + bl != 1)
    return diag_set(r->err, r->path, xml_line(e), "<%s> takes exactly one of 'above' and 'below'", (const char*)e->name);
  cd->above = a;
  if (bl) cd->threshold = b;
  if (!(fabs(cd->threshold) <= 1e6))
    return diag_set(r->err, r->path, xml_line(e), "<%s> field '%s': %g is not within [-1e6, 1e6]", (const char*)e->name,
                    a ? "above" : "below", cd->threshold);
  cd->threshold *= scale;
  return 0;
}

static int read_cond(reader* r, const xmlNode* e) {
  phase_ctl* c = r->c;
  const char* path = r->path;
  pc_cond cd = {.first = c->nitem};
  int line = xml_line(e);
  if (xml_is(e, "joint")) {
    static const char* const allowed[] = {"name", "above", "below", NULL};
    char name[LIMB_NAME_MAX];
    if (xml_check_attrs(e, allowed, path, r->err) || xml_string(e, "name", 1, name, sizeof name, path, r->err) < 0)
      return -1;
    int j = limb_joint(r->m, name);
    if (j < 0) return diag_set(r->err, path, line, "<joint> field 'name': %s has no joint '%s'", r->m->file, name);
    cd.kind = PC_JOINT;
    if (threshold(r, e, &cd, r->m->joint_type[j] == LIMB_SLIDE ? 1.0 : PC_DEG) || add_item(r, j)) return -1;
  } else if (xml_is(e, "afferent")) {
    static const char* const allowed[] = {"muscles", "type", "delay", "above", "below", NULL};
    char type[8];
    double delay = 0.0;
    int mus[PC_LIST_MAX];
    if (xml_check_attrs(e, allowed, path, r->err) || xml_string(e, "type", 1, type, sizeof type, path, r->err) < 0 ||
        xml_double(e, "delay", 0, &delay, path, r->err) < 0 || threshold(r, e, &cd, 1.0))
      return -1;
    int aff = reflex_afferent_of(type);
    if (aff < 0) return diag_set(r->err, path, line, "<afferent> field 'type': '%s' is not ia, ii or ib", type);
    if (!(delay >= 0.0 && delay <= 1.0))
      return diag_set(r->err, path, line, "<afferent> field 'delay': %g s is outside [0, 1] s", delay);
    int nm = muscle_list(r, e, mus);
    if (nm < 0) return -1;
    cd.kind = PC_AFFERENT;
    // each muscle's rate through a delay line of its own (a gain-0 loop, never exciting)
    for (int k = 0; k < nm; k++) {
      reflex_spec s = {.from = mus[k], .to = mus[k], .afferent = aff, .gain = 0.0, .delay = delay, .line = line};
      if (add_item(r, r->nspec) || add_spec(r, s, -1)) return -1;
    }
  } else if (xml_is(e, "force")) {
    static const char* const allowed[] = {"muscles", "above", "below", NULL};
    int mus[PC_LIST_MAX];
    if (xml_check_attrs(e, allowed, path, r->err) || threshold(r, e, &cd, 1.0)) return -1;
    int nm = muscle_list(r, e, mus);
    if (nm < 0) return -1;
    cd.kind = PC_FORCE;
    for (int k = 0; k < nm; k++)
      if (add_item(r, mus[k])) return -1;
  } else if (xml_is(e, "contact")) {
    static const char* const allowed[] = {"names", "touching", NULL};
    char w[PC_LIST_MAX][LIMB_NAME_MAX];
    int touching;
    if (xml_check_attrs(e, allowed, path, r->err) || xml_int(e, "touching", 1, &touching, path, r->err) < 0) return -1;
    if (touching != 0 && touching != 1) return diag_set(r->err, path, line, "<contact> field 'touching': %d is not 1 or 0", touching);
    int n = words(e, "names", w, path, r->err);
    if (n < 0) return -1;
    cd.kind = PC_CONTACT;
    cd.above = touching;
    for (int k = 0; k < n; k++) {
      int ci = -1;
      for (int q = 0; q < r->m->ncontact && ci < 0; q++)
        if (!strcmp(r->m->contact_name[q], w[k])) ci = q;
      if (ci < 0) return diag_set(r->err, path, line, "<contact> field 'names': %s has no contact '%s'", r->m->file, w[k]);
      if (add_item(r, ci)) return -1;
    }
  } else if (xml_is(e, "time")) {
    static const char* const allowed[] = {"above", "below", NULL};
    if (xml_check_attrs(e, allowed, path, r->err) || threshold(r, e, &cd, 1.0)) return -1;
    cd.kind = PC_TIME;
  } else {
    return diag_set(r->err, path, line, "unknown condition <%s> (joint, afferent, force, contact or time)", (const char*)e->name);
  }
  cd.n = c->nitem - cd.first;
  if (grow(&c->cond, c->ncond, sizeof *c->cond)) return diag_set(r->err, path, 0, "out of memory");
  c->cond[c->ncond++] = cd;
  return 0;
}

static int phase_index(const phase_ctl* c, const char* name) {
  for (int p = 0; p < c->nphase; p++)
    if (!strcmp(c->name[p], name)) return p;
  return -1;
}

// the rule's target is resolved once every phase is named: its name kept by line until then
static int read_transition(reader* r, const xmlNode* e, int phase, const xmlNode*** targets) {
  static const char* const allowed[] = {"to", "when", NULL};
  phase_ctl* c = r->c;
  char when[8] = "all";
  if (xml_check_attrs(e, allowed, r->path, r->err) || xml_string(e, "when", 0, when, sizeof when, r->path, r->err) < 0)
    return -1;
  if (strcmp(when, "all") && strcmp(when, "any"))
    return diag_set(r->err, r->path, xml_line(e), "<transition> field 'when': '%s' is not all or any", when);
  if (!xmlHasProp(e, (const xmlChar*)"to")) return diag_set(r->err, r->path, xml_line(e), "<transition> field 'to' is missing");
  pc_rule rule = {.to = -1, .all = !strcmp(when, "all"), .first = c->ncond};
  for (const xmlNode* k = e->children; k; k = k->next)
    if (k->type == XML_ELEMENT_NODE && read_cond(r, k)) return -1;
  rule.n = c->ncond - rule.first;
  if (rule.n == 0) return diag_set(r->err, r->path, xml_line(e), "<transition> has no condition");
  if (grow(&c->rule, c->nrule, sizeof *c->rule) || grow(targets, c->nrule, sizeof *targets))
    return diag_set(r->err, r->path, 0, "out of memory");
  (*targets)[c->nrule] = e;
  c->rule[c->nrule++] = rule;
  c->rule_n[phase] = c->nrule - c->rule_first[phase];
  return 0;
}

int phase_ctl_load(phase_ctl* c, const char* path, const limb_model* m, double dt, diag* err) {
  memset(c, 0, sizeof *c);
  xmlDoc* doc = xml_read(path, err);
  if (!doc) return -1;
  reader r = {c, m, path, err, NULL, 0};
  const xmlNode** targets = NULL;
  int rc = 0;
  xmlNode* root = xmlDocGetRootElement(doc);
  if (!root || !xml_is(root, "controller")) {
    rc = diag_set(err, path, root ? xml_line(root) : 1, "the root element must be <controller>");
    goto done;
  }
  static const char* const root_attrs[] = {"initial", NULL};
  char initial[LIMB_NAME_MAX] = "";
  if (xml_check_attrs(root, root_attrs, path, err) || xml_string(root, "initial", 0, initial, sizeof initial, path, err) < 0) {
    rc = -1;
    goto done;
  }
  for (xmlNode* e = root->children; e; e = e->next)
    if (e->type == XML_ELEMENT_NODE) {
      if (!xml_is(e, "phase")) {
        rc = diag_set(err, path, xml_line(e), "unknown element <%s> (only <phase>)", (const char*)e->name);
        goto done;
      }
      c->nphase++;
    }
  if (c->nphase == 0) {
    rc = diag_set(err, path, xml_line(root), "<controller> has no <phase>");
    goto done;
  }
  size_t np = (size_t)c->nphase;
  c->name = calloc(np, sizeof *c->name);
  c->drive_first = calloc(np, sizeof(int));
  c->drive_n = calloc(np, sizeof(int));
  c->rule_first = calloc(np, sizeof(int));
  c->rule_n = calloc(np, sizeof(int));
  c->driven = calloc((size_t)(m->nmuscle > 0 ? m->nmuscle : 1), 1);
  if (!c->name || !c->drive_first || !c->drive_n || !c->rule_first || !c->rule_n || !c->driven) {
    rc = diag_set(err, path, 0, "out of memory");
    goto done;
  }
  int p = 0;
  static const char* const phase_attrs[] = {"name", NULL};
  for (xmlNode* e = root->children; e && !rc; e = e->next) {
    if (e->type != XML_ELEMENT_NODE) continue;
    if (xml_check_attrs(e, phase_attrs, path, err) || xml_name(e, "name", 1, c->name[p], LIMB_NAME_MAX, path, err) < 0) {
      rc = -1;
      break;
    }
    if (phase_index(c, c->name[p]) != p) {
      rc = diag_set(err, path, xml_line(e), "<phase> field 'name': a second phase '%s'", c->name[p]);
      break;
    }
    c->drive_first[p] = c->ndrive;
    c->rule_first[p] = c->nrule;
    for (xmlNode* k = e->children; k && !rc; k = k->next) {
      if (k->type != XML_ELEMENT_NODE) continue;
      if (xml_is(k, "drive")) rc = read_drive(&r, k, p);
      else if (xml_is(k, "reflex")) rc = read_reflex(&r, k, p);
      else if (xml_is(k, "transition")) rc = read_transition(&r, k, p, &targets);
      else rc = diag_set(err, path, xml_line(k), "unknown element <%s> in <phase> (drive, reflex or transition)", (const char*)k->name);
    }
    p++;
  }
  for (int k = 0; !rc && k < c->nrule; k++) {
    char to[LIMB_NAME_MAX];
    if (xml_string(targets[k], "to", 1, to, sizeof to, path, err) < 0) {
      rc = -1;
      break;
    }
    c->rule[k].to = phase_index(c, to);
    if (c->rule[k].to < 0) rc = diag_set(err, path, xml_line(targets[k]), "<transition> field 'to': no phase '%s'", to);
    // a rule's phase: the one whose rules hold it
    for (int q = 0; !rc && q < c->nphase; q++)
      if (k >= c->rule_first[q] && k < c->rule_first[q] + c->rule_n[q] && c->rule[k].to == q)
        rc = diag_set(err, path, xml_line(targets[k]), "<transition> field 'to': phase '%s' moving to itself", to);
  }
  if (!rc) {
    c->initial = initial[0] ? phase_index(c, initial) : 0;
    if (c->initial < 0) rc = diag_set(err, path, xml_line(root), "<controller> field 'initial': no phase '%s'", initial);
  }
  // the phases' loops and the rules' delay lines: the --reflex checks, without the model's
  // reflex overrides (they name the loops of a reflex file)
  if (!rc) rc = reflex_compile(&c->rx, r.spec, r.nspec, m, dt, path, xml_line(root), 0, err);
done:
  free(r.spec);
  free((void*)targets);
  xmlFreeDoc(doc);
  if (rc) phase_ctl_free(c);
  return rc ? -1 : 0;
}

// the summed value of a condition's items at this instant
static double cond_value(const phase_ctl* c, const pc_cond* cd, long onset, const pc_view* v) {
  double sum = 0.0;
  switch (cd->kind) {
    case PC_JOINT: return v->q[c->item[cd->first]];
    case PC_TIME: return (double)(v->steps - onset) * v->dt;
    case PC_FORCE:
      for (int k = 0; k < cd->n; k++) sum += v->force[c->item[cd->first + k]];
      return sum;
    case PC_AFFERENT:
      for (int k = 0; k < cd->n; k++) {
        const reflex_set* rx = &c->rx;
        int loop = c->item[cd->first + k], src = rx->src[loop];
        long j = v->steps - rx->delay[loop];
        if (j < 0) j = 0;  // before the start: a(t_0)
        sum += v->hist[rx->src_off[src] + j % rx->src_len[src]];
      }
      return sum;
    default:  // PC_CONTACT: how many listed contacts touch
      for (int k = 0; k < cd->n; k++) sum += v->contact_on[c->item[cd->first + k]] > 0.5;
      return sum;
  }
}

static int cond_holds(const phase_ctl* c, const pc_cond* cd, long onset, const pc_view* v) {
  double x = cond_value(c, cd, onset, v);
  if (cd->kind == PC_CONTACT) return cd->above ? x > 0.0 : x == 0.0;
  return cd->above ? x > cd->threshold : x < cd->threshold;
}

int phase_ctl_next(const phase_ctl* c, int p, long onset, const pc_view* v) {
  for (int k = c->rule_first[p]; k < c->rule_first[p] + c->rule_n[p]; k++) {
    const pc_rule* r = &c->rule[k];
    int holds = r->all;
    for (int q = r->first; q < r->first + r->n; q++) {
      int h = cond_holds(c, &c->cond[q], onset, v);
      if (r->all && !h) {
        holds = 0;
        break;
      }
      if (!r->all && h) {
        holds = 1;
        break;
      }
    }
    if (holds) return r->to;
  }
  return p;
}

void phase_ctl_drive(const phase_ctl* c, int p, double tau, double* e, double* rate) {
  // every driven muscle at 0 unless this phase drives it
  for (int d = 0; d < c->ndrive; d++) e[c->drive[d].muscle] = rate[c->drive[d].muscle] = 0.0;
  for (int d = c->drive_first[p]; d < c->drive_first[p] + c->drive_n[p]; d++) {
    const pc_drive* dr = &c->drive[d];
    const double *t = c->t + dr->first, *u = c->u + dr->first;
    int n = dr->n;
    double val = u[n - 1], slope = 0.0;
    if (tau < t[0]) val = u[0];
    else
      for (int k = 1; k < n; k++)
        if (tau < t[k]) {
          slope = (u[k] - u[k - 1]) / (t[k] - t[k - 1]);
          val = u[k - 1] + slope * (tau - t[k - 1]);
          break;
        }
    e[dr->muscle] = val;
    rate[dr->muscle] = slope;
  }
}
