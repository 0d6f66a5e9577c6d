#pragma once
// Load balance of a parallel pass over fixed blocks, by the clock.
//
// A pass (the contact pass, the integration) runs over fixed blocks of items whose partial
// sums are kept per block and added in block order, so which thread runs a block enters no
// result: the split between the threads may follow anything, the clock included, without
// changing a bit. Every thread runs one contiguous share of the blocks (each thread's data
// stay in its cache from step to step). A model gives each block a cost (contacts, live
// contacts, free bodies); the balancer multiplies it by the time a unit of model cost took
// on the thread that ran the block, smoothed over the last steps, and splits the product
// into equal shares. What the model misses (a cluster costs more than its members, a
// thread slowed by the machine) is then measured, not guessed.
//
// Use: prepare() (serial, before the parallel region) -> share() and finish() by every
// thread inside it -> update() (serial, once every share is done: after the region, or
// inside it on one thread after a barrier, as Simulation::step does for the contact pass).
// Allocates only when the block count changes or the thread count grows. One thread: the clock is
// not read.

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <vector>

namespace claydem::step {

class Balancer {
 public:
  // Before the region. model_prefix: the model costs as prefix sums (model_prefix[0] = 0,
  // [nb] = total).
  void prepare(const double* model_prefix, int64_t nb) {
    model_ = model_prefix;
    if (nb != nb_) {  // a rebuild grew or shrank the blocks: new ones get the mean rate
      double mean = 1.0;
      if (measured_ && nb_ > 0) {
        mean = 0.0;
        for (int64_t b = 0; b < nb_; ++b) mean += rate_[b];
        mean /= static_cast<double>(nb_);
      }
      rate_.resize(static_cast<size_t>(std::max<int64_t>(nb, 0)), mean);
      nb_ = nb;
    }
    prefix_.resize(static_cast<size_t>(nb) + 1);
    prefix_[0] = 0.0;
    for (int64_t b = 0; b < nb; ++b)
      prefix_[b + 1] = prefix_[b] + (model_prefix[b + 1] - model_prefix[b]) * rate_[b];
    const size_t most = static_cast<size_t>(omp_get_max_threads()) + 1;
    if (first_.size() < most) {
      first_.resize(most);
      seconds_.resize(most);
    }
    nt_ = 1;
  }

  // Thread t of nt (omp_get_thread_num(), omp_get_num_threads()): its blocks [b0, b1);
  // starts its clock. Every thread computes the same boundaries, so the shares tile [0, nb).
  void share(int t, int nt, int64_t& b0, int64_t& b1) {
    b0 = first_at(t, nt);
    b1 = first_at(t + 1, nt);
    if (nt <= 1 || static_cast<size_t>(nt) >= first_.size()) return;  // not timed
    if (t == 0) nt_ = nt;
    first_[t] = b0;
    if (t == nt - 1) first_[nt] = b1;
    seconds_[t] = -omp_get_wtime();
  }
  // Thread t of nt is done with its share.
  void finish(int t, int nt) {
    if (nt > 1 && static_cast<size_t>(nt) < first_.size()) seconds_[t] += omp_get_wtime();
  }
  // Sets the time thread t took for its share (finish() does it from the clock; tests give
  // made-up times).
  void set_seconds(int t, double seconds) { seconds_[t] = seconds; }

  // After the region: each block's rate moves towards the time per unit of model cost of
  // the thread that ran it. The first measurement is taken only if every share was timed
  // (else the model alone stays in use), so that all rates are on one scale.
  void update() {
    if (nt_ <= 1) return;
    bool all = true;
    for (int t = 0; t < nt_; ++t) {
      const int64_t b0 = first_[t], b1 = first_[t + 1];
      if (b1 <= b0) continue;
      const double cost = model_[b1] - model_[b0];
      if (!(cost > 0.0) || !(seconds_[t] > 0.0)) {
        all = false;
        continue;
      }
      const double rate = seconds_[t] / cost;
      for (int64_t b = b0; b < b1; ++b)
        rate_[b] = measured_ ? (1.0 - kWeight) * rate_[b] + kWeight * rate : rate;
    }
    if (!measured_ && !all) std::fill(rate_.begin(), rate_.end(), 1.0);
    measured_ = measured_ || all;
  }
  // The blocks' current relative costs (model x rate), for tests.
  double block_cost(int64_t b) const { return prefix_[b + 1] - prefix_[b]; }

 private:
  static constexpr double kWeight = 0.25;  // of the last step in the smoothed rate
  int64_t first_at(int s, int nt) const {
    if (s <= 0) return 0;
    if (s >= nt) return nb_;
    const double target = prefix_[nb_] * static_cast<double>(s) / static_cast<double>(nt);
    // the block boundary nearest to the target, not the first one past it: with a few
    // dozen blocks, always rounding up gave the first thread up to a block more than its
    // share on every step (the cap cover's 8 cluster blocks split 5 : 3)
    int64_t b = std::min<int64_t>(
        nb_, std::lower_bound(prefix_.begin(), prefix_.end(), target) - prefix_.begin());
    if (b > 0 && target - prefix_[b - 1] < prefix_[b] - target) --b;
    return b;
  }
  const double* model_ = nullptr;
  int64_t nb_ = -1;
  int nt_ = 1;
  bool measured_ = false;
  std::vector<double> rate_, prefix_, seconds_;
  std::vector<int64_t> first_;
};

// Two threads sharing fixed blocks [0, nb) from both ends: thread 0 takes blocks from the
// front, thread 1 from the back, a quarter of what is left at a time (at least one block),
// until they meet. Whichever thread runs a block enters no result (see above); the meeting
// point follows each step's actual speeds, a thread slowed for a moment included, where a
// split made before the pass can only follow the last steps'. Each thread keeps to its end
// of the arrays, as with contiguous shares.
class TwoEnds {
 public:
  TwoEnds() = default;
  // (a copy starts empty: the ends are set by reset() before every pass)
  TwoEnds(const TwoEnds&) {}
  TwoEnds& operator=(const TwoEnds&) { return *this; }
  void reset(int64_t nb) {
    ends_.store(static_cast<uint64_t>(nb) << 32, std::memory_order_relaxed);
  }
  // The next blocks [b0, b1) of thread t (0: front, 1: back); false when none are left.
  bool claim(int t, int64_t& b0, int64_t& b1) {
    uint64_t e = ends_.load(std::memory_order_relaxed);
    for (;;) {
      const int64_t f = static_cast<int64_t>(e & 0xFFFFFFFFu), b = static_cast<int64_t>(e >> 32);
      if (f >= b) return false;
      const int64_t n = std::max<int64_t>(1, (b - f) / 4);
      const uint64_t next = t == 0
                                ? (static_cast<uint64_t>(b) << 32) | static_cast<uint64_t>(f + n)
                                : (static_cast<uint64_t>(b - n) << 32) | static_cast<uint64_t>(f);
      if (ends_.compare_exchange_weak(e, next, std::memory_order_relaxed)) {
        b0 = t == 0 ? f : b - n;
        b1 = t == 0 ? f + n : b;
        return true;
      }
    }
  }

 private:
  alignas(64) std::atomic<uint64_t> ends_{0};
};

}  // namespace claydem::step
