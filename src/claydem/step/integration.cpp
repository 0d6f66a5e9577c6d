// claydem::step::Simulation integration: leapfrog with local damping for free discs and rigid
// clusters (vector kernels where the CPU has them), the cluster spans, the walls' motion
// (velocity, ramps, servo control).
#include "claydem/step/simulation.h"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <exception>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "claydem/contact/extended_law.h"
#include "claydem/step/cluster_step.h"
#include "claydem/step/pass_blocks.h"

#if defined(__x86_64__) && defined(__GNUC__)
// (GCC 12's AVX-512 intrinsics start masked operations from an undefined register, which
// its -Wmaybe-uninitialized reports wherever they are inlined: GCC bug 105593, fixed in 13)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#define CLAYDEM_GATHER_AVX2 1
#endif

namespace claydem::step {

using contact::ContactFlag;
using core::Vec2;

namespace {

// a where mask is all ones, b where it is zero: a select by bit masks, which the compiler
// vectorises (a ?: on doubles it keeps as a branch under the default trapping math).
inline double pick(uint64_t mask, double a, double b) {
  return std::bit_cast<double>((std::bit_cast<uint64_t>(a) & mask) |
                               (std::bit_cast<uint64_t>(b) & ~mask));
}

// The leapfrog of the particles [lo, hi) (one block), branch-free so that the compiler
// vectorises it: every particle is computed, a cluster member keeps its state (its body's
// pass sets it), a fixed velocity component its value. Per particle, the damping work,
// kinetic energy and squared displacement since the last build go to dmp, kin, dsq
// (indexed from lo), for the caller to sum in particle order. A function of its own, not
// inlined, its arrays restrict parameters: inside the OpenMP region's outlined body, or
// with the pointers in a struct, GCC 12 leaves the loop scalar. Built twice, for AVX2 and
// for generic x86-64, the processor choosing at run time: the same IEEE operations in the
// same order either way (no fused multiply-add: -ffp-contract=off), so the same bits.
//
// With mvx, mvy, mom (the running means, Settings::damping_mean_time > 0; else null) the
// damping acts on the velocity relative to its mean, and the means follow the new velocity
// by the fraction mean_rate of the difference each step; without, the loop is built without
// them (the same bits as before they existed).
[[gnu::noinline, gnu::target_clones("avx2", "default")]] void leapfrog_block(
    int64_t lo, int64_t hi, double gx, double gy, double alpha, double dt, double mean_rate,
    double* __restrict mvx, double* __restrict mvy, double* __restrict mom,
    const int32_t* __restrict pbody, const uint8_t* __restrict pfix, const double* __restrict pim,
    const double* __restrict pii, const double* __restrict pm, const double* __restrict phi,
    const double* __restrict pfx, const double* __restrict pfy, const double* __restrict ptq,
    const double* __restrict xb, const double* __restrict yb, double* __restrict pvx,
    double* __restrict pvy, double* __restrict pom, double* __restrict px, double* __restrict py,
    double* __restrict pth, double* __restrict dmp, double* __restrict kin,
    double* __restrict dsq) {
  static_assert(core::kFixVx == 1 && core::kFixVy == 2 && core::kFixSpin == 4);
  // The fixity bits and "free body" (bit 3) first as 64-bit words: with the 1-byte and
  // 4-byte fields in the loop below, GCC took 32 particles per vector iteration (the lanes
  // of the narrowest type), 8 registers per variable, and spilled most of them.
  uint64_t bits[kLeapfrogBlockMax];
  uint64_t all_free = 8, any_free = 0;
  for (int64_t i = lo; i < hi; ++i) {
    bits[i - lo] = static_cast<uint64_t>(pfix[i]) | (static_cast<uint64_t>(pbody[i] < 0) << 3);
    all_free &= bits[i - lo] == 8 ? 8 : 0;
    any_free |= bits[i - lo] & 8;
  }
  // (a block of cluster members only, common in a layer of clusters: the loop below would
  // keep every state and give each a squared displacement of 0, and the caller skips the
  // members' damping and energy terms: the same bits without it)
  if (!any_free) {
    for (int64_t i = lo; i < hi; ++i) dsq[i - lo] = 0.0;
    return;
  }
  // (all_free: every particle of the block free and unfixed, most blocks; the loop is then
  // built a second time with the bits known, its selects folded away: the same bits)
  const auto loop = [&](auto all_free_tag, auto mean_tag) __attribute__((always_inline)) {
    constexpr bool kMean = decltype(mean_tag)::value;
    for (int64_t i = lo; i < hi; ++i) {
      const uint64_t fix = decltype(all_free_tag)::value ? uint64_t{8} : bits[i - lo];
      const uint64_t free_body = 0 - (fix >> 3);
      const double im = pim[i], ii = pii[i];
      const double m = pm[i];
      double Fx = pfx[i] + m * gx, Fy = pfy[i] + m * gy, T = ptq[i];
      const double vx0 = pvx[i], vy0 = pvy[i], w0 = pom[i];
      // (the damping's reference: the velocity itself, or relative to its running mean)
      const double rx = kMean ? vx0 - mvx[i] : vx0, ry = kMean ? vy0 - mvy[i] : vy0;
      const double rw = kMean ? w0 - mom[i] : w0;
      const double dFx = -alpha * Fx * sgn(Fx * rx);
      const double dFy = -alpha * Fy * sgn(Fy * ry);
      const double dT = -alpha * T * sgn(T * rw);
      Fx += dFx;
      Fy += dFy;
      T += dT;
      // the fixity bits as masks by shifts (a test of the bits into bool does not vectorise)
      const double vx1f = vx0 + Fx * im * dt, vy1f = vy0 + Fy * im * dt, w1f = w0 + T * ii * dt;
      const double vx1 = pick(0 - (fix & 1), vx0, vx1f);
      const double vy1 = pick(0 - ((fix >> 1) & 1), vy0, vy1f);
      const double w1 = pick(0 - ((fix >> 2) & 1), w0, w1f);
      const double vxm = 0.5 * (vx0 + vx1), vym = 0.5 * (vy0 + vy1), wm = 0.5 * (w0 + w1);
      dmp[i - lo] = (dFx * vxm + dFy * vym + dT * wm) * dt;
      kin[i - lo] = 0.5 * m * (vxm * vxm + vym * vym) + phi[i] * wm * wm;
      const double x0 = px[i], y0 = py[i], th0 = pth[i];
      const double x1 = x0 + vx1 * dt, y1 = y0 + vy1 * dt, th1 = th0 + w1 * dt;
      if constexpr (kMean) {
        const double mx = mvx[i], my = mvy[i], mw = mom[i];
        mvx[i] = pick(free_body, mx + (vx1 - mx) * mean_rate, mx);
        mvy[i] = pick(free_body, my + (vy1 - my) * mean_rate, my);
        mom[i] = pick(free_body, mw + (w1 - mw) * mean_rate, mw);
      }
      pvx[i] = pick(free_body, vx1, vx0);
      pvy[i] = pick(free_body, vy1, vy0);
      pom[i] = pick(free_body, w1, w0);
      px[i] = pick(free_body, x1, x0);
      py[i] = pick(free_body, y1, y0);
      pth[i] = pick(free_body, th1, th0);
      const double ddx = x1 - xb[i], ddy = y1 - yb[i];
      dsq[i - lo] = pick(free_body, ddx * ddx + ddy * ddy, 0.0);  // (a member's: its body's)
    }
  };
  if (mvx == nullptr) {
    if (all_free)
      loop(std::true_type{}, std::false_type{});
    else
      loop(std::false_type{}, std::false_type{});
  } else if (all_free) {
    loop(std::true_type{}, std::true_type{});
  } else {
    loop(std::false_type{}, std::true_type{});
  }
}

#if CLAYDEM_GATHER_AVX2
// The force gather of particles [lo, hi) (one block, lo a multiple of 256) with AVX2: each
// particle's sum as one 256-bit accumulator (fx, fy, torque, unused), a contact's record
// (fx, fy, ti, tj) added in one instruction (as j: its lanes permuted and the signs of fx
// and fy flipped, (-fx, -fy, tj, ti), v + (-w) being v - w in IEEE arithmetic), in the
// order of the scalar loops (its contacts as i, as j, its walls), each lane the same IEEE
// operations: the same bits. A particle's accumulator is found from the low byte of its
// index (ContactList::jlow as j), without a load through the contact.
static_assert(kPartBlock == 256, "the gather places a particle in its block by its low byte");
[[gnu::target("avx2")]] void gather_block_avx2(
    int64_t lo, int64_t hi, const int32_t* __restrict cstart, const int32_t* __restrict jstart,
    const int32_t* __restrict jlist, const uint8_t* __restrict jlow, const int32_t* __restrict ci,
    const contact::PairForce* __restrict cforce, const int32_t* __restrict wstart,
    const int32_t* __restrict wp, const double* __restrict wfx, const double* __restrict wfy,
    const double* __restrict wtq, double* __restrict pfx, double* __restrict pfy,
    double* __restrict ptq) {
  alignas(32) double acc[kPartBlock][4];
  const int64_t m = hi - lo;
  const __m256d zero = _mm256_setzero_pd();
  for (int64_t q = 0; q < m; ++q) _mm256_store_pd(acc[q], zero);
  const double* f = &cforce[0].fx;
  for (int32_t k = cstart[lo], e = cstart[hi]; k < e; ++k) {
    double* a = acc[static_cast<uint8_t>(ci[k])];
    _mm256_store_pd(a, _mm256_add_pd(_mm256_load_pd(a), _mm256_loadu_pd(f + 4 * k)));
  }
  const __m256d flip = _mm256_setr_pd(-0.0, -0.0, 0.0, 0.0);
  for (int32_t s = jstart[lo], e = jstart[hi]; s < e; ++s) {
    double* a = acc[jlow[s]];
    const __m256d w =
        _mm256_xor_pd(_mm256_permute4x64_pd(_mm256_loadu_pd(f + 4 * jlist[s]), 0xB4), flip);
    _mm256_store_pd(a, _mm256_add_pd(_mm256_load_pd(a), w));
  }
  for (int32_t k = wstart[lo], e = wstart[hi]; k < e; ++k) {
    double* a = acc[wp[k] - lo];
    a[0] += wfx[k];
    a[1] += wfy[k];
    a[2] += wtq[k];
  }
  // out, four particles at a time: their four sums transposed into fx, fy, torque vectors
  int64_t q = 0;
  for (; q + 4 <= m; q += 4) {
    const __m256d r0 = _mm256_load_pd(acc[q]), r1 = _mm256_load_pd(acc[q + 1]);
    const __m256d r2 = _mm256_load_pd(acc[q + 2]), r3 = _mm256_load_pd(acc[q + 3]);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    _mm256_storeu_pd(pfx + lo + q, _mm256_permute2f128_pd(t0, t2, 0x20));
    _mm256_storeu_pd(pfy + lo + q, _mm256_permute2f128_pd(t1, t3, 0x20));
    _mm256_storeu_pd(ptq + lo + q, _mm256_permute2f128_pd(t0, t2, 0x31));
  }
  for (; q < m; ++q) {
    pfx[lo + q] = acc[q][0];
    pfy[lo + q] = acc[q][1];
    ptq[lo + q] = acc[q][2];
  }
}
#endif

// The forces of particles [lo, hi) (one block): each particle's sum over its contacts as i,
// then as j, then its wall contacts, in that order (the same sums in the same order for any
// thread count). The three lists of the block's particles are contiguous, so each is one flat
// loop that adds into the particle's entry: no loop per particle, whose trip counts of 0-5
// mispredicted a branch or more per particle. With AVX2, gather_block_avx2 does the same
// with one vector per particle's sum.
[[gnu::always_inline]] inline void gather_block(
    int64_t lo, int64_t hi, [[maybe_unused]] bool vector_gather, const int32_t* __restrict cstart,
    const int32_t* __restrict jstart, const int32_t* __restrict jlist,
    [[maybe_unused]] const uint8_t* __restrict jlow, const int32_t* __restrict ci,
    const int32_t* __restrict cj, const contact::PairForce* __restrict cforce,
    const int32_t* __restrict wstart, const int32_t* __restrict wp, const double* __restrict wfx,
    const double* __restrict wfy, const double* __restrict wtq, double* __restrict pfx,
    double* __restrict pfy, double* __restrict ptq) {
#if CLAYDEM_GATHER_AVX2
  // (where the block has at least two entries per particle: on sparse blocks, a loose
  // deposition's, zeroing and copying out the accumulators costs more than it saves)
  const int64_t entries = (cstart[hi] - cstart[lo]) + (jstart[hi] - jstart[lo]);
  if (vector_gather && entries >= 2 * (hi - lo)) {
    gather_block_avx2(lo, hi, cstart, jstart, jlist, jlow, ci, cforce, wstart, wp, wfx, wfy, wtq,
                      pfx, pfy, ptq);
    return;
  }
#endif
  for (int64_t i = lo; i < hi; ++i) {
    pfx[i] = 0.0;
    pfy[i] = 0.0;
    ptq[i] = 0.0;
  }
  for (int32_t k = cstart[lo], ke_ = cstart[hi]; k < ke_; ++k) {
    const int32_t i = ci[k];
    pfx[i] += cforce[k].fx;
    pfy[i] += cforce[k].fy;
    ptq[i] += cforce[k].ti;
  }
  for (int32_t s = jstart[lo], se = jstart[hi]; s < se; ++s) {
    const int32_t k = jlist[s], j = cj[k];
    const contact::PairForce& f = cforce[k];
    pfx[j] -= f.fx;
    pfy[j] -= f.fy;
    ptq[j] += f.tj;
  }
  for (int32_t k = wstart[lo], we = wstart[hi]; k < we; ++k) {
    const int32_t i = wp[k];
    pfx[i] += wfx[k];
    pfy[i] += wfy[k];
    ptq[i] += wtq[k];
  }
}

// A block's totals from leapfrog_block's per-particle terms dmp, kin, dsq (indexed from lo):
// the damping work and kinetic energy summed in particle order, skipping cluster members (the
// same sums, in the same order, as one loop that skipped them), and the largest squared
// displacement (0 for a member).
[[gnu::always_inline]] inline void sum_block_terms(int64_t lo, int64_t hi,
                                                   const int32_t* __restrict pbody,
                                                   const double* __restrict dmp,
                                                   const double* __restrict kin,
                                                   const double* __restrict dsq, double& damp,
                                                   double& ke, double& disp2) {
  for (int64_t i = lo; i < hi; ++i) {
    if (pbody[i] >= 0) continue;  // cluster member: integrated with its body
    damp -= dmp[i - lo];
    ke += kin[i - lo];
  }
  // A max is the same in any order, so four chains of it (one chain of maxsd was the loop's
  // critical path).
  double m4[4] = {0.0, 0.0, 0.0, 0.0};
  const int64_t nq = hi - lo;
  int64_t q = 0;
  for (; q + 4 <= nq; q += 4)
    for (int l = 0; l < 4; ++l) m4[l] = std::max(m4[l], dsq[q + l]);
  for (; q < nq; ++q) m4[0] = std::max(m4[0], dsq[q]);
  disp2 = std::max(std::max(m4[0], m4[1]), std::max(m4[2], m4[3]));
}

}  // namespace

void Simulation::refresh_mass_cache() {
  const auto& p = particles;
  const size_t n = p.size();
  mass_.resize(n);
  half_inertia_.resize(n);
  // The same expressions as the step used to evaluate per particle (1/inv_mass,
  // 0.5/inv_inertia): the cache changes no bits. Cluster members (inverse mass 0) are
  // skipped by the integration, their entries are never read.
  for (size_t i = 0; i < n; ++i) {
    mass_[i] = 1.0 / p.inv_mass[i];
    half_inertia_[i] = 0.5 / p.inv_inertia[i];
  }
  mass_cache_n_ = n;
}

// Cost of each block of the integration: its contact, reverse and wall entries (force
// gathering) and its free bodies (integration; cluster members are integrated with
// their cluster). The entries change at rebuilds only.
void Simulation::refresh_part_cost() {
  const auto& p = particles;
  const auto& c = contacts;
  const auto& wc = wall_contacts;
  const int64_t n = static_cast<int64_t>(p.size());
  const int64_t nb = (n + kPartBlock - 1) / kPartBlock;
  part_cost_prefix_.resize(nb + 1);
  part_cost_prefix_[0] = 0.0;
  const bool indexed = c.start.size() == static_cast<size_t>(n + 1) &&
                       c.jstart.size() == static_cast<size_t>(n + 1) &&
                       wc.start.size() == static_cast<size_t>(n + 1);
  for (int64_t b = 0; b < nb; ++b) {
    const int64_t lo = b * kPartBlock, hi = std::min(n, (b + 1) * kPartBlock);
    double cost = 0.0;
    if (indexed)
      cost += static_cast<double>((c.start[hi] - c.start[lo]) + (c.jstart[hi] - c.jstart[lo]) +
                                  (wc.start[hi] - wc.start[lo]));
    for (int64_t i = lo; i < hi; ++i) cost += p.body[i] < 0 ? kFreeBodyCost : 1.0;
    part_cost_prefix_[b + 1] = cost;
  }
  // a cluster in the block of its lowest member (where the thread running that block
  // integrates it, if it holds all its members)
  if (cluster_lo_.size() == clusters.size())
    for (int32_t lo : cluster_lo_)
      if (lo >= 0 && lo < n) part_cost_prefix_[lo / kPartBlock + 1] += kClusterCost;
  for (int64_t b = 0; b < nb; ++b) part_cost_prefix_[b + 1] += part_cost_prefix_[b];
}

// The integration in three parts, as the contact pass: integrate_prepare() (serial; it
// reads nothing that the contact pass writes, so step() calls it before that pass),
// integrate_share() (every thread), integrate_finish() (serial, after every share).
void Simulation::integrate_prepare() {
  auto& p = particles;
  auto& cl = clusters;
  const int64_t n = static_cast<int64_t>(p.size());
  // Blocks of kPartBlock particles: enough of them to share between threads evenly.
  const int64_t nb = (n + kPartBlock - 1) / kPartBlock;
  if (mass_cache_n_ != p.size()) refresh_mass_cache();
  if (cluster_lo_.size() != cl.size()) {
    refresh_cluster_spans();
    part_cost_prefix_.clear();  // (its cluster costs were from other spans)
  }
  // The damping's running means: from the bodies' velocities where they begin (or where the
  // count of bodies changed), dropped where the damping is on the velocity itself.
  if (settings.damping_mean_time > 0.0) {
    if (p.mean_vx.size() != p.size()) {
      p.mean_vx = p.vx;
      p.mean_vy = p.vy;
      p.mean_omega = p.omega;
    }
    if (cl.mean_vx.size() != cl.size()) {
      cl.mean_vx = cl.vx;
      cl.mean_vy = cl.vy;
      cl.mean_omega = cl.omega;
    }
  } else {
    for (auto* v :
         {&p.mean_vx, &p.mean_vy, &p.mean_omega, &cl.mean_vx, &cl.mean_vy, &cl.mean_omega})
      std::vector<double>().swap(*v);
  }
  part_damp_.resize(std::max<int64_t>(nb, 1));
  part_ke_.resize(std::max<int64_t>(nb, 1));
  part_disp_.resize(std::max<int64_t>(nb, 1));
  if (part_cost_prefix_.size() != static_cast<size_t>(nb + 1)) refresh_part_cost();
  part_balance_.prepare(part_cost_prefix_.data(), nb);
}

// The applied forces (by particle id) added to the block's forces, before the leapfrog.
static void add_applied(int64_t lo, int64_t hi, const int32_t* __restrict pid,
                        const double* __restrict afx, const double* __restrict afy,
                        double* __restrict pfx, double* __restrict pfy) {
  for (int64_t i = lo; i < hi; ++i) {
    pfx[i] += afx[pid[i]];
    pfy[i] += afy[pid[i]];
  }
}

void Simulation::integrate_share(int t, int nt) {
  auto& p = particles;
  const auto& c = contacts;
  const auto& wc = wall_contacts;
  const int64_t n = static_cast<int64_t>(p.size());
  auto& cl = clusters;
  const int64_t nbody = static_cast<int64_t>(cl.size());
  const double dt = settings.dt, alpha = settings.local_damping;
  const double gx = settings.gravity.x, gy = settings.gravity.y;
  const bool mean = settings.damping_mean_time > 0.0;
  const double mean_rate = mean_rate_of(settings);
  double* __restrict mvx = mean ? p.mean_vx.data() : nullptr;
  double* __restrict mvy = mean ? p.mean_vy.data() : nullptr;
  double* __restrict mom = mean ? p.mean_omega.data() : nullptr;
  const int32_t* __restrict cstart = c.start.data();
  const int32_t* __restrict jstart = c.jstart.data();
  const int32_t* __restrict jlist = c.jlist.data();
  const uint8_t* __restrict jlow = c.jlow.data();
  const int32_t* __restrict ci = c.i.data();
  const int32_t* __restrict cj = c.j.data();
  const contact::PairForce* __restrict cforce = c.force.data();
  const int32_t* __restrict wstart = wc.start.data();
  const int32_t* __restrict wp = wc.p.data();
  const double* __restrict wfx = wc.fx.data();
  const double* __restrict wfy = wc.fy.data();
  const double* __restrict wtq = wc.tq.data();
  double* __restrict pfx = p.fx.data();
  double* __restrict pfy = p.fy.data();
  double* __restrict ptq = p.tq.data();
  double* __restrict px = p.x.data();
  double* __restrict py = p.y.data();
  double* __restrict pth = p.theta.data();
  double* __restrict pvx = p.vx.data();
  double* __restrict pvy = p.vy.data();
  double* __restrict pom = p.omega.data();
  const double* __restrict pim = p.inv_mass.data();
  const double* __restrict pii = p.inv_inertia.data();
  const double* __restrict pm = mass_.data();
  const double* __restrict phi = half_inertia_.data();
  const int32_t* __restrict pbody = p.body.data();
  const uint8_t* __restrict pfix = p.fixity.data();
  const double* __restrict xb = x_build_.data();
  const double* __restrict yb = y_build_.data();
  double* __restrict damp_blocks = part_damp_.data();
  double* __restrict ke_blocks = part_ke_.data();
  double* __restrict disp_blocks = part_disp_.data();
  const ClusterStep cs =
      cluster_step_of(*this, x_build_, y_build_, cluster_damp_, cluster_ke_, cluster_disp2_);
  const bool vector_gather = contact::vector_kernels();
  const bool applied = !applied_fx_.empty();
  const int32_t* __restrict pid = p.id.data();
  const double* __restrict afx = applied_fx_.data();
  const double* __restrict afy = applied_fy_.data();
  int64_t b_first, b_last;
  part_balance_.share(t, nt, b_first, b_last);
  for (int64_t b = b_first; b < b_last; ++b) {
    double damp = 0.0, ke = 0.0, disp2 = 0.0;
    const int64_t hi = std::min(n, (b + 1) * kPartBlock);
    // The block's forces first (then, from L1, the leapfrog).
    const int64_t lo = b * kPartBlock;
    gather_block(lo, hi, vector_gather, cstart, jstart, jlist, jlow, ci, cj, cforce, wstart, wp,
                 wfx, wfy, wtq, pfx, pfy, ptq);
    // The leapfrog (leapfrog_block), then its energy terms summed.
    double dmp[kPartBlock], kin[kPartBlock], dsq[kPartBlock];
    if (applied) add_applied(lo, hi, pid, afx, afy, pfx, pfy);
    leapfrog_block(lo, hi, gx, gy, alpha, dt, mean_rate, mvx, mvy, mom, pbody, pfix, pim, pii, pm,
                   phi, pfx, pfy, ptq, xb, yb, pvx, pvy, pom, px, py, pth, dmp, kin, dsq);
    sum_block_terms(lo, hi, pbody, dmp, kin, dsq, damp, ke, disp2);
    damp_blocks[b] = damp;
    ke_blocks[b] = ke;
    disp_blocks[b] = disp2;
  }
  // Then the rigid clusters whose lowest member is in this thread's particles; one with a
  // member beyond them waits for the end of the region (the other thread's leapfrog still
  // writes that member back).
  if (nbody > 0) {
    const int64_t p0 = b_first * kPartBlock, p1 = std::min(n, b_last * kPartBlock);
    step_share_clusters(cs, cluster_lo_sorted_.data(), cluster_by_lo_.data(), cluster_hi_.data(),
                        nbody, p0, p1, straddle_[t]);
  }
  part_balance_.finish(t, nt);
}

void Simulation::set_applied_forces(std::vector<double> fx_by_id, std::vector<double> fy_by_id) {
  if (fx_by_id.size() != fy_by_id.size())
    throw std::invalid_argument("applied forces: the x and y arrays differ in size");
  for (size_t i = 0; i < particles.size(); ++i)
    if (static_cast<size_t>(particles.id[i]) >= fx_by_id.size())
      throw std::invalid_argument("applied forces: a particle id beyond the arrays");
  applied_fx_ = std::move(fx_by_id);
  applied_fy_ = std::move(fy_by_id);
}

void Simulation::clear_applied_forces() {
  applied_fx_.clear();
  applied_fy_.clear();
}

// The applied forces' work over the step just taken, F . v_new dt (v_new dt: the step's
// displacement), per block of particles in order, then the blocks in order.
static double applied_work_of(const core::Particles& p, const std::vector<double>& afx,
                              const std::vector<double>& afy, double dt) {
  double work = 0.0;
  const int64_t n = static_cast<int64_t>(p.size());
  for (int64_t lo = 0; lo < n; lo += kPartBlock) {
    double w = 0.0;
    for (int64_t i = lo, hi = std::min(n, lo + kPartBlock); i < hi; ++i) {
      const auto id = static_cast<size_t>(p.id[i]);
      w += (afx[id] * p.vx[i] + afy[id] * p.vy[i]) * dt;
    }
    work += w;
  }
  return work;
}

void Simulation::integrate_finish(int threads_used) {
  const int64_t n = static_cast<int64_t>(particles.size());
  const int64_t nb = (n + kPartBlock - 1) / kPartBlock;
  const int64_t nbody = static_cast<int64_t>(clusters.size());
  const ClusterStep cs =
      cluster_step_of(*this, x_build_, y_build_, cluster_damp_, cluster_ke_, cluster_disp2_);
  part_balance_.update();
  damping_work_ += sum_blocks(part_damp_, nb);
  kinetic_ = sum_blocks(part_ke_, nb);
  max_disp2_ = 0.0;
  for (int64_t b = 0; b < nb; ++b) max_disp2_ = std::max(max_disp2_, part_disp_[b]);
  if (nbody == 0) {
    if (!applied_fx_.empty())
      applied_work_ += applied_work_of(particles, applied_fx_, applied_fy_, settings.dt);
    return;
  }
  for (int t = 0; t < threads_used; ++t) {
    step_cluster_list(cs, straddle_[t].data(), straddle_[t].size());
    clusters_late_ += static_cast<int64_t>(straddle_[t].size());
  }
  // The clusters' energy terms: per block of kClusterBlock clusters in cluster order, then
  // the blocks in order (the order the golden state hashes were made with).
  double damp_sum = 0.0, ke_sum = 0.0;
  for (int64_t blk = 0; blk * kClusterBlock < nbody; ++blk) {
    double damp = 0.0, ke = 0.0;
    for (int64_t b = blk * kClusterBlock, hi = std::min(nbody, (blk + 1) * kClusterBlock); b < hi;
         ++b) {
      damp -= cluster_damp_[b];
      ke += cluster_ke_[b];
    }
    damp_sum += damp;
    ke_sum += ke;
  }
  // (the largest displacement in four max chains, as for the particles: the same value)
  double m4[4] = {0.0, 0.0, 0.0, 0.0};
  int64_t b = 0;
  for (; b + 4 <= nbody; b += 4)
    for (int l = 0; l < 4; ++l) m4[l] = std::max(m4[l], cluster_disp2_[b + l]);
  for (; b < nbody; ++b) m4[0] = std::max(m4[0], cluster_disp2_[b]);
  max_disp2_ = std::max(max_disp2_, std::max(std::max(m4[0], m4[1]), std::max(m4[2], m4[3])));
  damping_work_ += damp_sum;
  kinetic_ += ke_sum;
  if (!applied_fx_.empty())
    applied_work_ += applied_work_of(particles, applied_fx_, applied_fy_, settings.dt);
}

void Simulation::integrate() {
  integrate_prepare();
  int threads_used = 1;
#pragma omp parallel if (static_cast <int64_t>(particles.size()) > kParallelMin)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    if (t == 0) threads_used = nt;
    integrate_share(t, nt);
  }
  integrate_finish(threads_used);
}

// Each cluster's lowest and highest member index, and the clusters in order of the lowest:
// the integration gives a cluster to the thread whose particle share holds all its members
// (after that thread's particles: their forces are then gathered, in its cache). The
// members change their indices only when the store is reordered or clusters are added,
// both before a rebuild.
void Simulation::refresh_cluster_spans() {
  const auto& cl = clusters;
  const int64_t nbody = static_cast<int64_t>(cl.size());
  cluster_lo_.resize(nbody);
  cluster_hi_.resize(nbody);
  for (int64_t b = 0; b < nbody; ++b) {
    int32_t lo = INT32_MAX, hi = -1;
    for (int32_t m = cl.first[b]; m < cl.first[b] + cl.count[b]; ++m) {
      lo = std::min(lo, cl.member_particle[m]);
      hi = std::max(hi, cl.member_particle[m]);
    }
    cluster_lo_[b] = lo;
    cluster_hi_[b] = hi;
  }
  cluster_by_lo_.resize(nbody);
  std::iota(cluster_by_lo_.begin(), cluster_by_lo_.end(), 0);
  std::stable_sort(cluster_by_lo_.begin(), cluster_by_lo_.end(),
                   [&](int32_t a, int32_t b) { return cluster_lo_[a] < cluster_lo_[b]; });
  cluster_lo_sorted_.resize(nbody);
  for (int64_t q = 0; q < nbody; ++q) cluster_lo_sorted_[q] = cluster_lo_[cluster_by_lo_[q]];
  const size_t nt = static_cast<size_t>(omp_get_max_threads());
  straddle_.resize(std::max(straddle_.size(), nt));
  for (auto& v : straddle_) v.reserve(nbody);
  cluster_damp_.resize(nbody);
  cluster_ke_.resize(nbody);
  cluster_disp2_.resize(nbody);
}

void Simulation::move_walls() {
  const double dt = settings.dt;
  double wmax = 0.0;
  for (auto& w : walls) {
    if (w.control == core::WallControl::kServo) {
      const double measured = -dot(w.force, w.normal);  // particles pushing on the wall
      // Gain from the wall's contact stiffnesses; with no contact yet, from the stiffest
      // law of the wall's material with a material other than its own (the particles').
      double kmax = 0.0;
      for (size_t m = 0; m < materials.size(); ++m)
        if (static_cast<int32_t>(m) != w.material) kmax = std::max(kmax, law(m, w.material).kn);
      if (kmax == 0.0) kmax = law(w.material, w.material).kn;
      const double ksum = std::max(w.stiffness_sum, kmax);
      const double gain = w.servo_gain_factor / (ksum * dt);
      double vn = gain * (w.servo_target_N - measured);
      vn = std::clamp(vn, -w.servo_max_speed, w.servo_max_speed);
      w.velocity = vn * w.normal;
    } else if (w.ramp_duration > 0.0) {
      const double f = std::clamp((time + dt - w.ramp_t0) / w.ramp_duration, 0.0, 1.0);
      w.velocity = w.ramp_from + f * (w.ramp_to - w.ramp_from);
    }
    // work done on the particles: force on particles (-force) . velocity
    wall_work_ -= dot(w.force, w.velocity) * dt;
    const Vec2 dp = dt * w.velocity;
    w.p0 += dp;
    w.p1 += dp;
    w.displacement += dp;
    wmax = std::max(wmax, norm(dp));
  }
  wall_disp_since_build_ += wmax;
}

}  // namespace claydem::step
