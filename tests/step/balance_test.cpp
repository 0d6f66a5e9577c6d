// The clock-driven load balance of the parallel passes (step/balance.h): the shares tile
// the blocks for any thread count, follow the measured times, and ignore an incomplete
// first measurement. (That the split enters no result is what the thread-count
// determinism tests check: tests/step/conservation_test.cpp.)
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <vector>

#include "claydem/step/balance.h"

using claydem::step::Balancer;

namespace {

std::vector<double> uniform_prefix(int64_t nb) {
  std::vector<double> p(nb + 1);
  for (int64_t b = 0; b <= nb; ++b) p[b] = static_cast<double>(b);
  return p;
}

// The shares [b0, b1) of every thread of nt, one after the other.
std::vector<int64_t> bounds(Balancer& bal, int nt) {
  std::vector<int64_t> out;
  for (int t = 0; t < nt; ++t) {
    int64_t b0, b1;
    bal.share(t, nt, b0, b1);
    if (t == 0) out.push_back(b0);
    EXPECT_EQ(b0, out.back()) << "share " << t << " of " << nt
                              << " does not start where the last ended";
    out.push_back(b1);
  }
  return out;
}

// The balancer sizes its timers for omp_get_max_threads(): the timed tests model two
// threads, so they need at least two whatever OMP_NUM_THREADS says (restored after).
struct AtLeastTwoThreads {
  int saved = omp_get_max_threads();
  AtLeastTwoThreads() { omp_set_num_threads(saved < 2 ? 2 : saved); }
  ~AtLeastTwoThreads() { omp_set_num_threads(saved); }
};

}  // namespace

TEST(Balance, SharesTileTheBlocksForAnyThreadCount) {
  const std::vector<double> model = {0, 5, 6, 6.5, 20, 21, 22, 40};  // 7 blocks, uneven
  for (int nt = 1; nt <= 9; ++nt) {
    Balancer bal;
    bal.prepare(model.data(), 7);
    const auto b = bounds(bal, nt);
    EXPECT_EQ(b.front(), 0);
    EXPECT_EQ(b.back(), 7) << nt << " threads";
  }
}

TEST(Balance, TheSplitFollowsTheMeasuredTimes) {
  const AtLeastTwoThreads two;
  const auto model = uniform_prefix(8);
  Balancer bal;
  bal.prepare(model.data(), 8);
  auto b = bounds(bal, 2);
  ASSERT_EQ(b[1], 4);  // equal model costs: half each
  // Thread 0 took three times as long for its four blocks as thread 1 for its four.
  bal.set_seconds(0, 3e-3);
  bal.set_seconds(1, 1e-3);
  bal.update();
  bal.prepare(model.data(), 8);
  EXPECT_NEAR(bal.block_cost(0), 3 * bal.block_cost(7), 1e-9 * bal.block_cost(0));
  b = bounds(bal, 2);
  EXPECT_EQ(b[1], 3) << "thread 0 gives a block to thread 1";
  // The same rates again: the split stays (the smoothing keeps the rates where they are).
  bal.set_seconds(0, 3e-3 * 3 / 4);
  bal.set_seconds(1, 1e-3 * 5 / 4);
  bal.update();
  bal.prepare(model.data(), 8);
  EXPECT_EQ(bounds(bal, 2)[1], 3);
  // A block layout of another size keeps the rates it had and gives the new blocks their mean.
  double mean = 0.0;
  for (int64_t k = 0; k < 8; ++k) mean += bal.block_cost(k) / 8;
  const auto model10 = uniform_prefix(10);
  bal.prepare(model10.data(), 10);
  EXPECT_NEAR(bal.block_cost(0), 3 * bal.block_cost(7), 1e-9 * bal.block_cost(0));
  EXPECT_NEAR(bal.block_cost(9), mean, 1e-12 * mean);
  EXPECT_LT(bal.block_cost(9), bal.block_cost(0));
  EXPECT_GT(bal.block_cost(9), bal.block_cost(7));
  const auto b10 = bounds(bal, 2);
  EXPECT_EQ(b10.back(), 10);
}

TEST(Balance, AnUntimedFirstShareLeavesTheModel) {
  const AtLeastTwoThreads two;
  const auto model = uniform_prefix(6);
  Balancer bal;
  bal.prepare(model.data(), 6);
  bounds(bal, 2);
  bal.set_seconds(0, 2e-3);
  bal.set_seconds(1, 0.0);  // no reading: the clock's resolution, or a thread never timed
  bal.update();
  bal.prepare(model.data(), 6);
  for (int64_t b = 0; b < 6; ++b) EXPECT_DOUBLE_EQ(bal.block_cost(b), 1.0);
  EXPECT_EQ(bounds(bal, 2)[1], 3);
}

TEST(Balance, OneThreadIsNeverTimed) {
  const AtLeastTwoThreads two;
  const auto model = uniform_prefix(4);
  Balancer bal;
  bal.prepare(model.data(), 4);
  const auto b = bounds(bal, 1);
  EXPECT_EQ(b[0], 0);
  EXPECT_EQ(b[1], 4);
  bal.update();  // nothing measured: the model stays
  bal.prepare(model.data(), 4);
  EXPECT_DOUBLE_EQ(bal.block_cost(2), 1.0);
}

// Two threads sharing blocks from both ends, simulated: a block costs thread 0 `ratio` times
// what it costs thread 1, and the thread whose work ends first claims next. Every block
// taken once, thread 0's a prefix, thread 1's the rest, the faster thread taking more; an
// empty pass and one block.
TEST(Balance, TwoEndsTileTheBlocksFromBothEnds) {
  const AtLeastTwoThreads two;
  using claydem::step::TwoEnds;
  for (int64_t nb : {0, 1, 2, 7, 35, 1000})
    for (int ratio : {1, 3}) {
      TwoEnds ends;
      ends.reset(nb);
      std::vector<int> owner(static_cast<size_t>(nb), -1);
      int64_t taken[2] = {0, 0};
      double clock[2] = {0.0, 0.0};
      const double cost[2] = {static_cast<double>(ratio), 1.0};
      bool open[2] = {true, true};
      while (open[0] || open[1]) {
        const int t = !open[1] || (open[0] && clock[0] <= clock[1]) ? 0 : 1;
        int64_t b0, b1;
        open[t] = ends.claim(t, b0, b1);
        if (!open[t]) continue;
        ASSERT_LT(b0, b1);
        for (int64_t b = b0; b < b1; ++b) {
          ASSERT_EQ(owner[b], -1) << "block " << b << " taken twice";
          owner[b] = t;
        }
        taken[t] += b1 - b0;
        clock[t] += cost[t] * static_cast<double>(b1 - b0);
      }
      EXPECT_EQ(taken[0] + taken[1], nb);
      for (int64_t b = 0; b < taken[0]; ++b) EXPECT_EQ(owner[b], 0) << b;
      for (int64_t b = taken[0]; b < nb; ++b) EXPECT_EQ(owner[b], 1) << b;
      if (nb >= 35) {
        // the two finish within a few blocks of each other
        EXPECT_GT(taken[1], (ratio == 1 ? 0.8 : 2.0) * static_cast<double>(taken[0])) << nb;
        EXPECT_LT(std::abs(clock[0] - clock[1]), 0.15 * std::max(clock[0], clock[1])) << nb;
      }
    }
}

// The same from two OpenMP threads at once (whatever their speeds: a thread may even start
// after the other has taken everything): every block once, a prefix and a suffix.
TEST(Balance, TwoEndsFromTwoThreadsAtOnce) {
  const AtLeastTwoThreads two;
  using claydem::step::TwoEnds;
  for (int64_t nb : {0, 1, 35, 1000})
    for (int rep = 0; rep < 20; ++rep) {
      TwoEnds ends;
      ends.reset(nb);
      std::vector<int> owner(static_cast<size_t>(nb), -1);
      std::vector<int64_t> taken(2, 0);
      int threads = 1;
#pragma omp parallel num_threads(2)
      {
        const int t = omp_get_thread_num();
        if (t == 0) threads = omp_get_num_threads();
        int64_t b0, b1;
        if (omp_get_num_threads() == 2)
          while (ends.claim(t, b0, b1)) {
            for (int64_t b = b0; b < b1; ++b) owner[b] = owner[b] == -1 ? t : 2;  // 2: twice
            taken[t] += b1 - b0;
          }
      }
      if (threads < 2) GTEST_SKIP() << "one thread";
      EXPECT_EQ(taken[0] + taken[1], nb);
      for (int64_t b = 0; b < taken[0]; ++b) ASSERT_EQ(owner[b], 0) << b;
      for (int64_t b = taken[0]; b < nb; ++b) ASSERT_EQ(owner[b], 1) << b;
    }
}
