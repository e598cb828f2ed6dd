// xml_util.h - strict attribute reading over libxml2, with file:line errors.
#ifndef SINEW_XML_UTIL_H_
#define SINEW_XML_UTIL_H_

#include <libxml/tree.h>

#include "diag.h"

// Parse path into a document. NULL with err filled (parse errors carry their line).
xmlDoc* xml_read(const char* path, diag* err);
// The same for a document in memory; path names it in messages (and is its base URL).
xmlDoc* xml_read_memory(const char* buf, size_t len, const char* path, diag* err);

// Line of a node, for messages.
int xml_line(const xmlNode* node);

// Fail if node has an attribute not in the NULL-terminated list `allowed`.
int xml_check_attrs(const xmlNode* node, const char* const* allowed, const char* file, diag* err);

// Read a required (required != 0) or optional attribute. Optional ones keep *out when absent.
// Return 1 if present, 0 if absent, -1 with err filled if malformed or required but missing.
int xml_double(const xmlNode* node, const char* name, int required, double* out, const char* file, diag* err);
int xml_int(const xmlNode* node, const char* name, int required, int* out, const char* file, diag* err);
int xml_string(const xmlNode* node, const char* name, int required, char* out, int size,
               const char* file, diag* err);

// Names (of muscles, joints, bodies, wraps, fibre types, limbs) become CSV column names and
// command-line keys, so they are identifiers: [A-Za-z_][A-Za-z0-9_]*, 1 to size - 1 characters.
// xml_name reads one like xml_string and fails with the field's line otherwise.
int xml_name_ok(const char* s);
int xml_name(const xmlNode* node, const char* name, int required, char* out, int size, const char* file, diag* err);

// x with the fewest digits (6 to 17) that read back as x, for messages; returns buf.
const char* xml_num(double x, char* buf, int size);

// Is node an element named name?
int xml_is(const xmlNode* node, const char* name);

#endif  // SINEW_XML_UTIL_H_
