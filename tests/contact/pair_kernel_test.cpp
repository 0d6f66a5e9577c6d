// The vector pair kernel (AVX2) against the scalar one: the same bits for every output,
// on states built to take every branch of the law (open, overlapping, bonded under every
// rule, breaking in tension and in shear, held at the limit, sliding, viscous damping,
// several materials), for block sizes that leave every tail length.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <random>

#include "claydem/contact/pair_kernel.h"
#include "test_util.h"

namespace claydem {
namespace {

using contact::BondRule;

struct State {
  std::vector<double> x, y, r, vx, vy, om, me;
  std::vector<int32_t> mat, ci, cj;
  std::vector<double> fs, fn;
  std::vector<uint8_t> flags;
  std::vector<contact::PairForce> force;
};

// n particles on a jittered grid (spacing about one diameter, so that neighbours overlap,
// touch or stand apart) and every pair of grid neighbours as a candidate, a random history.
// Materials at random, or (banded) in bands of rows: most groups of four pairs then have
// one law, some two (the vector kernel's two ways of reading the laws).
State make_state(uint32_t seed, int nm, int side, bool banded) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s;
  const int n = side * side;
  for (int q = 0; q < n; ++q) {
    const double r = 0.01 * (1.0 + 0.2 * u(g));
    s.r.push_back(r);
    s.x.push_back((q % side) * 0.0198 + 0.0015 * u(g));
    s.y.push_back((q / side) * 0.0198 + 0.0015 * u(g));
    s.vx.push_back(0.05 * u(g));
    s.vy.push_back(0.05 * u(g));
    s.om.push_back(2.0 * u(g));
    s.me.push_back(0.5 + 0.4 * u(g));
    s.mat.push_back(banded ? static_cast<int32_t>((q / side / 5) % nm)
                           : static_cast<int32_t>(g() % nm));
  }
  for (int q = 0; q < n; ++q)
    for (int d : {1, side - 1, side, side + 1}) {
      const int p = q + d;
      if (p >= n) continue;
      s.ci.push_back(q);
      s.cj.push_back(p);
    }
  const size_t nc = s.ci.size();
  for (size_t k = 0; k < nc; ++k) {
    // shear histories from small to beyond every limit; half the pairs bonded (the engine
    // only bonds pairs whose law is bondable: the caller clears the others)
    s.fs.push_back(std::ldexp(u(g), static_cast<int>(g() % 24) - 6));
    s.fn.push_back(u(g));
    uint8_t f = 0;
    if (g() % 2) f |= contact::kBonded | contact::kWasBonded;
    if (g() % 2) f |= contact::kTouching;
    if (g() % 7 == 0) f |= contact::kYielded;
    s.flags.push_back(f);
  }
  s.force.assign(nc, contact::PairForce{1.0, 2.0, 3.0, 4.0});  // overwritten by the pass
  return s;
}

std::vector<contact::PairLaw> make_laws(int nm, uint32_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const BondRule rules[] = {BondRule::kNone, BondRule::kPfc, BondRule::kLaw1, BondRule::kLaw2,
                            BondRule::kLaw3};
  std::vector<contact::PairLaw> laws(nm * nm);
  for (int a = 0; a < nm; ++a)
    for (int b = a; b < nm; ++b) {
      contact::PairLaw L;
      L.kn = 1e6 * (1.0 + u(g));
      L.ks = (a + b) % 4 == 3 ? 0.0 : 4e5 * (1.0 + u(g));  // one law without shear spring
      L.mu = 0.6 * u(g);
      L.rule = rules[(a * nm + b + seed) % 5];
      L.an = 5e3 * u(g);
      L.as = 5e3 * u(g);
      L.beta = (a + b) % 3 == 1 ? 0.3 * u(g) : 0.0;
      laws[a * nm + b] = laws[b * nm + a] = L;
    }
  return laws;
}

contact::PairArgs args_of(State& s, const std::vector<contact::PairLaw>& laws,
                          const contact::LawColumns& cols, int nm) {
  return {s.x.data(),  s.y.data(),     s.r.data(),
          s.vx.data(), s.vy.data(),    s.om.data(),
          s.me.data(), s.mat.data(),   static_cast<int64_t>(s.x.size()),
          s.ci.data(), s.cj.data(),    s.fs.data(),
          s.fn.data(), s.flags.data(), s.force.data(),
          laws.data(), &cols,          nm,
          1e-4};
}

bool same_bits(double a, double b) {
  return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

struct Coverage {
  int64_t live = 0, events = 0;
  int slip = 0, released = 0, visc = 0;
};

// Runs both kernels over blocks of `block` pairs, `steps` times (each step moves the
// particles a little, so that the histories evolve), and compares every bit.
// pair_law: the vector kernel reads each pair's law index (the engine's contacts.law)
// instead of the particles' materials.
void compare(uint32_t seed, int nm, int64_t block, int steps, bool banded, bool pair_law,
             Coverage& cov) {
  State s = make_state(seed, nm, 24, banded);
  const auto laws = make_laws(nm, seed);
  for (size_t k = 0; k < s.ci.size(); ++k)
    if (!laws[s.mat[s.ci[k]] * nm + s.mat[s.cj[k]]].bondable())
      s.flags[k] &= static_cast<uint8_t>(~(contact::kBonded | contact::kWasBonded));
  contact::LawColumns cols;
  cols.assign(laws);
  State v = s;
  const int64_t nc = static_cast<int64_t>(s.ci.size());
  std::vector<uint16_t> law(nc);
  for (int64_t k = 0; k < nc; ++k)
    law[k] = static_cast<uint16_t>(s.mat[s.ci[k]] * nm + s.mat[s.cj[k]]);
  for (int step = 0; step < steps; ++step) {
    for (int64_t lo = 0; lo < nc; lo += block) {
      const int64_t hi = std::min(nc, lo + block);
      contact::PairSums a, b;
      contact::pair_block_scalar(args_of(s, laws, cols, nm), lo, hi, a);
      contact::PairArgs va = args_of(v, laws, cols, nm);
      if (pair_law) va.pair_law = law.data();
      contact::pair_block(va, lo, hi, b);
      ASSERT_TRUE(same_bits(a.slip, b.slip)) << "block " << lo << " step " << step;
      ASSERT_TRUE(same_bits(a.visc, b.visc)) << "block " << lo << " step " << step;
      ASSERT_TRUE(same_bits(a.released, b.released)) << "block " << lo << " step " << step;
      ASSERT_EQ(a.live, b.live);
      ASSERT_EQ(a.events, b.events);
      cov.live += a.live;
      cov.events += a.events;
      cov.slip += a.slip > 0.0;
      cov.released += a.released > 0.0;
      cov.visc += a.visc != 0.0;
    }
    for (int64_t k = 0; k < nc; ++k) {
      ASSERT_TRUE(same_bits(s.fs[k], v.fs[k])) << "pair " << k << " step " << step;
      ASSERT_TRUE(same_bits(s.fn[k], v.fn[k])) << "pair " << k << " step " << step;
      ASSERT_EQ(s.flags[k], v.flags[k]) << "pair " << k << " step " << step;
      ASSERT_EQ(std::memcmp(&s.force[k], &v.force[k], sizeof(contact::PairForce)), 0)
          << "pair " << k << " step " << step;
    }
    // move: each particle by its velocity over a long step (both states alike), and
    // clear the events as the engine's log does
    for (size_t q = 0; q < s.x.size(); ++q) {
      s.x[q] += s.vx[q] * 2e-3;
      s.y[q] += s.vy[q] * 2e-3;
    }
    v.x = s.x;
    v.y = s.y;
    for (auto* st : {&s, &v})
      for (auto& f : st->flags)
        f &= static_cast<uint8_t>(~(contact::kEventTensile | contact::kEventShear));
  }
}

// The lane widths this processor runs: 4 (AVX2) and 8 (AVX-512), each capped in turn.
std::vector<int> lane_widths() {
  std::vector<int> w;
  for (int lanes : {4, 8}) {
    contact::set_vector_lanes(lanes);
    if (contact::vector_lanes() == lanes) w.push_back(lanes);
  }
  contact::set_vector_kernels(true);
  return w;
}

void vector_and_scalar_same_bits(int lanes) {
  contact::set_vector_lanes(lanes);
  ASSERT_EQ(contact::vector_lanes(), lanes);
  Coverage cov;
  for (int nm : {1, 3})
    for (bool banded : {false, true})
      for (bool pair_law : {false, true})
        for (uint32_t seed : {1u, 2u, 3u, 4u, 5u})
          for (int64_t block : {1, 3, 4, 5, 7, 8, 12, 13, 15, 64, 1021, 1024}) {
            if (nm == 1 && (banded || pair_law)) continue;
            compare(seed, nm, block, 6, banded, pair_law, cov);
            if (::testing::Test::HasFatalFailure()) return;
          }
  // the states took the law's branches
  EXPECT_GT(cov.live, 1000);
  EXPECT_GT(cov.events, 50);
  EXPECT_GT(cov.slip, 50);
  EXPECT_GT(cov.released, 50);
  EXPECT_GT(cov.visc, 50);
  contact::set_vector_kernels(true);
}

TEST(PairKernel, VectorAndScalarGiveTheSameBits) {
  const auto widths = lane_widths();
  if (widths.empty()) GTEST_SKIP() << "no AVX2 on this processor";
  for (int lanes : widths) {
    SCOPED_TRACE(lanes);
    vector_and_scalar_same_bits(lanes);
    if (HasFatalFailure()) return;
  }
}

TEST(PairKernel, EightLanesWhereTheProcessorHasAvx512) {
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512dq") ||
      !__builtin_cpu_supports("avx512bw") || !__builtin_cpu_supports("avx512vl"))
    GTEST_SKIP() << "no AVX-512 on this processor";
  EXPECT_EQ(contact::vector_lanes(), 8);
  EXPECT_EQ(lane_widths(), (std::vector<int>{4, 8}));
}

TEST(PairKernel, TheSwitchSelectsTheScalarKernel) {
  const bool had = contact::vector_kernels();
  const int lanes = contact::vector_lanes();
  contact::set_vector_kernels(false);
  EXPECT_FALSE(contact::vector_kernels());
  EXPECT_EQ(contact::vector_lanes(), 0);
  contact::set_vector_lanes(4);
  EXPECT_EQ(contact::vector_lanes(), had ? 4 : 0);
  contact::set_vector_kernels(true);
  EXPECT_EQ(contact::vector_kernels(), had);
  EXPECT_EQ(contact::vector_lanes(), lanes);
}

// The engine: a bonded, compressed block of discs of two materials with viscous damping,
// run with either kernel, ends in the same state.
uint64_t run_block(bool vector, int lanes = 8) {
  contact::set_vector_lanes(vector ? lanes : 0);
  auto s = test::make_sim(2e8, 8e7, 0.4);
  s.materials.push_back({"m2", 2500.0, 1e8, 5e7, 0.3});
  s.default_laws();
  for (auto& L : s.laws) {
    L.rule = BondRule::kPfc;
    L.an = 2e5;
    L.as = 1e5;
    L.beta = 0.2;
  }
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int q = 0; q < 900; ++q)
    s.particles.add_disc((q % 30) * 0.0199, (q / 30) * 0.0199, 0.01 * (1.0 + 0.05 * u(g)), 2000.0,
                         static_cast<int32_t>(q % 2));
  s.settings.dt = 2e-6;
  s.settings.gravity = {0.0, -9.81};
  s.rebuild();
  s.install_bonds(0, 0, 1e-4);
  s.install_bonds(0, 1, 1e-4);
  s.install_bonds(1, 1, 1e-4);
  for (size_t q = 0; q < s.particles.size(); ++q) {  // shake it: bonds break, pairs slide
    s.particles.vx[q] = 0.5 * u(g);
    s.particles.vy[q] = 0.5 * u(g);
  }
  for (int k = 0; k < 400; ++k) s.step();
  contact::set_vector_kernels(true);
  return s.state_hash();
}

TEST(PairKernel, EngineRunsAreTheSameWithEitherKernel) {
  const auto widths = lane_widths();
  if (widths.empty()) GTEST_SKIP() << "no AVX2 on this processor";
  const uint64_t scalar = run_block(false);
  for (int lanes : widths) {
    contact::set_vector_lanes(lanes);
    EXPECT_EQ(run_block(true, lanes), scalar) << lanes << " lanes";
  }
  contact::set_vector_kernels(true);
}

}  // namespace
}  // namespace claydem
