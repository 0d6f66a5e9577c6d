// claydem::run::History -- history.csv of a stage run and its energy balance, as an observer
// of the stage loop.
//
// A row every `history_every` steps of a stage and at its end: step, time, stage, dt, the
// energies, the balance error, the unbalanced ratio, contacts, bonds, failures, each wall's
// force and displacement, then the columns of every HistoryColumns source (the cap-cover
// analysis). Every `check_every` steps the balance is checked: energy created from nothing
// (the balance gains more than a quarter of all the energy exchanged) is an unstable
// integration, stopped with a RunError naming the timestep, before positions become
// non-finite.
//
// Balance: K + U + P + dissipated (local and viscous damping, friction slip, the springs of
// bonds that broke open) - work of the walls stays equal to its value at the first row, plus
// the strain energy of bonds installed across a gap since (bonds_installed): that is work
// of the installation, not an error.
#pragma once
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "claydem/core/bytes.h"
#include "claydem/run/stage_loop.h"

namespace claydem::run {

// A source of extra history.csv columns.
class HistoryColumns {
 public:
  virtual ~HistoryColumns() = default;
  virtual void history_header(std::ostream& out) const = 0;  // ",name,name..."
  virtual void history_row(std::ostream& out, const step::Simulation& sim) const = 0;
};

// The energy balance's reference and last reading (carried by checkpoints).
struct Balance {
  double e0 = 0.0, p0 = 0.0;
  bool have_e0 = false;
  double last_error = 0.0, last_scale = 0.0;
  // The balance error relative to the energy that changed hands (kinetic, strain,
  // dissipated, walls' work, change of potential): 0 when nothing happened.
  double relative_error() const;
  // Reads this step's energies into the balance (the first call sets the reference).
  void update(const step::Energies& e);
};

class History : public StageObserver {
 public:
  History(std::string where, std::vector<const HistoryColumns*> extra)
      : where_(std::move(where)), extra_(std::move(extra)) {}
  // Opens `path`: a fresh file with its header, or one holding `earlier` (a resumed run's
  // rows so far). Never opened, it writes no rows and checks the balance only (the Python
  // module's stages).
  void open(const std::string& path, const step::Simulation& sim, const std::string& earlier);
  // The stage's intervals; `stable_dt` for the blow-up message.
  void set_stage(int64_t history_every, int64_t check_every, double stable_dt) {
    every_ = history_every;
    check_every_ = check_every;
    stable_dt_ = stable_dt;
  }
  void bonds_installed(double energy) {
    if (balance.have_e0) balance.e0 += energy;
  }
  std::string after_step(StageView& v) override;
  void stage_ends(StageView& v, const StopReason&) override {
    if (v.n % every_ != 0) row(v.sim, v.name, v.energies());
  }
  // Flushes (throws naming the file when it cannot be written) and returns the file so far.
  std::string text_so_far();
  // Closes the file; `check`: throws naming it when it could not be written.
  void close(bool check = true);

  Balance balance;

 private:
  void header(const step::Simulation& s);
  void row(const step::Simulation& s, const std::string& stage, const step::Energies& e);
  void check_energy(const step::Simulation& s, const step::Energies& e);
  std::string where_, path_;
  std::vector<const HistoryColumns*> extra_;
  std::ofstream out_;
  int64_t every_ = 1, check_every_ = 1;
  double stable_dt_ = 0.0;
};

}  // namespace claydem::run
