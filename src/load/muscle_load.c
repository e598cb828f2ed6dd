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

void path_beside(const char* base, const char* rel, char* out, int size) {
  if (rel[0] == '/') {
    snprintf(out, (size_t)size, "%s", rel);
    return;
  }
  const char* slash = strrchr(base, '/');
  if (!slash) {
    snprintf(out, (size_t)size, "%s", rel);
    return;
  }
  snprintf(out, (size_t)size, "%.*s/%s", (int)(slash - base), base, rel);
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
  if (xml_string(node, "name", 1, t->name, VM_NAME_MAX, file, err) < 0) return -1;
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
    return diag_set(err, file, xml_line(node), "fibre type '%s': %s", t->name, ve.msg);
  return 0;
}

int fibre_table_load(const char* path, fibre_table* table, diag* err) {
  memset(table, 0, sizeof *table);
  snprintf(table->file, sizeof table->file, "%s", path);
  table->passive = vm_passive_default();
  xmlDoc* doc = xml_read(path, err);
  if (!doc) return -1;
  int rc = 0;
  xmlNode* root = xmlDocGetRootElement(doc);
  if (!xml_is(root, "fiber_types")) {
    rc = diag_set(err, path, xml_line(root), "the root element must be <fiber_types>, got <%s>", (const char*)root->name);
    goto done;
  }
  for (xmlNode* n = root->children; n && rc == 0; n = n->next) {
    if (n->type != XML_ELEMENT_NODE) continue;
    if (xml_is(n, "passive")) {
      static const char* const allowed[] = {PASSIVE_FIELDS(NAME_OF) NULL};
      if ((rc = xml_check_attrs(n, allowed, path, err))) break;
#define READ(f) if (rc == 0 && xml_double(n, #f, 0, &table->passive.f, path, err) < 0) rc = -1;
      PASSIVE_FIELDS(READ)
#undef READ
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
  if (xml_string(node, "name", 1, name, MUSCLE_NAME_MAX, file, err) < 0) return -1;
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
    if (xml_int(c, "units", 0, &g->units, file, err) < 0) return -1;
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
  char rel[256] = "fiber_types.xml", tpath[512];
  if (xml_string(root, "fiber_types", 0, rel, sizeof rel, path, err) < 0) {
    rc = -1;
    goto done;
  }
  path_beside(path, rel, tpath, sizeof tpath);
  if ((rc = fibre_table_load(tpath, table, err))) goto done;
  rc = muscle_spec_from_xml(root, path, table, NULL, spec, name, err);
done:
  xmlFreeDoc(doc);
  return rc;
}
