// xml_util.c - strict attribute reading over libxml2, with file:line errors.
#include "xml_util.h"

#include <errno.h>
#include <limits.h>
#include <libxml/parser.h>
#include <libxml/xmlerror.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

// libxml2 prints parse errors itself unless told otherwise; we report through diag instead,
// keeping the first error (the cause; later ones are often consequences of it)
static void quiet(void* ctx, const char* msg, ...) {
  (void)ctx;
  (void)msg;
}

typedef struct first_error {
  int set, line;
  char msg[200];
} first_error;

static void keep_first(void* ctx, xmlError* e) {
  first_error* f = ctx;
  if (f->set || !e || e->level < XML_ERR_ERROR) return;
  f->set = 1;
  f->line = e->line;
  // one line: libxml2's messages may hold newlines (the bytes of bad UTF-8 on a second line)
  const char* m = e->message ? e->message : "unknown error";
  size_t n = 0;
  for (; *m && n + 1 < sizeof f->msg; m++) {
    char c = (*m == '\n' || *m == '\r' || *m == '\t') ? ' ' : *m;
    if (c == ' ' && (n == 0 || f->msg[n - 1] == ' ')) continue;
    if ((unsigned char)c < 0x20 || (unsigned char)c >= 0x7f) c = '?';
    f->msg[n++] = c;
  }
  while (n > 0 && (f->msg[n - 1] == ' ' || f->msg[n - 1] == ',')) n--;
  f->msg[n] = '\0';
}

// Model files are small (the cat hindlimb is 18 kB); past this size a file is refused before
// parsing, so that a stray huge file cannot take the memory of a parse.
#define XML_FILE_MAX (64L << 20)

static xmlDoc* parse(const char* path, const char* buf, size_t len, diag* err);

xmlDoc* xml_read(const char* path, diag* err) {
  // say what is wrong with the path itself plainly (libxml2 says "failed to load external
  // entity" for a missing file and "Document is empty" for a folder)
  struct stat st;
  if (stat(path, &st) != 0) {
    diag_set(err, path, 0, "cannot open: %s", strerror(errno));
    return NULL;
  }
  if (S_ISDIR(st.st_mode)) {
    diag_set(err, path, 0, "cannot open: it is a directory");
    return NULL;
  }
  if (!S_ISREG(st.st_mode)) {
    diag_set(err, path, 0, "cannot open: not a regular file");
    return NULL;
  }
  if (st.st_size > XML_FILE_MAX) {
    diag_set(err, path, 0, "the file is larger than %ld MB", XML_FILE_MAX >> 20);
    return NULL;
  }
  FILE* fp = fopen(path, "rb");
  if (!fp) {
    diag_set(err, path, 0, "cannot open: %s", strerror(errno));
    return NULL;
  }
  fclose(fp);
  return parse(path, NULL, 0, err);
}

xmlDoc* xml_read_memory(const char* buf, size_t len, const char* path, diag* err) {
  if (!buf) {
    diag_set(err, path, 0, "no document");
    return NULL;
  }
  if (len > (size_t)XML_FILE_MAX || len > (size_t)INT_MAX) {
    diag_set(err, path, 0, "the document is larger than %ld MB", XML_FILE_MAX >> 20);
    return NULL;
  }
  return parse(path, buf, len, err);
}

// a file (buf NULL) or a buffer, with xml_read's checks after the parse
static xmlDoc* parse(const char* path, const char* buf, size_t len, diag* err) {
  first_error first = {0};
  xmlSetGenericErrorFunc(NULL, quiet);
  xmlSetStructuredErrorFunc(&first, keep_first);
  xmlResetLastError();
  const int opts = XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING;
  xmlDoc* doc = buf ? xmlReadMemory(buf, (int)len, path, NULL, opts) : xmlReadFile(path, NULL, opts);
  xmlSetStructuredErrorFunc(NULL, NULL);
  if (!doc || first.set) {
    if (first.set) {
      diag_set(err, path, first.line, "malformed XML: %s", first.msg);
    } else {
      const xmlError* e = xmlGetLastError();
      first_error last = {0};
      keep_first(&last, (xmlError*)e);
      if (last.set) diag_set(err, path, last.line, "malformed XML: %s", last.msg);
      else diag_set(err, path, 0, "cannot read or parse the file");
    }
    xmlFreeDoc(doc);
    return NULL;
  }
  if (!xmlDocGetRootElement(doc)) {
    xmlFreeDoc(doc);
    diag_set(err, path, 0, "the file has no root element");
    return NULL;
  }
  // a DTD may declare entities (expansion bombs, external files): model files have none
  if (doc->intSubset || doc->extSubset) {
    xmlFreeDoc(doc);
    diag_set(err, path, 1, "malformed XML: a <!DOCTYPE> is not allowed in a model file");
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

int xml_name_ok(const char* s) {
  if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || *s == '_')) return 0;
  for (s++; *s; s++)
    if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') || *s == '_')) return 0;
  return 1;
}

int xml_name(const xmlNode* node, const char* name, int required, char* out, int size, const char* file, diag* err) {
  xmlChar* v = attr(node, name);
  if (!v) {
    if (required)
      return diag_set(err, file, xml_line(node), "<%s>: missing attribute '%s'", (const char*)node->name, name);
    return 0;
  }
  int n = (int)strlen((const char*)v), ok = n > 0 && n < size && xml_name_ok((const char*)v);
  if (!ok) {
    diag_set(err, file, xml_line(node),
             "<%s>: attribute '%s' must be a name of 1 to %d letters, digits and '_', not starting with a digit, got '%.40s%s'",
             (const char*)node->name, name, size - 1, (const char*)v, n > 40 ? "..." : "");
    // the echo of the bad name stays on one line
    for (char* c = err ? err->msg : NULL; c && *c; c++)
      if ((unsigned char)*c < 0x20) *c = '?';
    xmlFree(v);
    return -1;
  }
  memcpy(out, v, (size_t)n + 1);
  xmlFree(v);
  return 1;
}

const char* xml_num(double x, char* buf, int size) {
  char tmp[DIAG_NUM_SIZE];
  snprintf(buf, (size_t)size, "%s", diag_num(x, tmp));
  return buf;
}
