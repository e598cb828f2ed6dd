// overlay.h - 2-D drawing over frames and plots with cairo (text in DejaVu Sans through
// fontconfig, antialiased, hinting off so that a string's pixels do not depend on its place).
#ifndef SINEW_OVERLAY_H_
#define SINEW_OVERLAY_H_

#include <cairo.h>

// the font every picture uses; size in pixels
void ov_font(cairo_t* cr, double size, int bold);
// text at (x, y) (y the baseline) aligned by ax (0 left, 0.5 centre, 1 right), in rgb; with
// halo > 0 first a stroke of that width in the background colour, so that it reads over
// anything drawn beneath. Returns the text's advance [px].
double ov_text(cairo_t* cr, double x, double y, double ax, const char* text, const double* rgb, double halo);
// a new cairo context drawing onto data (CAIRO_FORMAT_ARGB32, stride 4 w), font options set
cairo_t* ov_new(unsigned char* data, int w, int h);
void ov_free(cairo_t* cr);

#endif  // SINEW_OVERLAY_H_
