// Helpers to build small simulations by hand in tests.
#pragma once
#include "claydem/step/simulation.h"

namespace claydem::test {

// One material of the given particle stiffnesses; pair law = series (kn/2 for a pair).
inline step::Simulation make_sim(double kn, double ks, double mu, double density = 2000.0) {
  step::Simulation s;
  s.materials.push_back({"m", density, kn, ks, mu});
  s.default_laws();
  s.settings.gravity = {0.0, 0.0};
  s.settings.local_damping = 0.0;
  s.settings.skin = 1e-3;
  return s;
}

inline core::Wall line_wall(core::Vec2 point, core::Vec2 normal, int32_t material = 0) {
  return core::line_wall("wall", point, normal, material);
}

}  // namespace claydem::test
