// text.c - a 5x7 bitmap font for time stamps and plot labels (digits, a few letters).
#include <string.h>

#include "render.h"

typedef struct { char c; uint8_t rows[7]; } glyph;

// bit 4 is the leftmost column
static const glyph font[] = {
    {'0', {14, 17, 19, 21, 25, 17, 14}}, {'1', {4, 12, 4, 4, 4, 4, 14}},    {'2', {14, 17, 1, 2, 4, 8, 31}},
    {'3', {31, 2, 4, 2, 1, 17, 14}},     {'4', {2, 6, 10, 18, 31, 2, 2}},   {'5', {31, 16, 30, 1, 1, 17, 14}},
    {'6', {6, 8, 16, 30, 17, 17, 14}},   {'7', {31, 1, 2, 4, 8, 8, 8}},     {'8', {14, 17, 17, 14, 17, 17, 14}},
    {'9', {14, 17, 17, 15, 1, 2, 12}},   {'.', {0, 0, 0, 0, 0, 12, 12}},    {'-', {0, 0, 0, 31, 0, 0, 0}},
    {'=', {0, 0, 31, 0, 31, 0, 0}},      {'(', {2, 4, 8, 8, 8, 4, 2}},      {')', {8, 4, 2, 2, 2, 4, 8}},
    {'/', {1, 1, 2, 4, 8, 16, 16}},      {'a', {0, 0, 14, 1, 15, 17, 15}},  {'c', {0, 0, 14, 16, 16, 17, 14}},
    {'e', {0, 0, 14, 17, 31, 16, 14}},   {'f', {6, 9, 8, 28, 8, 8, 8}},     {'g', {0, 15, 17, 17, 15, 1, 14}},
    {'h', {16, 16, 22, 25, 17, 17, 17}}, {'i', {4, 0, 12, 4, 4, 4, 14}},    {'l', {12, 4, 4, 4, 4, 4, 14}},
    {'m', {0, 0, 26, 21, 21, 21, 21}},   {'n', {0, 0, 22, 25, 17, 17, 17}}, {'o', {0, 0, 14, 17, 17, 17, 14}},
    {'p', {0, 0, 30, 17, 30, 16, 16}},   {'r', {0, 0, 22, 25, 16, 16, 16}}, {'s', {0, 0, 15, 16, 14, 1, 30}},
    {'t', {8, 8, 28, 8, 8, 9, 6}},       {'u', {0, 0, 17, 17, 17, 19, 13}}, {'I', {14, 4, 4, 4, 4, 4, 14}},
    {'L', {16, 16, 16, 16, 16, 16, 31}}, {'T', {31, 4, 4, 4, 4, 4, 4}},
};

void render_text(uint8_t* rgba, int w, int h, int x0, int y0, int scale, const char* text, const uint8_t* rgb) {
  for (const char* c = text; *c; c++, x0 += 6 * scale) {
    const glyph* g = NULL;
    for (size_t k = 0; k < sizeof font / sizeof font[0] && !g; k++)
      if (font[k].c == *c) g = &font[k];
    if (!g) continue;  // a space, or a character the font lacks
    for (int row = 0; row < 7; row++)
      for (int col = 0; col < 5; col++) {
        if (!(g->rows[row] & (16 >> col))) continue;
        for (int dy = 0; dy < scale; dy++)
          for (int dx = 0; dx < scale; dx++) {
            int x = x0 + col * scale + dx, y = y0 + row * scale + dy;
            if (x < 0 || y < 0 || x >= w || y >= h) continue;
            uint8_t* p = &rgba[4 * ((size_t)y * w + x)];
            p[0] = rgb[0];
            p[1] = rgb[1];
            p[2] = rgb[2];
            p[3] = 255;
          }
      }
  }
}
