// xml_util.c - strict attribute reading over libxml2, with file:line errors.
#include "xml_util.h"

#include <errno.h>
#include <libxml/parser.h>
#include <libxml/xmlerror.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

// libxml2 prints parse errors itself unless told otherwise; we report through diag instead
static void quiet(void* ctx, const char* msg, ...) {
  (void)ctx;
  (void)msg;
}

xmlDoc* xml_read(const char* path, diag* err) {
  xmlSetGenericErrorFunc(NULL, quiet);
  xmlDoc* doc = xmlReadFile(path, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
  if (!doc) {
    const xmlError* e = xmlGetLastError();
    if (e && e->message) {
      char msg[256];
      snprintf(msg, sizeof msg, "%s", e->message);
      size_t n = strlen(msg);
      while (n > 0 && (msg[n - 1] == '\n' || msg[n - 1] == ' ')) msg[--n] = '\0';
      diag_set(err, path, e->line, "malformed XML: %s", msg);
    } else {
      diag_set(err, path, 0, "cannot read or parse the file");
    }
    return NULL;
  }
  if (!xmlDocGetRootElement(doc)) {
    xmlFreeDoc(doc);
    diag_set(err, path, 0, "the file has no root element");
    return NULL;
  }
  return doc;
}

int xml_line(const xmlNode* node) { return (int)xmlGetLineNo((xmlNode*)node); }

int xml_is(const xmlNode* node, const char* name) {
  return node->type == XML_ELEMENT_NODE && strcmp((const char*)node->name, name) == 0;
}

int xml_check_attrs(const xmlNode* node, const char* const* allowed, const char* file, diag* err) {
  for (const xmlAttr* a = node->properties; a; a = a->next) {
    int ok = 0;
    for (const char* const* p = allowed; *p && !ok; p++) ok = strcmp(*p, (const char*)a->name) == 0;
    if (!ok)
      return diag_set(err, file, xml_line(node), "<%s>: unknown attribute '%s'", (const char*)node->name,
                      (const char*)a->name);
  }
  return 0;
}

static xmlChar* attr(const xmlNode* node, const char* name) {
  return xmlGetProp((xmlNode*)node, (const xmlChar*)name);
}

int xml_double(const xmlNode* node, const char* name, int required, double* out, const char* file, diag* err) {
  xmlChar* v = attr(node, name);
  if (!v) {
    if (required)
      return diag_set(err, file, xml_line(node), "<%s>: missing attribute '%s'", (const char*)node->name, name);
    return 0;
  }
  char* end = NULL;
  errno = 0;
  double x = strtod((const char*)v, &end);
  while (end && (*end == ' ' || *end == '\t')) end++;
  int bad = end == (char*)v || *end != '\0' || errno == ERANGE || !isfinite(x);
  if (bad) {
    diag_set(err, file, xml_line(node), "<%s>: attribute '%s' must be a finite number, got '%s'",
             (const char*)node->name, name, (const char*)v);
    xmlFree(v);
    return -1;
  }
  xmlFree(v);
  *out = x;
  return 1;
}

int xml_int(const xmlNode* node, const char* name, int required, int* out, const char* file, diag* err) {
  xmlChar* v = attr(node, name);
  if (!v) {
    if (required)
      return diag_set(err, file, xml_line(node), "<%s>: missing attribute '%s'", (const char*)node->name, name);
    return 0;
  }
  char* end = NULL;
  errno = 0;
  long x = strtol((const char*)v, &end, 10);
  if (end == (char*)v || *end != '\0' || errno == ERANGE || x < -1000000 || x > 1000000) {
    diag_set(err, file, xml_line(node), "<%s>: attribute '%s' must be a whole number, got '%s'",
             (const char*)node->name, name, (const char*)v);
    xmlFree(v);
    return -1;
  }
  xmlFree(v);
  *out = (int)x;
  return 1;
}

int xml_string(const xmlNode* node, const char* name, int required, char* out, int size,
               const char* file, diag* err) {
  xmlChar* v = attr(node, name);
  if (!v) {
    if (required)
      return diag_set(err, file, xml_line(node), "<%s>: missing attribute '%s'", (const char*)node->name, name);
    return 0;
  }
  int n = (int)strlen((const char*)v);
  if (n == 0 || n >= size) {
    diag_set(err, file, xml_line(node), "<%s>: attribute '%s' must have 1 to %d characters",
             (const char*)node->name, name, size - 1);
    xmlFree(v);
    return -1;
  }
  memcpy(out, v, (size_t)n + 1);
  xmlFree(v);
  return 1;
}
