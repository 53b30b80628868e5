/* PNG reading (tests and tools that compare images): any PNG to 8-bit RGBA. */
#include "png_io.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <png.h>

enum umb_status umb_png_read(const char *path, int *width, int *height, uint8_t **rgba,
			     struct umb_err *err)
{
	png_image img;
	uint8_t *buf;
	memset(&img, 0, sizeof img);
	img.version = PNG_IMAGE_VERSION;
	FILE *f = fopen(path, "rb");
	if (!f)
		return umb_err_set(err, UMB_ERR_IO, "%s: %s", path, strerror(errno));
	if (!png_image_begin_read_from_stdio(&img, f)) {
		fclose(f);
		return umb_err_set(err, UMB_ERR_FORMAT, "%s: not a PNG: %s", path, img.message);
	}
	img.format = PNG_FORMAT_RGBA;
	buf = malloc(PNG_IMAGE_SIZE(img));
	if (!buf) {
		png_image_free(&img);
		fclose(f);
		return umb_err_set(err, UMB_ERR_NOMEM, "%s: out of memory", path);
	}
	if (!png_image_finish_read(&img, NULL, buf, 0, NULL)) {
		enum umb_status st = umb_err_set(err, UMB_ERR_FORMAT, "%s: damaged PNG: %s", path,
						 img.message);
		free(buf);
		png_image_free(&img);
		fclose(f);
		return st;
	}
	fclose(f);
	*width = (int)img.width;
	*height = (int)img.height;
	*rgba = buf;
	return UMB_OK;
}
