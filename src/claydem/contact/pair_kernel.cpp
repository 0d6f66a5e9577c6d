#include "claydem/contact/pair_kernel.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <type_traits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define CLAYDEM_PAIR_AVX2 1
#endif

namespace claydem::contact {

void LawColumns::assign(const std::vector<PairLaw>& laws) {
  const size_t n = laws.size();
  for (auto* v : {&kn, &ks, &mu, &an, &as, &beta}) v->resize(n);
  max_form.resize(n);
  breaks.resize(n);
  any_beta = false;
  for (size_t k = 0; k < n; ++k) {
    const PairLaw& L = laws[k];
    kn[k] = L.kn;
    ks[k] = L.ks;
    mu[k] = L.mu;
    an[k] = L.an;
    as[k] = L.as;
    beta[k] = L.beta;
    any_beta |= L.beta > 0.0;
    max_form[k] = (L.rule == BondRule::kPfc || L.rule == BondRule::kLaw2) ? ~uint64_t{0} : 0;
    breaks[k] = (L.rule == BondRule::kPfc || L.rule == BondRule::kLaw1) ? ~uint64_t{0} : 0;
  }
}

namespace {

// The law on live pair k (scalar): kinematics at the contact point, apply_law(), the
// history and the force record; the block's sums added to in order.
inline void live_pair(const PairArgs& a, int64_t k, PairSums& s) {
  const int32_t i = a.ci[k], j = a.cj[k];
  const double* __restrict px = a.x;
  const double* __restrict py = a.y;
  const double* __restrict pr = a.r;
  const double* __restrict pvx = a.vx;
  const double* __restrict pvy = a.vy;
  const double* __restrict pom = a.omega;
  const double dx = px[j] - px[i], dy = py[j] - py[i];
  const double d2 = dx * dx + dy * dy, rsum = pr[i] + pr[j];
  uint8_t flags = a.flags[k];
  const double dist = std::sqrt(d2);
  const double nx = dx / dist, ny = dy / dist;  // from i to j
  const double tx = -ny, ty = nx;
  const double overlap = rsum - dist;
  const double li = pr[i] - 0.5 * overlap, lj = pr[j] - 0.5 * overlap;
  // velocity of j relative to i at the contact point
  const double spin = -lj * pom[j] - li * pom[i];
  const double rvx = pvx[j] - pvx[i] + spin * tx;
  const double rvy = pvy[j] - pvy[i] + spin * ty;
  const double closing = -(rvx * nx + rvy * ny);
  const double vs = rvx * tx + rvy * ty;
  const PairLaw& L = a.nm == 1 ? a.laws[0] : a.laws[a.material[i] * a.nm + a.material[j]];
  // The effective mass only enters the law's viscous term (beta > 0).
  double meff = 0.0;
  if (L.beta > 0.0) {
    const double mi = a.mass_eff[i], mj = a.mass_eff[j];
    meff = mi * mj / (mi + mj);
  }
  double fs = a.fs[k];
  const LawResult res =
      apply_law(L, overlap, closing, vs, a.dt, meff, std::min(pr[i], pr[j]), fs, flags);
  s.slip += res.slip_work;
  s.visc += res.visc_work;
  s.released += res.released;
  if (flags & (kEventTensile | kEventShear)) ++s.events;
  a.fs[k] = fs;
  a.fn[k] = res.fn_elastic;
  a.flags[k] = flags;
  a.force[k] = {-res.fn * nx + fs * tx, -res.fn * ny + fs * ty, li * fs, lj * fs};
}

}  // namespace

void pair_block_scalar(const PairArgs& a, int64_t lo, int64_t hi, PairSums& s) {
  const double* __restrict px = a.x;
  const double* __restrict py = a.y;
  const double* __restrict pr = a.r;
  const int32_t* __restrict ci = a.ci;
  const int32_t* __restrict cj = a.cj;
  double* __restrict cfs = a.fs;
  double* __restrict cfn = a.fn;
  uint8_t* __restrict cfl = a.flags;
  PairForce* __restrict cforce = a.force;
  // Pass 1 (branch-free): clear every pair's outputs, and list the pairs that carry a
  // force (bonded, or overlapping) in order. Open unbonded pairs are done.
  int32_t active[kPairBlockMax];
  int32_t na = 0;
  for (int64_t k = lo; k < hi; ++k) {
    const int32_t i = ci[k], j = cj[k];
    const double dx = px[j] - px[i], dy = py[j] - py[i];
    const double d2 = dx * dx + dy * dy, rsum = pr[i] + pr[j];
    const uint8_t flags = cfl[k];
    const bool live = (flags & kBonded) || d2 < rsum * rsum;
    cforce[k] = PairForce{};
    // Masks, not branches (which pairs are live is unpredictable): keep the history of a
    // live pair, clear an open one (+0.0 and the touching bit off).
    const uint64_t keep = 0 - static_cast<uint64_t>(live);
    cfs[k] = std::bit_cast<double>(std::bit_cast<uint64_t>(cfs[k]) & keep);
    cfn[k] = std::bit_cast<double>(std::bit_cast<uint64_t>(cfn[k]) & keep);
    cfl[k] = static_cast<uint8_t>(flags & ~(kTouching * !live));
    active[na] = static_cast<int32_t>(k);
    na += live;
  }
  // Pass 2: the law on the live pairs, in pair order.
  for (int32_t q = 0; q < na; ++q) live_pair(a, active[q], s);
  s.live += na;
}

#if CLAYDEM_PAIR_AVX2
namespace {

#define CLAYDEM_AVX2 __attribute__((target("avx2"), always_inline)) inline
using V = __m256d;
using VI = __m256i;

CLAYDEM_AVX2 V add(V a, V b) { return _mm256_add_pd(a, b); }
CLAYDEM_AVX2 V sub(V a, V b) { return _mm256_sub_pd(a, b); }
CLAYDEM_AVX2 V mul(V a, V b) { return _mm256_mul_pd(a, b); }
CLAYDEM_AVX2 V dvd(V a, V b) { return _mm256_div_pd(a, b); }
CLAYDEM_AVX2 V band(V a, V b) { return _mm256_and_pd(a, b); }
CLAYDEM_AVX2 V bor(V a, V b) { return _mm256_or_pd(a, b); }
CLAYDEM_AVX2 V andnot(V a, V b) { return _mm256_andnot_pd(a, b); }  // ~a & b
// m ? a : b, m a lane mask (all ones or all zeros)
CLAYDEM_AVX2 V sel(V m, V a, V b) { return _mm256_blendv_pd(b, a, m); }
CLAYDEM_AVX2 VI seli(V m, VI a, VI b) {
  return _mm256_blendv_epi8(b, a, _mm256_castpd_si256(m));
}
// -x and |x| flip or clear the sign bit, as the scalar code compiles them
CLAYDEM_AVX2 V neg(V x) { return _mm256_xor_pd(x, _mm256_set1_pd(-0.0)); }
CLAYDEM_AVX2 V vabs(V x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x); }
CLAYDEM_AVX2 V lt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
CLAYDEM_AVX2 V le(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LE_OQ); }
CLAYDEM_AVX2 V gt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
// Four loads and inserts, not the vgatherdpd instruction: measured slower here (on
// processors with the gather-data-sampling fix it is several times slower).
CLAYDEM_AVX2 V load4(const double* base, const int32_t* id) {
  return _mm256_setr_pd(base[id[0]], base[id[1]], base[id[2]], base[id[3]]);
}
// The first members of four consecutive pairs (sorted: i0 <= i1 <= i2 <= i3): where they
// lie within four entries of i0, one load of base[i0 .. i0 + 3] and a lane permutation
// replace the four loads and inserts (most groups: a particle is the first member of
// one to two pairs).
struct FirstMembers {
  const int32_t* id;
  int32_t i0;
  bool near;
  __m256i perm;  // 32-bit lane indices: 2 d, 2 d + 1 for d = i_l - i0
};
CLAYDEM_AVX2 FirstMembers first_members(const int32_t* id, int64_t n) {
  FirstMembers f;
  f.id = id;
  f.i0 = id[0];
  f.near = id[3] - id[0] <= 3 && id[0] + 4 <= n;
  const __m128i d = _mm_sub_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(id)),
                                  _mm_set1_epi32(id[0]));
  const __m256i d2 = _mm256_slli_epi32(_mm256_cvtepu32_epi64(d), 1);  // 2 d in each 64-bit lane
  f.perm = _mm256_or_si256(d2, _mm256_slli_epi64(_mm256_add_epi32(d2, _mm256_set1_epi32(1)), 32));
  return f;
}
CLAYDEM_AVX2 V load_first(const double* base, const FirstMembers& f) {
  if (!f.near) return load4(base, f.id);
  const __m256i v = _mm256_castpd_si256(_mm256_loadu_pd(base + f.i0));
  return _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(v, f.perm));
}
CLAYDEM_AVX2 V splat_mask(bool b) {
  return _mm256_castsi256_pd(_mm256_set1_epi64x(b ? -1 : 0));
}
// Adds the four lanes of v to s in lane order; a group of zeros (+0.0 or -0.0) is
// skipped: adding a zero to a sum that started at +0.0 leaves it unchanged.
CLAYDEM_AVX2 void add_lanes(double& s, V v) {
  if (_mm256_movemask_pd(_mm256_cmp_pd(v, _mm256_setzero_pd(), _CMP_NEQ_UQ)) == 0) return;
  alignas(32) double l[4];
  _mm256_store_pd(l, v);
  s += l[0];
  s += l[1];
  s += l[2];
  s += l[3];
}

static_assert(sizeof(PairForce) == 32 && std::is_standard_layout_v<PairForce>);

// The constants of a block, loaded once.
struct Consts {
  V zero, half, two, one, mone, dt;
  // the law when the model has one (kOneLaw)
  V kn, ks, mu, an, as, beta, max_form, breaks;
  VI bonded, touch, evt, evs, yield, izero, events, not_touch, not_bonded, not_bt;
  __m128i nm;
  __m256i pack_idx;
  __m128i pack_bytes;
};

// Four live-or-open pairs k..k+3 whose geometry is computed: the law, the history and the
// force records. kBonds: some lane is bonded (else every bond branch is left out);
// kOneLaw: the model has one material; kBeta: some law has viscous damping.
template <bool kBonds, bool kOneLaw, bool kBeta>
CLAYDEM_AVX2 void law_group(const PairArgs& a, const Consts& c, int64_t k,
                            const FirstMembers& fi, V dx, V dy, V d2, V rsum, V ri, V rj,
                            VI fl, V bonded, V live, double& slip, double& visc,
                            double& released, int64_t& events) {
  const V zero = c.zero;
  const int32_t* ik = a.ci + k;
  const int32_t* jk = a.cj + k;
  const V dead = andnot(live, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)));
  const V vxi = load_first(a.vx, fi), vxj = load4(a.vx, jk);
  const V vyi = load_first(a.vy, fi), vyj = load4(a.vy, jk);
  const V wi = load_first(a.omega, fi), wj = load4(a.omega, jk);
  const V dist = _mm256_sqrt_pd(d2);
  const V nx = dvd(dx, dist), ny = dvd(dy, dist);
  const V tx = neg(ny), ty = nx;
  const V overlap = sub(rsum, dist);
  const V li = sub(ri, mul(c.half, overlap)), lj = sub(rj, mul(c.half, overlap));
  const V spin = sub(mul(neg(lj), wj), mul(li, wi));
  const V rvx = add(sub(vxj, vxi), mul(spin, tx));
  const V rvy = add(sub(vyj, vyi), mul(spin, ty));
  const V closing = neg(add(mul(rvx, nx), mul(rvy, ny)));
  const V vs = add(mul(rvx, tx), mul(rvy, ty));
  // the pair laws, per lane
  V kn, ks, mu, an, as, beta, max_form, breaks;
  if constexpr (kOneLaw) {
    kn = c.kn, ks = c.ks, mu = c.mu, an = c.an, as = c.as, beta = c.beta;
    max_form = c.max_form, breaks = c.breaks;
  } else {
    alignas(16) int32_t law[4];
    bool one;
    if (a.pair_law) {
      // the four pairs' law indices in one 8-byte load; one law if all four equal the first
      uint64_t l4;
      std::memcpy(&l4, a.pair_law + k, 8);
      one = l4 == (l4 & 0xFFFF) * 0x0001000100010001ull;
      _mm_store_si128(reinterpret_cast<__m128i*>(law),
                      _mm_cvtepu16_epi32(_mm_cvtsi64_si128(static_cast<int64_t>(l4))));
    } else {
      const __m128i mi = _mm_setr_epi32(a.material[ik[0]], a.material[ik[1]],
                                        a.material[ik[2]], a.material[ik[3]]);
      const __m128i mj = _mm_setr_epi32(a.material[jk[0]], a.material[jk[1]],
                                        a.material[jk[2]], a.material[jk[3]]);
      _mm_store_si128(reinterpret_cast<__m128i*>(law),
                      _mm_add_epi32(_mm_mullo_epi32(mi, c.nm), mj));
      one = law[0] == law[1] && law[0] == law[2] && law[0] == law[3];
    }
    const LawColumns& col = *a.columns;
    if (one) {
      // one law for the four (most groups: inside the clay, inside the sand)
      const int32_t l = law[0];
      kn = _mm256_broadcast_sd(&col.kn[l]);
      ks = _mm256_broadcast_sd(&col.ks[l]);
      mu = _mm256_broadcast_sd(&col.mu[l]);
      beta = _mm256_broadcast_sd(&col.beta[l]);
      if constexpr (kBonds) {
        an = _mm256_broadcast_sd(&col.an[l]);
        as = _mm256_broadcast_sd(&col.as[l]);
        max_form = _mm256_castsi256_pd(_mm256_set1_epi64x(static_cast<int64_t>(col.max_form[l])));
        breaks = _mm256_castsi256_pd(_mm256_set1_epi64x(static_cast<int64_t>(col.breaks[l])));
      }
    } else {
      kn = load4(col.kn.data(), law);
      ks = load4(col.ks.data(), law);
      mu = load4(col.mu.data(), law);
      beta = load4(col.beta.data(), law);
      if constexpr (kBonds) {
        an = load4(col.an.data(), law);
        as = load4(col.as.data(), law);
        max_form = _mm256_castsi256_pd(_mm256_setr_epi64x(
            static_cast<int64_t>(col.max_form[law[0]]), static_cast<int64_t>(col.max_form[law[1]]),
            static_cast<int64_t>(col.max_form[law[2]]), static_cast<int64_t>(col.max_form[law[3]])));
        breaks = _mm256_castsi256_pd(_mm256_setr_epi64x(
            static_cast<int64_t>(col.breaks[law[0]]), static_cast<int64_t>(col.breaks[law[1]]),
            static_cast<int64_t>(col.breaks[law[2]]), static_cast<int64_t>(col.breaks[law[3]])));
      }
    }
  }
  const V rmin = _mm256_min_pd(rj, ri);  // std::min(ri, rj): rj < ri ? rj : ri
  // apply_law, every branch a mask
  const V fs0 = _mm256_loadu_pd(a.fs + k);
  const V fn = mul(kn, overlap);
  const V fs1 = add(fs0, mul(mul(ks, vs), c.dt));
  const V ks_pos = gt(ks, zero), kn_pos = gt(kn, zero);
  const V m_open = andnot(bonded, le(overlap, zero));  // unbonded, not overlapping
  const V mufn = mul(mu, fn);
  V m_tensile = zero, m_break = zero, m_hold = zero, now_bonded = zero;
  V fs2 = fs1, slip1 = zero;
  if constexpr (kBonds) {
    const V cn = mul(an, rmin);
    m_tensile = band(bonded, band(lt(fn, zero), gt(neg(fn), cn)));
    const V cs = mul(as, rmin);
    // std::max(cs, mu fn) and std::max(0, cs + mu fn): max_pd(a, b) is a > b ? a : b
    const V limit =
        sel(max_form, _mm256_max_pd(mufn, cs), _mm256_max_pd(add(cs, mufn), zero));
    const V m_bond = andnot(m_tensile, bonded);  // bonded past the tension test
    const V exceed = band(m_bond, gt(vabs(fs1), limit));
    m_break = band(exceed, breaks);   // pfc, law1: bond lost in shear
    m_hold = andnot(breaks, exceed);  // law2, law3: held at the limit
    // The rarer branches (a bond held at its limit or broken, a sliding contact) only
    // where a lane takes them: their divisions cost more than the rest of the law.
    if (_mm256_movemask_pd(m_hold)) {
      const V held_b = mul(sel(lt(fs1, zero), c.mone, c.one), limit);
      const V slip_b = sel(ks_pos, dvd(mul(limit, vabs(sub(fs1, held_b))), ks), zero);
      fs2 = sel(m_hold, held_b, fs1);
      slip1 = sel(m_hold, slip_b, zero);
    }
    now_bonded = andnot(m_break, m_bond);
  }
  const V unbonded = andnot(now_bonded, andnot(bor(m_open, m_tensile), live));
  const V fn_le0 = le(fn, zero);
  const V m_free = band(unbonded, fn_le0);    // lost in shear across a gap
  const V m_fric = andnot(fn_le0, unbonded);  // Coulomb friction
  V rel_out = zero;
  if (_mm256_movemask_pd(bor(m_tensile, m_free))) {
    const V half_fn2_kn = dvd(mul(mul(c.half, fn), fn), kn);
    const V rel_tensile =
        add(half_fn2_kn, sel(ks_pos, dvd(mul(mul(c.half, fs1), fs1), ks), zero));
    const V rel_free = add(sel(kn_pos, half_fn2_kn, zero),
                           sel(ks_pos, dvd(mul(mul(c.half, fs2), fs2), ks), zero));
    rel_out = sel(m_tensile, rel_tensile, sel(m_free, rel_free, zero));
  }
  const V flim = mufn;
  const V slide = band(m_fric, gt(vabs(fs2), flim));
  V slip2 = slip1, fs3 = fs2;
  if (_mm256_movemask_pd(slide)) {
    const V held_f = mul(sel(lt(fs2, zero), c.mone, c.one), flim);
    const V slip_f = add(slip1, sel(ks_pos, dvd(mul(flim, vabs(sub(fs2, held_f))), ks), zero));
    slip2 = sel(slide, slip_f, slip1);
    fs3 = sel(slide, held_f, fs2);
  }
  V ftot = fn, vwork = zero;
  if constexpr (kBeta) {
    const V mi = load_first(a.mass_eff, fi), mj = load4(a.mass_eff, jk);
    const V meff = dvd(mul(mi, mj), add(mi, mj));
    V ft = add(fn, mul(mul(mul(c.two, beta), _mm256_sqrt_pd(mul(meff, kn))), closing));
    ft = sel(andnot(now_bonded, lt(ft, zero)), zero, ft);
    const V vv = mul(mul(sub(ft, fn), closing), c.dt);
    const V beta_pos = gt(beta, zero);
    ftot = sel(beta_pos, ft, fn);
    vwork = sel(beta_pos, vv, zero);
  }
  // the results: an open, broken-in-tension or freely separating pair carries nothing
  const V nothing = bor(bor(m_open, m_tensile), bor(m_free, dead));
  const V fs_out = sel(nothing, zero, fs3);
  const V fn_el = sel(bor(m_open, dead), zero, fn);
  const V f_app = sel(nothing, zero, ftot);
  const V fx = sel(dead, zero, add(mul(neg(f_app), nx), mul(fs_out, tx)));
  const V fy = sel(dead, zero, add(mul(neg(f_app), ny), mul(fs_out, ty)));
  const V ti = sel(dead, zero, mul(li, fs_out));
  const V tj = sel(dead, zero, mul(lj, fs_out));
  // flags
  VI fl_c = fl;
  if constexpr (kBonds)
    fl_c = seli(m_break, _mm256_or_si256(_mm256_and_si256(fl, c.not_bonded), c.evs),
                seli(m_hold, _mm256_or_si256(fl, c.yield), fl));
  VI fl_out = _mm256_or_si256(fl_c, c.touch);
  fl_out = seli(m_free, _mm256_and_si256(fl_c, c.not_touch), fl_out);
  if constexpr (kBonds)
    fl_out = seli(m_tensile, _mm256_or_si256(_mm256_and_si256(fl, c.not_bt), c.evt), fl_out);
  fl_out = seli(bor(m_open, dead), _mm256_and_si256(fl, c.not_touch), fl_out);
  const V no_event =
      _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(fl_out, c.events), c.izero));
  events += std::popcount(static_cast<unsigned>(_mm256_movemask_pd(andnot(no_event, live))));
  // stores
  _mm256_storeu_pd(a.fs + k, fs_out);
  _mm256_storeu_pd(a.fn + k, fn_el);
  const __m128i fl32 = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(fl_out, c.pack_idx));
  const uint32_t fl_bytes =
      static_cast<uint32_t>(_mm_cvtsi128_si32(_mm_shuffle_epi8(fl32, c.pack_bytes)));
  std::memcpy(a.flags + k, &fl_bytes, 4);
  const V t0 = _mm256_unpacklo_pd(fx, fy), t1 = _mm256_unpackhi_pd(fx, fy);
  const V t2 = _mm256_unpacklo_pd(ti, tj), t3 = _mm256_unpackhi_pd(ti, tj);
  double* f = &a.force[k].fx;
  _mm256_storeu_pd(f, _mm256_permute2f128_pd(t0, t2, 0x20));
  _mm256_storeu_pd(f + 4, _mm256_permute2f128_pd(t1, t3, 0x20));
  _mm256_storeu_pd(f + 8, _mm256_permute2f128_pd(t0, t2, 0x31));
  _mm256_storeu_pd(f + 12, _mm256_permute2f128_pd(t1, t3, 0x31));
  // the block's sums, in pair order
  add_lanes(slip, sel(nothing, zero, slip2));
  if constexpr (kBeta) add_lanes(visc, sel(nothing, zero, vwork));
  add_lanes(released, rel_out);
}

// Pairs [lo, n4), n4 - lo a multiple of four.
template <bool kOneLaw, bool kBeta>
__attribute__((target("avx2"))) void pair_groups(const PairArgs& a, int64_t lo, int64_t n4,
                                                    PairSums& s) {
  Consts c;
  c.zero = _mm256_setzero_pd();
  c.half = _mm256_set1_pd(0.5);
  c.two = _mm256_set1_pd(2.0);
  c.one = _mm256_set1_pd(1.0);
  c.mone = _mm256_set1_pd(-1.0);
  c.dt = _mm256_set1_pd(a.dt);
  const PairLaw& L0 = a.laws[0];
  c.kn = _mm256_set1_pd(L0.kn);
  c.ks = _mm256_set1_pd(L0.ks);
  c.mu = _mm256_set1_pd(L0.mu);
  c.an = _mm256_set1_pd(L0.an);
  c.as = _mm256_set1_pd(L0.as);
  c.beta = _mm256_set1_pd(L0.beta);
  c.max_form = splat_mask(L0.rule == BondRule::kPfc || L0.rule == BondRule::kLaw2);
  c.breaks = splat_mask(L0.rule == BondRule::kPfc || L0.rule == BondRule::kLaw1);
  c.bonded = _mm256_set1_epi64x(kBonded);
  c.touch = _mm256_set1_epi64x(kTouching);
  c.evt = _mm256_set1_epi64x(kEventTensile);
  c.evs = _mm256_set1_epi64x(kEventShear);
  c.yield = _mm256_set1_epi64x(kYielded);
  c.izero = _mm256_setzero_si256();
  c.events = _mm256_set1_epi64x(kEventTensile | kEventShear);
  c.not_touch = _mm256_set1_epi64x(~int64_t{kTouching});
  c.not_bonded = _mm256_set1_epi64x(~int64_t{kBonded});
  c.not_bt = _mm256_set1_epi64x(~int64_t{kBonded | kTouching});
  c.nm = _mm_set1_epi32(a.nm);
  c.pack_idx = _mm256_setr_epi32(0, 2, 4, 6, 0, 0, 0, 0);
  c.pack_bytes = _mm_setr_epi8(0, 4, 8, 12, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1);
  double slip = s.slip, visc = s.visc, released = s.released;
  int64_t live_n = 0, events = 0;
  for (int64_t k = lo; k < n4; k += 4) {
    const int32_t* ik = a.ci + k;
    const int32_t* jk = a.cj + k;
    const FirstMembers fi = first_members(ik, a.n_particles);
    const V xi = load_first(a.x, fi), xj = load4(a.x, jk);
    const V yi = load_first(a.y, fi), yj = load4(a.y, jk);
    const V ri = load_first(a.r, fi), rj = load4(a.r, jk);
    const V dx = sub(xj, xi), dy = sub(yj, yi);
    const V d2 = add(mul(dx, dx), mul(dy, dy)), rsum = add(ri, rj);
    uint32_t fl4;
    std::memcpy(&fl4, a.flags + k, 4);
    const VI fl = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(static_cast<int>(fl4)));
    const V bonded =
        _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(fl, c.bonded), c.bonded));
    const V live = bor(bonded, lt(d2, mul(rsum, rsum)));
    const int live_bits = _mm256_movemask_pd(live);
    if (live_bits == 0) {  // four open pairs: cleared, as the scalar first pass does
      _mm256_storeu_pd(a.fs + k, c.zero);
      _mm256_storeu_pd(a.fn + k, c.zero);
      fl4 &= ~(0x01010101u * kTouching);
      std::memcpy(a.flags + k, &fl4, 4);
      double* f = &a.force[k].fx;
      for (int q = 0; q < 4; ++q) _mm256_storeu_pd(f + 4 * q, c.zero);
      continue;
    }
    live_n += std::popcount(static_cast<unsigned>(live_bits));
    if (_mm256_movemask_pd(bonded))
      law_group<true, kOneLaw, kBeta>(a, c, k, fi, dx, dy, d2, rsum, ri, rj, fl, bonded, live,
                                      slip, visc, released, events);
    else
      law_group<false, kOneLaw, kBeta>(a, c, k, fi, dx, dy, d2, rsum, ri, rj, fl, bonded, live,
                                       slip, visc, released, events);
  }
  s.slip = slip;
  s.visc = visc;
  s.released = released;
  s.live += static_cast<int32_t>(live_n);
  s.events += events;
}

// Pairs [lo, hi): four at a time, the rest (fewer than four) by the scalar kernel.
void pair_block_avx2(const PairArgs& a, int64_t lo, int64_t hi, PairSums& s) {
  const int64_t n4 = lo + ((hi - lo) & ~int64_t{3});
  const bool any_beta = a.columns->any_beta;
  if (a.nm == 1)
    any_beta ? pair_groups<true, true>(a, lo, n4, s) : pair_groups<true, false>(a, lo, n4, s);
  else
    any_beta ? pair_groups<false, true>(a, lo, n4, s) : pair_groups<false, false>(a, lo, n4, s);
  if (n4 < hi) pair_block_scalar(a, n4, hi, s);
}
#undef CLAYDEM_AVX2

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

}  // namespace
#endif

namespace {
std::atomic<bool> g_vector_on{true};
}

bool vector_kernels() {
#if CLAYDEM_PAIR_AVX2
  return g_vector_on.load(std::memory_order_relaxed) && cpu_has_avx2();
#else
  return false;
#endif
}

void set_vector_kernels(bool on) { g_vector_on.store(on, std::memory_order_relaxed); }

void pair_block(const PairArgs& a, int64_t lo, int64_t hi, PairSums& s) {
#if CLAYDEM_PAIR_AVX2
  if (vector_kernels()) {
    pair_block_avx2(a, lo, hi, s);
    return;
  }
#endif
  pair_block_scalar(a, lo, hi, s);
}

}  // namespace claydem::contact
