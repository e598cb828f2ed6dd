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

int reflex_load(reflex_set* r, const char* path, const limb_model* m, double dt, diag* err) {
  memset(r, 0, sizeof *r);
  xmlDoc* doc = xml_read(path, err);
  if (!doc) return -1;
  int rc = 0;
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
  size_t nn = (size_t)(n > 0 ? n : 1);
  // one block: two double arrays, then five int arrays per loop and four per source (at most
  // one source per loop)
  char* block = calloc(1, nn * (9 * sizeof(int) + 2 * sizeof(double)));
  if (!block) {
    rc = diag_set(err, path, 0, "out of memory");
    goto done;
  }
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
  static const char* const allowed[] = {"from", "afferent", "to", "gain", "delay", "threshold", NULL};
  int k = 0;
  r->min_delay = 0;
  for (xmlNode* e = root->children; e; e = e->next) {
    if (e->type != XML_ELEMENT_NODE) continue;
    int line = xml_line(e);
    char aff[8];
    double gain = 0, delay = 0, thr = 0;
    for (const xmlNode* c = e->children; c; c = c->next)
      if (c->type == XML_ELEMENT_NODE) {
        rc = diag_set(err, path, xml_line(c), "<reflex> takes no elements, got <%s>", (const char*)c->name);
        break;
      }
    if (rc) break;
    if (xml_check_attrs(e, allowed, path, err) || muscle_attr(e, "from", m, path, &r->from[k], err) ||
        muscle_attr(e, "to", m, path, &r->to[k], err) || xml_string(e, "afferent", 1, aff, sizeof aff, path, err) < 0 ||
        xml_double(e, "gain", 1, &gain, path, err) < 0 || xml_double(e, "delay", 1, &delay, path, err) < 0 ||
        xml_double(e, "threshold", 0, &thr, path, err) < 0) {
      rc = -1;
      break;
    }
    if (!strcmp(aff, "ia")) r->afferent[k] = REFLEX_IA;
    else if (!strcmp(aff, "ii")) r->afferent[k] = REFLEX_II;
    else if (!strcmp(aff, "ib")) r->afferent[k] = REFLEX_IB;
    else {
      rc = diag_set(err, path, line, "<reflex> field 'afferent': '%s' is not ia, ii or ib", aff);
      break;
    }
    // excitation per pps: a gain of 1 would saturate a muscle on a single pulse per second
    if (!(fabs(gain) <= 1.0)) {
      rc = diag_set(err, path, line, "<reflex> field 'gain': %g is outside [-1, 1] (excitation per pps)", gain);
      break;
    }
    if (!(delay >= 0.0 && delay <= 1.0)) {
      rc = diag_set(err, path, line, "<reflex> field 'delay': %g s is outside [0, 1] s", delay);
      break;
    }
    if (!(thr >= 0.0 && thr <= 1000.0)) {
      rc = diag_set(err, path, line, "<reflex> field 'threshold': %g pps is outside [0, 1000] pps", thr);
      break;
    }
    // delay <= 1 s and dt > 0: a finite step count, bounded below (the history's cap)
    double steps = round(delay / dt);
    if (!(steps <= (double)REFLEX_HISTORY_MAX)) {
      rc = diag_set(err, path, line, "<reflex> field 'delay': %.17g s is more than %ld steps of %.17g s", delay,
                    REFLEX_HISTORY_MAX, dt);
      break;
    }
    r->delay[k] = steps < 1 ? 1 : (int)steps;
    r->gain[k] = gain;
    r->threshold[k] = thr;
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
    k++;
  }
  r->n = k;
  long total = 0;
  for (int sidx = 0; rc == 0 && sidx < r->nsrc; sidx++) {
    r->src_off[sidx] = (int)(total < REFLEX_HISTORY_MAX ? total : 0);
    total += r->src_len[sidx];  // each at most REFLEX_HISTORY_MAX + 1, at most 2^31 of them: no overflow
  }
  if (rc == 0 && total > REFLEX_HISTORY_MAX)
    rc = diag_set(err, path, xml_line(root),
                  "the reflex delay lines would hold %ld values (per source muscle and afferent, its longest delay / "
                  "dt + 1, with dt %.17g s), more than %ld (128 MiB): use fewer sources, shorter delays or a longer dt",
                  total, dt, REFLEX_HISTORY_MAX);
  r->hist_size = total;
  if (rc) {
    free(block);
    memset(r, 0, sizeof *r);
  }
done:
  xmlFreeDoc(doc);
  return rc;
}
