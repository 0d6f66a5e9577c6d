// claydem::field::QuasiStaticWatch -- how far a moving-base run (a cover's plate, trapdoor,
// trough or heave; any [cap_cover] run) is from equilibrium while its base moves, at each
// row of history.csv:
//  * the force balance: the vertical reactions R of every wall (the base, the moving part,
//    the sides) against the weight W of every particle (the surcharge's ballast included),
//    departure |R - W| / W (0 in static equilibrium; what damping or inertia carries
//    shows here: the grains over a lowering trapdoor that are still falling, the local
//    damping's share of a moving grain's weight);
//  * the kinetic energy against the strain energy stored in the contacts and bonds, K / U
//    (the base's own motion gives the grains that ride with it kinetic energy too, so this
//    one does not vanish at a finite speed: it falls as the square of the speed).
// A reading of one row is noisy (contact forces chatter, a crack releases its energy in a
// burst), so the headline is a window's mean, as the loads are: the rows are grouped by
// the base's displacement into windows of kWindow_m, and quasi_static_error_max is the
// largest window mean of the force departure during the movement (with where it is, the
// largest single row, the mean of all rows and the largest K / U), against
// quasi_static_tolerance: a run beyond it says so in report.txt and in summary.json's
// warnings.
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "claydem/run/run_history.h"
#include "claydem/run/run_part.h"
#include "claydem/scenario/scenario.h"

namespace claydem::field {

// The total weight of the particles (N per metre of profile): free discs and clusters, each
// counted once, under the scenario's gravity.
double particles_weight(const step::Simulation& sim);
// The vertical force the particles put on all walls together, upwards positive (N/m).
double walls_reaction(const step::Simulation& sim);

class QuasiStaticWatch : public run::RunPart, public run::HistoryColumns {
 public:
  explicit QuasiStaticWatch(const scenario::Scenario& sc);
  std::string_view name() const override { return "quasi_static"; }
  const run::HistoryColumns* history_columns() const override { return this; }
  void stage_begins(run::StageView& v) override;
  std::string after_step(run::StageView& v) override;
  void stage_ends(run::StageView& v, const run::StopReason&) override;
  void history_header(std::ostream& out) const override;
  void history_row(std::ostream& out, const step::Simulation& sim) const override;
  void save_state(core::ByteWriter& w) const override;
  void load_state(core::ByteReader& r, const step::Simulation& sim, const std::string& from_dir,
                  std::string& missing) override;
  void finish(const step::Simulation& sim, run::RunEnd& end) override;

  static constexpr double kWindow_m = 0.01;  // of the base's displacement
  // The readings so far (tests).
  struct Readings {
    int64_t rows = 0;                // history rows read during the movement
    double force_error_peak = 0.0;   // largest |R - W| / W of one row
    double force_error_sum = 0.0;    // for the mean
    double kinetic_ratio_max = 0.0;  // largest K / U
    // per window of the displacement (k: [k, k + 1) x kWindow_m): sum and count
    std::vector<double> window_sum;
    std::vector<int64_t> window_rows;
    // The largest window mean (windows of at least 3 rows; else of any), and the middle of
    // its window (m).
    std::pair<double, double> largest_window() const;
  };
  const Readings& readings() const { return r_; }

 private:
  void sample(run::StageView& v);
  double displacement(const step::Simulation& sim) const;

  const scenario::CapCoverSpec& spec_;
  double tolerance_;
  std::string slow_down_;  // how to slow this scenario's base, for the warning
  int64_t every_ = 0;      // the movement stage's history interval
  bool moving_ = false;
  double weight_ = 0.0, y0_ = 0.0;
  double last_force_error_ = 0.0, last_kinetic_ratio_ = 0.0;
  bool have_last_ = false;
  Readings r_;
};

}  // namespace claydem::field
