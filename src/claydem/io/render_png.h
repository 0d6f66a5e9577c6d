// claydem::io render -- a picture of the model state (Cairo, PNG).
// Discs filled by material (a fixed palette, named in a key of the materials under the
// title), discs holding a bond that yielded in shear (law2/law3: kept, plastic) outlined in
// orange, each broken bond drawn as its face (the short segment across the line between
// its two discs' centres, as long as the smaller disc's diameter: red when it broke in
// tension, blue in shear), so that a crack reads as a line; walls in black, clipped to the
// model's area; axes in metres under and left of it. Notes (a ring and its label) mark
// what a picture is about (the first crack).
//
// In two steps: `picture_of` takes what is drawn from the model (in pixel coordinates, a
// few tens of bytes per disc), `draw_picture` draws and writes it. A long run takes its
// crack frames as pictures and draws them later, several at once on the run's threads
// (field::CapCoverReport); `render_png` does both at once.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "claydem/step/simulation.h"

namespace claydem::io {

struct Picture {
  int width = 0, height = 0;  // pixels; 0: nothing to draw (no extent), no file written
  std::string title;
  // The model's area: pixel x = left + (x - x0) * scale, pixel y = top + (y1 - y) * scale,
  // over plot_w x plot_h pixels.
  double x0 = 0.0, y1 = 0.0, scale = 1.0, left = 0.0, top = 0.0, plot_w = 0.0, plot_h = 0.0;
  double px(double x) const { return left + (x - x0) * scale; }
  double py(double y) const { return top + (y1 - y) * scale; }
  struct Disc {
    float x, y, r;    // pixels
    uint8_t colour;   // palette entry (material)
    uint8_t outline;  // 0 plain, 1 holds a yielded bond (orange)
  };
  std::vector<Disc> discs;
  struct Face {
    float x0, y0, x1, y1;  // pixels
    bool tensile;          // red; else blue (shear)
  };
  std::vector<Face> faces;    // broken bonds
  std::vector<double> lines;  // walls: x0, y0, x1, y1 per segment, pixels
  struct Key {
    uint8_t colour;
    std::string name;
  };
  std::vector<Key> materials;  // the materials drawn, in material order
  struct Note {
    double x, y, r;  // a ring, pixels
    std::string label;
  };
  std::vector<Note> notes;
};

Picture picture_of(const step::Simulation& sim, const std::string& title, int width_px = 1600);

// Draws `pic` and writes it to `path` (a temporary name, then renamed); throws
// std::runtime_error naming the file on failure. Thread-safe for distinct paths (each
// is written to "<path>.tmp", then renamed).
void draw_picture(const Picture& pic, const std::string& path);

void render_png(const step::Simulation& sim, const std::string& path, const std::string& title,
                int width_px = 1600);

}  // namespace claydem::io
