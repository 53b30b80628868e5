/* Internal: PNG files of check images (libpng). */
#ifndef UMBRA_RENDER_PNG_IO_H
#define UMBRA_RENDER_PNG_IO_H

#include <stdint.h>

#include "umbra/status.h"

/* Write an 8-bit RGB (channels 3) or RGBA (channels 4) image, rows top-down,
 * to path atomically: a temporary file in the same folder, renamed over path
 * only when complete.  The bytes depend only on the pixels: no time stamp or
 * text chunk, fixed compression settings.  On failure path is untouched and
 * no temporary file remains; UMB_ERR_IO names the path and the reason. */
enum umb_status umb_png_write(const char *path, int width, int height, int channels,
			      const uint8_t *pixels, struct umb_err *err);

/* Read a PNG of any bit depth / colour type as 8-bit RGBA, rows top-down.
 * *rgba is malloc'ed (free it).  UMB_ERR_IO if the file cannot be opened,
 * UMB_ERR_FORMAT if it is not a valid PNG; outputs untouched on failure. */
enum umb_status umb_png_read(const char *path, int *width, int *height, uint8_t **rgba,
			     struct umb_err *err);

#endif
