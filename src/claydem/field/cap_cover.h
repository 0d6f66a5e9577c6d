// claydem::field::CapCoverReport -- the analysis of the cap-cover bursting test (the
// paper's Figures 7-9): plate load against plate displacement, first crack, crack depth
// through the clay layer, snapshots, and a one-screen report against paper and field.
//
// Definitions (docs/cap_cover.md):
//  * plate load (kPa) = vertical force of the particles on the plate per metre of profile
//    / plate width / 1000, averaged over each millimetre of plate displacement;
//  * reference state = the model at the start of the lift stage; failures are located at
//    the reference positions of their two particles (material coordinates);
//  * a crack = a set of clay-clay bond failures linked pairwise closer than
//    crack_link_diameters (default 2) x the mean clay diameter, with at least
//    crack_min_bonds members (cracks.csv lists every failure with its crack);
//    the first crack is the earliest failure of the first set to reach that size, and
//    first_crack_displacement_m is the plate displacement at that failure (isolated failures
//    that never grow into a crack are not the first crack);
//  * crack depth ratio = vertical extent of a crack in the reference clay layer (plus one
//    mean diameter) / layer thickness, at most 1; the barrier loses tightness when a crack
//    comes within one mean diameter of both the bottom and the top of the layer.
#pragma once
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "claydem/analysis/cracks.h"
#include "claydem/field/barrier_tightness.h"
#include "claydem/io/output_dir.h"
#include "claydem/io/render_png.h"
#include "claydem/run/run_history.h"
#include "claydem/run/run_part.h"
#include "claydem/run/stage_loop.h"
#include "claydem/scenario/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::field {

// An observer of the run's stages (the lift stage's start is the reference state; each step
// samples the load and takes the crack frames) and a source of history.csv columns.
class CapCoverReport : public run::RunPart, public run::HistoryColumns {
 public:
  CapCoverReport(const scenario::CapCoverSpec& spec, const io::OutputDir& dir);
  // As a part of a stage run (run/run_part.h): an analysis, seeing each step first.
  std::string_view name() const override { return "cap_cover"; }
  const run::HistoryColumns* history_columns() const override { return this; }
  void load_state(core::ByteReader& r, const step::Simulation& sim, const std::string& from_dir,
                  std::string& missing) override {
    load_state(r, from_dir, missing);
    if (!consistent_with(sim)) throw core::TruncatedError("inconsistent cap-cover state");
  }
  void flush() override { draw_frames(); }
  // The analysis' figures, files and report.txt into the run's summary and report.
  void finish(const step::Simulation& sim, run::RunEnd& end) override;
  void stage_begins(run::StageView& v) override { stage_started(v.sim, v.name); }
  std::string after_step(run::StageView& v) override {
    observe(v.sim);
    return {};
  }
  // "plate displacement 12.3 cm" once the movement has begun
  std::string progress(const run::StageView& v) const override;
  void history_header(std::ostream& out) const override;
  void history_row(std::ostream& out, const step::Simulation& sim) const override;
  // Analysis, plots, report.txt; returns the figures for summary.json and the text report.
  nlohmann::json analyse(const step::Simulation& sim, std::string& text);
  // Checkpoints: the analysis state (curve so far, reference positions, frames). Loading
  // copies the frames already drawn from the folder of the checkpoint (`from_dir`) into
  // this run's folder; a frame that is no longer there is reported in `missing`.
  // Crack frames are taken as pictures (io::Picture) and drawn later, as many at once as
  // the run has threads: this draws those taken so far. Called after a step once as many
  // are taken as the run has threads, and before a checkpoint (whose frames must exist),
  // at a stage's start, by finish() and when a run fails (its last frames).
  void draw_frames();
  void save_state(core::ByteWriter& w) const override;
  void load_state(core::ByteReader& r, const std::string& from_dir, std::string& missing);
  // The loaded state fits the model: reference positions for every particle id (once the
  // lift started), event displacements no more than the events.
  bool consistent_with(const step::Simulation& sim) const {
    return (!lifted_ || ref_x_.size() == sim.particles.size()) &&
           event_disp_.size() <= sim.events.size() && spec_.plate_wall >= 0 &&
           static_cast<size_t>(spec_.plate_wall) < sim.walls.size();
  }

 private:
  void stage_started(const step::Simulation& sim, const std::string& stage);
  void observe(const step::Simulation& sim);  // after each step
  double load_kPa(const step::Simulation& sim) const;
  double displacement(const step::Simulation& sim) const;
  // The reference clay layer: its bottom and top (m) and its discs' mean diameter.
  struct Layer {
    double bottom = 1e300, top = -1e300, dmean = 0.0;
  };
  Layer clay_layer(const step::Simulation& sim) const;
  // The clay-clay failures so far in time order, at reference positions (in `sand`, the
  // failures that involve the sand).
  std::vector<analysis::Failure> clay_failures(const step::Simulation& sim,
                                               int64_t* sand = nullptr) const;
  // first_crack.png: the state at the first crack's earliest failure (at most
  // kCandidates states taken when clay bonds broke, one per half millimetre, until a crack
  // is confirmed); its displacement, or -1 when none was drawn
  void take_first_crack_candidate(const step::Simulation& sim, double d);
  void write_cracks_csv(const std::vector<analysis::Failure>& f,
                        const std::vector<int>& crack_of) const;
  nlohmann::json load_figures() const;
  nlohmann::json shear_damage(const step::Simulation& sim,
                              const std::vector<analysis::Failure>& f) const;
  std::string barrier_figures(const step::Simulation& sim, const std::vector<int>& crack_of,
                              nlohmann::json& out);
  double draw_first_crack(const step::Simulation& sim, const analysis::Cracks& cr,
                          const std::vector<analysis::Failure>& f,
                          const std::vector<size_t>& event_of);

  scenario::CapCoverSpec spec_;
  const io::OutputDir& dir_;
  mutable BarrierTightness flow_{spec_};  // (its reference is rebuilt after a resume)
  bool lifting_ = false, lifted_ = false;
  double y0_plate_ = 0.0;
  double weight_kPa_ = 0.0;
  std::vector<double> ref_x_, ref_y_;  // by particle id
  std::vector<double> event_disp_;     // plate displacement at each event
  std::vector<double> curve_d_, curve_load_;
  double acc_load_ = 0.0;
  int64_t acc_n_ = 0;
  double next_sample_ = 0.0;
  double next_frame_ = 0.0;
  int frame_ = 0;
  std::vector<std::pair<double, std::string>> frames_;        // displacement, file
  std::vector<std::pair<io::Picture, std::string>> pending_;  // taken, not drawn: file
  struct Candidate {
    double d, load;
    io::Picture picture;
  };
  // (not in checkpoints: a run resumed before its first crack draws the next frame)
  std::vector<Candidate> candidates_;
  size_t events_seen_ = 0;
  bool crack_seen_ = false;
};

}  // namespace claydem::field
