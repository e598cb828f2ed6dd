// overlay.c - cairo helpers shared by the frames' overlays (render.c) and the plots (plot.c).
#include "overlay.h"

#include <stddef.h>

void ov_font(cairo_t* cr, double size, int bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double ov_text(cairo_t* cr, double x, double y, double ax, const char* text, const double* rgb, double halo) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text, &e);
  double x0 = x - ax * e.x_advance;
  cairo_move_to(cr, x0, y);
  if (halo > 0) {
    cairo_text_path(cr, text);
    cairo_set_source_rgba(cr, 0.98, 0.98, 0.96, 0.9);
    cairo_set_line_width(cr, halo);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    cairo_move_to(cr, x0, y);
  }
  cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
  cairo_show_text(cr, text);
  return e.x_advance;
}

cairo_t* ov_new(unsigned char* data, int w, int h) {
  cairo_surface_t* s = cairo_image_surface_create_for_data(data, CAIRO_FORMAT_ARGB32, w, h, 4 * w);
  cairo_t* cr = cairo_create(s);
  cairo_surface_destroy(s);  // the context holds its own reference
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    cairo_destroy(cr);
    return NULL;
  }
  // the same pixels wherever a string lands, on any screen: grey antialiasing, no hinting
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
  return cr;
}

void ov_free(cairo_t* cr) {
  if (cr) cairo_destroy(cr);
}
