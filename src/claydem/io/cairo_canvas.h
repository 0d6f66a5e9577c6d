// claydem::io::Canvas -- a white RGB picture of w x h pixels to draw on with Cairo, in the
// sans-serif face, written as a PNG (io/png_write.h): the set-up shared by the plots
// (io/plot_png.h) and the model's pictures (io/render_png.h). The surface is released on
// every way out, an error of the writer included.
#pragma once
#include <cairo.h>

#include <memory>
#include <string>

#include "claydem/io/png_write.h"

namespace claydem::io {

class Canvas {
 public:
  Canvas(int w, int h)
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h), cairo_surface_destroy),
        cr_(cairo_create(surface_.get()), cairo_destroy) {
    cairo_set_source_rgb(cr(), 1, 1, 1);
    cairo_paint(cr());
    cairo_select_font_face(cr(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  cairo_t* cr() const { return cr_.get(); }
  // Finishes the drawing and writes the picture (zlib `level`).
  void write(const std::string& path, int level) {
    cr_.reset();
    write_png(surface_.get(), path, level);
  }

 private:
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr_;
};

}  // namespace claydem::io
