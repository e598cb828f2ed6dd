// osim_import.h - OpenSim 4.0 models (.osim) to sinew limb files.
//
// Reads an OpenSim document (Version >= 40000) with libxml2 and writes a limb file that
// limb_load reads: bodies on hinges (WeldJoint bodies merged into their parent, PinJoint
// and single-rotation CustomJoint as hinges), muscles with their path points and cylinder
// wraps, and Virtual Muscle parameters mapped from the Thelen/Millard ones (the mapping is
// in osim_import.c and in the written file's comments). Everything it cannot carry over is
// refused by name with its line, or, with OSIM_SKIP_UNSUPPORTED, listed in the report.
#ifndef SINEW_OSIM_IMPORT_H_
#define SINEW_OSIM_IMPORT_H_

#include "diag.h"

enum {
  OSIM_PLANAR = 1,             // project onto the x-y plane (hinges within 5 deg of z)
  OSIM_SKIP_UNSUPPORTED = 2,   // leave out what sinew cannot model, listing it in the report
};

// Import osim_path into the limb file out_path (and the Markdown report report_path, if
// not NULL), both staged and renamed into place together: 0, or -1 with err naming the
// file, line and field, and nothing written. fiber_types_csv (NULL: the default split)
// is a CSV table "muscle,<type>,<type>..." of fibre-type PCSA fractions per muscle; a row
// named "*" sets the default for muscles not listed.
// ranges (nrange of them; NULL when 0) set coordinates' ranges [rad] in the output, in place
// of the model's: range_coord[k] (a coordinate's name) takes range_lo_hi[2 k] .. [2 k + 1].
// The wraps' segments and sides, and --planar's fit, are chosen over the ranges so set.
int osim_import(const char* osim_path, const char* out_path, int flags, const char* fiber_types_csv,
                const char* report_path, const char* const* range_coord, const double* range_lo_hi, int nrange,
                diag* err);

#endif  // SINEW_OSIM_IMPORT_H_
