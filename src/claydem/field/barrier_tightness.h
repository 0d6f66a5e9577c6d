// claydem::field::BarrierTightness -- whether the cap cover's clay layer still seals, and what
// holds the seal: its cracks' apertures, the flow through the barrier and the layer under it
// (analysis/barrier_flow.h), and the seal's ligament (analysis/seal_ligament.h), for the
// cap-cover analysis (field/cap_cover.h).
//
// Every clay-clay bond that broke is a crack segment: at the mid-point of its two discs'
// reference positions (the lift's start), along the line perpendicular to the bond, of length
// (r_i + r_j) / sqrt(3) (the face between two touching discs of a hexagonal packing); its
// mechanical gap is the gap between the two disc surfaces now (0 while they touch), its
// hydraulic aperture the aperture law's (analysis/hydraulic_aperture.h) of that gap and of
// the clay's stress across it. Where the barrier has come off the layer under it, the gap
// between the two (per flow column, against the reference) is a channel along the barrier's
// bottom face. The flow grid covers the clay's reference layer with cells of
// flow_cell_diameters mean clay diameters, and the layer under it down to its reference
// bottom (the drained base). The barrier stops sealing when k_eq passes
// tightness_threshold_m_per_s.
#pragma once
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "claydem/analysis/barrier_flow.h"
#include "claydem/analysis/packing_dual.h"
#include "claydem/analysis/seal_ligament.h"
#include "claydem/io/table.h"
#include "claydem/scenario/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::field {

// The seal's ligament is searched for with stretches up to this many mean clay diameters
// (analysis::seal_ligament: exact below it, an upper bound above).
inline constexpr double kLigamentSearchGrains = 6.0;

// The particles' positions now, by id (the reference a movement's analysis takes at its start).
inline void positions_by_id(const step::Simulation& sim, std::vector<double>& x,
                            std::vector<double>& y) {
  const auto& p = sim.particles;
  x.assign(p.size(), 0.0);
  y.assign(p.size(), 0.0);
  for (size_t i = 0; i < p.size(); ++i) {
    x[p.id[i]] = p.x[i];
    y[p.id[i]] = p.y[i];
  }
}

class BarrierTightness {
 public:
  explicit BarrierTightness(const scenario::CapCoverSpec& spec) : spec_(spec) {}
  // The reference state: the clay layer's box and mean diameter (positions by particle id).
  void set_reference(const step::Simulation& sim, const std::vector<double>& ref_x,
                     const std::vector<double>& ref_y);
  bool ready() const { return ready_; }

  struct Reading {
    analysis::FlowResult flow;
    analysis::SealLigament seal;
    std::vector<analysis::CrackSegment> segments;  // every broken clay bond (hydraulic aperture)
    std::vector<double> gap;                       // and its mechanical gap, m
    std::vector<int32_t> failure;       // and its clay failure (in the events' order; -1: unbonded)
    std::vector<double> normal_stress;  // and the clay's stress across it, Pa (compression > 0)
    std::vector<std::pair<int32_t, int32_t>> ids;   // and its two discs' ids
    std::vector<analysis::CrackSegment> interface;  // channels along the bottom face (gaps)
    int open = 0;                                   // segments with a gap > 0
    int opened_unbonded = 0;                        // of them, faces that were not bonded
    int interface_channels = 0;                     // flow columns where the barrier came off
    double max_aperture = 0.0, max_aperture_top = 0.0, max_aperture_bottom = 0.0;  // gaps, m
    double max_hydraulic_aperture = 0.0, max_interface_gap = 0.0;                  // m
  };
  // The current state's cracks, flow and seal (ready() must hold); `without`: the flow is
  // solved again without the seal's ligament (seal.k_eq_without); `stresses`: the clay's
  // stress across each segment (always with a closure law).
  Reading read(const step::Simulation& sim, bool without = true, bool stresses = false) const;
  // The cracks and the flow alone (seal left empty).
  Reading read_flow(const step::Simulation& sim) const;
  // The drained base's reference height (the bottom of the layer under the barrier, or the
  // barrier's bottom face where none lies under it), m.
  double drained_base_y() const { return grid_.y0 - options_.below.thickness_m; }
  // The flow of the same cracks under another aperture law (the verdict's sensitivity).
  double k_eq_with(const Reading& r, const analysis::HydraulicApertureLaw& law) const;
  double grain() const { return dmean_; }
  const analysis::FlowGrid& grid() const { return grid_; }
  // The flow along each segment for 1 m of head (m^3/s per m of profile): the largest along
  // any of its pieces.
  std::vector<double> segment_flows(const Reading& r) const { return r.flow.segment_flow; }
  // Each segment's crack (-1: none, an opened unbonded face among them) from each clay
  // failure's (crack_of: analysis::find_cracks' over the clay failures in the events' order).
  std::vector<int> segment_cracks(const Reading& r, const std::vector<int>& crack_of) const;
  // Per crack (crack_of as above): broken bonds and opened faces,
  // open segments, length, mean (length-weighted) and largest aperture, orientation
  // (degrees from the faces), mean x, reference y range, flow.
  nlohmann::json crack_list(const Reading& r, const std::vector<int>& crack_of,
                            const std::vector<double>& q) const;
  // crack_segments.csv: every segment with its gap, hydraulic aperture, flow and crack (-1:
  // none; -2: a channel along the barrier's bottom face).
  std::string segments_csv(const Reading& r, const std::vector<int>& crack_of,
                           const std::vector<double>& q) const;
  // summary.json's keys of the barrier at the end (`final`), with the displacement at which
  // it stopped sealing from history.csv (`history`: its lift-stage rows), and the report's
  // line.
  nlohmann::json summary(const Reading& final, const io::Table& history,
                         std::string& report_line) const;
  // The seal of a reading: its ligament (m, in grains, its stretches), k_eq without it and
  // the verdict ("sealing", "not sealing", "limited by resolution").
  nlohmann::json seal_json(const Reading& r) const;
  std::string report_lines(const Reading& final, double lost, double end,
                           const std::string& verdict) const;
  nlohmann::json aperture_law_sensitivity(const Reading& final) const;

 private:
  // the cracks, the interface's channels and the flow (read's and read_flow's common part)
  Reading flow_of(const step::Simulation& sim, bool stresses) const;
  // set_reference's parts
  void set_interface(const step::Simulation& sim, const std::vector<int32_t>& by_id,
                     const std::vector<double>& ref_x, const std::vector<double>& ref_y,
                     double cell);
  void set_faces(const step::Simulation& sim, const std::vector<int32_t>& by_id,
                 const std::vector<double>& ref_x, const std::vector<double>& ref_y);
  void set_interface_gaps(const step::Simulation& sim, const std::vector<double>& ref_y);
  scenario::CapCoverSpec spec_;
  bool ready_ = false;
  analysis::FlowGrid grid_{};
  analysis::FlowOptions options_{};
  double dmean_ = 0.0;
  // the interface: per flow column, the barrier's bottom-row discs and the top-row particles
  // of the layer under it (by id), and their reference gap
  std::vector<std::vector<int32_t>> bottom_ids_, below_ids_;
  std::vector<double> ref_gap_;
  // the mechanical gaps and the clay's stress across each segment, for a law
  std::vector<analysis::CrackSegment> with_law(const Reading& r,
                                               const analysis::HydraulicApertureLaw& law) const;
  double plate_x0_ = 0.0, plate_x1_ = 0.0;
  std::vector<double> ref_x_, ref_y_;
  // the faces between neighbour clay discs (analysis/packing_dual.h), in its edges' order
  struct Face {
    int32_t id_i = 0, id_j = 0;    // particle ids
    analysis::CrackSegment seg{};  // the crack's reference geometry (aperture 0)
    double gap_ref = 0.0;          // the gap between the two discs at the reference, m
    double stretch_max = 0.0;      // the stretch of a bond between them at failure, m
    bool bonded = false;           // bonded at the reference
  };
  analysis::PackingDual dual_;
  std::vector<Face> faces_;
  std::vector<int32_t> clay_index_;  // particle id -> index among the clay discs (-1 none)
};

}  // namespace claydem::field
