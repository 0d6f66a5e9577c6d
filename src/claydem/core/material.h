// claydem::core::Material -- per-particle (or per-wall) material properties.
// kn, ks are the PARTICLE stiffnesses of PFC2D's convention (a contact combines the two
// in series); density in kg/m^3 (discs of unit thickness: mass = rho pi R^2 per metre).
#pragma once
#include <string>

namespace claydem::core {

struct Material {
  std::string name;
  double density = 0.0;  // kg/m^3
  double kn = 0.0;       // N/m
  double ks = 0.0;       // N/m
  double mu = 0.0;       // friction coefficient
};

}  // namespace claydem::core
