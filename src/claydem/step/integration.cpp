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
// sign(F v) as -1, 0, +1 (0 for NaN), from selects of doubles (vectorisable)
inline double sgn(double v) {
  return (v > 0.0 ? 1.0 : 0.0) - (v < 0.0 ? 1.0 : 0.0);
}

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
[[gnu::noinline, gnu::target_clones("avx2", "default")]] void leapfrog_block(
    int64_t lo, int64_t hi, double gx, double gy, double alpha, double dt,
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
  const auto loop = [&](auto all_free_tag) __attribute__((always_inline)) {
    for (int64_t i = lo; i < hi; ++i) {
      const uint64_t fix = decltype(all_free_tag)::value ? uint64_t{8} : bits[i - lo];
      const uint64_t free_body = 0 - (fix >> 3);
      const double im = pim[i], ii = pii[i];
      const double m = pm[i];
      double Fx = pfx[i] + m * gx, Fy = pfy[i] + m * gy, T = ptq[i];
      const double vx0 = pvx[i], vy0 = pvy[i], w0 = pom[i];
      const double dFx = -alpha * Fx * sgn(Fx * vx0);
      const double dFy = -alpha * Fy * sgn(Fy * vy0);
      const double dT = -alpha * T * sgn(T * w0);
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
  if (all_free)
    loop(std::true_type{});
  else
    loop(std::false_type{});
}

#if CLAYDEM_GATHER_AVX2
// The force gather of particles [lo, hi) (one block) with AVX2: each particle's sum as one
// 256-bit accumulator (fx, fy, torque, unused), a contact's record (fx, fy, ti, tj) added
// in one instruction (as j: fx and fy subtracted, tj added, from the record's lanes
// permuted), in the order of the scalar loops (its contacts as i, as j, its walls), each
// lane the same IEEE operations: the same bits. Half the instructions of three scalar
// read-modify-writes per contact.
[[gnu::target("avx2")]] void gather_block_avx2(
    int64_t lo, int64_t hi, const int32_t* __restrict cstart, const int32_t* __restrict jstart,
    const int32_t* __restrict jlist, const int32_t* __restrict ci, const int32_t* __restrict cj,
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
    double* a = acc[ci[k] - lo];
    _mm256_store_pd(a, _mm256_add_pd(_mm256_load_pd(a), _mm256_loadu_pd(f + 4 * k)));
  }
  for (int32_t s = jstart[lo], e = jstart[hi]; s < e; ++s) {
    const int32_t k = jlist[s];
    double* a = acc[cj[k] - lo];
    // (fx, fy, ti, tj) -> (fx, fy, tj, ti); lanes 0, 1 subtracted, 2 added
    const __m256d w = _mm256_permute4x64_pd(_mm256_loadu_pd(f + 4 * k), 0xB4);
    const __m256d v = _mm256_load_pd(a);
    _mm256_store_pd(a, _mm256_blend_pd(_mm256_sub_pd(v, w), _mm256_add_pd(v, w), 0xC));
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

// A rigid cluster's step: its members' forces summed about its centroid, the damped
// leapfrog of the body, the members placed on it; its damping work, kinetic energy and
// largest squared member displacement since the build go to damp, ke, disp2 [b] (summed
// afterwards in cluster order). Each cluster on its own: whichever thread runs it, and
// when, enters no result.
struct ClusterStep {
  const double *mass, *inertia;
  const int32_t *first, *count, *member;
  const double *mdx, *mdy;
  double *x, *y, *th, *vx, *vy, *om, *fx, *fy, *tq;
  const double *pfx, *pfy, *ptq;
  double *px, *py, *pth, *pvx, *pvy, *pom;
  const double *xb, *yb;
  double *damp, *ke, *disp2;
  double gx, gy, alpha, dt;
  bool wide;  // full batches with AVX-512 (step_clusters8): the same bits
};

ClusterStep cluster_step_of(Simulation& sim, const std::vector<double>& xb,
                            const std::vector<double>& yb, std::vector<double>& damp,
                            std::vector<double>& ke, std::vector<double>& disp2) {
  auto& cl = sim.clusters;
  auto& p = sim.particles;
  return ClusterStep{cl.mass.data(),
                     cl.inertia.data(),
                     cl.first.data(),
                     cl.count.data(),
                     cl.member_particle.data(),
                     cl.member_dx.data(),
                     cl.member_dy.data(),
                     cl.x.data(),
                     cl.y.data(),
                     cl.theta.data(),
                     cl.vx.data(),
                     cl.vy.data(),
                     cl.omega.data(),
                     cl.fx.data(),
                     cl.fy.data(),
                     cl.tq.data(),
                     p.fx.data(),
                     p.fy.data(),
                     p.tq.data(),
                     p.x.data(),
                     p.y.data(),
                     p.theta.data(),
                     p.vx.data(),
                     p.vy.data(),
                     p.omega.data(),
                     xb.data(),
                     yb.data(),
                     damp.data(),
                     ke.data(),
                     disp2.data(),
                     sim.settings.gravity.x,
                     sim.settings.gravity.y,
                     sim.settings.local_damping,
                     sim.settings.dt,
                     contact::vector_lanes() >= 8};
}

// The step of the clusters list[0 .. n), n <= kClusterBatch, in three passes over the
// batch: each cluster's sums, damped leapfrog and orientation; the cosines and sines; the
// members placed. Each cluster gets the operations of stepping it alone, in the same order
// (the same bits); the batch gives the processor independent clusters side by side, where
// one cluster at a time was a chain of latencies (a division, then sin and cos, then the
// members).
constexpr int kClusterBatch = 8;
#if CLAYDEM_GATHER_AVX2
// step_clusters for a full batch of eight with AVX-512: each cluster a lane, the same IEEE
// operations per cluster in the same order (a member beyond a cluster's count leaves its
// lane's sums unchanged by a masked add), the cosines and sines still one at a time (glibc's
// scalar sincos; a vector one gives other bits). Loads and stores of the clusters' and the
// members' entries go through their indices one lane at a time.
#define CLAYDEM_AVX512 [[gnu::target("avx512f,avx512dq,avx512vl"), gnu::always_inline]] inline
CLAYDEM_AVX512 __m512d load8(const double* base, const int32_t* id) {
  const __m256d lo = _mm256_setr_pd(base[id[0]], base[id[1]], base[id[2]], base[id[3]]);
  const __m256d hi = _mm256_setr_pd(base[id[4]], base[id[5]], base[id[6]], base[id[7]]);
  return _mm512_insertf64x4(_mm512_zextpd256_pd512(lo), hi, 1);
}
CLAYDEM_AVX512 void store8(double* base, const int32_t* id, __m512d v, unsigned lanes = 0xFF) {
  alignas(64) double t[8];
  _mm512_store_pd(t, v);
  for (int l = 0; l < 8; ++l)
    if (lanes >> l & 1) base[id[l]] = t[l];
}
// sgn(v): (v > 0 ? 1 : 0) - (v < 0 ? 1 : 0)
CLAYDEM_AVX512 __m512d sgn8(__m512d v) {
  const __m512d z = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  return _mm512_sub_pd(_mm512_maskz_mov_pd(_mm512_cmp_pd_mask(v, z, _CMP_GT_OQ), one),
                       _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(v, z, _CMP_LT_OQ), one));
}
#undef CLAYDEM_AVX512

[[gnu::target("avx512f,avx512dq,avx512vl")]] void step_clusters8(const ClusterStep& s,
                                                                 const int32_t* list) {
  using V = __m512d;
  alignas(32) int32_t b8[8], m0[8], cnt[8], k8[8];
  int maxc = 0;
  for (int l = 0; l < 8; ++l) {
    b8[l] = list[l];
    m0[l] = s.first[b8[l]];
    cnt[l] = s.count[b8[l]];
    maxc = std::max(maxc, cnt[l]);
  }
  const V mass = load8(s.mass, b8), inertia = load8(s.inertia, b8);
  const V x0 = load8(s.x, b8), y0 = load8(s.y, b8);
  const V gx = _mm512_set1_pd(s.gx), gy = _mm512_set1_pd(s.gy), dt = _mm512_set1_pd(s.dt);
  const V half = _mm512_set1_pd(0.5), malpha = _mm512_set1_pd(-s.alpha);
  V Fx = _mm512_mul_pd(mass, gx), Fy = _mm512_mul_pd(mass, gy), T = _mm512_setzero_pd();
  // the members' indices of round m (a lane past its count repeats its first member, masked)
  const auto members = [&](int m) {
    unsigned act = 0;
    for (int l = 0; l < 8; ++l) {
      const bool in = m < cnt[l];
      k8[l] = s.member[m0[l] + (in ? m : 0)];
      act |= static_cast<unsigned>(in) << l;
    }
    return static_cast<__mmask8>(act);
  };
  for (int m = 0; m < maxc; ++m) {
    const __mmask8 act = members(m);
    const V fx = load8(s.pfx, k8), fy = load8(s.pfy, k8), tq = load8(s.ptq, k8);
    const V xk = load8(s.px, k8), yk = load8(s.py, k8);
    Fx = _mm512_mask_add_pd(Fx, act, Fx, fx);
    Fy = _mm512_mask_add_pd(Fy, act, Fy, fy);
    const V t = _mm512_add_pd(_mm512_sub_pd(_mm512_mul_pd(_mm512_sub_pd(xk, x0), fy),
                                            _mm512_mul_pd(_mm512_sub_pd(yk, y0), fx)),
                              tq);
    T = _mm512_mask_add_pd(T, act, T, t);
  }
  store8(s.fx, b8, _mm512_sub_pd(Fx, _mm512_mul_pd(mass, gx)));
  store8(s.fy, b8, _mm512_sub_pd(Fy, _mm512_mul_pd(mass, gy)));
  store8(s.tq, b8, T);
  const V vx0 = load8(s.vx, b8), vy0 = load8(s.vy, b8), w0 = load8(s.om, b8);
  const V dFx = _mm512_mul_pd(_mm512_mul_pd(malpha, Fx), sgn8(_mm512_mul_pd(Fx, vx0)));
  const V dFy = _mm512_mul_pd(_mm512_mul_pd(malpha, Fy), sgn8(_mm512_mul_pd(Fy, vy0)));
  const V dT = _mm512_mul_pd(_mm512_mul_pd(malpha, T), sgn8(_mm512_mul_pd(T, w0)));
  Fx = _mm512_add_pd(Fx, dFx);
  Fy = _mm512_add_pd(Fy, dFy);
  T = _mm512_add_pd(T, dT);
  const V vx1 = _mm512_add_pd(vx0, _mm512_mul_pd(_mm512_div_pd(Fx, mass), dt));
  const V vy1 = _mm512_add_pd(vy0, _mm512_mul_pd(_mm512_div_pd(Fy, mass), dt));
  const V w1 = _mm512_add_pd(w0, _mm512_mul_pd(_mm512_div_pd(T, inertia), dt));
  const V vxm = _mm512_mul_pd(half, _mm512_add_pd(vx0, vx1));
  const V vym = _mm512_mul_pd(half, _mm512_add_pd(vy0, vy1));
  const V wm = _mm512_mul_pd(half, _mm512_add_pd(w0, w1));
  store8(
      s.damp, b8,
      _mm512_mul_pd(_mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dFx, vxm), _mm512_mul_pd(dFy, vym)),
                                  _mm512_mul_pd(dT, wm)),
                    dt));
  store8(
      s.ke, b8,
      _mm512_add_pd(_mm512_mul_pd(_mm512_mul_pd(half, mass),
                                  _mm512_add_pd(_mm512_mul_pd(vxm, vxm), _mm512_mul_pd(vym, vym))),
                    _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(half, inertia), wm), wm)));
  store8(s.vx, b8, vx1);
  store8(s.vy, b8, vy1);
  store8(s.om, b8, w1);
  const V x1 = _mm512_add_pd(x0, _mm512_mul_pd(vx1, dt));
  const V y1 = _mm512_add_pd(y0, _mm512_mul_pd(vy1, dt));
  const V th1 = _mm512_add_pd(load8(s.th, b8), _mm512_mul_pd(w1, dt));
  store8(s.x, b8, x1);
  store8(s.y, b8, y1);
  store8(s.th, b8, th1);
  alignas(64) double TH[8], CS[8], SN[8];
  _mm512_store_pd(TH, th1);
  for (int l = 0; l < 8; ++l) {
    CS[l] = std::cos(TH[l]);
    SN[l] = std::sin(TH[l]);
  }
  const V cs = _mm512_load_pd(CS), sn = _mm512_load_pd(SN);
  V disp2 = _mm512_setzero_pd();
  alignas(32) int32_t mi[8];
  for (int m = 0; m < maxc; ++m) {
    const __mmask8 act = members(m);
    for (int l = 0; l < 8; ++l) mi[l] = m0[l] + (m < cnt[l] ? m : 0);
    const V mdx = load8(s.mdx, mi), mdy = load8(s.mdy, mi);
    const V ox = _mm512_sub_pd(_mm512_mul_pd(cs, mdx), _mm512_mul_pd(sn, mdy));
    const V oy = _mm512_add_pd(_mm512_mul_pd(sn, mdx), _mm512_mul_pd(cs, mdy));
    const V xk = _mm512_add_pd(x1, ox), yk = _mm512_add_pd(y1, oy);
    store8(s.px, k8, xk, act);
    store8(s.py, k8, yk, act);
    store8(s.pvx, k8, _mm512_sub_pd(vx1, _mm512_mul_pd(w1, oy)), act);
    store8(s.pvy, k8, _mm512_add_pd(vy1, _mm512_mul_pd(w1, ox)), act);
    store8(s.pom, k8, w1, act);
    store8(s.pth, k8, th1, act);
    const V ddx = _mm512_sub_pd(xk, load8(s.xb, k8)), ddy = _mm512_sub_pd(yk, load8(s.yb, k8));
    const V d = _mm512_add_pd(_mm512_mul_pd(ddx, ddx), _mm512_mul_pd(ddy, ddy));
    // std::max(disp2, d), d < disp2 ... as (disp2 < d ? d : disp2): max_pd(d, disp2)
    disp2 = _mm512_mask_max_pd(disp2, act, d, disp2);
  }
  store8(s.disp2, b8, disp2);
}
#endif
inline void step_clusters(const ClusterStep& s, const int32_t* list, int n) {
#if CLAYDEM_GATHER_AVX2
  if (n == 8 && s.wide) {
    step_clusters8(s, list);
    return;
  }
#endif
  const double gx = s.gx, gy = s.gy, alpha = s.alpha, dt = s.dt;
  double X1[kClusterBatch], Y1[kClusterBatch], TH1[kClusterBatch];
  double VX1[kClusterBatch], VY1[kClusterBatch], W1[kClusterBatch];
  for (int q = 0; q < n; ++q) {
    const int32_t b = list[q];
    const double mass = s.mass[b], inertia = s.inertia[b];
    const double x0 = s.x[b], y0 = s.y[b];
    const int32_t m0 = s.first[b], m1 = s.first[b] + s.count[b];
    double Fx = mass * gx, Fy = mass * gy, T = 0.0;
    for (int32_t m = m0; m < m1; ++m) {
      const int32_t k = s.member[m];
      Fx += s.pfx[k];
      Fy += s.pfy[k];
      T += (s.px[k] - x0) * s.pfy[k] - (s.py[k] - y0) * s.pfx[k] + s.ptq[k];
    }
    s.fx[b] = Fx - mass * gx;
    s.fy[b] = Fy - mass * gy;
    s.tq[b] = T;
    const double vx0 = s.vx[b], vy0 = s.vy[b], w0 = s.om[b];
    const double dFx = -alpha * Fx * sgn(Fx * vx0), dFy = -alpha * Fy * sgn(Fy * vy0);
    const double dT = -alpha * T * sgn(T * w0);
    Fx += dFx;
    Fy += dFy;
    T += dT;
    const double vx1 = vx0 + Fx / mass * dt, vy1 = vy0 + Fy / mass * dt;
    const double w1 = w0 + T / inertia * dt;
    const double vxm = 0.5 * (vx0 + vx1), vym = 0.5 * (vy0 + vy1), wm = 0.5 * (w0 + w1);
    s.damp[b] = (dFx * vxm + dFy * vym + dT * wm) * dt;
    s.ke[b] = 0.5 * mass * (vxm * vxm + vym * vym) + 0.5 * inertia * wm * wm;
    s.vx[b] = vx1;
    s.vy[b] = vy1;
    s.om[b] = w1;
    const double x1 = x0 + vx1 * dt, y1 = y0 + vy1 * dt, th1 = s.th[b] + w1 * dt;
    s.x[b] = x1;
    s.y[b] = y1;
    s.th[b] = th1;
    X1[q] = x1;
    Y1[q] = y1;
    TH1[q] = th1;
    VX1[q] = vx1;
    VY1[q] = vy1;
    W1[q] = w1;
  }
  double CS[kClusterBatch], SN[kClusterBatch];
  for (int q = 0; q < n; ++q) {
    CS[q] = std::cos(TH1[q]);
    SN[q] = std::sin(TH1[q]);
  }
  for (int q = 0; q < n; ++q) {
    const int32_t b = list[q];
    const int32_t m0 = s.first[b], m1 = s.first[b] + s.count[b];
    const double cs = CS[q], sn = SN[q], x1 = X1[q], y1 = Y1[q], th1 = TH1[q];
    const double vx1 = VX1[q], vy1 = VY1[q], w1 = W1[q];
    double disp2 = 0.0;
    for (int32_t m = m0; m < m1; ++m) {
      const int32_t k = s.member[m];
      const double ox = cs * s.mdx[m] - sn * s.mdy[m];
      const double oy = sn * s.mdx[m] + cs * s.mdy[m];
      const double xk = x1 + ox, yk = y1 + oy;
      s.px[k] = xk;
      s.py[k] = yk;
      s.pvx[k] = vx1 - w1 * oy;
      s.pvy[k] = vy1 + w1 * ox;
      s.pom[k] = w1;
      s.pth[k] = th1;
      const double ddx = xk - s.xb[k], ddy = yk - s.yb[k];
      disp2 = std::max(disp2, ddx * ddx + ddy * ddy);
    }
    s.disp2[b] = disp2;  // (a max over squares: any grouping gives the same value)
  }
}
// The clusters list[0 .. n), a batch at a time.
inline void step_cluster_list(const ClusterStep& s, const int32_t* list, size_t n) {
  for (size_t q = 0; q < n; q += kClusterBatch)
    step_clusters(s, list + q, static_cast<int>(std::min<size_t>(kClusterBatch, n - q)));
}

// The forces of particles [lo, hi) (one block): each particle's sum over its contacts as i,
// then as j, then its wall contacts, in that order (the same sums in the same order for any
// thread count). The three lists of the block's particles are contiguous, so each is one flat
// loop that adds into the particle's entry: no loop per particle, whose trip counts of 0-5
// mispredicted a branch or more per particle. With AVX2, gather_block_avx2 does the same
// with one vector per particle's sum.
[[gnu::always_inline]] inline void gather_block(
    int64_t lo, int64_t hi, [[maybe_unused]] bool vector_gather, const int32_t* __restrict cstart,
    const int32_t* __restrict jstart, const int32_t* __restrict jlist, const int32_t* __restrict ci,
    const int32_t* __restrict cj, const contact::PairForce* __restrict cforce,
    const int32_t* __restrict wstart, const int32_t* __restrict wp, const double* __restrict wfx,
    const double* __restrict wfy, const double* __restrict wtq, double* __restrict pfx,
    double* __restrict pfy, double* __restrict ptq) {
#if CLAYDEM_GATHER_AVX2
  // (where the block has at least two entries per particle: on sparse blocks, a loose
  // deposition's, zeroing and copying out the accumulators costs more than it saves)
  const int64_t entries = (cstart[hi] - cstart[lo]) + (jstart[hi] - jstart[lo]);
  if (vector_gather && entries >= 2 * (hi - lo)) {
    gather_block_avx2(lo, hi, cstart, jstart, jlist, ci, cj, cforce, wstart, wp, wfx, wfy, wtq, pfx,
                      pfy, ptq);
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

// The rigid clusters whose lowest member is in the particles [p0, p1), in that order (memory
// order of the members), stepped a batch at a time; one with a member at p1 or beyond goes to
// later (lo_sorted: the clusters' lowest members in order, by_lo: the clusters in that order,
// hi: each cluster's highest member).
[[gnu::always_inline]] inline void step_share_clusters(const ClusterStep& cs,
                                                       const int32_t* lo_sorted,
                                                       const int32_t* by_lo, const int32_t* hi,
                                                       int64_t nbody, int64_t p0, int64_t p1,
                                                       std::vector<int32_t>& later) {
  const int64_t q0 = std::lower_bound(lo_sorted, lo_sorted + nbody, p0) - lo_sorted;
  const int64_t q1 = std::lower_bound(lo_sorted, lo_sorted + nbody, p1) - lo_sorted;
  later.clear();
  int32_t batch[kClusterBatch];
  int nbatch = 0;
  for (int64_t q = q0; q < q1; ++q) {
    const int32_t b = by_lo[q];
    if (hi[b] < p1) {
      batch[nbatch++] = b;
      if (nbatch == kClusterBatch) {
        step_clusters(cs, batch, nbatch);
        nbatch = 0;
      }
    } else {
      later.push_back(b);
    }
  }
  step_clusters(cs, batch, nbatch);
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
  const auto& p = particles;
  const auto& cl = clusters;
  const int64_t n = static_cast<int64_t>(p.size());
  // Blocks of kPartBlock particles: enough of them to share between threads evenly.
  const int64_t nb = (n + kPartBlock - 1) / kPartBlock;
  if (mass_cache_n_ != p.size()) refresh_mass_cache();
  if (cluster_lo_.size() != cl.size()) {
    refresh_cluster_spans();
    part_cost_prefix_.clear();  // (its cluster costs were from other spans)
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
  const int32_t* __restrict cstart = c.start.data();
  const int32_t* __restrict jstart = c.jstart.data();
  const int32_t* __restrict jlist = c.jlist.data();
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
    gather_block(lo, hi, vector_gather, cstart, jstart, jlist, ci, cj, cforce, wstart, wp, wfx, wfy,
                 wtq, pfx, pfy, ptq);
    // The leapfrog (leapfrog_block), then its energy terms summed.
    double dmp[kPartBlock], kin[kPartBlock], dsq[kPartBlock];
    if (applied) add_applied(lo, hi, pid, afx, afy, pfx, pfy);
    leapfrog_block(lo, hi, gx, gy, alpha, dt, pbody, pfix, pim, pii, pm, phi, pfx, pfy, ptq, xb, yb,
                   pvx, pvy, pom, px, py, pth, dmp, kin, dsq);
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
