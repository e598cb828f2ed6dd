// muscle_load.h - fibre-type tables and muscle files (XML) into vm specs.
#ifndef SINEW_MUSCLE_LOAD_H_
#define SINEW_MUSCLE_LOAD_H_

#include <libxml/tree.h>

#include "diag.h"
#include "vm.h"

#define FIBRE_TABLE_MAX 16      // fibre types in one table
#define MUSCLE_NAME_MAX 64
#ifndef SINEW_PATH_MAX
#define SINEW_PATH_MAX 4096     // longest path of a file named by another (NUL included)
#endif

typedef struct fibre_table {
  int ntype;
  vm_fibre_type type[FIBRE_TABLE_MAX];
  vm_passive passive;
  char file[SINEW_PATH_MAX];    // where it came from
} fibre_table;

// Load muscles/fiber_types.xml (or another table). Return 0, or -1 with err filled.
int fibre_table_load(const char* path, fibre_table* table, diag* err);

// Index of the type called name, or -1.
int fibre_table_find(const fibre_table* table, const char* name);

// What a caller embedding a muscle in a larger element (a limb's <muscle>) reads itself.
typedef struct muscle_xml_extras {
  const char* const* attrs;     // more attributes it allows (NULL-terminated, or NULL)
  const char* const* children;  // more child elements it allows (NULL-terminated, or NULL)
  int lmt_max_optional;         // lmt_max may be absent: spec->lmt_max is then 0, for the caller to fill and check
} muscle_xml_extras;

// Read a muscle's attributes and <fibers> children from node into spec and name. The
// attributes are those of the muscle file, plus `extras` (NULL for none). Ranges are
// checked here too, with the field's line.
int muscle_spec_from_xml(const xmlNode* node, const char* file, const fibre_table* table,
                         const muscle_xml_extras* extras, vm_muscle_spec* spec, char* name, diag* err);

// Load a muscle file: one <muscle> element. Its fibre types come from the attribute
// fiber_types (relative to the muscle file), else fiber_types.xml beside it.
int muscle_file_load(const char* path, fibre_table* table, vm_muscle_spec* spec, char* name, diag* err);

// Resolve rel against the directory of base into out. Return 0, or -1 if it does not fit.
int path_beside(const char* base, const char* rel, char* out, int size);

#endif  // SINEW_MUSCLE_LOAD_H_
