// muscle_load.c - fibre-type tables and muscle files (XML) into vm specs.
#include "muscle_load.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "xml_util.h"

// every fibre-type coefficient, listed once: attribute name and field (VMref §8); SI units
#define FIBRE_FIELDS(X)                                                                       \
  X(omega) X(beta) X(rho) X(vmax) X(cv0) X(cv1) X(av0) X(av1) X(av2) X(bv) X(af) X(nf0)       \
  X(nf1) X(tf1) X(tf2) X(tf3) X(tf4) X(cy) X(vy) X(ty) X(as1) X(as2) X(ts) X(f05)              \
  X(e1) X(e2) X(e3) X(e4) X(erec)
#define PASSIVE_FIELDS(X) X(c1) X(k1) X(lr1) X(eta) X(c2) X(k2) X(lr2) X(ct) X(kt) X(lrt)
#define NAME_OF(f) #f,

int path_beside(const char* base, const char* rel, char* out, int size) {
  const char* slash = strrchr(base, '/');
  int n;
  if (rel[0] == '/' || !slash) n = snprintf(out, (size_t)size, "%s", rel);
  else n = snprintf(out, (size_t)size, "%.*s/%s", (int)(slash - base), base, rel);
  return n >= 0 && n < size ? 0 : -1;
}

// Physically sensible ranges of the <passive> coefficients (virtual-muscle.md §4, §8: the
// shipped values c1 23, k1 0.046, lr1 1.17, eta 0.01, c2 -0.02, k2 -21, lr2 0.70, ct 27.8,
// kt 0.0047, lrt 0.964), generous but finite, so that no value freezes the fascicle or
// overflows the curves. The units are F0, L0 and L0T: lr* are lengths in L0 (L0T for lrt).
static const struct { const char* field; double lo, hi; } passive_range[] = {
    {"c1", 1e-3, 1000}, {"k1", 1e-3, 1},   {"lr1", 0.5, 3},    {"eta", 0, 1},      {"c2", -10, 0},
    {"k2", -100, 0},    {"lr2", 0.1, 1.5}, {"ct", 1e-3, 1000}, {"kt", 1e-4, 0.1},  {"lrt", 0.5, 1.5},
};

static int check_passive(const vm_passive* p, const char* file, int line, diag* err) {
  const double v[] = {p->c1, p->k1, p->lr1, p->eta, p->c2, p->k2, p->lr2, p->ct, p->kt, p->lrt};
  for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
    if (!(v[k] >= passive_range[k].lo && v[k] <= passive_range[k].hi)) {
      char a[32], b[32], c[32];
      return diag_set(err, file, line, "<passive>: field '%s' must be in [%s, %s], got %s", passive_range[k].field,
                      xml_num(passive_range[k].lo, a, 32), xml_num(passive_range[k].hi, b, 32), xml_num(v[k], c, 32));
    }
  // the tendon must carry PE1(L_max) at a sane strain: L_T* of VMref §4 within [0.5, 1.5] L0T
  double pe1 = p->c1 * p->k1 * log1p(exp((1.0 - p->lr1) / p->k1));
  double lt_star = p->kt * log(expm1(pe1 / (p->ct * p->kt))) + p->lrt;
  if (!(lt_star >= 0.5 && lt_star <= 1.5)) {
    char a[32];
    return diag_set(err, file, line,
                    "<passive>: fields 'c1', 'k1', 'lr1' against 'ct', 'kt', 'lrt': the tendon carries the passive "
                    "force at L_max at a length of %s L0T; it must be in [0.5, 1.5]",
                    xml_num(lt_star, a, 32));
  }
  return 0;
}

int fibre_table_find(const fibre_table* table, const char* name) {
  for (int k = 0; k < table->ntype; k++)
    if (strcmp(table->type[k].name, name) == 0) return k;
  return -1;
}

static int read_type(const xmlNode* node, const char* file, vm_fibre_type* t, diag* err) {
  static const char* const allowed[] = {"name", "rank", FIBRE_FIELDS(NAME_OF) NULL};
  if (xml_check_attrs(node, allowed, file, err)) return -1;
  *t = (vm_fibre_type){.as1 = 1.0, .as2 = 1.0, .ts = 0.043, .cy = 0.0, .vy = 0.1, .ty = 0.2};
  if (xml_name(node, "name", 1, t->name, VM_NAME_MAX, file, err) < 0) return -1;
  if (xml_int(node, "rank", 1, &t->rank, file, err) < 0) return -1;
  // optional: yield (cy, vy, ty) and sag (as1, as2, ts); the rest are required
#define READ(f)                                                                                 \
  {                                                                                             \
    int opt = !strcmp(#f, "cy") || !strcmp(#f, "vy") || !strcmp(#f, "ty") || !strcmp(#f, "as1") || \
              !strcmp(#f, "as2") || !strcmp(#f, "ts") || #f[0] == 'e';                          \
    if (xml_double(node, #f, !opt, &t->f, file, err) < 0) return -1;                            \
  }
  FIBRE_FIELDS(READ)
#undef READ
  vm_error ve;
  if (vm_fibre_type_check(t, &ve))
    return diag_set(err, file, xml_line(node), "fibre type '%s': field '%s': %s", t->name, ve.field, ve.msg);
  return 0;
}

int fibre_table_load(const char* path, fibre_table* table, diag* err) {
  memset(table, 0, sizeof *table);
  if (strlen(path) >= sizeof table->file)
    return diag_set(err, path, 0, "the path is longer than %d characters", (int)sizeof table->file - 1);
  snprintf(table->file, sizeof table->file, "%s", path);
  table->passive = vm_passive_default();
  xmlDoc* doc = xml_read(path, err);
  if (!doc) return -1;
  int rc = 0, passive_line = 0;
  xmlNode* root = xmlDocGetRootElement(doc);
  if (!xml_is(root, "fiber_types")) {
    rc = diag_set(err, path, xml_line(root), "the root element must be <fiber_types>, got <%s>", (const char*)root->name);
    goto done;
  }
  for (xmlNode* n = root->children; n && rc == 0; n = n->next) {
    if (n->type != XML_ELEMENT_NODE) continue;
    if (xml_is(n, "passive")) {
      static const char* const allowed[] = {PASSIVE_FIELDS(NAME_OF) NULL};
      if (passive_line) {
        rc = diag_set(err, path, xml_line(n), "a second <passive> element (the first is on line %d)", passive_line);
        break;
      }
      passive_line = xml_line(n);
      if ((rc = xml_check_attrs(n, allowed, path, err))) break;
#define READ(f) if (rc == 0 && xml_double(n, #f, 0, &table->passive.f, path, err) < 0) rc = -1;
      PASSIVE_FIELDS(READ)
#undef READ
      if (rc == 0) rc = check_passive(&table->passive, path, passive_line, err);
    } else if (xml_is(n, "fiber_type")) {
      if (table->ntype == FIBRE_TABLE_MAX) {
        rc = diag_set(err, path, xml_line(n), "more than %d fibre types", FIBRE_TABLE_MAX);
        break;
      }
      vm_fibre_type* t = &table->type[table->ntype];
      if ((rc = read_type(n, path, t, err))) break;
      if (fibre_table_find(table, t->name) >= 0) {
        rc = diag_set(err, path, xml_line(n), "fibre type '%s' is defined twice", t->name);
        break;
      }
      table->ntype++;
    } else {
      rc = diag_set(err, path, xml_line(n), "unknown element <%s> in <fiber_types>", (const char*)n->name);
    }
  }
  if (rc == 0 && table->ntype == 0) rc = diag_set(err, path, xml_line(root), "no <fiber_type> elements");
  if (rc == 0 && !passive_line) rc = check_passive(&table->passive, path, xml_line(root), err);
done:
  xmlFreeDoc(doc);
  return rc;
}

static int is_listed(const char* const* list, const char* s) {
  for (int k = 0; list && list[k]; k++)
    if (!strcmp(list[k], s)) return 1;
  return 0;
}

int muscle_spec_from_xml(const xmlNode* node, const char* file, const fibre_table* table,
                         const muscle_xml_extras* extras, vm_muscle_spec* spec, char* name, diag* err) {
  static const muscle_xml_extras none = {NULL, NULL, 0};
  if (!extras) extras = &none;
  static const char* const base[] = {"name", "mass", "l0", "l0t", "lmt_max", "pennation",
                                     "recruitment", "ur", "fiber_types"};
  const char* allowed[32];
  int na = 0;
  for (size_t k = 0; k < sizeof base / sizeof base[0]; k++) allowed[na++] = base[k];
  for (int k = 0; extras->attrs && extras->attrs[k] && na < 31; k++) allowed[na++] = extras->attrs[k];
  allowed[na] = NULL;
  if (xml_check_attrs(node, allowed, file, err)) return -1;
  memset(spec, 0, sizeof *spec);
  spec->ur = 0.8;
  if (xml_name(node, "name", 1, name, MUSCLE_NAME_MAX, file, err) < 0) return -1;
  if (xml_double(node, "mass", 1, &spec->mass, file, err) < 0) return -1;
  if (xml_double(node, "l0", 1, &spec->l0, file, err) < 0) return -1;
  if (xml_double(node, "l0t", 1, &spec->l0t, file, err) < 0) return -1;
  int lmt_max_given = xml_double(node, "lmt_max", !extras->lmt_max_optional, &spec->lmt_max, file, err);
  if (lmt_max_given < 0) return -1;
  if (xml_double(node, "pennation", 0, &spec->pennation, file, err) < 0) return -1;
  if (xml_double(node, "ur", 0, &spec->ur, file, err) < 0) return -1;
  char rec[32];
  if (xml_string(node, "recruitment", 1, rec, sizeof rec, file, err) < 0) return -1;
  if (!strcmp(rec, "continuous")) spec->recruitment = VM_RECRUIT_CONTINUOUS;
  else if (!strcmp(rec, "discrete")) spec->recruitment = VM_RECRUIT_DISCRETE;
  else if (!strcmp(rec, "fes")) spec->recruitment = VM_RECRUIT_FES;
  else
    return diag_set(err, file, xml_line(node), "muscle '%s': recruitment must be continuous, discrete or fes, got '%s'",
                    name, rec);
  int line_of_group[VM_MAX_GROUPS] = {0};
  for (const xmlNode* c = node->children; c; c = c->next) {
    if (c->type != XML_ELEMENT_NODE || is_listed(extras->children, (const char*)c->name)) continue;
    if (!xml_is(c, "fibers"))
      return diag_set(err, file, xml_line(c), "muscle '%s': unknown element <%s>", name, (const char*)c->name);
    if (spec->ngroup == VM_MAX_GROUPS)
      return diag_set(err, file, xml_line(c), "muscle '%s': more than %d <fibers> elements", name, VM_MAX_GROUPS);
    static const char* const fa[] = {"type", "fraction", "units", "threshold", NULL};
    if (xml_check_attrs(c, fa, file, err)) return -1;
    vm_group_spec* g = &spec->group[spec->ngroup];
    char tname[VM_NAME_MAX];
    if (xml_string(c, "type", 1, tname, sizeof tname, file, err) < 0) return -1;
    g->type = fibre_table_find(table, tname);
    if (g->type < 0)
      return diag_set(err, file, xml_line(c), "muscle '%s': <fibers> field 'type': unknown fibre type '%s' (not in %s)",
                      name, tname, table->file);
    if (xml_double(c, "fraction", 1, &g->fraction, file, err) < 0) return -1;
    g->threshold = -1.0;
    int units_given = xml_int(c, "units", 0, &g->units, file, err);
    if (units_given < 0) return -1;
    // 0 means "the default" to the core; in a file, a count is a count
    if (units_given && !(g->units >= 1 && g->units <= VM_MAX_UNITS))
      return diag_set(err, file, xml_line(c), "muscle '%s': <fibers> field 'units' must be in [1, %d], got %d", name,
                      VM_MAX_UNITS, g->units);
    if (xml_double(c, "threshold", 0, &g->threshold, file, err) < 0) return -1;
    if (g->threshold < 0.0 && xmlHasProp((xmlNode*)c, (const xmlChar*)"threshold"))
      return diag_set(err, file, xml_line(c), "muscle '%s': <fibers> field 'threshold' must be in [0, 1)", name);
    line_of_group[spec->ngroup++] = xml_line(c);
  }
  // the core checks every range; we place its complaint at the line of the field
  vm_error ve;
  vm_model* m = vm_model_new(table->type, table->ntype, &table->passive, spec, 1, &ve);
  // lmt_max checks come last in the core, so an absent one hides no other complaint
  if (!m && !lmt_max_given && !strcmp(ve.field, "lmt_max")) return 0;
  if (!m) {
    int line = ve.group >= 0 ? line_of_group[ve.group] : xml_line(node);
    return diag_set(err, file, line, "muscle '%s': field '%s': %s", name, ve.field, ve.msg);
  }
  vm_model_free(m);
  return 0;
}

int muscle_file_load(const char* path, fibre_table* table, vm_muscle_spec* spec, char* name, diag* err) {
  xmlDoc* doc = xml_read(path, err);
  if (!doc) return -1;
  int rc = 0;
  xmlNode* root = xmlDocGetRootElement(doc);
  if (!xml_is(root, "muscle")) {
    rc = diag_set(err, path, xml_line(root), "the root element must be <muscle>, got <%s>", (const char*)root->name);
    goto done;
  }
  char rel[SINEW_PATH_MAX] = "fiber_types.xml", tpath[SINEW_PATH_MAX];
  if (xml_string(root, "fiber_types", 0, rel, sizeof rel, path, err) < 0) {
    rc = -1;
    goto done;
  }
  if (path_beside(path, rel, tpath, sizeof tpath)) {
    rc = diag_set(err, path, xml_line(root), "<muscle>: field 'fiber_types': the path is longer than %d characters",
                  SINEW_PATH_MAX - 1);
    goto done;
  }
  if ((rc = fibre_table_load(tpath, table, err))) goto done;
  rc = muscle_spec_from_xml(root, path, table, NULL, spec, name, err);
done:
  xmlFreeDoc(doc);
  return rc;
}
