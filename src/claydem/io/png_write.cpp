#include "claydem/io/png_write.h"

#include <png.h>

#include <cstdio>
#include <stdexcept>

namespace claydem::io {

namespace {

// The libpng calls (its errors longjmp back here: nothing in this frame needs a destructor).
bool write_rows(FILE* f, unsigned char* data, int width, int height, int stride, bool alpha,
                int level) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               alpha ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, level);
  // one filter for every row (the default tries all five per row): "Sub" suits pictures
  // of flat colours with antialiased edges
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_write_info(png, info);
  // Cairo's pixels are native-endian 32-bit words 0xAARRGGBB: bytes B, G, R, A on a
  // little-endian machine, A, R, G, B on a big-endian one.
  const unsigned one = 1;
  const bool little = *reinterpret_cast<const unsigned char*>(&one) == 1;
  if (little) png_set_bgr(png);
  if (alpha) {
    if (!little) png_set_swap_alpha(png);
  } else {
    png_set_filler(png, 0, little ? PNG_FILLER_AFTER : PNG_FILLER_BEFORE);  // the unused byte
  }
  for (int y = 0; y < height; ++y) png_write_row(png, data + static_cast<ptrdiff_t>(y) * stride);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void write_png(cairo_surface_t* surface, const std::string& path, int level) {
  cairo_surface_flush(surface);
  const cairo_format_t fmt = cairo_image_surface_get_format(surface);
  if (fmt != CAIRO_FORMAT_RGB24 && fmt != CAIRO_FORMAT_ARGB32)
    throw std::runtime_error("cannot write " + path + ": not an RGB24 or ARGB32 image");
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr)
    throw std::runtime_error("cannot write " + path + " (cannot create " + tmp + ")");
  // (ARGB32 is premultiplied: exact for the opaque pictures claydem draws)
  const bool ok =
      write_rows(f, cairo_image_surface_get_data(surface), cairo_image_surface_get_width(surface),
                 cairo_image_surface_get_height(surface), cairo_image_surface_get_stride(surface),
                 fmt == CAIRO_FORMAT_ARGB32, level);
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + " (disk full?)");
  }
}

}  // namespace claydem::io
