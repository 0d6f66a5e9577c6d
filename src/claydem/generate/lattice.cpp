#include "claydem/generate/lattice.h"

#include <cmath>
#include <random>

namespace claydem::generate {

std::vector<core::DiscShape> hex_block(core::Vec2 origin, int nx, int ny, double r, double jitter,
                                       uint64_t seed) {
  std::vector<core::DiscShape> out;
  out.reserve(static_cast<size_t>(nx) * ny);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double dy = std::sqrt(3.0) * r;
  for (int row = 0; row < ny; ++row)
    for (int col = 0; col < nx; ++col) {
      const double x = origin.x + r + 2.0 * r * col + ((row % 2) ? r : 0.0);
      const double y = origin.y + r + dy * row;
      const double rr = jitter > 0.0 ? r * (1.0 - jitter * u(rng)) : r;
      out.push_back({{x, y}, rr});
    }
  return out;
}

}  // namespace claydem::generate
