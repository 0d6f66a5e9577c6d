// claydem::generate lattices -- regular packings used by demos, tests and benchmarks.
// A hexagonal block: rows of nx discs of radius r, odd rows shifted by r, row spacing
// sqrt(3) r, discs touching (each interior disc has 6 touching neighbours).
// `jitter` (fraction of r, >= 0) shrinks each radius by a uniform random factor in
// [1 - jitter, 1] drawn from a seeded generator (same seed, same block), so a block can
// be made slightly polydisperse without overlaps.
#pragma once
#include <cstdint>
#include <vector>

#include "claydem/core/clusters.h"

namespace claydem::generate {

std::vector<core::DiscShape> hex_block(core::Vec2 origin, int nx, int ny, double r,
                                       double jitter = 0.0, uint64_t seed = 1);

}  // namespace claydem::generate
