// claydem::io PNG writer -- a Cairo image surface (RGB24 or ARGB32) to a PNG file with
// libpng, at a chosen zlib level: the crack frames of a long run are written at a low
// level (several times faster to compress than Cairo's own writer, whose level is fixed;
// a larger file). Written to "<path>.tmp" and renamed: never a half-written picture.
#pragma once
#include <cairo.h>

#include <string>

namespace claydem::io {

// Throws std::runtime_error naming the file on any failure (the temporary file removed).
// level: zlib compression level, 1 (fastest) to 9 (smallest).
void write_png(cairo_surface_t* surface, const std::string& path, int level);

}  // namespace claydem::io
