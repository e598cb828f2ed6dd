// import.c - sinew_import_osim: OpenSim models to limb files (src/import/osim_import.c).
#include "osim_import.h"
#include "sinew.h"

// sinew_error and diag have the same layout (api.c's static assertions)
static diag* D(sinew_error* e) { return (diag*)e; }

int sinew_import_osim(const char* osim_path, const char* out_path, int flags, const char* fiber_types_csv,
                      const char* report_path, sinew_error* err) {
  return sinew_import_osim_ranges(osim_path, out_path, flags, fiber_types_csv, report_path, NULL, NULL, 0, err);
}

int sinew_import_osim_ranges(const char* osim_path, const char* out_path, int flags, const char* fiber_types_csv,
                             const char* report_path, const char* const* range_coord, const double* range_lo_hi,
                             int nrange, sinew_error* err) {
  if (!osim_path || !out_path) return diag_set(D(err), "", 0, "sinew_import_osim: the model and output paths are required");
  if (flags & ~(SINEW_IMPORT_PLANAR | SINEW_IMPORT_SKIP_UNSUPPORTED))
    return diag_set(D(err), "", 0, "sinew_import_osim: unknown flags %#x", (unsigned)flags);
  if (nrange < 0 || (nrange > 0 && (!range_coord || !range_lo_hi)))
    return diag_set(D(err), "", 0, "sinew_import_osim_ranges: %d ranges without their names or values", nrange);
  for (int k = 0; k < nrange; k++)
    if (!range_coord[k]) return diag_set(D(err), "", 0, "sinew_import_osim_ranges: range %d has no coordinate name", k + 1);
  int f = (flags & SINEW_IMPORT_PLANAR ? OSIM_PLANAR : 0) | (flags & SINEW_IMPORT_SKIP_UNSUPPORTED ? OSIM_SKIP_UNSUPPORTED : 0);
  return osim_import(osim_path, out_path, f, fiber_types_csv, report_path, range_coord, range_lo_hi, nrange, D(err));
}
