#include "claydem/io/render_png.h"
#include "claydem/io/png_write.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace claydem::io {

// zlib level of the frames and pictures: with the Sub filter, level 3 writes the cap
// cover's 1600 x 407 frame twice as fast as Cairo's own writer, and a smaller file
constexpr int kFrameLevel = 3;

namespace {
const double kPalette[][3] = {{0.80, 0.62, 0.38}, {0.55, 0.55, 0.60}, {0.45, 0.65, 0.85},
                              {0.55, 0.75, 0.45}, {0.75, 0.55, 0.75}, {0.85, 0.80, 0.40}};
}  // namespace

Picture picture_of(const step::Simulation& sim, const std::string& title, int width_px) {
  const auto& p = sim.particles;
  Picture pic;
  const core::Box box = core::bounding_box(p);
  double xmin = box.x0, xmax = box.x1, ymin = box.y0, ymax = box.y1;
  for (const auto& w : sim.walls)
    if (w.kind == core::WallKind::kSegment)
      for (const auto& q : {w.p0, w.p1}) {
        xmin = std::min(xmin, q.x);
        xmax = std::max(xmax, q.x);
        ymin = std::min(ymin, q.y);
        ymax = std::max(ymax, q.y);
      }
  if (!(xmax > xmin) || !(ymax > ymin)) return pic;
  const double margin = 0.03 * std::max(xmax - xmin, ymax - ymin);
  xmin -= margin;
  xmax += margin;
  ymin -= margin;
  ymax += margin;
  const double scale = width_px / (xmax - xmin);
  const int title_h = 54;  // the title, and the key to the marks under it
  pic.width = width_px;
  pic.height = std::clamp(static_cast<int>((ymax - ymin) * scale), 50, 8000) + title_h;
  pic.title = title;
  auto X = [&](double x) { return (x - xmin) * scale; };
  auto Y = [&](double y) { return title_h + (ymax - y) * scale; };
  std::vector<int> broken(p.size(), 0);
  {
    std::vector<int32_t> index_of(p.size());
    for (size_t i = 0; i < p.size(); ++i) index_of[p.id[i]] = static_cast<int32_t>(i);
    for (const auto& e : sim.events) {
      ++broken[index_of[e.id_i]];
      ++broken[index_of[e.id_j]];
    }
  }
  // discs holding a bond that yielded in shear (kept, plastic): orange outline
  std::vector<char> yielded(p.size(), 0);
  for (size_t k = 0; k < sim.contacts.size(); ++k) {
    const uint8_t f = sim.contacts.flags[k];
    if ((f & contact::kBonded) && (f & contact::kYielded))
      yielded[sim.contacts.i[k]] = yielded[sim.contacts.j[k]] = 1;
  }
  pic.discs.resize(p.size());
  for (size_t i = 0; i < p.size(); ++i)
    pic.discs[i] = {X(p.x[i]), Y(p.y[i]), std::max(0.5, p.r[i] * scale),
                    static_cast<uint8_t>(p.material[i] % 6),
                    static_cast<uint8_t>(broken[i] > 0 ? 1
                                         : yielded[i]  ? 2
                                                       : 0)};
  pic.marks.reserve(sim.events.size());
  for (const auto& e : sim.events)
    pic.marks.push_back({X(e.x), Y(e.y), e.mode == step::FailureMode::kTensile});
  for (const auto& w : sim.walls) {
    core::Vec2 a = w.p0, b = w.p1;
    if (w.kind != core::WallKind::kSegment) {
      const core::Vec2 t{-w.normal.y, w.normal.x};
      const double L = 4.0 * (xmax - xmin + ymax - ymin);
      a = {w.p0.x - L * t.x, w.p0.y - L * t.y};
      b = {w.p0.x + L * t.x, w.p0.y + L * t.y};
    }
    pic.lines.insert(pic.lines.end(), {X(a.x), Y(a.y), X(b.x), Y(b.y)});
  }
  return pic;
}

void draw_picture(const Picture& pic, const std::string& path) {
  if (pic.width <= 0 || pic.height <= 0) return;
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, pic.width, pic.height);
  // (destroyed on every way out, an error of the writer included)
  const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> owner(
      surf, cairo_surface_destroy);
  cairo_t* cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 18);
  {  // a long title (a varied scenario's) is set smaller to fit the width
    cairo_text_extents_t e;
    cairo_text_extents(cr, pic.title.c_str(), &e);
    if (e.x_advance > pic.width - 20)
      cairo_set_font_size(cr, std::max(9.0, 18.0 * (pic.width - 20) / e.x_advance));
  }
  cairo_move_to(cr, 10, 26);
  cairo_show_text(cr, pic.title.c_str());
  // Each disc as two fills, the outline's colour at r + w/2 then the disc's at r - w/2: the
  // pixels of a fill and a stroke of width w on r, at less than half the cost of a stroke.
  for (const Picture::Disc& d : pic.discs) {
    const double* c = kPalette[d.colour];
    const double w = d.outline ? 2.0 : 0.5;
    if (d.outline == 1)
      cairo_set_source_rgb(cr, 0.85, 0.0, 0.0);
    else if (d.outline == 2)
      cairo_set_source_rgb(cr, 1.0, 0.55, 0.0);
    else
      cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_new_path(cr);
    cairo_arc(cr, d.x, d.y, d.r + 0.5 * w, 0, 2 * std::numbers::pi);
    cairo_fill(cr);
    if (d.r > 0.5 * w) {
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      cairo_arc(cr, d.x, d.y, d.r - 0.5 * w, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
    }
  }
  for (const Picture::Mark& m : pic.marks) {
    cairo_new_path(cr);
    if (m.tensile) {
      cairo_set_source_rgb(cr, 0.9, 0.0, 0.0);
      cairo_arc(cr, m.x, m.y, 2.5, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
    } else {
      cairo_set_source_rgb(cr, 1.0, 0.55, 0.0);
      cairo_set_line_width(cr, 1.5);
      cairo_move_to(cr, m.x - 3, m.y - 3);
      cairo_line_to(cr, m.x + 3, m.y + 3);
      cairo_move_to(cr, m.x - 3, m.y + 3);
      cairo_line_to(cr, m.x + 3, m.y - 3);
      cairo_stroke(cr);
    }
  }
  // the key to the marks, under the title
  {
    cairo_set_font_size(cr, 13);
    double x = 10;
    const double y = 44;
    auto item = [&](double r, double g, double b, const char* text, int kind) {
      cairo_set_source_rgb(cr, r, g, b);
      cairo_new_path(cr);
      if (kind == 0) {  // a dot
        cairo_arc(cr, x + 4, y - 4, 3.0, 0, 2 * std::numbers::pi);
        cairo_fill(cr);
      } else if (kind == 1) {  // a cross
        cairo_set_line_width(cr, 1.5);
        cairo_move_to(cr, x + 1, y - 7);
        cairo_line_to(cr, x + 7, y - 1);
        cairo_move_to(cr, x + 1, y - 1);
        cairo_line_to(cr, x + 7, y - 7);
        cairo_stroke(cr);
      } else {  // an outline
        cairo_set_line_width(cr, 2.0);
        cairo_arc(cr, x + 4, y - 4, 4.0, 0, 2 * std::numbers::pi);
        cairo_stroke(cr);
      }
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      cairo_move_to(cr, x + 12, y);
      cairo_show_text(cr, text);
      cairo_text_extents_t e;
      cairo_text_extents(cr, text, &e);
      x += 12 + e.x_advance + 18;
    };
    item(0.9, 0.0, 0.0, "bond broken in tension", 0);
    item(1.0, 0.55, 0.0, "bond broken in shear", 1);
    item(0.85, 0.0, 0.0, "disc that lost a bond", 2);
    item(1.0, 0.55, 0.0, "disc holding a bond yielded in shear (kept, sliding)", 2);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 3.0);
  for (size_t k = 0; k + 3 < pic.lines.size(); k += 4) {
    cairo_new_path(cr);
    cairo_move_to(cr, pic.lines[k], pic.lines[k + 1]);
    cairo_line_to(cr, pic.lines[k + 2], pic.lines[k + 3]);
    cairo_stroke(cr);
  }
  cairo_destroy(cr);
  write_png(surf, path, kFrameLevel);
}

void render_png(const step::Simulation& sim, const std::string& path, const std::string& title,
                int width_px) {
  draw_picture(picture_of(sim, title, width_px), path);
}

}  // namespace claydem::io
