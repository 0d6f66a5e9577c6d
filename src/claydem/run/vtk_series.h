// claydem::run::VtkSeries -- ParaView output of a run as an observer of the stage loop: a
// VTK frame (vtk/particles_N.vtp, contacts_N.vtp, walls_N.vtp) every `every` steps, at
// the end of each stage and of the run, and the .pvd collections (particles.pvd,
// contacts.pvd, walls.pvd) that list them with their times. The list of frames so far is
// part of a checkpoint; a resumed run copies the frames already written from the
// checkpoint's folder.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "claydem/core/bytes.h"
#include "claydem/io/output_dir.h"
#include "claydem/run/stage_loop.h"

namespace claydem::run {

class VtkSeries : public StageObserver {
 public:
  VtkSeries(const io::OutputDir& dir, int64_t every) : dir_(dir), every_(every) {}
  void going_on(StageView& v) override {
    if (every_ > 0 && v.sim.step_count % every_ == 0) frame(v.sim);
  }
  // A frame of the current state (at most one per step; none when every <= 0).
  void frame(const step::Simulation& sim);
  void write_pvds() const;
  size_t frames() const { return frames_.size(); }
  int64_t every() const { return every_; }

  void save_state(core::ByteWriter& w) const;
  // Takes the saved interval when this run gives none; copies the saved frames from
  // `from_dir`, naming those no longer there in `missing`.
  void load_state(core::ByteReader& r, const std::string& from_dir, std::string& missing);

 private:
  const io::OutputDir& dir_;
  int64_t every_;
  int32_t index_ = 0;
  int64_t last_step_ = -1;
  std::vector<std::pair<double, std::array<std::string, 3>>> frames_;  // time, files
};

}  // namespace claydem::run
