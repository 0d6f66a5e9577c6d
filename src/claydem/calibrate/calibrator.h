// claydem::calibrate -- micro parameters from macro targets (the paper's section 3.2).
//
// The calibrator knows nothing of DEM: it minimises the weighted squared relative misfit
//   J(x) = sum_t w_t ((f_t(x) - target_t) / target_t)^2
// (a target with a scale s > 0 contributes w_t ((f_t(x) - target_t) / s)^2 instead: one
// whose value may be 0, as a crack's offset from the axis)
// of a model f (a callback: parameters -> figures) over bounded free parameters, in two
// phases:
//   1. structure: the paper's known proportionalities are used first -- a figure that
//      is proportional to one free parameter (E to kn at fixed ks/kn, Rt to a_n) is
//      brought onto its target by scaling that parameter, from the starting point, for a
//      few rounds (each round one evaluation);
//   2. search: a derivative-free bounded optimiser (NLopt's BOBYQA, in the logarithms of
//      the parameters, so that bounds an order of magnitude wide are searched evenly) on
//      the remaining misfit, from the best point so far.
// Every evaluation is recorded. At the end each target is met (within its tolerance) or
// not; an unmet target is explained: "a free parameter it depends on is at its bound"
// (out of reach within the bounds) or "conflicts with the other targets" (the optimum is
// interior: the targets cannot be met together by this model).
// Evaluations are cached by their exact parameter vector, so a calibration replayed from
// its log (resume) repeats no model run.
#pragma once
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace claydem::calibrate {

struct FreeParameter {
  std::string name;
  double lo = 0.0, hi = 0.0;  // bounds, > 0 (searched in log space)
  double start = 0.0;         // starting value, clipped into the bounds
};

struct Target {
  std::string name;    // a figure the model returns
  double value = 0.0;  // != 0 (unless scale > 0)
  double weight = 1.0;
  double tolerance = 0.05;  // relative (with a scale: of |f - value| / scale)
  // the free parameter this figure is proportional to (structure phase), or "" for none
  std::string proportional_to;
  // the figure is an angle in degrees whose tangent (not the angle) is taken as
  // proportional to that parameter: the friction angle to the contact friction mu. A
  // first-order model only (phi does not vanish with mu); the rounds of the structure
  // phase, then the search, correct it.
  bool tangent = false;
  // > 0: the error is (f - value) / scale instead of (f - value) / value (0: relative)
  double scale = 0.0;
};

// The error of figure f against target t: (f - value) / value, or (f - value) / scale; the
// misfit sums weight x error^2, a target is met where |error| <= tolerance.
double target_error(const Target& t, double f);

// The factor the structure phase (and the refinement on fresh samples) applies to the
// parameter a target is proportional to, from the figure got: target / got, or the ratio
// of the tangents; 0 when the figure cannot be used (not positive, or not below 90 deg).
double structure_factor(const Target& t, double got);

using Figures = std::map<std::string, double>;
using Model = std::function<Figures(const std::vector<double>& params)>;

// Thrown by a model for a candidate it cannot evaluate (a DEM run that blew up: contacts
// too soft for the load at a corner of wide bounds). The calibrator records a failed
// evaluation (its figures NaN, its misfit infinite), steers the search away from it (a
// finite penalty above every misfit seen), and carries on; only when every evaluation
// failed does the calibration end with an error.
class Infeasible : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Evaluation {
  int index = 0;
  std::string phase;  // "start", "restart" (after a failed start), "structure", "search"
  std::vector<double> params;
  Figures figures;
  double objective = 0.0;
  std::string failure;  // why the model could not evaluate it; "" when it could
};

struct TargetOutcome {
  std::string name;
  // relative_error: target_error (the error of a target with a scale is scaled, not relative)
  double target = 0.0, achieved = 0.0, relative_error = 0.0, tolerance = 0.0;
  bool met = false;
  std::string why;  // for an unmet target
};

struct Result {
  std::vector<Evaluation> evaluations;
  int best = -1;  // index into evaluations
  std::vector<TargetOutcome> targets;
  bool all_met = false;
  std::string stop_reason;
  int failed = 0;  // evaluations the model could not make (Infeasible)
};

struct Options {
  int max_evaluations = 40;
  int structure_rounds = 3;
  double xtol_rel = 1e-3;  // search: relative parameter tolerance
  // called after each evaluation (progress, logging)
  std::function<void(const Evaluation&)> on_evaluation;
  // evaluations already made (a resumed calibration): reused when the parameters match
  std::vector<Evaluation> cache;
};

double objective(const std::vector<Target>& targets, const Figures& f);

// Throws std::invalid_argument for bad bounds, a zero target without a scale, a proportional_to
// naming no free parameter, or a target the model does not return.
Result calibrate(const std::vector<FreeParameter>& free, const std::vector<Target>& targets,
                 const Model& model, const Options& opt);

}  // namespace claydem::calibrate
