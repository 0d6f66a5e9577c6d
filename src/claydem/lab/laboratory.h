// claydem::lab laboratory -- the virtual laboratory: biaxial, unconfined compression,
// direct tension and Brazilian tests of one ERDF sample, and their macro parameters.
//
// A scenario with a [lab] section (scenario::LabSpec) and exactly one [[erdf]] sample runs:
//   1. preparation: the ERDF sample in its box, four frictionless line walls of the
//      platen material on the box sides, all servo-controlled to the ERDF stress until
//      the unbalanced-force ratio is below 1e-3 ("stabilise"); bonds installed on every
//      touching pair of the sample material when its pair law has a failure rule;
//   2. each test on its own copy of the prepared sample (so every test sees the same
//      packing and bonds):
//      biaxial(P)  all walls servo to P (targets P x current side length, every step),
//                  then top and bottom platens approach at the strain rate while the
//                  lateral walls stay servo-controlled to P x current height;
//                  sigma1 = mean platen force / current width, sigma3 = mean lateral
//                  force / current height, strains from wall positions, the Love-Weber
//                  mean stress of the interior (one largest diameter from the walls)
//                  alongside;
//      unconfined  lateral walls removed, platens held at the seating stress while the
//                  sample relaxes, then compression; stress = platen force / initial
//                  width; lateral strain from the mean x of the particles of the two
//                  outer bands (one largest diameter wide);
//      tension     all walls removed; the particles of a top and a bottom band
//                  (grip_band_diameters mean diameters) gripped: held, relaxed, then
//                  moved apart rigidly; stress = mean grip reaction / width, strain =
//                  grip separation / free length between the grips;
//      brazilian   the disc of diameter D = box side carved from the sample (particles
//                  wholly inside), bonds re-installed, relaxed free, then squeezed
//                  between two platens; Rt = 2 F / (pi D H), H = 1.
//   3. figures (analysis::analyse_curve): initial tangent modulus, Poisson's ratio, peak
//      and strain at peak, tensile strength; for three or more biaxial pressures the
//      Mohr-Coulomb fit (analysis::fit_mohr_coulomb) of the failure states.
// Outputs: summary.json (sample, stages, per-test figures, top-level macro keys),
// sample.png, and per test a folder with history.csv, stress_strain.png, events.csv,
// final.png; for biaxial series biaxial_curves.png, biaxial_volumetric.png, mohr.png.
// Loading rate: strain_rate_per_s, or derived from the target inertial number
// I = rate d_mean sqrt(rho / sigma_ref); the measured I of each test is reported and a
// test above 1e-3 (not quasi-static) gets a warning.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "claydem/io/output_dir.h"
#include "claydem/run/run_types.h"
#include "claydem/scenario/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::lab {

// Quasi-static bound on the inertial number (GDR MiDi 2004: I < 1e-3 is the
// quasi-static regime of dense granular flow).
inline constexpr double kQuasiStaticInertialNumber = 1e-3;

run::RunReport run_lab(const scenario::Scenario& sc, const run::RunOptions& opt);

// The laboratory as a library: the sample generated and prepared once (construction:
// ERDF, platens, stabilisation, bonds), then any number of test series on copies of it,
// each with its own micro parameter values (calibration reuses one sample, so the noise
// is the model's, not the packing's).
class Laboratory {
 public:
  Laboratory(const scenario::Scenario& sc, const run::RunOptions& opt);
  ~Laboratory();
  Laboratory(const Laboratory&) = delete;
  Laboratory& operator=(const Laboratory&) = delete;

  // The prepared sample (platens on, bonds installed).
  const step::Simulation& sample() const;
  // Runs the scenario's tests on a copy of the sample with the contact laws of `laws`
  // (the same scenario with other material / pair values: stiffness, friction,
  // adherences; same particles), writing each test's folder under dir/prefix. Returns the
  // summary (sample, loading, tests, macro keys at the top level, stages, warnings).
  nlohmann::json run_tests(const scenario::Scenario& laws, io::OutputDir& dir,
                           const std::string& prefix) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace claydem::lab
