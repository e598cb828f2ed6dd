// reflex.c - reading reflex files (libxml2).
#include "reflex.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xml_util.h"

void reflex_free(reflex_set* r) {
  free(r->gain);  // the block's start
  memset(r, 0, sizeof *r);
}

static int muscle_attr(const xmlNode* e, const char* attr, const limb_model* m, const char* path, int* out, diag* err) {
  char name[LIMB_NAME_MAX];
  if (xml_string(e, attr, 1, name, sizeof name, path, err) < 0) return -1;
  *out = limb_muscle(m, name);
  if (*out < 0) return diag_set(err, path, xml_line(e), "<reflex> field '%s': %s has no muscle '%s'", attr, m->file, name);
  return 0;
}

// Compile n loops (each from a file line, or an index of a list) into r: the model's reflex
// overrides applied to every matching loop, each value range-checked, the delay lines sized.
int reflex_compile(reflex_set* r, const reflex_spec* spec, int n, const limb_model* m, double dt, const char* path,
                   int set_line, int overrides, diag* err) {
  memset(r, 0, sizeof *r);
  const int nover = overrides ? m->nreflex_override : 0;
  size_t nn = (size_t)(n > 0 ? n : 1);
  // one block: two double arrays, then five int arrays per loop and four per source (at most
  // one source per loop)
  char* block = calloc(1, nn * (9 * sizeof(int) + 2 * sizeof(double)));
  if (!block) return diag_set(err, path, 0, "out of memory");
  r->gain = (double*)block;
  r->threshold = r->gain + nn;
  r->from = (int*)(r->threshold + nn);
  r->to = r->from + nn;
  r->afferent = r->to + nn;
  r->delay = r->afferent + nn;
  r->src = r->delay + nn;
  r->src_muscle = r->src + nn;
  r->src_afferent = r->src_muscle + nn;
  r->src_len = r->src_afferent + nn;
  r->src_off = r->src_len + nn;
  int rc = 0;
  r->min_delay = 0;
  // every override must reach a loop: a key that matches none names a loop that is not there
  for (int o = 0; o < nover; o++) {
    const limb_reflex_override* ov = &m->reflex_override[o];
    int hit = 0;
    for (int k = 0; k < n; k++) hit |= spec[k].from == ov->from && spec[k].to == ov->to && spec[k].afferent == ov->afferent;
    if (!hit) {
      rc = diag_set(err, path, set_line, "the override '%s' matches no reflex loop here", ov->key);
      break;
    }
  }
  for (int k = 0; rc == 0 && k < n; k++) {
    const reflex_spec* sp = &spec[k];
    double v[3] = {sp->gain, sp->delay, sp->threshold};
    const char* by[3] = {NULL, NULL, NULL};
    for (int o = 0; o < nover; o++) {
      const limb_reflex_override* ov = &m->reflex_override[o];
      if (ov->from == sp->from && ov->to == sp->to && ov->afferent == sp->afferent) {
        v[ov->attr] = ov->value;
        by[ov->attr] = ov->key;
      }
    }
    char what[64];
    if (sp->line > 0) snprintf(what, sizeof what, "<reflex>");
    else snprintf(what, sizeof what, "reflex %d:", k);
    int bad = -1;
    for (int a = 0; a < 3 && bad < 0; a++)
      if (limb_reflex_value_check(a, v[a], path, sp->line, what, err)) bad = a;
    if (bad >= 0) {
      if (by[bad]) {
        size_t len = strlen(err->msg);
        snprintf(err->msg + len, sizeof err->msg - len, " (set by the override '%s')", by[bad]);
      }
      rc = -1;
      break;
    }
    // delay <= 1 s and dt > 0: a finite step count, bounded below (the history's cap)
    double steps = round(v[1] / dt);
    if (!(steps <= (double)REFLEX_HISTORY_MAX)) {
      rc = diag_set(err, path, sp->line, "%s field 'delay': %.17g s is more than %ld steps of %.17g s", what, v[1],
                    REFLEX_HISTORY_MAX, dt);
      break;
    }
    r->from[k] = sp->from;
    r->to[k] = sp->to;
    r->afferent[k] = sp->afferent;
    r->delay[k] = steps < 1 ? 1 : (int)steps;
    r->gain[k] = v[0];
    r->threshold[k] = v[2];
    if (r->delay[k] > r->max_delay) r->max_delay = r->delay[k];
    if (k == 0 || r->delay[k] < r->min_delay) r->min_delay = r->delay[k];
    // the loop's source: a ring as long as the longest delay that reads it, + 1
    int sidx = 0;
    while (sidx < r->nsrc && (r->src_muscle[sidx] != r->from[k] || r->src_afferent[sidx] != r->afferent[k])) sidx++;
    if (sidx == r->nsrc) {
      r->src_muscle[sidx] = r->from[k];
      r->src_afferent[sidx] = r->afferent[k];
      r->nsrc++;
    }
    if (r->delay[k] + 1 > r->src_len[sidx]) r->src_len[sidx] = r->delay[k] + 1;
    r->src[k] = sidx;
    r->n = k + 1;
  }
  long total = 0;
  for (int sidx = 0; rc == 0 && sidx < r->nsrc; sidx++) {
    r->src_off[sidx] = (int)(total < REFLEX_HISTORY_MAX ? total : 0);
    total += r->src_len[sidx];  // each at most REFLEX_HISTORY_MAX + 1, at most 2^31 of them: no overflow
  }
  if (rc == 0 && total > REFLEX_HISTORY_MAX)
    rc = diag_set(err, path, set_line,
                  "the reflex delay lines would hold %ld values (per source muscle and afferent, its longest delay / "
                  "dt + 1, with dt %.17g s), more than %ld (128 MiB): use fewer sources, shorter delays or a longer dt",
                  total, dt, REFLEX_HISTORY_MAX);
  r->hist_size = total;
  if (rc) {
    free(block);
    memset(r, 0, sizeof *r);
  }
  return rc;
}

int reflex_load(reflex_set* r, const char* path, const limb_model* m, double dt, diag* err) {
  memset(r, 0, sizeof *r);
  xmlDoc* doc = xml_read(path, err);
  if (!doc) return -1;
  int rc = 0;
  reflex_spec* spec = NULL;
  xmlNode* root = xmlDocGetRootElement(doc);
  if (!root || !xml_is(root, "reflexes")) {
    rc = diag_set(err, path, root ? xml_line(root) : 1, "the root element must be <reflexes>");
    goto done;
  }
  static const char* const none[] = {NULL};
  if (xml_check_attrs(root, none, path, err)) {
    rc = -1;
    goto done;
  }
  int n = 0;
  for (xmlNode* e = root->children; e; e = e->next) {
    if (e->type != XML_ELEMENT_NODE) continue;
    if (!xml_is(e, "reflex")) {
      rc = diag_set(err, path, xml_line(e), "unknown element <%s> (only <reflex>)", (const char*)e->name);
      goto done;
    }
    n++;
  }
  spec = calloc((size_t)(n > 0 ? n : 1), sizeof *spec);
  if (!spec) {
    rc = diag_set(err, path, 0, "out of memory");
    goto done;
  }
  static const char* const allowed[] = {"from", "afferent", "to", "gain", "delay", "threshold", NULL};
  int k = 0;
  for (xmlNode* e = root->children; e; e = e->next) {
    if (e->type != XML_ELEMENT_NODE) continue;
    reflex_spec* sp = &spec[k];
    sp->line = xml_line(e);
    char aff[8];
    for (const xmlNode* c = e->children; c; c = c->next)
      if (c->type == XML_ELEMENT_NODE) {
        rc = diag_set(err, path, xml_line(c), "<reflex> takes no elements, got <%s>", (const char*)c->name);
        break;
      }
    if (rc) break;
    if (xml_check_attrs(e, allowed, path, err) || muscle_attr(e, "from", m, path, &sp->from, err) ||
        muscle_attr(e, "to", m, path, &sp->to, err) || xml_string(e, "afferent", 1, aff, sizeof aff, path, err) < 0 ||
        xml_double(e, "gain", 1, &sp->gain, path, err) < 0 || xml_double(e, "delay", 1, &sp->delay, path, err) < 0 ||
        xml_double(e, "threshold", 0, &sp->threshold, path, err) < 0) {
      rc = -1;
      break;
    }
    sp->afferent = reflex_afferent_of(aff);
    if (sp->afferent < 0) {
      rc = diag_set(err, path, sp->line, "<reflex> field 'afferent': '%s' is not ia, ii or ib", aff);
      break;
    }
    k++;
  }
  if (rc == 0) rc = reflex_compile(r, spec, k, m, dt, path, xml_line(root), 1, err);
done:
  free(spec);
  xmlFreeDoc(doc);
  return rc;
}

int reflex_afferent_of(const char* name) {
  return !strcmp(name, "ia") ? REFLEX_IA : !strcmp(name, "ii") ? REFLEX_II : !strcmp(name, "ib") ? REFLEX_IB : -1;
}
