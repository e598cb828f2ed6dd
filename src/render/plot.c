// plot.c - simple line plots to PNG with the project's own rasteriser and PNG writer.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render.h"

static void put(uint8_t* px, int w, int h, int x, int y, const uint8_t* c) {
  if (x < 0 || y < 0 || x >= w || y >= h) return;
  uint8_t* p = &px[4 * ((size_t)y * w + x)];
  p[0] = c[0];
  p[1] = c[1];
  p[2] = c[2];
  p[3] = 255;
}

// a line of the given width (Bresenham, thickened by a square brush)
static void line(uint8_t* px, int w, int h, int x0, int y0, int x1, int y1, const uint8_t* c, int width) {
  int dx = abs(x1 - x0), dy = -abs(y1 - y0), sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1, e = dx + dy;
  int r0 = -(width - 1) / 2, r1 = width / 2;
  for (;;) {
    for (int a = r0; a <= r1; a++)
      for (int b = r0; b <= r1; b++) put(px, w, h, x0 + a, y0 + b, c);
    if (x0 == x1 && y0 == y1) break;
    int e2 = 2 * e;
    if (e2 >= dy) { e += dy; x0 += sx; }
    if (e2 <= dx) { e += dx; y0 += sy; }
  }
}

// a "nice" tick step for a span
static double tick_step(double span, int target) {
  double raw = span / target, mag = pow(10.0, floor(log10(raw))), f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

int plot_write_png(FILE* fp, const char* path, int w, int h, int npanel, const plot_series* const* series,
                   const int* nseries, const char* const* ylabel, const char* xlabel, diag* err) {
  uint8_t* px = malloc((size_t)w * h * 4);
  if (!px) return diag_set(err, path, 0, "out of memory");
  memset(px, 255, (size_t)w * h * 4);
  static const uint8_t ink[3] = {40, 40, 40}, grid[3] = {225, 225, 225};
  double t0 = INFINITY, t1 = -INFINITY;
  for (int p = 0; p < npanel; p++)
    for (int s = 0; s < nseries[p]; s++)
      for (int k = 0; k < series[p][s].n; k++) {
        t0 = fmin(t0, series[p][s].t[k]);
        t1 = fmax(t1, series[p][s].t[k]);
      }
  if (!(t1 > t0)) t1 = t0 + 1;
  const int left = 70, right = 20, top = 20, bottom = 40, gap = 30;
  int ph = (h - top - bottom - gap * (npanel - 1)) / npanel;
  for (int p = 0; p < npanel; p++) {
    int y_top = top + p * (ph + gap), y_bot = y_top + ph;
    double lo = INFINITY, hi = -INFINITY;
    for (int s = 0; s < nseries[p]; s++)
      for (int k = 0; k < series[p][s].n; k++) {
        lo = fmin(lo, series[p][s].y[k]);
        hi = fmax(hi, series[p][s].y[k]);
      }
    if (!(hi > lo)) hi = lo + 1;
    double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
    // grid and ticks
    double ts = tick_step(t1 - t0, 8), ys = tick_step(hi - lo, 5);
    char lab[32];
    for (double v = ceil(lo / ys) * ys; v <= hi; v += ys) {
      int y = y_bot - (int)lround((v - lo) / (hi - lo) * ph);
      line(px, w, h, left, y, w - right, y, grid, 1);
      snprintf(lab, sizeof lab, "%g", fabs(v) < 1e-12 ? 0.0 : v);
      render_text(px, w, h, left - 6 - 6 * (int)strlen(lab), y - 3, 1, lab, ink);
    }
    for (double v = ceil(t0 / ts) * ts; v <= t1 + 1e-12; v += ts) {
      int x = left + (int)lround((v - t0) / (t1 - t0) * (w - left - right));
      line(px, w, h, x, y_top, x, y_bot, grid, 1);
      if (p == npanel - 1) {
        snprintf(lab, sizeof lab, "%g", v);
        render_text(px, w, h, x - 3 * (int)strlen(lab), y_bot + 6, 1, lab, ink);
      }
    }
    line(px, w, h, left, y_top, left, y_bot, ink, 1);
    line(px, w, h, left, y_bot, w - right, y_bot, ink, 1);
    render_text(px, w, h, 4, y_top - 14 < 0 ? 0 : y_top - 14, 1, ylabel[p], ink);
    // series and their legend
    int lx = left + 10;
    for (int s = 0; s < nseries[p]; s++) {
      const plot_series* se = &series[p][s];
      int px0 = 0, py0 = 0;
      for (int k = 0; k < se->n; k++) {
        int x = left + (int)lround((se->t[k] - t0) / (t1 - t0) * (w - left - right));
        int y = y_bot - (int)lround((se->y[k] - lo) / (hi - lo) * ph);
        if (k) line(px, w, h, px0, py0, x, y, se->rgb, se->width);
        px0 = x;
        py0 = y;
      }
      line(px, w, h, lx, y_top + 8, lx + 18, y_top + 8, se->rgb, se->width);
      render_text(px, w, h, lx + 22, y_top + 5, 1, se->label, ink);
      lx += 30 + 6 * (int)strlen(se->label);
    }
  }
  render_text(px, w, h, w / 2 - 3 * (int)strlen(xlabel), h - 14, 1, xlabel, ink);
  int rc = render_write_png_fp(fp, path, px, w, h, err);
  free(px);
  return rc;
}
