// claydem::field water in the cracks -- a ponded head of water on a cover loading the open
// cracks of its barrier ([water], docs/cover.md, "Water in the cracks").
//
// A face is a clay-clay bond that broke: it lies between the two disc surfaces, across the
// line of their centres, (r_i + r_j) / sqrt(3) long (the face of two touching discs of a
// hexagonal packing, as the barrier's flow model takes it). Faces whose ends come closer
// than the join distance (crack_join_diameters mean clay diameters) join. Its pressure:
// * hydrostatic ([water] pressure = "hydrostatic", the default; a crack fills at once, the
//   head losses neglected): p = rho_w g (y_s + h - y), y_s the cover's surface (its highest
//   particle in the column two mean diameters wide around the face), h the ponded head, y the
//   face's centre. It gets into a face that is open (its discs no longer touch), or closed
//   with p times the face's length above the normal force of its discs' contact (hydraulic
//   fracturing: the water parts what presses together less than it pushes). It fills every
//   face it gets into, from those that end within the join distance and half a grain of the
//   barrier's top surface (the highest clay disc of the column) along the joins;
// * from the steady seepage ("seepage"): the barrier's flow model solved with its cracks at
//   every update gives each face its head (field/crack_seepage.h): the head losses along the
//   cracks and through the clay, water in a buried crack at its pores' pressure, none in a
//   crack that drains into the layer under the barrier. It gets into a face as above.
// Each face in water pushes its two discs apart with p times its length, along the line of
// their centres, while its gap is at most its length (wider, its two discs no longer bound
// one crack: the water surrounds each, and its pressure on each sums to nothing; the water
// still passes it on to the faces beyond); a crack the water does not reach carries nothing.
// The forces are held on the model (Simulation::set_applied_forces) and updated every
// update_every steps of the movement; their work enters the energy balance
// (Energies::applied_work).
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "claydem/field/barrier_tightness.h"
#include "claydem/field/crack_seepage.h"
#include "claydem/run/run_history.h"
#include "claydem/run/run_part.h"
#include "claydem/scenario/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::field {

struct CrackFace {
  int32_t id_i = -1, id_j = -1;  // the two discs (stable ids)
  double cx = 0.0, cy = 0.0;     // centre, m
  double nx = 0.0, ny = 0.0;     // unit normal, from disc i to disc j
  double length = 0.0;           // m
  bool open = false;             // its discs no longer touch
  double gap = 0.0;              // between the two discs' surfaces, m (< 0: overlapping)
  double contact_force = 0.0;    // closed: their contact's normal force, N/m
  bool wet = false;              // the water has got in
  double pressure = 0.0;         // Pa (0 when dry)
};

struct WaterLoading {
  std::vector<CrackFace> faces;  // every broken clay face, open or closed
  std::vector<double> fx, fy;    // the forces by particle id, N/m
  int wet_faces = 0;             // faces in water that push their discs apart
  double wet_length = 0.0;       // m of them
  double force = 0.0;            // sum of p x length over the wet faces, N/m
  // the shallowest and the deepest face in water, below the clay's top over its thickness
  // (in its column; -1: none)
  double wet_depth_min = -1.0, wet_depth_max = -1.0;
};

// The open faces of the clay (material `clay`) and, with the water at head `head_m` over
// the cover's surface, their pressures and the forces on their discs: hydrostatic from the
// barrier's top surface along the joins, or, given `seepage` (field/crack_seepage.h), the
// steady seepage's at each face.
WaterLoading water_loading(const step::Simulation& sim, int32_t clay, double head_m, double density,
                           double join_diameters,
                           const std::vector<FaceSeepage>* seepage = nullptr);

class WaterLoadPart : public run::RunPart, public run::HistoryColumns {
 public:
  explicit WaterLoadPart(const scenario::Scenario& sc);
  std::string_view name() const override { return "water"; }
  const run::HistoryColumns* history_columns() const override { return this; }
  void stage_begins(run::StageView& v) override;
  void before_step(run::StageView& v) override;
  void history_header(std::ostream& out) const override;
  void history_row(std::ostream& out, const step::Simulation& sim) const override;
  void save_state(core::ByteWriter& w) const override;
  void load_state(core::ByteReader& r, const step::Simulation& sim, const std::string& from_dir,
                  std::string& missing) override;
  void finish(const step::Simulation& sim, run::RunEnd& end) override;

 private:
  void update(step::Simulation& sim);
  bool seepage() const;

  const scenario::WaterSpec& water_;
  const scenario::CapCoverSpec& spec_;
  // pressure = "seepage": the barrier's flow model, on the positions (by id) at the
  // movement's start
  BarrierTightness tightness_;
  std::vector<double> ref_x_, ref_y_;
  bool moving_ = false;
  int64_t updates_ = 0;
  int wet_faces_ = 0, wet_faces_max_ = 0;
  double force_ = 0.0, force_max_ = 0.0, wet_length_max_ = 0.0;
  double depth_min_ = -1.0, depth_max_ = -1.0;  // over the run (-1: no face in water)
};

}  // namespace claydem::field
