/* Internal: a small 5x7 (+ descenders) bitmap font for labels composited into check images
 * on the CPU (after read-back), so labels do not depend on GL text support. */
#ifndef UMBRA_RENDER_FONT_H
#define UMBRA_RENDER_FONT_H

#include <stdint.h>

/* Glyph cell: 5x9 pixels (7 above the baseline, 2 descender rows) plus one
 * column of spacing; scaled by an integer. */
#define UMB_FONT_W 5
#define UMB_FONT_H 9
#define UMB_FONT_ASCENT 7
#define UMB_FONT_ADVANCE 6

/* Width and height in pixels of text drawn at the given scale (>= 1). */
int umb_font_text_width(const char *text, int scale);
int umb_font_text_height(int scale);

/* Draw text into an RGBA image (rows top-down, width x height), top-left of
 * the first glyph at (x, y), clipped to the image.  Characters without a
 * glyph are drawn as a hollow box. */
void umb_font_draw(uint8_t *rgba, int width, int height, int x, int y, int scale,
		   const uint8_t rgb[3], const char *text);

/* Non-zero if pixel (col, row) of the glyph of c is set (tests). */
int umb_font_pixel(char c, int col, int row);

#endif
