#include "claydem/calibrate/calibrator.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <nlopt.hpp>
#include <stdexcept>

namespace claydem::calibrate {

double target_error(const Target& t, double f) {
  return t.scale > 0.0 ? (f - t.value) / t.scale : (f - t.value) / t.value;
}

double objective(const std::vector<Target>& targets, const Figures& f) {
  double j = 0.0;
  for (const auto& t : targets) {
    const auto it = f.find(t.name);
    if (it == f.end() || !std::isfinite(it->second)) return HUGE_VAL;
    const double e = target_error(t, it->second);
    j += t.weight * e * e;
  }
  return j;
}

double structure_factor(const Target& t, double got) {
  if (!(got > 0.0) || !(t.value > 0.0)) return 0.0;
  if (!t.tangent) return t.value / got;
  if (!(got < 90.0) || !(t.value < 90.0)) return 0.0;
  const double deg = std::acos(-1.0) / 180.0;
  return std::tan(t.value * deg) / std::tan(got * deg);
}

namespace {

struct Run {
  const std::vector<FreeParameter>& free;
  const std::vector<Target>& targets;
  const Model& model;
  const Options& opt;
  Result& res;

  bool budget_left() const {
    return static_cast<int>(res.evaluations.size()) < opt.max_evaluations;
  }
  // What the search is told of a failed evaluation: worse than every misfit seen, but
  // finite (BOBYQA's quadratic model cannot take an infinity).
  double penalty() const {
    double worst = 1.0;
    for (const auto& e : res.evaluations)
      if (std::isfinite(e.objective)) worst = std::max(worst, e.objective);
    return 4.0 * worst;
  }
  bool all_met(const Figures& f) const {
    for (const auto& t : targets) {
      const auto it = f.find(t.name);
      if (it == f.end() || !(std::abs(target_error(t, it->second)) <= t.tolerance))
        return false;  // (a NaN figure, from a failed evaluation, is not met)
    }
    return true;
  }
  const Evaluation& eval(const std::vector<double>& x, const std::string& phase) {
    Evaluation e;
    e.index = static_cast<int>(res.evaluations.size());
    e.phase = phase;
    e.params = x;
    bool cached = false;
    for (const auto& c : opt.cache)
      if (c.params == x) {
        e.figures = c.figures;
        cached = true;
        break;
      }
    if (!cached) {
      try {
        e.figures = model(x);
      } catch (const Infeasible& why) {
        e.failure = why.what();
        for (const auto& t : targets) e.figures[t.name] = std::nan("");
      }
    }
    for (const auto& t : targets)
      if (!e.figures.count(t.name))
        throw std::invalid_argument("calibrate: the model returns no figure '" + t.name + "'");
    e.objective = objective(targets, e.figures);
    if (cached && !std::isfinite(e.objective)) e.failure = "failed in the run resumed from";
    if (!e.failure.empty()) ++res.failed;
    res.evaluations.push_back(e);
    if (res.best < 0 || e.objective < res.evaluations[res.best].objective) res.best = e.index;
    if (opt.on_evaluation) opt.on_evaluation(res.evaluations.back());
    return res.evaluations.back();
  }
};

std::vector<double> clip(const std::vector<FreeParameter>& free, std::vector<double> x) {
  for (size_t k = 0; k < x.size(); ++k) x[k] = std::clamp(x[k], free[k].lo, free[k].hi);
  return x;
}

// Throws std::invalid_argument for bad bounds, a zero target without a scale or a
// proportional_to naming no free parameter. Each target's proportional parameter (-1:
// none).
std::vector<int> proportional_parameters(const std::vector<FreeParameter>& free,
                                         const std::vector<Target>& targets) {
  if (free.empty()) throw std::invalid_argument("calibrate: no free parameter");
  if (targets.empty()) throw std::invalid_argument("calibrate: no target");
  for (const auto& p : free)
    if (!(p.lo > 0.0 && p.hi > p.lo))
      throw std::invalid_argument("calibrate: parameter '" + p.name + "' needs bounds 0 < lo < hi");
  std::vector<int> prop(targets.size(), -1);
  for (size_t t = 0; t < targets.size(); ++t) {
    if (targets[t].value == 0.0 && !(targets[t].scale > 0.0))
      throw std::invalid_argument("calibrate: target '" + targets[t].name +
                                  "' is 0; the misfit is relative (give a scale)");
    if (targets[t].proportional_to.empty()) continue;
    for (size_t k = 0; k < free.size(); ++k)
      if (free[k].name == targets[t].proportional_to) prop[t] = static_cast<int>(k);
    if (prop[t] < 0)
      throw std::invalid_argument("calibrate: target '" + targets[t].name +
                                  "' is proportional to '" + targets[t].proportional_to +
                                  "', which is not free");
  }
  return prop;
}

// The start, evaluated at x: each parameter's start (the geometric mean of its bounds
// without one). A start the model cannot evaluate (too soft for the load, ...): the search
// is local and learns nothing from a plateau of failures, so restart from the centre of
// the box (in log space), then from three quarters and one quarter of each range. The
// figures of the last point evaluated.
Figures evaluate_start(Run& run, std::vector<double>& x) {
  const std::vector<FreeParameter>& free = run.free;
  for (size_t k = 0; k < free.size(); ++k)
    x[k] = free[k].start > 0.0 ? free[k].start : std::sqrt(free[k].lo * free[k].hi);
  x = clip(free, x);
  Figures f = run.eval(x, "start").figures;
  for (double frac : {0.5, 0.75, 0.25}) {
    if (run.res.evaluations.back().failure.empty() || !run.budget_left()) break;
    for (size_t k = 0; k < free.size(); ++k)
      x[k] = std::exp(std::log(free[k].lo) + frac * (std::log(free[k].hi) - std::log(free[k].lo)));
    x = clip(free, x);
    f = run.eval(x, "restart").figures;
  }
  return f;
}

// The structure phase: each proportional parameter scaled onto its target, round after
// round from x and its figures f. From the second round on, the last two rounds give a
// secant: the figure (or its tangent) against the parameter, solved for the target. Where
// the relation is not a proportion (the sand's E against kn, its phi against mu), it
// converges where plain scaling under-corrects; a secant that is not rising, or a step
// beyond x3 / /3, falls back to the scaling.
void structure_rounds(Run& run, const std::vector<int>& prop, std::vector<double> x, Figures f) {
  const std::vector<Target>& targets = run.targets;
  const double deg = std::acos(-1.0) / 180.0;
  auto transformed = [&](size_t t, double v) { return targets[t].tangent ? std::tan(v * deg) : v; };
  std::vector<double> prev_p(targets.size(), std::nan("")), prev_g(targets.size(), std::nan(""));
  for (int round = 0; round < run.opt.structure_rounds && run.budget_left(); ++round) {
    if (run.all_met(f)) break;
    std::vector<double> y = x;
    for (size_t t = 0; t < targets.size(); ++t) {
      if (prop[t] < 0) continue;
      const double got = f.at(targets[t].name);
      double factor = structure_factor(targets[t], got);
      if (!(factor > 0.0)) continue;
      const double p = x[prop[t]], g = transformed(t, got);
      // (only over a step of 10 % or more: across a smaller one the sample's noise
      // dominates the difference -- on the full sand, mu 0.445 -> 0.473 moved phi by
      // 0.1 deg, and that secant asked for mu 0.83 and phi 38 deg)
      if (std::isfinite(prev_g[t]) && std::abs(p / prev_p[t] - 1.0) >= 0.1) {
        const double slope = (g - prev_g[t]) / (p - prev_p[t]);
        const double pn = p + (transformed(t, targets[t].value) - g) / slope;
        if (std::isfinite(slope) && slope > 0.0 && pn > p / 3.0 && pn < 3.0 * p) factor = pn / p;
      }
      prev_p[t] = p;
      prev_g[t] = g;
      y[prop[t]] *= factor;
    }
    y = clip(run.free, y);
    bool moved = false;
    for (size_t k = 0; k < y.size(); ++k) moved = moved || std::abs(y[k] / x[k] - 1.0) > 1e-3;
    if (!moved) break;
    x = y;
    f = run.eval(x, "structure").figures;
  }
}

// The search from the best point, in log space (BOBYQA; COBYLA for one parameter), until
// the budget is spent, the targets are met or it converges; its stop reason into res.
void search(Run& run) {
  const std::vector<FreeParameter>& free = run.free;
  const Options& opt = run.opt;
  Result& res = run.res;
  const size_t n = free.size();
  nlopt::opt o(n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA, static_cast<unsigned>(n));
  std::vector<double> lo(n), hi(n), y(n), step(n);
  const std::vector<double>& xb = res.evaluations[res.best].params;
  for (size_t k = 0; k < n; ++k) {
    lo[k] = std::log(free[k].lo);
    hi[k] = std::log(free[k].hi);
    y[k] = std::log(xb[k]);
    step[k] = std::min(0.2, 0.25 * (hi[k] - lo[k]));
  }
  o.set_lower_bounds(lo);
  o.set_upper_bounds(hi);
  o.set_initial_step(step);
  o.set_xtol_rel(opt.xtol_rel);
  o.set_maxeval(opt.max_evaluations - static_cast<int>(res.evaluations.size()));
  std::exception_ptr failure;
  bool met = false;
  struct Ctx {
    Run* run;
    std::exception_ptr* failure;
    bool* met;
  } ctx{&run, &failure, &met};
  o.set_min_objective(
      [](const std::vector<double>& yy, std::vector<double>&, void* data) -> double {
        auto* c = static_cast<Ctx*>(data);
        if (!c->run->budget_left()) throw nlopt::forced_stop();
        std::vector<double> xx(yy.size());
        for (size_t k = 0; k < yy.size(); ++k) xx[k] = std::exp(yy[k]);
        xx = clip(c->run->free, xx);
        // BOBYQA starts at the best point, which comes back through log and exp a few
        // ulps off: a DEM sample is chaotic enough that those ulps change its figures
        // (the full sand: E 12.7 against 13.4 MPa), and the model run would cost a whole
        // evaluation. A point within 1e-12 of one evaluated gets that evaluation's misfit.
        for (const auto& e : c->run->res.evaluations) {
          bool same = true;
          for (size_t k = 0; k < xx.size() && same; ++k)
            same = std::abs(xx[k] / e.params[k] - 1.0) < 1e-12;
          if (same) return std::isfinite(e.objective) ? e.objective : c->run->penalty();
        }
        try {
          const Evaluation& e = c->run->eval(xx, "search");
          if (c->run->all_met(e.figures)) {
            *c->met = true;
            throw nlopt::forced_stop();
          }
          return std::isfinite(e.objective) ? e.objective : c->run->penalty();
        } catch (const nlopt::forced_stop&) {
          throw;
        } catch (...) {
          *c->failure = std::current_exception();
          throw nlopt::forced_stop();
        }
      },
      &ctx);
  double jy = 0.0;
  try {
    const nlopt::result r = o.optimize(y, jy);
    res.stop_reason = r == nlopt::XTOL_REACHED      ? "converged (parameter tolerance)"
                      : r == nlopt::MAXEVAL_REACHED ? "max_evaluations"
                                                    : "converged";
  } catch (const nlopt::forced_stop&) {
    if (failure) std::rethrow_exception(failure);
    res.stop_reason = met ? "all targets met" : "max_evaluations";
  } catch (const nlopt::roundoff_limited&) {
    res.stop_reason = "converged (round-off limited)";
  }
}

// The outcome per target at the best evaluation, and whether all are met, into res; throws
// Infeasible where every evaluation failed.
void target_outcomes(const std::vector<FreeParameter>& free, const std::vector<Target>& targets,
                     Result& res) {
  const Evaluation& b = res.evaluations[res.best];
  if (!b.failure.empty())
    throw Infeasible("calibrate: every one of the " + std::to_string(res.evaluations.size()) +
                     " evaluations failed; the first: " + res.evaluations[0].failure);
  res.all_met = true;
  for (size_t t = 0; t < targets.size(); ++t) {
    TargetOutcome o;
    o.name = targets[t].name;
    o.target = targets[t].value;
    o.achieved = b.figures.at(o.name);
    o.relative_error = target_error(targets[t], o.achieved);
    o.tolerance = targets[t].tolerance;
    o.met = std::abs(o.relative_error) <= o.tolerance;
    if (!o.met) {
      res.all_met = false;
      std::string at_bound;
      for (size_t k = 0; k < free.size(); ++k) {
        const bool lo_b = b.params[k] <= free[k].lo * (1.0 + 1e-6);
        const bool hi_b = b.params[k] >= free[k].hi * (1.0 - 1e-6);
        if (lo_b || hi_b)
          at_bound += (at_bound.empty() ? "" : ", ") + free[k].name + " at its " +
                      (lo_b ? "lower" : "upper") + " bound";
      }
      o.why = !at_bound.empty()
                  ? "out of reach within the bounds (" + at_bound + ")"
                  : "conflicts with the other targets: the best compromise is interior, "
                    "this model cannot meet them together";
    }
    res.targets.push_back(o);
  }
}

}  // namespace

Result calibrate(const std::vector<FreeParameter>& free, const std::vector<Target>& targets,
                 const Model& model, const Options& opt) {
  const std::vector<int> prop = proportional_parameters(free, targets);
  Result res;
  Run run{free, targets, model, opt, res};
  std::vector<double> x(free.size());
  // 1. structure: scale each proportional parameter onto its target
  const Figures f = evaluate_start(run, x);
  res.stop_reason = "max_evaluations";
  structure_rounds(run, prop, x, f);
  // 2. search from the best point, in log space
  if (!run.all_met(res.evaluations[res.best].figures) && run.budget_left()) {
    search(run);
  } else if (run.all_met(res.evaluations[res.best].figures)) {
    res.stop_reason = "all targets met";
  }
  target_outcomes(free, targets, res);
  return res;
}

}  // namespace claydem::calibrate
