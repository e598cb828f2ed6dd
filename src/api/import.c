// import.c - sinew_import_osim: OpenSim models to limb files (src/import/osim_import.c).
#include "osim_import.h"
#include "sinew.h"

// sinew_error and diag have the same layout (api.c's static assertions)
static diag* D(sinew_error* e) { return (diag*)e; }

int sinew_import_osim(const char* osim_path, const char* out_path, int flags, const char* fiber_types_csv,
                      const char* report_path, sinew_error* err) {
  if (!osim_path || !out_path) return diag_set(D(err), "", 0, "sinew_import_osim: the model and output paths are required");
  if (flags & ~(SINEW_IMPORT_PLANAR | SINEW_IMPORT_SKIP_UNSUPPORTED))
    return diag_set(D(err), "", 0, "sinew_import_osim: unknown flags %#x", (unsigned)flags);
  int f = (flags & SINEW_IMPORT_PLANAR ? OSIM_PLANAR : 0) | (flags & SINEW_IMPORT_SKIP_UNSUPPORTED ? OSIM_SKIP_UNSUPPORTED : 0);
  return osim_import(osim_path, out_path, f, fiber_types_csv, report_path, D(err));
}
