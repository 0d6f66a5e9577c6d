// The calibrator (calibrate/calibrator.h) on synthetic models with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "claydem/calibrate/calibrator.h"

namespace {

using namespace claydem::calibrate;

// A model with the structure the paper describes: E linear in kn, Rt linear in a_n,
// Rc depending on a_n, a_s and mu. The calibrator must find the parameters that made
// the targets, from bounds an order of magnitude wide.
Figures clay_like(const std::vector<double>& x) {
  const double kn = x[0], an = x[1], as = x[2];
  return {{"E", 0.38e-6 * kn},                  // MPa, kn in N/m
          {"Rt", 0.18e-3 * an},                 // kPa
          {"Rc", 0.5e-3 * an + 0.12e-3 * as}};  // kPa
}

TEST(Calibrator, RecoversKnownParametersOfASyntheticModel) {
  const std::vector<double> truth{7.9e6, 5.5e4, 9.0e5};
  const Figures t = clay_like(truth);
  const std::vector<FreeParameter> free{
      {"kn", 1e6, 1e8, 1e7}, {"an", 1e4, 1e6, 1e5}, {"as", 1e5, 1e7, 4e5}};
  const std::vector<Target> targets{{"E", t.at("E"), 1.0, 0.01, "kn"},
                                    {"Rt", t.at("Rt"), 1.0, 0.01, "an"},
                                    {"Rc", t.at("Rc"), 1.0, 0.01, ""}};
  Options opt;
  opt.max_evaluations = 80;
  int calls = 0;
  const Result r = calibrate(
      free, targets,
      [&](const std::vector<double>& x) {
        ++calls;
        return clay_like(x);
      },
      opt);
  ASSERT_TRUE(r.all_met) << r.stop_reason;
  const auto& b = r.evaluations[r.best];
  for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(b.params[k], truth[k], 0.03 * truth[k]) << k;
  // the structure phase puts E and Rt on target at the second evaluation
  ASSERT_GE(r.evaluations.size(), 2u);
  EXPECT_NEAR(r.evaluations[1].figures.at("E"), t.at("E"), 1e-9 * t.at("E"));
  EXPECT_NEAR(r.evaluations[1].figures.at("Rt"), t.at("Rt"), 1e-9 * t.at("Rt"));
  EXPECT_EQ(calls, static_cast<int>(r.evaluations.size()));
  EXPECT_LE(calls, 80);
}

// Targets the model cannot meet together: Rc / Rt is fixed at 4 by the model, the
// targets ask for 17. The calibrator ends with the best compromise and says which
// target is out of reach and why.
TEST(Calibrator, IncompatibleTargetsAreReportedNotSilentlyMissed) {
  auto model = [](const std::vector<double>& x) {
    return Figures{{"E", 0.38e-6 * x[0]}, {"Rt", 0.18e-3 * x[1]}, {"Rc", 0.72e-3 * x[1]}};
  };
  const std::vector<FreeParameter> free{{"kn", 1e6, 1e8, 1e7}, {"an", 1e4, 1e6, 1e5}};
  const std::vector<Target> targets{
      {"E", 3.0, 1.0, 0.05, "kn"}, {"Rt", 10.0, 1.0, 0.05, "an"}, {"Rc", 170.0, 1.0, 0.05, ""}};
  Options opt;
  opt.max_evaluations = 40;
  const Result r = calibrate(free, targets, model, opt);
  EXPECT_FALSE(r.all_met);
  ASSERT_EQ(r.targets.size(), 3u);
  EXPECT_TRUE(r.targets[0].met);  // E: kn alone
  // Rt and Rc pull a_n apart: at least one is unmet, and the reason names the conflict
  bool conflict = false;
  for (const auto& t : r.targets)
    if (!t.met) conflict = conflict || t.why.find("cannot meet them together") != std::string::npos;
  EXPECT_TRUE(conflict);
  // the search reran no point already evaluated (its start comes back through log and
  // exp a few ulps off; a chaotic DEM sample would give other figures at a full
  // evaluation's cost)
  ASSERT_GT(r.evaluations.size(), 3u);
  for (size_t a = 0; a < r.evaluations.size(); ++a)
    for (size_t b = a + 1; b < r.evaluations.size(); ++b) {
      bool same = true;
      for (size_t k = 0; k < 2; ++k)
        same =
            same && std::abs(r.evaluations[a].params[k] / r.evaluations[b].params[k] - 1.0) < 1e-12;
      EXPECT_FALSE(same) << "evaluations " << a << " and " << b << " repeat a point";
    }
  // the compromise lies between the two single-target optima (a_n = 5.6e4 for Rt,
  // 2.4e5 for Rc)
  const double an = r.evaluations[r.best].params[1];
  EXPECT_GT(an, 5.0e4);
  EXPECT_LT(an, 2.6e5);
}

TEST(Calibrator, TargetBeyondTheBoundsSaysWhichBound) {
  auto model = [](const std::vector<double>& x) { return Figures{{"E", 0.38e-6 * x[0]}}; };
  const Result r = calibrate({{"kn", 1e6, 1e7, 5e6}}, {{"E", 30.0, 1.0, 0.05, "kn"}}, model, {});
  ASSERT_FALSE(r.all_met);
  EXPECT_NEAR(r.evaluations[r.best].params[0], 1e7, 1e-6 * 1e7);
  EXPECT_NE(r.targets[0].why.find("kn at its upper bound"), std::string::npos) << r.targets[0].why;
}

TEST(Calibrator, ResumeReusesRecordedEvaluations) {
  const std::vector<FreeParameter> free{{"kn", 1e6, 1e8, 1e7}, {"an", 1e4, 1e6, 1e5}};
  const std::vector<Target> targets{{"E", 3.0, 1.0, 0.01, "kn"}, {"Rt", 10.0, 1.0, 0.01, "an"}};
  int calls = 0;
  auto model = [&](const std::vector<double>& x) {
    ++calls;
    return Figures{{"E", 0.38e-6 * x[0] + 1e-8 * x[1]}, {"Rt", 0.18e-3 * x[1]}};
  };
  const Result first = calibrate(free, targets, model, {});
  const int n = calls;
  Options again;
  again.cache = first.evaluations;
  calls = 0;
  const Result second = calibrate(free, targets, model, again);
  EXPECT_EQ(calls, 0);  // every evaluation came from the log
  ASSERT_EQ(second.evaluations.size(), first.evaluations.size());
  EXPECT_EQ(second.evaluations[second.best].params, first.evaluations[first.best].params);
  EXPECT_GT(n, 0);
}

// A model that cannot evaluate part of the box (a DEM run that blows up with contacts too
// soft for the load: here kn below 4e6, and the start lies there). The failed candidates
// are recorded, the search steers away from them and still meets the targets.
TEST(Calibrator, FailedEvaluationsAreRecordedAndSearchedAwayFrom) {
  const std::vector<FreeParameter> free{{"kn", 1e6, 1e8, 2e6}, {"an", 1e4, 1e6, 1e5}};
  const std::vector<Target> targets{{"E", 3.0, 1.0, 0.01, "kn"}, {"Rt", 10.0, 1.0, 0.01, "an"}};
  int calls = 0;
  auto model = [&](const std::vector<double>& x) {
    ++calls;
    if (x[0] < 4e6) throw Infeasible("blew up: kn " + std::to_string(x[0]) + " too soft");
    return Figures{{"E", 0.38e-6 * x[0] + 1e-8 * x[1]}, {"Rt", 0.18e-3 * x[1]}};
  };
  Options opt;
  opt.max_evaluations = 60;
  const Result r = calibrate(free, targets, model, opt);
  ASSERT_TRUE(r.all_met) << r.stop_reason;
  EXPECT_GE(r.failed, 1);
  int failed = 0;
  for (const auto& e : r.evaluations)
    if (!e.failure.empty()) {
      ++failed;
      EXPECT_NE(e.failure.find("too soft"), std::string::npos) << e.failure;
      EXPECT_TRUE(std::isnan(e.figures.at("E")));
      EXPECT_FALSE(std::isfinite(e.objective));
    }
  EXPECT_EQ(failed, r.failed);
  EXPECT_TRUE(r.evaluations[0].failure.size() > 0);  // the start itself failed
  EXPECT_EQ(r.evaluations[1].phase, "restart");      // from the centre of the box
  EXPECT_TRUE(r.evaluations[r.best].failure.empty());
  EXPECT_NEAR(r.evaluations[r.best].params[0], 3.0 / 0.38e-6, 0.03 * 3.0 / 0.38e-6);
  // a resumed calibration replays the failures from the log without running them
  Options again = opt;
  again.cache = r.evaluations;
  calls = 0;
  const Result second = calibrate(free, targets, model, again);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(second.failed, r.failed);
  EXPECT_EQ(second.evaluations[second.best].params, r.evaluations[r.best].params);
}

// When no candidate can be evaluated, the calibration ends with the first reason.
TEST(Calibrator, EveryEvaluationFailingIsAnError) {
  auto model = [](const std::vector<double>&) -> Figures { throw Infeasible("blew up"); };
  Options opt;
  opt.max_evaluations = 8;
  try {
    calibrate({{"kn", 1e6, 1e8, 1e7}}, {{"E", 3.0, 1.0, 0.05, "kn"}}, model, opt);
    FAIL() << "no error";
  } catch (const Infeasible& e) {
    EXPECT_NE(std::string(e.what()).find("every one of the"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("blew up"), std::string::npos) << e.what();
  }
}

// A sand-like model: E grows with kn (and a little with mu), the friction angle with mu
// but not in proportion (tan phi = 0.25 + 0.75 mu: some friction without contact
// friction). The structure phase scales mu by the ratio of the tangents, then follows
// the secant of the last two rounds, and reaches both targets in its three rounds from
// a start far from the answer (the search is not needed).
TEST(Calibrator, FrictionAngleStructureScalesMuByTheTangents) {
  const double deg = std::acos(-1.0) / 180.0;
  auto model = [&](const std::vector<double>& x) {
    return Figures{{"E", 0.2e-6 * x[0] * (1.0 + 0.3 * x[1])},
                   {"phi", std::atan(0.25 + 0.75 * x[1]) / deg}};
  };
  Target e{"E", 13.0, 1.0, 0.02, "kn"};
  Target phi{"phi", 31.0, 1.0, 0.02, "mu"};
  phi.tangent = true;
  EXPECT_NEAR(structure_factor(phi, 21.0), std::tan(31.0 * deg) / std::tan(21.0 * deg), 1e-12);
  EXPECT_EQ(structure_factor(phi, 95.0), 0.0);
  EXPECT_EQ(structure_factor(e, -1.0), 0.0);
  Options opt;
  opt.max_evaluations = 30;
  const Result r =
      calibrate({{"kn", 1e7, 2e8, 2e7}, {"mu", 0.15, 1.5, 0.25}}, {e, phi}, model, opt);
  ASSERT_TRUE(r.all_met) << r.stop_reason;
  // the start is 7 deg short; the structure rounds alone bring phi within 0.3 deg
  ASSERT_GE(r.evaluations.size(), 4u);
  EXPECT_LT(r.evaluations[0].figures.at("phi"), 24.0);
  EXPECT_EQ(r.evaluations[3].phase, "structure");
  EXPECT_NEAR(r.evaluations[3].figures.at("phi"), 31.0, 0.3);
  EXPECT_LE(r.evaluations.size(), 4u);
}

TEST(Calibrator, BadInput) {
  auto model = [](const std::vector<double>&) { return Figures{{"E", 1.0}}; };
  EXPECT_THROW(calibrate({{"kn", 0.0, 1.0, 0.5}}, {{"E", 1.0, 1.0, 0.05, ""}}, model, {}),
               std::invalid_argument);
  EXPECT_THROW(calibrate({{"kn", 1.0, 2.0, 1.5}}, {{"E", 0.0, 1.0, 0.05, ""}}, model, {}),
               std::invalid_argument);
  EXPECT_THROW(calibrate({{"kn", 1.0, 2.0, 1.5}}, {{"E", 1.0, 1.0, 0.05, "an"}}, model, {}),
               std::invalid_argument);
  EXPECT_THROW(calibrate({{"kn", 1.0, 2.0, 1.5}}, {{"Rt", 1.0, 1.0, 0.05, ""}}, model, {}),
               std::invalid_argument);
}

// A target with a scale: the misfit is ((f - value) / scale)^2, so a target of 0 can be
// fitted (a crack's offset from the axis), and tolerance is on |f - value| / scale.
TEST(Calibrator, AScaledTargetMayBeZero) {
  Target rel{"a", 2.0, 1.0, 0.1, ""};
  Target sc{"b", 0.0, 3.0, 0.2, ""};
  sc.scale = 0.5;
  EXPECT_DOUBLE_EQ(target_error(rel, 2.5), 0.25);
  EXPECT_DOUBLE_EQ(target_error(sc, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(target_error(sc, -0.1), -0.2);
  // J = 1 x 0.25^2 + 3 x 0.5^2
  EXPECT_DOUBLE_EQ(objective({rel, sc}, {{"a", 2.5}, {"b", 0.25}}), 0.0625 + 0.75);
  // the same target without its scale is refused (the misfit would be relative to 0)
  Target zero = sc;
  zero.scale = 0.0;
  const std::vector<FreeParameter> free{{"x", 0.1, 10.0, 3.0}};
  auto model = [](const std::vector<double>& x) { return Figures{{"b", x[0] - 1.0}}; };
  EXPECT_THROW(calibrate(free, {zero}, model, Options{}), std::invalid_argument);
  // with it, the search finds x = 1, where the figure is 0, within the tolerance
  Options opt;
  opt.max_evaluations = 40;
  const Result r = calibrate(free, {sc}, model, opt);
  ASSERT_TRUE(r.all_met) << r.stop_reason;
  const Evaluation& b = r.evaluations[r.best];
  EXPECT_LE(std::abs(b.params[0] - 1.0), 0.2 * 0.5);
  EXPECT_DOUBLE_EQ(r.targets[0].relative_error, (b.params[0] - 1.0) / 0.5);
  EXPECT_TRUE(r.targets[0].met);
}

}  // namespace
