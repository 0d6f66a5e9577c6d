// claydem::step pass blocks -- the fixed blocks the engine's passes are cut into. Each block
// is summed on its own and the block sums are added in block order, so that a result is the
// same whatever the number of threads (the blocks do not depend on it). Internal to step/.
#pragma once
#include <cstdint>
#include <vector>

#include "claydem/contact/pair_kernel.h"

namespace claydem::step {

constexpr int64_t kPartBlock = 256;  // particles per block of the integration
constexpr int64_t kLeapfrogBlockMax = kPartBlock;
constexpr int64_t kContactBlock = contact::kPairBlockMax;  // contacts per block of the contact pass
constexpr int64_t kClusterBlock = 256;  // rigid clusters per block of their energy sums
// Below this many particles (contacts) a pass runs on one thread: the fork and join of
// the threads would cost more than the work. The fixed blocks are the same either way.
constexpr int64_t kParallelMin = 2048;

// Relative costs of the work items (estimates: a live contact's law against the
// branch-free first pass over a contact; a free body's integration against one gathered
// contact entry). On the full cap cover's lift, 3-12 and 4-30 gave the same wall time
// within the machine's noise.
constexpr double kLiveContactCost = 6.0;
constexpr double kFreeBodyCost = 8.0;
constexpr double kClusterCost = 16.0;  // a rigid cluster's step (sin, cos, divisions)

inline double sum_blocks(const std::vector<double>& b, int64_t nb) {
  double s = 0.0;
  for (int64_t k = 0; k < nb; ++k) s += b[k];
  return s;
}

}  // namespace claydem::step
