#include "claydem/io/render_png.h"
#include "claydem/io/cairo_canvas.h"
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
const double kTensile[3] = {0.85, 0.0, 0.0}, kShear[3] = {0.1, 0.35, 0.95},
             kYielded[3] = {1.0, 0.55, 0.0};
// the bands around the model's area: the title and the key above, the axes left and under
constexpr double kTitleH = 30, kKeyH = 44, kLeft = 64, kRight = 16, kBottom = 42;

// A tick spacing of 1, 2 or 5 times a power of ten giving 5 to 13 ticks over `range`.
double tick_step(double range) {
  const double raw = range / 8.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * p) return m * p;
  return 10.0 * p;
}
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
  pic.left = kLeft;
  pic.top = kTitleH + kKeyH;
  pic.plot_w = width_px - kLeft - kRight;
  pic.scale = pic.plot_w / (xmax - xmin);
  pic.plot_h = std::clamp((ymax - ymin) * pic.scale, 50.0, 8000.0);
  pic.x0 = xmin;
  pic.y1 = ymax;
  pic.width = width_px;
  pic.height = static_cast<int>(std::ceil(pic.top + pic.plot_h + kBottom));
  pic.title = title;
  std::vector<int32_t> index_of(p.size());
  for (size_t i = 0; i < p.size(); ++i) index_of[p.id[i]] = static_cast<int32_t>(i);
  // discs holding a bond that yielded in shear (kept, plastic): orange outline
  std::vector<char> yielded(p.size(), 0);
  for (size_t k = 0; k < sim.contacts.size(); ++k) {
    const uint8_t f = sim.contacts.flags[k];
    if ((f & contact::kBonded) && (f & contact::kYielded))
      yielded[sim.contacts.i[k]] = yielded[sim.contacts.j[k]] = 1;
  }
  std::vector<char> present(sim.materials.size(), 0);
  pic.discs.resize(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    pic.discs[i] = {static_cast<float>(pic.px(p.x[i])), static_cast<float>(pic.py(p.y[i])),
                    static_cast<float>(std::max(0.5, p.r[i] * pic.scale)),
                    static_cast<uint8_t>(p.material[i] % 6), static_cast<uint8_t>(yielded[i])};
    if (static_cast<size_t>(p.material[i]) < present.size()) present[p.material[i]] = 1;
  }
  for (size_t m = 0; m < sim.materials.size(); ++m)
    if (present[m]) pic.materials.push_back({static_cast<uint8_t>(m % 6), sim.materials[m].name});
  // each broken bond as its face: across the line of centres at the point dividing it as
  // the radii do, as long as the smaller disc's diameter
  pic.faces.reserve(sim.events.size());
  for (const auto& e : sim.events) {
    const size_t a = index_of[e.id_i], b = index_of[e.id_j];
    double nx = p.x[b] - p.x[a], ny = p.y[b] - p.y[a];
    const double d = std::hypot(nx, ny);
    if (!(d > 0.0)) continue;
    nx /= d;
    ny /= d;
    const double s = p.r[a] / (p.r[a] + p.r[b]);
    const double cx = p.x[a] + s * d * nx, cy = p.y[a] + s * d * ny;
    const double h = std::min(p.r[a], p.r[b]);
    pic.faces.push_back(
        {static_cast<float>(pic.px(cx - h * ny)), static_cast<float>(pic.py(cy + h * nx)),
         static_cast<float>(pic.px(cx + h * ny)), static_cast<float>(pic.py(cy - h * nx)),
         e.mode == step::FailureMode::kTensile});
  }
  for (const auto& w : sim.walls) {
    core::Vec2 a = w.p0, b = w.p1;
    if (w.kind != core::WallKind::kSegment) {
      const core::Vec2 t{-w.normal.y, w.normal.x};
      const double L = 4.0 * (xmax - xmin + ymax - ymin);
      a = {w.p0.x - L * t.x, w.p0.y - L * t.y};
      b = {w.p0.x + L * t.x, w.p0.y + L * t.y};
    }
    pic.lines.insert(pic.lines.end(), {pic.px(a.x), pic.py(a.y), pic.px(b.x), pic.py(b.y)});
  }
  return pic;
}

namespace {
void fit_text(cairo_t* cr, const std::string& s, double size, double room) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  if (e.x_advance > room) cairo_set_font_size(cr, std::max(8.0, size * room / e.x_advance));
}

// The axes in metres: ticks and their values under and left of the model's area.
void draw_axes(cairo_t* cr, const Picture& pic) {
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, pic.left, pic.top, pic.plot_w, pic.plot_h);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 12);
  const double xa = pic.x0, xb = pic.x0 + pic.plot_w / pic.scale;
  const double yb = pic.y1, ya = pic.y1 - pic.plot_h / pic.scale;
  const double xstep = tick_step(xb - xa), ystep = tick_step(yb - ya);
  char buf[32];
  for (double x = std::ceil(xa / xstep) * xstep; x <= xb + 1e-9 * xstep; x += xstep) {
    const double X = pic.px(x), Y = pic.top + pic.plot_h;
    cairo_move_to(cr, X, Y);
    cairo_line_to(cr, X, Y + 5);
    cairo_stroke(cr);
    std::snprintf(buf, sizeof buf, "%g", std::abs(x) < 1e-12 ? 0.0 : x);
    cairo_text_extents_t e;
    cairo_text_extents(cr, buf, &e);
    cairo_move_to(cr, X - 0.5 * e.x_advance, Y + 18);
    cairo_show_text(cr, buf);
  }
  for (double y = std::ceil(ya / ystep) * ystep; y <= yb + 1e-9 * ystep; y += ystep) {
    const double Y = pic.py(y);
    cairo_move_to(cr, pic.left - 5, Y);
    cairo_line_to(cr, pic.left, Y);
    cairo_stroke(cr);
    std::snprintf(buf, sizeof buf, "%g", std::abs(y) < 1e-12 ? 0.0 : y);
    cairo_text_extents_t e;
    cairo_text_extents(cr, buf, &e);
    cairo_move_to(cr, pic.left - 8 - e.x_advance, Y + 4);
    cairo_show_text(cr, buf);
  }
  cairo_move_to(cr, pic.left + pic.plot_w - 40, pic.top + pic.plot_h + 36);
  cairo_show_text(cr, "x (m)");
  cairo_save(cr);  // along the y axis, at its top
  cairo_move_to(cr, 16, pic.top + 40);
  cairo_rotate(cr, -std::numbers::pi / 2);
  cairo_show_text(cr, "y (m)");
  cairo_restore(cr);
}

// The key under the title: the materials' colours, then the marks.
void draw_key(cairo_t* cr, const Picture& pic) {
  cairo_set_font_size(cr, 13);
  double x = 10, y = kTitleH + 16;
  auto advance = [&](const std::string& text) {
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_move_to(cr, x + 16, y);
    cairo_show_text(cr, text.c_str());
    cairo_text_extents_t e;
    cairo_text_extents(cr, text.c_str(), &e);
    x += 16 + e.x_advance + 20;
  };
  for (const Picture::Key& k : pic.materials) {
    const double* c = kPalette[k.colour];
    cairo_new_path(cr);
    cairo_arc(cr, x + 6, y - 4, 6.0, 0, 2 * std::numbers::pi);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_set_line_width(cr, 0.7);
    cairo_stroke(cr);
    advance(k.name);
  }
  x = 10;
  y += 20;
  auto segment = [&](const double* c, const char* text) {
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_set_line_width(cr, 2.5);
    cairo_new_path(cr);
    cairo_move_to(cr, x + 6, y - 11);
    cairo_line_to(cr, x + 6, y + 2);
    cairo_stroke(cr);
    advance(text);
  };
  segment(kTensile, "bond broken in tension (its face)");
  segment(kShear, "bond broken in shear (its face)");
  cairo_set_source_rgb(cr, kYielded[0], kYielded[1], kYielded[2]);
  cairo_set_line_width(cr, 2.0);
  cairo_new_path(cr);
  cairo_arc(cr, x + 6, y - 4, 5.0, 0, 2 * std::numbers::pi);
  cairo_stroke(cr);
  advance("disc holding a bond yielded in shear (kept, sliding)");
}
}  // namespace

void draw_picture(const Picture& pic, const std::string& path) {
  if (pic.width <= 0 || pic.height <= 0) return;
  Canvas canvas(pic.width, pic.height);
  cairo_t* cr = canvas.cr();
  cairo_set_source_rgb(cr, 0, 0, 0);
  fit_text(cr, pic.title, 18, pic.width - 20);  // a long title is set smaller to fit
  cairo_move_to(cr, 10, 22);
  cairo_show_text(cr, pic.title.c_str());
  draw_key(cr, pic);
  draw_axes(cr, pic);
  // the model, clipped to its area: nothing runs into the title, the key or the axes
  cairo_save(cr);
  cairo_rectangle(cr, pic.left, pic.top, pic.plot_w, pic.plot_h);
  cairo_clip(cr);
  // Each disc as two fills, the outline's colour at r + w/2 then the disc's at r - w/2: the
  // pixels of a fill and a stroke of width w on r, at less than half the cost of a stroke.
  for (const Picture::Disc& d : pic.discs) {
    const double* c = kPalette[d.colour];
    const double w = d.outline ? 2.0 : 0.5;
    if (d.outline)
      cairo_set_source_rgb(cr, kYielded[0], kYielded[1], kYielded[2]);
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
  cairo_set_line_width(cr, 2.5);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const bool tensile : {false, true}) {  // the tensile faces on top
    const double* c = tensile ? kTensile : kShear;
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_new_path(cr);
    for (const Picture::Face& f : pic.faces)
      if (f.tensile == tensile) {
        cairo_move_to(cr, f.x0, f.y0);
        cairo_line_to(cr, f.x1, f.y1);
      }
    cairo_stroke(cr);
  }
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 3.0);
  for (size_t k = 0; k + 3 < pic.lines.size(); k += 4) {
    cairo_new_path(cr);
    cairo_move_to(cr, pic.lines[k], pic.lines[k + 1]);
    cairo_line_to(cr, pic.lines[k + 2], pic.lines[k + 3]);
    cairo_stroke(cr);
  }
  // the notes: a ring, and its label on a white box above it, kept inside the area
  cairo_set_font_size(cr, 15);
  for (const Picture::Note& n : pic.notes) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 2.5);
    cairo_new_path(cr);
    cairo_arc(cr, n.x, n.y, n.r, 0, 2 * std::numbers::pi);
    cairo_stroke(cr);
    cairo_text_extents_t e;
    cairo_text_extents(cr, n.label.c_str(), &e);
    const double w = e.x_advance + 10, h = 22;
    double bx = std::clamp(n.x - 0.5 * w, pic.left + 2, pic.left + pic.plot_w - w - 2);
    double by = n.y - n.r - h - 4;
    if (by < pic.top + 2) by = n.y + n.r + 4;  // no room above: under the ring
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_rectangle(cr, bx, by, w, h);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, bx, by, w, h);
    cairo_stroke(cr);
    cairo_move_to(cr, bx + 5, by + 16);
    cairo_show_text(cr, n.label.c_str());
  }
  cairo_restore(cr);
  canvas.write(path, kFrameLevel);
}

void render_png(const step::Simulation& sim, const std::string& path, const std::string& title,
                int width_px) {
  draw_picture(picture_of(sim, title, width_px), path);
}

}  // namespace claydem::io
