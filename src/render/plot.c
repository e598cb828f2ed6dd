// plot.c - line plots to PNG, drawn with cairo (DejaVu Sans: text with its descenders).
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "overlay.h"
#include "render.h"

// a "nice" tick step for a span
static double tick_step(double span, int target) {
  double raw = span / target, mag = pow(10.0, floor(log10(raw))), f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

static const double ink[3] = {0.15, 0.15, 0.15}, soft[3] = {0.40, 0.40, 0.40};

static void draw_panel(cairo_t* cr, int w, int h, const plot_panel* pn) {
  double x0 = pn->box[0] * w, y0 = pn->box[1] * h, bw = pn->box[2] * w, bh = pn->box[3] * h;
  const double left = 70, right = 12, top = 30, bottom = 44;
  double px = x0 + left, py = y0 + top, pw = bw - left - right, ph = bh - top - bottom;
  double xlo = INFINITY, xhi = -INFINITY, lo = INFINITY, hi = -INFINITY;
  for (int s = 0; s < pn->nseries; s++)
    for (int k = 0; k < pn->series[s].n; k++) {
      xlo = fmin(xlo, pn->series[s].t[k]);
      xhi = fmax(xhi, pn->series[s].t[k]);
      lo = fmin(lo, pn->series[s].y[k]);
      hi = fmax(hi, pn->series[s].y[k]);
    }
  if (!(xhi > xlo)) xhi = (isfinite(xlo) ? xlo : (xlo = 0)) + 1;
  if (!(hi > lo)) hi = (isfinite(lo) ? lo : (lo = 0)) + 1;
  double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  char lab[32];
  cairo_set_line_width(cr, 1);
  ov_font(cr, 12, 0);
  // grid, ticks and their labels
  double ys = tick_step(hi - lo, 5), xs = tick_step(xhi - xlo, 8);
  for (double v = ceil(lo / ys) * ys; v <= hi; v += ys) {
    double y = round(py + ph - (v - lo) / (hi - lo) * ph) + 0.5;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, px, y);
    cairo_line_to(cr, px + pw, y);
    cairo_stroke(cr);
    snprintf(lab, sizeof lab, "%g", fabs(v) < 1e-9 * ys ? 0.0 : v);
    ov_text(cr, px - 6, y + 4, 1.0, lab, ink, 0);
  }
  for (double v = ceil(xlo / xs) * xs; v <= xhi + 1e-9 * xs; v += xs) {
    double x = round(px + (v - xlo) / (xhi - xlo) * pw) + 0.5;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, x, py);
    cairo_line_to(cr, x, py + ph);
    cairo_stroke(cr);
    snprintf(lab, sizeof lab, "%g", fabs(v) < 1e-9 * xs ? 0.0 : v);
    ov_text(cr, x, py + ph + 16, 0.5, lab, ink, 0);
  }
  cairo_set_source_rgb(cr, ink[0], ink[1], ink[2]);
  cairo_rectangle(cr, round(px) + 0.5, round(py) + 0.5, round(pw), round(ph));
  cairo_stroke(cr);
  // axis labels and title
  ov_font(cr, 13, 0);
  ov_text(cr, px + pw / 2, py + ph + 36, 0.5, pn->xlabel, ink, 0);
  cairo_save(cr);
  cairo_translate(cr, x0 + 18, py + ph / 2);
  cairo_rotate(cr, -1.57079632679489661923);
  ov_text(cr, 0, 0, 0.5, pn->ylabel, ink, 0);
  cairo_restore(cr);
  if (pn->title) {
    ov_font(cr, 14, 1);
    ov_text(cr, px, py - 10, 0, pn->title, ink, 0);
  }
  // the series, clipped to the axes, and their legend in the top-left corner
  cairo_save(cr);
  cairo_rectangle(cr, px, py, pw, ph);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (int s = 0; s < pn->nseries; s++) {
    const plot_series* se = &pn->series[s];
    for (int k = 0; k < se->n; k++) {
      double x = px + (se->t[k] - xlo) / (xhi - xlo) * pw, y = py + ph - (se->y[k] - lo) / (hi - lo) * ph;
      if (k) cairo_line_to(cr, x, y);
      else cairo_move_to(cr, x, y);
    }
    cairo_set_source_rgb(cr, se->rgb[0] / 255.0, se->rgb[1] / 255.0, se->rgb[2] / 255.0);
    cairo_set_line_width(cr, se->width);
    cairo_stroke(cr);
  }
  ov_font(cr, 12, 0);
  for (int s = 0; s < pn->nseries; s++) {
    const plot_series* se = &pn->series[s];
    double ly = py + 16 + 17 * s;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
    cairo_text_extents_t e;
    cairo_text_extents(cr, se->label, &e);
    cairo_rectangle(cr, px + 6, ly - 12, 34 + e.x_advance, 16);
    cairo_fill(cr);
    cairo_move_to(cr, px + 10, ly - 4);
    cairo_line_to(cr, px + 32, ly - 4);
    cairo_set_source_rgb(cr, se->rgb[0] / 255.0, se->rgb[1] / 255.0, se->rgb[2] / 255.0);
    cairo_set_line_width(cr, se->width);
    cairo_stroke(cr);
    ov_text(cr, px + 36, ly, 0, se->label, soft, 0);
  }
  cairo_restore(cr);
}

int plot_write_png(FILE* fp, const char* path, int w, int h, int npanel, const plot_panel* panels, diag* err) {
  uint8_t* px = malloc((size_t)w * h * 4);
  cairo_t* cr = px ? ov_new(px, w, h) : NULL;
  if (!cr) {
    free(px);
    return diag_set(err, path, 0, "out of memory");
  }
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  for (int p = 0; p < npanel; p++) draw_panel(cr, w, h, &panels[p]);
  cairo_surface_flush(cairo_get_target(cr));
  ov_free(cr);
  // ARGB32 (opaque: no premultiplication to undo) to RGBA, in place
  uint32_t* v = (uint32_t*)(void*)px;
  for (size_t k = 0, n = (size_t)w * h; k < n; k++) {
    uint32_t c = v[k];
    uint8_t* q = &px[4 * k];
    q[0] = (uint8_t)(c >> 16);
    q[1] = (uint8_t)(c >> 8);
    q[2] = (uint8_t)c;
    q[3] = 255;
  }
  int rc = render_write_png_fp(fp, path, px, w, h, err);
  free(px);
  return rc;
}
