// claydem::lab::BarrierTightness -- whether the cap cover's clay layer still seals: its
// cracks' apertures and the layer's equivalent vertical conductivity (the flow model of
// analysis/barrier_flow.h), for the cap-cover analysis (lab/cap_cover.h).
//
// Every clay-clay bond that broke is a crack segment: at the mid-point of its two discs'
// reference positions (the lift's start), along the line perpendicular to the bond, of length
// (r_i + r_j) / sqrt(3) (the face between two touching discs of a hexagonal packing), open by
// the gap between the two disc surfaces now (0 while they touch). The flow grid covers the
// clay's reference layer with cells of flow_cell_diameters mean clay diameters; the intact
// clay has clay_conductivity_m_per_s. The barrier stops sealing when k_eq passes
// tightness_threshold_m_per_s.
#pragma once
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "claydem/analysis/barrier_flow.h"
#include "claydem/io/table.h"
#include "claydem/spec/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::lab {

class BarrierTightness {
 public:
  explicit BarrierTightness(const spec::CapCoverSpec& spec) : spec_(spec) {}
  // The reference state: the clay layer's box and mean diameter (positions by particle id).
  void set_reference(const step::Simulation& sim, const std::vector<double>& ref_x,
                     const std::vector<double>& ref_y);
  bool ready() const { return ready_; }

  struct Reading {
    analysis::FlowResult flow;
    std::vector<analysis::CrackSegment> segments;  // every broken clay bond
    int open = 0;                                  // segments with an aperture > 0
    double max_aperture = 0.0, max_aperture_top = 0.0, max_aperture_bottom = 0.0;  // m
  };
  // The current state's cracks and flow (ready() must hold).
  Reading read(const step::Simulation& sim) const;
  // The flow along each segment for 1 m of head across the layer (m^3/s per m of profile):
  // its share of its cell's conductivity in each direction times the flow the cell passes.
  std::vector<double> segment_flows(const Reading& r) const;
  // Per crack (crack_of: each segment's crack from analysis::find_cracks, -1 none): bonds,
  // open segments, length, mean (length-weighted) and largest aperture, orientation
  // (degrees from the faces), mean x, reference y range, flow.
  nlohmann::json crack_list(const Reading& r, const std::vector<int>& crack_of,
                            const std::vector<double>& q) const;
  // crack_segments.csv: every segment with its aperture, flow and crack.
  std::string segments_csv(const Reading& r, const std::vector<int>& crack_of,
                           const std::vector<double>& q) const;
  // summary.json's keys of the barrier at the end (`final`), with the displacement at which
  // it stopped sealing from history.csv (`history`: its lift-stage rows), and the report's
  // line.
  nlohmann::json summary(const Reading& final, const io::Table& history,
                         std::string& report_line) const;

 private:
  spec::CapCoverSpec spec_;
  bool ready_ = false;
  analysis::FlowGrid grid_{};
  double dmean_ = 0.0;
  double plate_x0_ = 0.0, plate_x1_ = 0.0;
  std::vector<double> ref_x_, ref_y_;
};

}  // namespace claydem::lab
