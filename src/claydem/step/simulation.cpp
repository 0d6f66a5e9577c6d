#include "claydem/step/simulation.h"

#include "claydem/contact/extended_law.h"

#include <omp.h>

#include <algorithm>
#include <exception>
#include <bit>
#include <cmath>
#include <cstring>
#include <numeric>
#include <type_traits>
#include <stdexcept>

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
constexpr int64_t kPartBlock = 256;  // particles per block of the integration
constexpr int64_t kLeapfrogBlockMax = kPartBlock;
constexpr int64_t kContactBlock = contact::kPairBlockMax;  // contacts per block of the contact pass
constexpr int64_t kClusterBlock = 256;  // rigid clusters per block of their energy sums
// Below this many particles (contacts) a pass runs on one thread: the fork and join of
// the threads would cost more than the work. The fixed blocks are the same either way.
constexpr int64_t kParallelMin = 2048;

double sum_blocks(const std::vector<double>& b, int64_t nb) {
  double s = 0.0;
  for (int64_t k = 0; k < nb; ++k) s += b[k];
  return s;
}

// sign(F v) as -1, 0, +1 (0 for NaN), from selects of doubles (vectorisable)
inline double sgn(double v) { return (v > 0.0 ? 1.0 : 0.0) - (v < 0.0 ? 1.0 : 0.0); }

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
    const int32_t* __restrict pbody, const uint8_t* __restrict pfix,
    const double* __restrict pim, const double* __restrict pii, const double* __restrict pm,
    const double* __restrict phi, const double* __restrict pfx, const double* __restrict pfy,
    const double* __restrict ptq, const double* __restrict xb, const double* __restrict yb,
    double* __restrict pvx, double* __restrict pvy, double* __restrict pom,
    double* __restrict px, double* __restrict py, double* __restrict pth,
    double* __restrict dmp, double* __restrict kin, double* __restrict dsq) {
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
    const int32_t* __restrict jlist, const int32_t* __restrict ci,
    const int32_t* __restrict cj, const contact::PairForce* __restrict cforce,
    const int32_t* __restrict wstart, const int32_t* __restrict wp,
    const double* __restrict wfx, const double* __restrict wfy, const double* __restrict wtq,
    double* __restrict pfx, double* __restrict pfy, double* __restrict ptq) {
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
  return ClusterStep{cl.mass.data(), cl.inertia.data(), cl.first.data(), cl.count.data(),
                     cl.member_particle.data(), cl.member_dx.data(), cl.member_dy.data(),
                     cl.x.data(), cl.y.data(), cl.theta.data(), cl.vx.data(), cl.vy.data(),
                     cl.omega.data(), cl.fx.data(), cl.fy.data(), cl.tq.data(), p.fx.data(),
                     p.fy.data(), p.tq.data(), p.x.data(), p.y.data(), p.theta.data(),
                     p.vx.data(), p.vy.data(), p.omega.data(), xb.data(), yb.data(),
                     damp.data(), ke.data(), disp2.data(), sim.settings.gravity.x,
                     sim.settings.gravity.y, sim.settings.local_damping, sim.settings.dt,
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
  store8(s.damp, b8,
         _mm512_mul_pd(_mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dFx, vxm), _mm512_mul_pd(dFy, vym)),
                                     _mm512_mul_pd(dT, wm)),
                       dt));
  store8(s.ke, b8,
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

// Relative costs of the work items (estimates: a live contact's law against the
// branch-free first pass over a contact; a free body's integration against one gathered
// contact entry). On the full cap cover's lift, 3-12 and 4-30 gave the same wall time
// within the machine's noise.
constexpr double kLiveContactCost = 6.0;
constexpr double kFreeBodyCost = 8.0;
constexpr double kClusterCost = 16.0;  // a rigid cluster's step (sin, cos, divisions)
}  // namespace

void Simulation::default_laws() {
  const size_t nm = materials.size();
  laws.assign(nm * nm, {});
  for (size_t a = 0; a < nm; ++a)
    for (size_t b = 0; b < nm; ++b) {
      auto& L = laws[a * nm + b];
      L.kn = contact::series(materials[a].kn, materials[b].kn);
      L.ks = contact::series(materials[a].ks, materials[b].ks);
      L.mu = std::min(materials[a].mu, materials[b].mu);
    }
}

int32_t Simulation::add_cluster(const std::vector<core::DiscShape>& discs, double density,
                                int32_t material) {
  const core::AreaProps ap = core::union_of_discs(discs);
  auto& c = clusters;
  const int32_t b = static_cast<int32_t>(c.size());
  c.x.push_back(ap.centroid.x);
  c.y.push_back(ap.centroid.y);
  c.theta.push_back(0.0);
  for (auto* v : {&c.vx, &c.vy, &c.omega, &c.fx, &c.fy, &c.tq}) v->push_back(0.0);
  const double m = density * ap.area;
  c.mass.push_back(m);
  c.inertia.push_back(density * ap.polar_moment);
  c.first.push_back(static_cast<int32_t>(c.member_particle.size()));
  c.count.push_back(static_cast<int32_t>(discs.size()));
  for (const auto& d : discs) {
    const size_t k = particles.add_disc(d.centre.x, d.centre.y, d.r, density, material);
    particles.inv_mass[k] = 0.0;
    particles.inv_inertia[k] = 0.0;
    particles.mass_eff[k] = m;
    particles.body[k] = b;
    c.member_particle.push_back(static_cast<int32_t>(k));
    c.member_dx.push_back(d.centre.x - ap.centroid.x);
    c.member_dy.push_back(d.centre.y - ap.centroid.y);
  }
  dirty_ = true;
  return b;
}

// ---------------------------------------------------------------- neighbours

bool Simulation::need_rebuild() const {
  // Written so that a NaN displacement (a blown-up state) asks for a rebuild, whose
  // finiteness check stops the run at this step.
  return dirty_ || !(std::sqrt(max_disp2_) + wall_disp_since_build_ <= 0.5 * settings.skin);
}

// fs, fn and flags put in the order `order` (entry k takes the old entry order[k]), through
// one spare array for the two double fields.
static void permute_by(const std::vector<uint32_t>& order, std::vector<double>& fs,
                       std::vector<double>& fn, std::vector<uint8_t>& flags) {
  const size_t n = order.size();
  std::vector<double> spare(n);
  for (size_t k = 0; k < n; ++k) spare[k] = fs[order[k]];
  fs.swap(spare);
  for (size_t k = 0; k < n; ++k) spare[k] = fn[order[k]];
  fn.swap(spare);
  std::vector<uint8_t> f(n);
  for (size_t k = 0; k < n; ++k) f[k] = flags[order[k]];
  flags.swap(f);
}

void Simulation::reorder() {
  auto& p = particles;
  const std::vector<int32_t> perm = finder_.cell_order(p, settings.skin);
  const size_t n = p.size();
  std::vector<int32_t> inv(n);
  for (size_t k = 0; k < n; ++k) inv[perm[k]] = static_cast<int32_t>(k);
  p.permute(perm);
  for (auto& m : clusters.member_particle) m = inv[m];
  reorder_clusters();
  // Remap the contact history; the shear scalar is invariant under swapping i and j
  // (both the tangent and the force on "i" change sign). The lists are re-sorted in place,
  // one field at a time through one spare array (not a second copy of every array).
  auto& c = contacts;
  const size_t nc = c.size();
  std::vector<uint64_t> key(nc);
  std::vector<uint8_t> swapped(c.ext_stride > 0 ? nc : 0);
  for (size_t k = 0; k < nc; ++k) {
    int32_t a = inv[c.i[k]], b = inv[c.j[k]];
    if (a > b) {
      std::swap(a, b);
      if (!swapped.empty()) swapped[k] = 1;
    }
    key[k] = (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
  }
  std::vector<uint32_t> order(nc);
  std::iota(order.begin(), order.end(), uint32_t{0});
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key[a] < key[b]; });
  for (size_t k = 0; k < nc; ++k) {
    c.i[k] = static_cast<int32_t>(key[order[k]] >> 32);
    c.j[k] = static_cast<int32_t>(key[order[k]] & 0xffffffffu);
  }
  permute_by(order, c.fs, c.fn, c.flags);
  if (c.ext_stride > 0) {  // the extended rows, turned where i and j swapped places
    const size_t st = static_cast<size_t>(c.ext_stride);
    std::vector<double> rows(c.ext.size()), moment(nc);
    for (size_t k = 0; k < nc; ++k) {
      double* row = rows.data() + k * st;
      std::copy_n(c.ext.data() + order[k] * st, st, row);
      moment[k] = c.moment[order[k]];
      if (swapped[order[k]])
        contact::swap_ext_row(row, law(p.material[c.i[k]], p.material[c.j[k]]).fj_elements,
                              moment[k]);
    }
    c.ext.swap(rows);
    c.moment.swap(moment);
  }
  c.resize_outputs(nc);
  auto& w = wall_contacts;
  const size_t nw = w.size();
  key.resize(nw);
  for (size_t k = 0; k < nw; ++k) {
    w.p[k] = inv[w.p[k]];
    key[k] = (static_cast<uint64_t>(w.p[k]) << 32) | static_cast<uint32_t>(w.w[k]);
  }
  order.resize(nw);
  std::iota(order.begin(), order.end(), uint32_t{0});
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key[a] < key[b]; });
  for (size_t k = 0; k < nw; ++k) {
    w.p[k] = static_cast<int32_t>(key[order[k]] >> 32);
    w.w[k] = static_cast<int32_t>(key[order[k]] & 0xffffffffu);
  }
  permute_by(order, w.fs, w.fn, w.flags);
  w.resize_outputs(nw);
}

// Clusters sorted by their first member's place in the (cell-ordered) particle arrays, so
// that integrating clusters in order walks the member particles nearly in memory order
// instead of at random. Each cluster is integrated on its own: the order changes no
// particle's bits, only the order of the cluster energy sums. Cluster indices (body)
// change; Clusters::size() and every cluster's members and state do not.
void Simulation::reorder_clusters() {
  auto& cl = clusters;
  const size_t nb = cl.size();
  if (nb < 2) return;
  std::vector<int32_t> order(nb);
  std::iota(order.begin(), order.end(), 0);
  const auto key = [&](int32_t b) { return cl.member_particle[cl.first[b]]; };
  if (std::is_sorted(order.begin(), order.end(),
                     [&](int32_t a, int32_t b) { return key(a) < key(b); }))
    return;
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) { return key(a) < key(b); });
  core::Clusters out;
  const auto take = [&](std::vector<double> core::Clusters::*f) {
    auto& dst = out.*f;
    const auto& src = cl.*f;
    dst.resize(nb);
    for (size_t k = 0; k < nb; ++k) dst[k] = src[order[k]];
  };
  for (auto f : {&core::Clusters::x, &core::Clusters::y, &core::Clusters::theta,
                 &core::Clusters::vx, &core::Clusters::vy, &core::Clusters::omega,
                 &core::Clusters::fx, &core::Clusters::fy, &core::Clusters::tq,
                 &core::Clusters::mass, &core::Clusters::inertia})
    take(f);
  out.first.resize(nb);
  out.count.resize(nb);
  for (size_t k = 0; k < nb; ++k) {
    const int32_t b = order[k];
    out.first[k] = static_cast<int32_t>(out.member_particle.size());
    out.count[k] = cl.count[b];
    for (int32_t m = cl.first[b]; m < cl.first[b] + cl.count[b]; ++m) {
      out.member_particle.push_back(cl.member_particle[m]);
      out.member_dx.push_back(cl.member_dx[m]);
      out.member_dy.push_back(cl.member_dy[m]);
      particles.body[cl.member_particle[m]] = static_cast<int32_t>(k);
    }
  }
  cl = std::move(out);
}

void Simulation::rebuild() {
  if (!(settings.skin > 0.0)) throw std::invalid_argument("Verlet skin must be > 0");
  auto& p = particles;
  for (size_t k = 0; k < p.size(); ++k)
    if (!std::isfinite(p.x[k]) || !std::isfinite(p.y[k]))
      throw BlowUpError("particle " + std::to_string(p.id[k]) +
                               " has a non-finite position at step " +
                               std::to_string(step_count) +
                               " (the run blew up: timestep too large for the stiffness?)");
  if (settings.reorder_every > 0 && rebuilds % settings.reorder_every == 0) reorder();
  finder_.build(p, settings.skin, new_i_, new_j_);
  contact::merge_pairs(contacts, new_i_, new_j_);
  contacts.index(p.size());
  refresh_pair_laws();
  finder_.build_walls(p, walls, settings.skin, new_i_, new_j_);
  contact::merge_pairs(wall_contacts, new_i_, new_j_);
  wall_contacts.index(p.size());
  x_build_ = p.x;
  y_build_ = p.y;
  refresh_mass_cache();  // masses may have been edited (rescale, new discs) before a rebuild
  refresh_cluster_spans();
  refresh_part_cost();
  max_disp2_ = 0.0;
  wall_disp_since_build_ = 0.0;
  dirty_ = false;
  ++rebuilds;
}

void Simulation::rescale(double f) {
  auto& p = particles;
  const double f2 = f * f, f4 = f2 * f2;
  for (size_t i = 0; i < p.size(); ++i) {
    p.r[i] *= f;
    p.inv_mass[i] /= f2;
    p.inv_inertia[i] /= f4;
    p.mass_eff[i] *= f2;
  }
  auto& cl = clusters;
  for (size_t b = 0; b < cl.size(); ++b) {
    cl.mass[b] *= f2;
    cl.inertia[b] *= f4;
    const double cs = std::cos(cl.theta[b]), sn = std::sin(cl.theta[b]);
    for (int32_t m = cl.first[b]; m < cl.first[b] + cl.count[b]; ++m) {
      cl.member_dx[m] *= f;
      cl.member_dy[m] *= f;
      const int32_t k = cl.member_particle[m];
      p.x[k] = cl.x[b] + cs * cl.member_dx[m] - sn * cl.member_dy[m];
      p.y[k] = cl.y[b] + sn * cl.member_dx[m] + cs * cl.member_dy[m];
    }
  }
  dirty_ = true;
}

// ---------------------------------------------------------------- forces

// Each pair's law index, from the particles' materials (which change only with a
// rebuild: new particles mark the simulation dirty), for the vector pair kernel. Empty
// with one material (the kernel then has a single law) or too many for 16 bits.
void Simulation::refresh_pair_laws() {
  auto& c = contacts;
  const auto& p = particles;
  const size_t nm = materials.size();
  pair_law_nm_ = nm;
  if (nm <= 1 || nm * nm > 65536) {
    c.law.clear();
    return;
  }
  c.law.resize(c.size());
  for (size_t k = 0; k < c.size(); ++k)
    c.law[k] = static_cast<uint16_t>(p.material[c.i[k]] * nm + p.material[c.j[k]]);
}

// The paper's reading "C_n = a_n D_min / 2" with the sample's D_min: a law with
// bond_sample_diameter and no bond radius yet (new, or laws installed again) gets the
// smallest radius of the particles of its two materials.
void Simulation::refresh_bond_radius() {
  const size_t nm = materials.size();
  const auto& p = particles;
  for (size_t a = 0; a < nm; ++a)
    for (size_t b = 0; b < nm; ++b) {
      contact::PairLaw& L = laws[a * nm + b];
      if (!L.bond_sample_diameter || L.bond_radius > 0.0) continue;
      double rmin = 0.0;
      for (size_t k = 0; k < p.size(); ++k)
        if (p.material[k] == static_cast<int32_t>(a) || p.material[k] == static_cast<int32_t>(b))
          rmin = rmin > 0.0 ? std::min(rmin, p.r[k]) : p.r[k];
      L.bond_radius = rmin;
    }
}

// Rows of extended state for every contact where some law is extended (sized to the
// largest flat joint), none otherwise.
void Simulation::refresh_ext_rows() {
  bool any = false;
  int n_fj = 0;
  for (const auto& L : laws) {
    any |= L.extended();
    n_fj = std::max(n_fj, static_cast<int>(L.fj_elements));
  }
  contacts.set_ext_stride(any ? contact::ext_stride_for(n_fj) : 0);
}

// The contact pass in three parts, so that step() can run it and the integration in one
// parallel region: contact_prepare() (serial), contact_share() (every thread),
// contact_finish() (serial, after every share).
void Simulation::contact_prepare() {
  const auto& p = particles;
  auto& c = contacts;
  const int64_t nc = static_cast<int64_t>(c.size());
  // (stale after a load, or if materials were added since the last rebuild)
  if (pair_law_nm_ != materials.size() ||
      (materials.size() > 1 && c.law.size() != c.size()))
    refresh_pair_laws();
  const int64_t nb = (nc + kContactBlock - 1) / kContactBlock;
  block_a_.resize(std::max<int64_t>(nb, 1));
  block_v_.resize(std::max<int64_t>(nb, 1));
  block_r_.resize(std::max<int64_t>(nb, 1));
  refresh_bond_radius();      // (before the columns: laws may have been installed again)
  law_columns_.assign(laws);  // (materials.size()^2 entries; laws may have been edited)
  refresh_ext_rows();
  pair_args_ = contact::PairArgs{p.x.data(),        p.y.data(),      p.r.data(),
                                 p.vx.data(),       p.vy.data(),     p.omega.data(),
                                 p.mass_eff.data(), p.material.data(),
                                 static_cast<int64_t>(p.size()), c.i.data(),
                                 c.j.data(),        c.fs.data(),     c.fn.data(),
                                 c.flags.data(),    c.force.data(),  laws.data(),
                                 &law_columns_,     static_cast<int32_t>(materials.size()),
                                 settings.dt,       c.law.empty() ? nullptr : c.law.data(),
                                 c.ext.empty() ? nullptr : c.ext.data(), c.ext_stride,
                                 c.moment.empty() ? nullptr : c.moment.data()};
  // Shares of equal cost: every contact costs its first pass, a live one its law too
  // (counted on the last step; only the split between the threads depends on it).
  contact_block_live_.resize(std::max<int64_t>(nb, 1), 0);
  contact_cost_prefix_.resize(nb + 1);
  contact_cost_prefix_[0] = 0.0;
  for (int64_t b = 0; b < nb; ++b)
    contact_cost_prefix_[b + 1] =
        contact_cost_prefix_[b] +
        static_cast<double>(std::min(nc, (b + 1) * kContactBlock) - b * kContactBlock) +
        kLiveContactCost * static_cast<double>(contact_block_live_[b]);
  contact_balance_.prepare(contact_cost_prefix_.data(), nb);
  contact_ends_.reset(nb);
  const int64_t nwc = static_cast<int64_t>(wall_contacts.size());
  wall_live_.resize(nwc);
  for (auto* v : {&wall_moment_, &wall_kn_, &wall_slip_, &wall_visc_}) v->resize(nwc);
}

// Thread t of nt: its wall contacts and its blocks of pairs; adds its bond events to
// `events`.
void Simulation::contact_share(int t, int nt, int64_t& events) {
  const int64_t nc = static_cast<int64_t>(contacts.size());
  const contact::PairArgs& args = pair_args_;
  double* __restrict slip_blocks = block_a_.data();
  double* __restrict visc_blocks = block_v_.data();
  double* __restrict released_blocks = block_r_.data();
  int32_t* __restrict live_blocks = contact_block_live_.data();
  const auto blocks = [&](int64_t b0, int64_t b1) {
    for (int64_t b = b0; b < b1; ++b) {
      // The block's pairs (contact/pair_kernel.h: the vector kernel where the processor has
      // AVX2, the same bits either way); its sums in pair order.
      contact::PairSums sums;
      contact::pair_block(args, b * kContactBlock, std::min(nc, (b + 1) * kContactBlock), sums);
      slip_blocks[b] = sums.slip;
      visc_blocks[b] = sums.visc;
      released_blocks[b] = sums.released;
      live_blocks[b] = sums.live;
      events += sums.events;
    }
  };
  // The wall contacts first, an equal share each (they touch none of the arrays below).
  const int64_t nwc = static_cast<int64_t>(wall_contacts.size());
  wall_contact_range(nwc * t / nt, nwc * (t + 1) / nt);
  int64_t b_first, b_last;
  if (nt == 2) {
    while (contact_ends_.claim(t, b_first, b_last)) blocks(b_first, b_last);
  } else {
    contact_balance_.share(t, nt, b_first, b_last);
    blocks(b_first, b_last);
    contact_balance_.finish(t, nt);
  }
}

void Simulation::contact_finish(int64_t events) {
  const int64_t nb = (static_cast<int64_t>(contacts.size()) + kContactBlock - 1) / kContactBlock;
  contact_balance_.update();
  friction_work_ += sum_blocks(block_a_, nb);
  damping_work_ += sum_blocks(block_v_, nb);
  bond_released_ += sum_blocks(block_r_, nb);
  pending_events_ = events;
}

void Simulation::contact_forces() {
  contact_prepare();
  int64_t nevents = 0;
#pragma omp parallel reduction(+ : nevents) if (static_cast<int64_t>(contacts.size()) > kParallelMin)
  contact_share(omp_get_thread_num(), omp_get_num_threads(), nevents);
  contact_finish(nevents);
}

// The wall contacts [k0, k1): gap, law, force on the particle, and what the wall sums
// need (moment term, stiffness, works), per contact. Runs inside the contact pass's
// parallel region, each thread on its share; the sums over contacts are wall_forces'.
void Simulation::wall_contact_range(int64_t k0, int64_t k1) {
  const auto& p = particles;
  auto& c = wall_contacts;
  const double dt = settings.dt;
  const size_t nm = materials.size();
  for (int64_t k = k0; k < k1; ++k) {
    const int32_t i = c.p[k];
    const core::Wall& w = walls[c.w[k]];
    const contact::WallGap g = contact::wall_gap(w, {p.x[i], p.y[i]});
    const double overlap = p.r[i] - g.dist;
    uint8_t flags = c.flags[k];
    if (!(flags & contact::kBonded) && overlap <= 0.0) {
      c.fs[k] = c.fn[k] = c.fx[k] = c.fy[k] = c.tq[k] = 0.0;
      c.flags[k] = static_cast<uint8_t>(flags & ~contact::kTouching);
      wall_live_[k] = 0;
      continue;
    }
    const double nx = g.n.x, ny = g.n.y, tx = -ny, ty = nx;
    const double l = p.r[i] - 0.5 * overlap;
    // particle relative to wall at the contact point: v - l w t - v_wall
    const double rvx = p.vx[i] - l * p.omega[i] * tx - w.velocity.x;
    const double rvy = p.vy[i] - l * p.omega[i] * ty - w.velocity.y;
    const double closing = -(rvx * nx + rvy * ny);
    const double vs = rvx * tx + rvy * ty;
    const contact::PairLaw& L = laws[p.material[i] * nm + w.material];
    double fs = c.fs[k];
    const contact::LawResult res =
        contact::apply_law(L, overlap, closing, vs, dt, p.mass_eff[i], p.r[i], fs, flags);
    c.fs[k] = fs;
    c.fn[k] = res.fn_elastic;
    c.flags[k] = flags & static_cast<uint8_t>(~(contact::kEventTensile | contact::kEventShear));
    // the wall plays "i": force on the particle is +fn n - fs t, torque l fs
    const double fx = res.fn * nx - fs * tx, fy = res.fn * ny - fs * ty;
    c.fx[k] = fx;
    c.fy[k] = fy;
    c.tq[k] = l * fs;
    const Vec2 arm = g.point - w.reference();
    wall_live_[k] = 1;
    wall_moment_[k] = arm.x * fy - arm.y * fx;
    wall_kn_[k] = L.kn;
    wall_slip_[k] = res.slip_work;
    wall_visc_[k] = res.visc_work;
  }
}

void Simulation::wall_forces() {
  const auto& c = wall_contacts;
  const int64_t nc = static_cast<int64_t>(c.size());
  for (auto& w : walls) {
    w.force = {};
    w.moment = 0.0;
    w.stiffness_sum = 0.0;
    w.contacts = 0;
  }
  double slip_work = 0.0, visc_work = 0.0;
  // The sums in contact order, on one thread (the same bits for any thread count).
  for (int64_t k = 0; k < nc; ++k) {
    if (!wall_live_[k]) continue;
    core::Wall& w = walls[c.w[k]];
    slip_work += wall_slip_[k];
    visc_work += wall_visc_[k];
    w.force.x -= c.fx[k];
    w.force.y -= c.fy[k];
    w.moment -= wall_moment_[k];
    w.stiffness_sum += wall_kn_[k];
    ++w.contacts;
  }
  friction_work_ += slip_work;
  damping_work_ += visc_work;
}

// ---------------------------------------------------------------- integration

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
  const ClusterStep cs = cluster_step_of(*this, x_build_, y_build_, cluster_damp_, cluster_ke_,
                                         cluster_disp2_);
  [[maybe_unused]] const bool vector_gather = contact::vector_kernels();
  int64_t b_first, b_last;
  part_balance_.share(t, nt, b_first, b_last);
  for (int64_t b = b_first; b < b_last; ++b) {
    double damp = 0.0, ke = 0.0, disp2 = 0.0;
    const int64_t hi = std::min(n, (b + 1) * kPartBlock);
    // The block's forces first (then, from L1, the leapfrog): each particle's sum over its
    // contacts as i, then as j, then its wall contacts, in that order (the same sums in the
    // same order for any thread count). The three lists of the block's particles are
    // contiguous, so each is one flat loop that adds into the particle's entry: no loop
    // per particle, whose trip counts of 0-5 mispredicted a branch or more per particle.
    // With AVX2, gather_block_avx2 does the same with one vector per particle's sum.
    const int64_t lo = b * kPartBlock;
#if CLAYDEM_GATHER_AVX2
    // (where the block has at least two entries per particle: on sparse blocks, a loose
    // deposition's, zeroing and copying out the accumulators costs more than it saves)
    const int64_t entries = (cstart[hi] - cstart[lo]) + (jstart[hi] - jstart[lo]);
    if (vector_gather && entries >= 2 * (hi - lo)) {
      gather_block_avx2(lo, hi, cstart, jstart, jlist, ci, cj, cforce, wstart, wp, wfx, wfy,
                        wtq, pfx, pfy, ptq);
    } else
#endif
    {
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
    // The leapfrog (leapfrog_block), then its energy terms summed in particle order,
    // skipping cluster members: the same sums, in the same order, as one loop that
    // skipped them.
    double dmp[kPartBlock], kin[kPartBlock], dsq[kPartBlock];
    leapfrog_block(lo, hi, gx, gy, alpha, dt, pbody, pfix, pim, pii, pm, phi, pfx, pfy, ptq, xb,
                   yb, pvx, pvy, pom, px, py, pth, dmp, kin, dsq);
    for (int64_t i = lo; i < hi; ++i) {
      if (pbody[i] >= 0) continue;  // cluster member: integrated with its body
      damp -= dmp[i - lo];
      ke += kin[i - lo];
    }
    // The largest squared displacement (0 for a member): a max is the same in any order,
    // so four chains of it (one chain of maxsd was the loop's critical path).
    {
      double m4[4] = {0.0, 0.0, 0.0, 0.0};
      const int64_t nq = hi - lo;
      int64_t q = 0;
      for (; q + 4 <= nq; q += 4)
        for (int l = 0; l < 4; ++l) m4[l] = std::max(m4[l], dsq[q + l]);
      for (; q < nq; ++q) m4[0] = std::max(m4[0], dsq[q]);
      disp2 = std::max(std::max(m4[0], m4[1]), std::max(m4[2], m4[3]));
    }
    damp_blocks[b] = damp;
    ke_blocks[b] = ke;
    disp_blocks[b] = disp2;
  }
  // Then the rigid clusters whose lowest member is in this thread's particles, in that
  // order (memory order of the members); one with a member beyond them waits for the end
  // of the region (the other thread's leapfrog still writes that member back).
  if (nbody > 0) {
    const int64_t p0 = b_first * kPartBlock, p1 = std::min(n, b_last * kPartBlock);
    const int32_t* lo_sorted = cluster_lo_sorted_.data();
    const int64_t q0 = std::lower_bound(lo_sorted, lo_sorted + nbody, p0) - lo_sorted;
    const int64_t q1 = std::lower_bound(lo_sorted, lo_sorted + nbody, p1) - lo_sorted;
    auto& later = straddle_[t];
    later.clear();
    int32_t batch[kClusterBatch];
    int nbatch = 0;
    for (int64_t q = q0; q < q1; ++q) {
      const int32_t b = cluster_by_lo_[q];
      if (cluster_hi_[b] < p1) {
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
  part_balance_.finish(t, nt);
}

void Simulation::integrate_finish(int threads_used) {
  const int64_t n = static_cast<int64_t>(particles.size());
  const int64_t nb = (n + kPartBlock - 1) / kPartBlock;
  const int64_t nbody = static_cast<int64_t>(clusters.size());
  const ClusterStep cs = cluster_step_of(*this, x_build_, y_build_, cluster_damp_, cluster_ke_,
                                         cluster_disp2_);
  part_balance_.update();
  damping_work_ += sum_blocks(part_damp_, nb);
  kinetic_ = sum_blocks(part_ke_, nb);
  max_disp2_ = 0.0;
  for (int64_t b = 0; b < nb; ++b) max_disp2_ = std::max(max_disp2_, part_disp_[b]);
  if (nbody == 0) return;
  for (int t = 0; t < threads_used; ++t) {
    step_cluster_list(cs, straddle_[t].data(), straddle_[t].size());
    clusters_late_ += static_cast<int64_t>(straddle_[t].size());
  }
  // The clusters' energy terms: per block of kClusterBlock clusters in cluster order, then
  // the blocks in order (the sums of the cluster pass of sessions 4-6: the same bits).
  double damp_sum = 0.0, ke_sum = 0.0;
  for (int64_t blk = 0; blk * kClusterBlock < nbody; ++blk) {
    double damp = 0.0, ke = 0.0;
    for (int64_t b = blk * kClusterBlock, hi = std::min(nbody, (blk + 1) * kClusterBlock);
         b < hi; ++b) {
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
}

void Simulation::integrate() {
  integrate_prepare();
  int threads_used = 1;
#pragma omp parallel if (static_cast<int64_t>(particles.size()) > kParallelMin)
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

void Simulation::log_events() {
  auto& p = particles;
  auto& c = contacts;
  for (size_t k = 0; k < c.size() && pending_events_ > 0; ++k) {
    const uint8_t f = c.flags[k];
    if (!(f & (contact::kEventTensile | contact::kEventShear))) continue;
    const int32_t i = c.i[k], j = c.j[k];
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double li = p.r[i] - 0.5 * (p.r[i] + p.r[j] - dist);
    BondEvent e;
    e.step = step_count;
    e.time = time;
    e.x = p.x[i] + li * dx / dist;
    e.y = p.y[i] + li * dy / dist;
    e.id_i = std::min(p.id[i], p.id[j]);
    e.id_j = std::max(p.id[i], p.id[j]);
    e.material_i = p.material[i];
    e.material_j = p.material[j];
    e.mode = (f & contact::kEventTensile) ? FailureMode::kTensile : FailureMode::kShear;
    e.fn = c.fn[k];
    e.fs = c.fs[k];
    (e.mode == FailureMode::kTensile ? broken_tensile : broken_shear)++;
    events.push_back(e);
    c.flags[k] = static_cast<uint8_t>(f & ~(contact::kEventTensile | contact::kEventShear));
    --pending_events_;
  }
  pending_events_ = 0;
}

void Simulation::step() {
  if (!(settings.dt > 0.0)) throw std::invalid_argument("timestep must be > 0");
  if (need_rebuild()) rebuild();
  const int64_t nc = static_cast<int64_t>(contacts.size());
  const int64_t n = static_cast<int64_t>(particles.size());
  if (nc > kParallelMin && n > kParallelMin && omp_get_max_threads() > 1) {
    // Both passes in one parallel region (one fork and join a step, not two): the contact
    // pass; a barrier; the bond events logged (if any: on one thread, before any position
    // moves) and the wall sums on the master (which no share of the integration reads);
    // the integration. The same work and sums as the passes one after the other.
    contact_prepare();
    integrate_prepare();
    events_by_thread_.resize(static_cast<size_t>(omp_get_max_threads()));
    int threads_used = 1;
    std::exception_ptr failure;
#pragma omp parallel
    {
      const int t = omp_get_thread_num(), nt = omp_get_num_threads();
      int64_t events = 0;
      contact_share(t, nt, events);
      events_by_thread_[t] = events;
#pragma omp barrier
      int64_t all = 0;
      for (int s = 0; s < nt; ++s) all += events_by_thread_[s];
      if (all > 0) {  // (the same on every thread: all meet the single's barrier)
#pragma omp single
        {
          contact_finish(all);
          try {  // (an exception must not leave the region: rethrown after it)
            log_events();
          } catch (...) {
            failure = std::current_exception();
          }
        }
      }
#pragma omp master
      {
        threads_used = nt;
        if (all == 0) contact_finish(0);
        wall_forces();
      }
      integrate_share(t, nt);
    }
    if (failure) std::rethrow_exception(failure);
    integrate_finish(threads_used);
  } else {
    contact_forces();
    if (pending_events_ > 0) log_events();
    wall_forces();
    integrate();
  }
  move_walls();
  ++step_count;
  time += settings.dt;
}

// ---------------------------------------------------------------- bonds, diagnostics

int64_t Simulation::install_bonds(int32_t ma, int32_t mb, double gap_tolerance, double* energy) {
  auto& p = particles;
  const auto match = [&](int32_t a, int32_t b) {
    return (ma < 0 || a == ma || b == ma) && (mb < 0 || a == mb || b == mb) &&
           (ma < 0 || mb < 0 || (a == ma && b == mb) || (a == mb && b == ma));
  };
  // A law's interaction range reaches bond_range times the largest radius at most.
  double rmax = 0.0, reach = gap_tolerance;
  for (double r : p.r) rmax = std::max(rmax, r);
  const size_t nm = materials.size();
  for (size_t a = 0; a < nm; ++a)
    for (size_t b = 0; b < nm; ++b)
      if (match(static_cast<int32_t>(a), static_cast<int32_t>(b)) && laws[a * nm + b].bondable())
        reach = std::max(reach, laws[a * nm + b].bond_range * rmax);
  refresh_bond_radius();
  const double saved_skin = settings.skin;
  if (reach > settings.skin) settings.skin = reach * 1.01;
  rebuild();
  settings.skin = saved_skin;
  dirty_ = reach > saved_skin;
  refresh_ext_rows();
  auto& c = contacts;
  int64_t n = 0;
  for (size_t k = 0; k < c.size(); ++k) {
    const int32_t i = c.i[k], j = c.j[k];
    const int32_t a = p.material[i], b = p.material[j];
    const contact::PairLaw& L = law(a, b);
    if (!match(a, b) || !L.bondable()) continue;
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    const double gap = std::sqrt(dx * dx + dy * dy) - p.r[i] - p.r[j];
    const double range = L.bond_range * 0.5 * (p.r[i] + p.r[j]);
    if (gap > gap_tolerance && !(gap < range)) continue;
    if (!(c.flags[k] & contact::kBonded)) {
      ++n;
      // a bond within the law's range starts at rest; one across the stage's gap
      // tolerance holds the gap's spring
      const bool at_rest = gap > 0.0 && gap < range;
      if (energy && gap > 0.0 && !at_rest) *energy += 0.5 * L.kn * gap * gap;
      if (L.extended()) {
        double* row = c.ext_row(k);
        row[contact::kExtRest] = at_rest ? -gap : 0.0;
        if (L.fj_elements > 0) {
          c.moment[k] = 0.0;
          row[contact::kExtTheta] = 0.0;
          contact::set_ext_mask(row, ((1u << L.fj_elements) - 1u) | contact::kFjActive);
          for (int e = 0; e < L.fj_elements; ++e)
            row[contact::kExtElements + e] = c.fs[k] / L.fj_elements;
        }
      }
    }
    c.flags[k] |= contact::kBonded | contact::kWasBonded;
  }
  return n;
}

int64_t Simulation::bonds_intact() const {
  int64_t n = 0;
  for (uint8_t f : contacts.flags) n += (f & contact::kBonded) ? 1 : 0;
  return n;
}

int64_t Simulation::bonds_yielded() const {
  int64_t n = 0;
  for (uint8_t f : contacts.flags)
    n += ((f & contact::kBonded) && (f & contact::kYielded)) ? 1 : 0;
  return n;
}

int64_t Simulation::contacts_touching() const {
  int64_t n = 0;
  for (uint8_t f : contacts.flags) n += (f & contact::kTouching) ? 1 : 0;
  return n;
}

// (sqrt, not std::hypot, for the magnitudes: forces need no guard against overflow, and
// hypot made this scan 0.6 ms on the cap cover, at every history row and stage check)
double Simulation::unbalanced_ratio() const {
  const auto& p = particles;
  double fsum = 0.0;
  int64_t nbody = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.body[i] >= 0 || p.fixity[i] == (core::kFixVx | core::kFixVy | core::kFixSpin))
      continue;
    const double m = 1.0 / p.inv_mass[i];
    const double fx = p.fx[i] + m * settings.gravity.x, fy = p.fy[i] + m * settings.gravity.y;
    fsum += std::sqrt(fx * fx + fy * fy);
    ++nbody;
  }
  for (size_t b = 0; b < clusters.size(); ++b) {
    const double m = clusters.mass[b];
    const double fx = clusters.fx[b] + m * settings.gravity.x;
    const double fy = clusters.fy[b] + m * settings.gravity.y;
    fsum += std::sqrt(fx * fx + fy * fy);
    ++nbody;
  }
  double csum = 0.0;
  int64_t ncont = 0;
  const auto& c = contacts;
  for (size_t k = 0; k < c.size(); ++k)
    if (c.flags[k] & contact::kTouching) {
      csum += std::sqrt(c.force[k].fx * c.force[k].fx + c.force[k].fy * c.force[k].fy);
      ++ncont;
    }
  const auto& w = wall_contacts;
  for (size_t k = 0; k < w.size(); ++k)
    if (w.flags[k] & contact::kTouching) {
      csum += std::sqrt(w.fx[k] * w.fx[k] + w.fy[k] * w.fy[k]);
      ++ncont;
    }
  if (ncont == 0 || nbody == 0 || csum == 0.0) return 0.0;
  return (fsum / nbody) / (csum / ncont);
}

Energies Simulation::energies() const {
  Energies e;
  e.kinetic = kinetic_;
  e.damping = damping_work_;
  e.friction = friction_work_;
  e.wall_work = wall_work_;
  e.bond_released = bond_released_;
  const auto& p = particles;
  const auto spring = [](const contact::PairLaw& L, double fn, double fs) {
    double u = 0.0;
    if (L.kn > 0.0) u += 0.5 * fn * fn / L.kn;
    if (L.ks > 0.0) u += 0.5 * fs * fs / L.ks;
    return u;
  };
  const auto& c = contacts;
  for (size_t k = 0; k < c.size(); ++k)
    if (c.flags[k] & contact::kTouching) {
      const contact::PairLaw& L = law(p.material[c.i[k]], p.material[c.j[k]]);
      double u;
      if (L.extended()) {
        const int32_t i = c.i[k], j = c.j[k];
        const double* row = c.ext_row(k);
        const double ri = p.r[i], rj = p.r[j];
        if (L.fj_elements > 0 && (contact::ext_mask(row) & contact::kFjActive)) {
          u = contact::flat_joint_energy(L, std::min(ri, rj), row);
        } else {
          u = spring(L, c.fn[k], c.fs[k]) +
              contact::rolling_energy(L, ri * rj / (ri + rj), c.moment[k]);
        }
      } else {
        u = spring(L, c.fn[k], c.fs[k]);
      }
      e.strain += u;
      if (c.flags[k] & contact::kBonded) e.bond_strain += u;
    }
  const auto& w = wall_contacts;
  for (size_t k = 0; k < w.size(); ++k)
    if (w.flags[k] & contact::kTouching)
      e.strain += spring(law(p.material[w.p[k]], walls[w.w[k]].material), w.fn[k], w.fs[k]);
  const Vec2 g = settings.gravity;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.body[i] < 0) e.potential -= (p.x[i] * g.x + p.y[i] * g.y) / p.inv_mass[i];
  for (size_t b = 0; b < clusters.size(); ++b)
    e.potential -= (clusters.x[b] * g.x + clusters.y[b] * g.y) * clusters.mass[b];
  return e;
}

uint64_t Simulation::state_hash() const {
  uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](const void* data, size_t bytes) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t k = 0; k < bytes; ++k) {
      h ^= b[k];
      h *= 1099511628211ull;
    }
  };
  const auto& p = particles;
  for (const auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.theta, &p.omega})
    mix(v->data(), v->size() * sizeof(double));
  mix(p.id.data(), p.id.size() * sizeof(int32_t));
  mix(contacts.fs.data(), contacts.fs.size() * sizeof(double));
  mix(contacts.flags.data(), contacts.flags.size());
  if (contacts.ext_stride > 0) {
    mix(contacts.ext.data(), contacts.ext.size() * sizeof(double));
    mix(contacts.moment.data(), contacts.moment.size() * sizeof(double));
  }
  return h;
}

}  // namespace claydem::step
