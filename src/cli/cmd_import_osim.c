// cmd_import_osim.c - sinew import-osim: option parsing, then the library's sinew_import_osim
// (src/import/osim_import.c).
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sinew/sinew.h"
#include "sinew/units.h"

static const char help[] =
    "usage: sinew import-osim MODEL.osim --out LIMB.xml [--planar] [--fiber-types FILE.csv]\n"
    "                         [--report REPORT.md] [--skip-unsupported] [--range COORD:LO:HI ...]\n"
    "\n"
    "Reads an OpenSim 4.0 model (OpenSimDocument Version >= 40000) and writes a sinew limb file:\n"
    "bodies (WeldJoint children merged), PinJoint and single-rotation CustomJoint hinges,\n"
    "Thelen2003Muscle and Millard2012EquilibriumMuscle paths with their WrapCylinder and\n"
    "WrapEllipsoid wraps (with their quadrants), and\n"
    "Virtual Muscle parameters (the mapping is written in the file's comments). Anything else\n"
    "is refused with its line.\n"
    "  --planar            project onto the x-y plane (every hinge within 5 deg of z); a path\n"
    "                      whose moment arm about a joint is over 2 mm from the 3-D model's is\n"
    "                      fitted to it (a point, and a circle for a 3-D ellipsoid; see the report)\n"
    "  --range COORD:LO:HI coordinate COORD's range in degrees, in place of the model's (for the\n"
    "                      output, the wraps' choice and the planar fit); may be repeated\n"
    "  --fiber-types FILE  CSV muscle,<type>,... of fibre-type PCSA fractions (a row '*' is the\n"
    "                      default); without it every muscle is slow 0.5, fast 0.5\n"
    "  --report FILE.md    what was mapped, chosen and skipped\n"
    "  --skip-unsupported  leave out unsupported elements, listing each in the report\n";

int cmd_import_osim(int argc, char** argv) {
  static const struct option opts[] = {{"out", required_argument, 0, 'o'},         {"planar", no_argument, 0, 'p'},
                                       {"fiber-types", required_argument, 0, 'f'}, {"report", required_argument, 0, 'r'},
                                       {"skip-unsupported", no_argument, 0, 's'},  {"help", no_argument, 0, 'h'},
                                       {"range", required_argument, 0, 'g'},       {0, 0, 0, 0}};
  enum { MAX_RANGES = 64 };
  static char names[MAX_RANGES][128];
  const char* coords[MAX_RANGES];
  double lo_hi[2 * MAX_RANGES];
  int nrange = 0;
  const char *out = NULL, *fibres = NULL, *report = NULL;
  int flags = 0, c;
  optind = 1;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
      case 'o': out = optarg; break;
      case 'p': flags |= SINEW_IMPORT_PLANAR; break;
      case 'f': fibres = optarg; break;
      case 'r': report = optarg; break;
      case 's': flags |= SINEW_IMPORT_SKIP_UNSUPPORTED; break;
      case 'g': {
        // COORD:LO:HI, degrees
        const char* c1 = strchr(optarg, ':');
        const char* c2 = c1 ? strchr(c1 + 1, ':') : NULL;
        char *e1 = NULL, *e2 = NULL;
        double lo = c2 ? strtod(c1 + 1, &e1) : NAN, hi = c2 ? strtod(c2 + 1, &e2) : NAN;
        if (nrange == MAX_RANGES || !c2 || c1 == optarg || (size_t)(c1 - optarg) >= sizeof names[0] || e1 != c2 ||
            e1 == c1 + 1 || !e2 || e2 == c2 + 1 || *e2 || !isfinite(lo) || !isfinite(hi)) {
          fprintf(stderr, "sinew import-osim: --range '%s': want COORD:LO:HI in degrees (at most %d)\n", optarg, MAX_RANGES);
          return EXIT_BAD_INPUT;
        }
        memcpy(names[nrange], optarg, (size_t)(c1 - optarg));
        names[nrange][c1 - optarg] = '\0';
        coords[nrange] = names[nrange];
        lo_hi[2 * nrange] = lo * SINEW_DEG, lo_hi[2 * nrange + 1] = hi * SINEW_DEG;
        nrange++;
        break;
      }
      case 'h': fputs(help, stdout); return 0;
      default: fputs(help, stderr); return EXIT_BAD_INPUT;
    }
  }
  if (optind != argc - 1 || !out) {
    fputs(!out ? "sinew import-osim: missing --out\n" : "sinew import-osim: give one MODEL.osim\n", stderr);
    fputs(help, stderr);
    return EXIT_BAD_INPUT;
  }
  sinew_error err;
  if (sinew_import_osim_ranges(argv[optind], out, flags, fibres, report, coords, lo_hi, nrange, &err)) {
    cli_print_error(&err);
    return EXIT_BAD_INPUT;
  }
  return 0;
}
