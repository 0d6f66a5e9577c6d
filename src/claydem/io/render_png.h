// claydem::io render -- a picture of the model state (Cairo, PNG).
// Discs filled by material (a fixed palette), discs that lost a bond outlined in red,
// discs holding a bond that yielded in shear (law2/law3: kept, plastic) outlined in orange,
// bond-failure points as red dots (tensile) or orange crosses (shear), walls in black.
//
// In two steps: `picture_of` takes what is drawn from the model (in pixel coordinates, a
// few tens of bytes per disc), `draw_picture` draws and writes it. A long run takes its
// crack frames as pictures and draws them later, several at once on the run's threads
// (lab::CapCoverReport); `render_png` does both at once.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "claydem/step/simulation.h"

namespace claydem::io {

struct Picture {
  int width = 0, height = 0;  // pixels; 0: nothing to draw (no extent), no file written
  std::string title;
  struct Disc {
    double x, y, r;   // pixels
    uint8_t colour;   // palette entry (material)
    uint8_t outline;  // 0 plain, 1 lost a bond (red), 2 holds a yielded bond (orange)
  };
  std::vector<Disc> discs;
  struct Mark {
    double x, y;
    bool tensile;  // red dot; else an orange cross (shear)
  };
  std::vector<Mark> marks;    // bond failures
  std::vector<double> lines;  // walls: x0, y0, x1, y1 per segment, pixels
};

Picture picture_of(const step::Simulation& sim, const std::string& title, int width_px = 1600);

// Draws `pic` and writes it to `path` (a temporary name, then renamed); throws
// std::runtime_error naming the file on failure. Thread-safe for distinct paths (each
// is written to "<path>.tmp", then renamed).
void draw_picture(const Picture& pic, const std::string& path);

void render_png(const step::Simulation& sim, const std::string& path, const std::string& title,
                int width_px = 1600);

}  // namespace claydem::io
