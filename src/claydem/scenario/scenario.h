// claydem::scenario -- the scenario a run works on, as plain data (no parsing here).
//
// io/ reads TOML files into these types (io/scenario_reader.h) and writes results out of
// them; lab/, calibrate/ and the Python module run them. Every value is already checked
// against the key table (io/keys.cpp) when it gets here: units as in the key names (SI).
// Names (materials, walls) are resolved to indices by the reader.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "claydem/analysis/hydraulic_aperture.h"
#include "claydem/contact/laws.h"
#include "claydem/core/material.h"
#include "claydem/core/walls.h"
#include "claydem/generate/erdf.h"
#include "claydem/scenario/base_movement.h"
#include "claydem/scenario/input_error.h"

namespace claydem::scenario {

struct PairSpec {
  int32_t a = 0, b = 0;
  bool contact_stiffness = false;  // kn/ks given as contact stiffnesses (else series)
  double kn = 0.0, ks = 0.0;
  std::optional<double> mu;
  contact::BondRule rule = contact::BondRule::kNone;
  double an = 0.0, as = 0.0, damping_ratio = 0.0;
  contact::LawTerms terms;  // the law's opt-in terms (contact/laws.h; defaults: off)
  int line = 0;
};

struct DiscSpec {
  double x, y, r;
  int32_t material;
  double vx = 0.0, vy = 0.0, omega = 0.0;
  // where it was defined, for messages: "FILE:LINE: what" (what = "disc[3]", ...)
  std::string origin;
};

struct ClusterSpec {
  std::vector<double> x, y, r;  // member discs, world coordinates
  int32_t material;
  double vx = 0.0, vy = 0.0, omega = 0.0;
};

struct ErdfLayerSpec {
  generate::ErdfSpec spec;
  int32_t material = 0;
  // > 0: the sample's particles get the density that makes them weigh this under the
  // scenario's gravity, N per metre of profile (a cover's surcharge ballast); the material's
  // density is set to it
  double weight_N_per_m = 0.0;
  std::string where;  // "FILE:LINE: erdf[k]" for messages
};

// The seed of the k-th generated sample of a scenario of seed `seed`.
inline uint64_t erdf_seed(uint64_t seed, size_t k) {
  return seed * 1000003ull + 7919ull * (k + 1);
}

struct BondSpec {
  int32_t a = -1, b = -1;  // materials, -1 = any
  double gap_tolerance = 0.0;
};

struct WallControlSpec {
  int32_t wall = 0;
  bool servo = false;
  core::Vec2 velocity;
  double servo_force = 0.0, servo_max_speed = 0.0, servo_gain = 0.5;
  double ramp = 0.0;  // s to reach the velocity from the current one
};

struct StageSpec {
  std::string name;
  double local_damping = 0.7;
  double damping_mean_time = 0.0;  // s, step::Settings::damping_mean_time (0: off)
  int64_t max_steps = 0;           // 0 = no limit
  double max_time = 0.0;           // s, 0 = no limit
  int64_t min_steps = 0;
  double stop_unbalanced_ratio = 0.0;  // 0 = not used
  int64_t check_every = 100;
  int64_t history_every = 100;
  std::vector<BondSpec> bonds;
  std::vector<WallControlSpec> walls;
};

// The cap-cover bursting test's analysis ([cap_cover] section).

// A measured or published load-displacement curve (io/reference_curve reads it).
struct ReferenceCurve {
  std::string label, file;  // file: as given in the scenario
  std::vector<double> displacement_m, load_kPa;
};

struct CapCoverSpec {
  bool enabled = false;
  BaseMovement movement = BaseMovement::kPlate;
  // walls whose vertical force is the base load (empty: plate_wall alone); plate_wall is the
  // one whose displacement is the movement (the plate, the trapdoor, the trough's centre)
  std::vector<int32_t> moving_walls;
  int32_t plate_wall = -1;
  double plate_width = 0.0;      // m
  int32_t clay = -1, sand = -1;  // materials (sand -1: none)
  std::string lift_stage;
  int64_t crack_min_bonds = 5;
  double crack_link_diameters = 2.0;
  double frame_every = 0.01;                // m of plate displacement between snapshots (0: none)
  double clay_conductivity = 1e-9;          // intact clay, m/s
  double tightness_threshold = 1e-8;        // k_eq beyond it: the barrier no longer seals, m/s
  double flow_cell_diameters = 2.0;         // flow grid cell, mean clay diameters
  double below_conductivity = 1e-5;         // the layer under the barrier, m/s (0: drained face)
  double interface_conductivity = 0;        // the flow cells just under the barrier (0: as below)
  analysis::HydraulicApertureLaw aperture;  // mechanical gap -> hydraulic aperture
  double crack_join_diameters = 0.35;       // crack ends this close join, mean clay diameters
  double seal_min_grains = 3.0;             // a thinner seal: limited by the model's resolution
  // the walls' reactions may depart from the weight by this fraction during the movement
  // before the run says it is not quasi-static (field/quasi_static.h)
  double quasi_static_tolerance = 0.01;
  std::vector<ReferenceCurve> reference_curves;  // drawn in the load figure
};

// Water ponded on a cover ([water], field/water_load.h): its head over the cover's surface
// and whether it loads the barrier's open cracks.
enum class WaterPressure : uint8_t {
  kHydrostatic,  // from the surface down, in the cracks joined to the barrier's top
  kSeepage,      // the steady seepage through the barrier and its cracks at each face
};

struct WaterSpec {
  bool enabled = false;
  double head = 0.0;  // m of water over the surface
  bool load_cracks = false;
  WaterPressure pressure = WaterPressure::kHydrostatic;
  int64_t update_every = 100;  // steps between updates of the cracks' pressures
  double density = 1000.0;     // kg/m^3
};

// A virtual laboratory test series ([lab] section, lab/laboratory.h).
enum class LabTest : uint8_t { kBiaxial, kUnconfined, kTension, kBrazilian };

struct LabSpec {
  bool enabled = false;
  std::vector<LabTest> tests;
  std::vector<double> pressures_Pa;  // biaxial confining pressures
  int32_t platen = -1;               // material of the walls
  double strain_rate = 0.0;          // 1/s, 0 = from inertial_number
  double inertial_number = 1e-4;
  double max_axial_strain = 0.08, max_tensile_strain = 0.03, max_brazilian_strain = 0.04;
  double stop_below_peak_fraction = 0.5;
  double grip_band_diameters = 2.0;
  double seating_stress_Pa = 1e3;
  double modulus_fit_fraction = 0.3;
  double failure_strain = 0.0;  // 0 = peak
  double brazilian_crack_drop = 0.1;
  double local_damping = 0.7;
  int64_t rows = 1000;
  int64_t max_prepare_steps = 200000;
};

// A cover described as it is built ([cover], io/cover_reader.cpp, or Python):
// scenario::build_cover (cover_build.h) expands it into [[erdf]] boxes stacked bottom-up,
// the base and side walls, the settle and movement stages and the [cap_cover] analysis;
// this record of it goes into the summary.
struct CoverLayerSpec {
  std::string name;
  int32_t material = 0;
  double thickness = 0.0;  // m
  double porosity = 0.0;   // the generated layer's 2D porosity
  // the particles: `count` given, or from the mean diameter (m) when that is > 0
  int64_t count = 0;
  double mean_diameter = 0.0;
  // the generation's other settings (size distribution, clusters, ERDF controls); its box,
  // count, porosity and seed are the builder's
  generate::ErdfSpec generation;
  bool bonded = false, barrier = false;
  double bottom = 0.0;  // m, set by the builder (the layers stacked from y = 0)
  std::string where;    // "FILE:LINE: cover.layer[k]" of its table, for messages
};

struct CoverSpec {
  bool enabled = false;
  double width = 0.0;         // m, the profile between the side walls
  double surcharge_Pa = 0.0;  // carried by a ballast layer on the top face
  BaseMovement movement = BaseMovement::kPlate;
  std::string profile;                 // trough, heave: "cosine" | "gaussian" | "plateau"
  double edge_ramp = 0.0;              // m, the plateau's edge ramps
  double movement_width = 0.0;         // m: plate, trapdoor or trough width
  double movement_end = 0.0;           // m: the lift, or the largest settlement
  double speed = 0.0;                  // m/s of the plate, trapdoor or trough centre
  int64_t segments = 0;                // trough segments
  std::vector<CoverLayerSpec> layers;  // bottom-up (the ballast not included)
  // the layer that is the barrier, set by the builder: the one marked barrier, else the
  // one bonded layer
  int32_t barrier = -1;
  int32_t base_material = 0, side_material = 0;
  double ramp = 0.0;   // s, the base's speed ramp
  double skirt = 0.0;  // m, the plate's skirts or the trapdoor's pit walls
  double local_damping = 0.0;
  double damping_mean_time = 0.0;  // s, of the movement stage (step::Settings)
  double grain_scale = 1.0;        // every layer's grains this many times their size (read in)
  // the bonded layers' bonds installed before the settle stage (the layers as generated,
  // then loaded by their weight and the surcharge) instead of at the movement's start (on
  // the settled, loaded layers: the K0 state)
  bool bond_before_settling = false;
  int64_t settle_max_steps = 0, settle_min_steps = 0, history_every = 0;
  double settle_unbalanced_ratio = 0.0;
  std::string where;  // "FILE:LINE" of the [cover] table, for messages
  // what the builder added, so that a cover is built again in place: the ballast's
  // material (-1: none) and whether it wrote the title
  int32_t ballast_material = -1;
  bool title_generated = false;
};

struct Scenario {
  std::string file;  // path it was read from ("<built-in>" for the default)
  // What it was read from, so that a checkpoint can carry the scenario and a resumed run
  // parse the very same one: the TOML text, the folder of its relative paths, the --seed
  // and the --set KEY=VALUE overrides.
  std::string source_text, base_dir;
  std::optional<uint64_t> seed_override;
  std::vector<std::string> overrides;
  // values legal for their keys but far outside the physical range of their unit (the
  // reader's warnings: "FILE:LINE: key ... = ...: ..."), said by check and run
  std::vector<std::string> warnings;
  std::string title;
  uint64_t seed = 1;
  double timestep_safety = 0.2;
  double timestep = 0.0;  // > 0: forced
  double skin = 0.0;      // 0: derived (0.5 * smallest radius)
  core::Vec2 gravity{0.0, -9.81};
  int reorder_every = 10;
  std::vector<core::Material> materials;
  std::vector<PairSpec> pairs;
  std::vector<DiscSpec> discs;
  std::vector<ClusterSpec> clusters;
  std::vector<ErdfLayerSpec> erdf;  // generated when the model is built
  std::vector<core::Wall> walls;
  std::vector<StageSpec> stages;
  CapCoverSpec cap_cover;
  WaterSpec water;
  CoverSpec cover;
  LabSpec lab;
};

// A calibration targets file (claydem calibrate; calibrate/run_calibration.h). Two modes,
// decided by the scenario: a [lab] scenario (micro parameters: material, pair, check_seeds)
// or a stage scenario (stage = true, a back-analysis, calibrate/scenario_calibration.h:
// free parameters are --set addresses, targets summary.json keys, every evaluation runs
// every seed).
struct CalibrationTargetSpec {
  std::string quantity;  // a lab summary key; stage mode: a summary.json key (dotted path)
  double value = 0.0, weight = 1.0, tolerance = 0.05;
  double scale = 0.0;  // stage mode: > 0: misfit ((f - value) / scale)^2; 0: relative
  int line = 0;        // line of its [[target]] table (messages)
};
struct CalibrationFreeSpec {
  std::string parameter;  // kn, ks, an, as, mu, ...; stage mode: a --set address of a number
  double lo = 0.0, hi = 0.0;
  double start = 0.0;  // stage mode: the first point (in [lo, hi]); lab: the scenario's value
  int line = 0;        // line of its [[free]] table (messages)
};
struct CalibrationSpec {
  std::string file;
  Scenario scenario;      // the [lab] scenario; stage mode: the stage scenario with `sets`
  int32_t material = -1;  // kn, ks, mu of this material
  int32_t pair = -1;      // index into scenario.pairs (a_n, a_s, mu), -1: none
  int64_t max_evaluations = 30;
  std::vector<uint64_t> check_seeds{2, 3, 4};
  std::vector<CalibrationTargetSpec> targets;
  std::vector<CalibrationFreeSpec> free;
  // stage mode (a back-analysis of a [[stage]] or [cover] scenario)
  bool stage = false;
  std::vector<uint64_t> seeds;    // every evaluation runs each (never empty in stage mode)
  bool own_seed = false;          // no seeds in the file: the scenario's own seed
  std::vector<std::string> sets;  // --set KEY=VALUE of every run, before the free values
};

}  // namespace claydem::scenario
