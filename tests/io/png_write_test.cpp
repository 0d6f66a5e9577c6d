// io::write_png: the picture read back (Cairo's PNG reader) has every pixel of the surface
// written, for the opaque RGB24 frames and the ARGB32 format; a file that cannot be written
// is an error naming it, and no temporary file is left.
#include <gtest/gtest.h>

#include <cairo.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>

#include <unistd.h>

#include "claydem/io/png_write.h"

namespace claydem {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("claydem_png_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

// A surface of random opaque pixels and a few drawn shapes (flat colours, antialiased
// edges: what the filter and the compression see in a frame).
cairo_surface_t* make_surface(cairo_format_t fmt, int w, int h, uint32_t seed) {
  cairo_surface_t* s = cairo_image_surface_create(fmt, w, h);
  cairo_t* cr = cairo_create(s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0.8, 0.6, 0.4);
  cairo_arc(cr, w / 2.0, h / 2.0, h / 3.0, 0, 6.3);
  cairo_fill(cr);
  cairo_destroy(cr);
  cairo_surface_flush(s);
  std::mt19937 g(seed);
  unsigned char* d = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < h; y += 3)
    for (int x = 0; x < w; x += 2) {
      uint32_t px = 0xFF000000u | (g() & 0xFFFFFFu);  // opaque (premultiplied = straight)
      std::memcpy(d + y * stride + 4 * x, &px, 4);
    }
  cairo_surface_mark_dirty(s);
  return s;
}

void expect_same_pixels(cairo_surface_t* a, cairo_surface_t* b) {
  ASSERT_EQ(cairo_surface_status(b), CAIRO_STATUS_SUCCESS);
  const int w = cairo_image_surface_get_width(a), h = cairo_image_surface_get_height(a);
  ASSERT_EQ(cairo_image_surface_get_width(b), w);
  ASSERT_EQ(cairo_image_surface_get_height(b), h);
  const unsigned char* da = cairo_image_surface_get_data(a);
  const unsigned char* db = cairo_image_surface_get_data(b);
  const int sa = cairo_image_surface_get_stride(a), sb = cairo_image_surface_get_stride(b);
  int differ = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint32_t pa, pb;
      std::memcpy(&pa, da + y * sa + 4 * x, 4);
      std::memcpy(&pb, db + y * sb + 4 * x, 4);
      // (RGB24 has no alpha: the unused byte may differ)
      if ((pa & 0xFFFFFFu) != (pb & 0xFFFFFFu)) ++differ;
    }
  EXPECT_EQ(differ, 0);
}

TEST(PngWrite, Rgb24FrameReadsBackPixelForPixel) {
  for (int level : {1, 3, 9}) {
    cairo_surface_t* s = make_surface(CAIRO_FORMAT_RGB24, 161, 47, 7u + level);
    const fs::path path = scratch("frame_" + std::to_string(level) + ".png");
    io::write_png(s, path.string(), level);
    EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
    cairo_surface_t* back = cairo_image_surface_create_from_png(path.c_str());
    expect_same_pixels(s, back);
    cairo_surface_destroy(back);
    cairo_surface_destroy(s);
  }
}

TEST(PngWrite, Argb32ReadsBackPixelForPixel) {
  cairo_surface_t* s = make_surface(CAIRO_FORMAT_ARGB32, 64, 33, 3u);
  const fs::path path = scratch("argb.png");
  io::write_png(s, path.string(), 6);
  cairo_surface_t* back = cairo_image_surface_create_from_png(path.c_str());
  expect_same_pixels(s, back);
  cairo_surface_destroy(back);
  cairo_surface_destroy(s);
}

TEST(PngWrite, UnwritablePathIsAnErrorNamingTheFileAndLeavesNothing) {
  cairo_surface_t* s = make_surface(CAIRO_FORMAT_RGB24, 16, 16, 1u);
  const fs::path dir = scratch("missing_dir") / "no" / "such";
  const std::string path = (dir / "x.png").string();
  try {
    io::write_png(s, path, 3);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  cairo_surface_destroy(s);
}

}  // namespace
}  // namespace claydem
