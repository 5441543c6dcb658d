/* font5x9.h — a tiny bitmap font for labelling images: the gallery's
 * contact sheet and the legend of `scanlit compare --diff`.
 *
 * 5x9 pixel glyphs (7 rows above the baseline, 2 for the descenders of
 * g j p q y) for a-z (capitals are drawn as the small letters), 0-9,
 * space and - _ . , : / ( ) + = ^ * % ' ? < > # !; any other character is
 * drawn as '?'.  Each glyph advances FONT_ADVANCE pixels (5 + 1 of space)
 * times the scale; a line is FONT_HEIGHT pixels high.  Drawing clips to the
 * image.  Images are RGB888, rows top first, 3*width bytes a row.
 */
#ifndef SCANLIT_TOOLS_FONT5X9_H
#define SCANLIT_TOOLS_FONT5X9_H

#include <stdint.h>

#define FONT_ADVANCE 6
#define FONT_HEIGHT 9
#define FONT_BASELINE 7 /* rows above the baseline */

/* Draws text with its top-left corner at (x, y), each font pixel a
 * scale x scale square; returns the width drawn, in image pixels. */
int font_draw(uint8_t *rgb, int width, int height, int x, int y, const char *text,
              const uint8_t color[3], int scale);
/* Width in pixels that font_draw would take for text. */
int font_width(const char *text, int scale);

#endif
