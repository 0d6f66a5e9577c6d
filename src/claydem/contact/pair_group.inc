// The vector pair kernel's body, written once for any lane count: pair_kernel.cpp includes
// it in namespace w4 (AVX2, 4 lanes of 256 bits) and in namespace w8 (AVX-512, 8 lanes of
// 512 bits), each under its own `#pragma GCC target` and after its own definitions of
//   kLanes, V (kLanes doubles), M (a lane mask), VI (kLanes 64-bit integers),
//   the arithmetic add sub mul dvd vsqrt vmin vmax neg vabs splat vzero loadu storeu,
//   the masks band bor andnot mnot lt le gt sel any count mask_of,
//   the flags load_flags store_flags has_bits seli ior iand,
//   the loads First first_members load_first loadj load_masks read_laws,
//   and the outputs store_forces add_lanes.
// Every lane does the IEEE operations of apply_law() (linear_law.h) in the same order,
// every branch a mask; sums are added in pair order (see pair_kernel.h).

// What the lane term (laws.h's LaneTerm) sees of kLanes contacts after the linear law,
// and what it gives back: its slip and released energy, the contacts' moments (on i) and
// the torques on i and j (in: the linear law's).
struct TermLanesIn {
  V ri, rj, kn, an, rmin, fn_elastic, wi, wj;
  VI flags;  // after the linear law
  M live;
  double dt;
  V moment;  // the contacts' moments at the last step
};
struct TermLanesOut {
  V slip, released, moment, ti, tj;
};
// The lane term's lane kernel: Lanes<LaneTerm>, defined by its header's lane part.
template <class Term>
struct Lanes;
#define CLAYDEM_TERM_LANES
#include CLAYDEM_LANE_TERM_HEADER
#undef CLAYDEM_TERM_LANES

// The laws of a one-material model, loaded once per block.
struct OneLaw {
  V kn, ks, mu, an, as, beta;
  M max_form, breaks;
  Lanes<LaneTerm> term;  // (kTerm)
};

// kLanes live-or-open pairs k.. whose geometry is computed: the law, the history and the
// force records. kBonds: some lane is bonded (else every bond branch is left out);
// kOneLaw: the model has one material; kBeta: some law has viscous damping; kTerm: some
// law has the lane term.
template <bool kBonds, bool kOneLaw, bool kBeta, bool kTerm>
CLAYDEM_SIMD void law_group(const PairArgs& a, const OneLaw& L1, int64_t k, const First& fi, V dx,
                            V dy, V d2, V rsum, V ri, V rj, VI fl, M bonded, M live, V m_row,
                            double& slip, double& visc, double& released, int64_t& events) {
  const V zero = splat(0.0), half = splat(0.5), one = splat(1.0), mone = splat(-1.0);
  const int32_t* jk = a.cj + k;
  const M dead = mnot(live);
  const V vxi = load_first(a.vx, fi), vxj = loadj(a.vx, jk);
  const V vyi = load_first(a.vy, fi), vyj = loadj(a.vy, jk);
  const V wi = load_first(a.omega, fi), wj = loadj(a.omega, jk);
  const V dist = vsqrt(d2);
  const V nx = dvd(dx, dist), ny = dvd(dy, dist);
  const V tx = neg(ny), ty = nx;
  const V overlap = sub(rsum, dist);
  const V li = sub(ri, mul(half, overlap)), lj = sub(rj, mul(half, overlap));
  const V spin = sub(mul(neg(lj), wj), mul(li, wi));
  const V rvx = add(sub(vxj, vxi), mul(spin, tx));
  const V rvy = add(sub(vyj, vyi), mul(spin, ty));
  const V closing = neg(add(mul(rvx, nx), mul(rvy, ny)));
  const V vs = add(mul(rvx, tx), mul(rvy, ty));
  // the pair laws, per lane; the lane term's parameters too (kTerm)
  V kn, ks, mu, an = zero, as = zero, beta;
  M max_form = mask_of(false), breaks = mask_of(false);
  Lanes<LaneTerm> term;
  if constexpr (kOneLaw) {
    kn = L1.kn, ks = L1.ks, mu = L1.mu, an = L1.an, as = L1.as, beta = L1.beta;
    max_form = L1.max_form, breaks = L1.breaks;
    if constexpr (kTerm) term = L1.term;
  } else {
    alignas(64) int32_t law[kLanes];
    const LawColumns& col = *a.columns;
    if (read_laws(a, k, law)) {
      // one law for all lanes (most groups: inside the clay, inside the sand)
      const int32_t l = law[0];
      kn = splat(col.kn[l]);
      ks = splat(col.ks[l]);
      mu = splat(col.mu[l]);
      beta = splat(col.beta[l]);
      if constexpr (kBonds) {
        an = splat(col.an[l]);
        as = splat(col.as[l]);
        max_form = mask_of(col.max_form[l] != 0);
        breaks = mask_of(col.breaks[l] != 0);
      }
    } else {
      kn = loadj(col.kn.data(), law);
      ks = loadj(col.ks.data(), law);
      mu = loadj(col.mu.data(), law);
      beta = loadj(col.beta.data(), law);
      if constexpr (kBonds) {
        an = loadj(col.an.data(), law);
        as = loadj(col.as.data(), law);
        max_form = load_masks(col.max_form.data(), law);
        breaks = load_masks(col.breaks.data(), law);
      }
    }
    if constexpr (kTerm) term = Lanes<LaneTerm>::gather(col.lane_term, law);
  }
  const V rmin = vmin(rj, ri);  // std::min(ri, rj): rj < ri ? rj : ri
  // apply_law, every branch a mask
  const V fs0 = loadu(a.fs + k);
  const V fn = mul(kn, overlap);
  const V fs1 = add(fs0, mul(mul(ks, vs), splat(a.dt)));
  const M ks_pos = gt(ks, zero), kn_pos = gt(kn, zero);
  const M m_open = andnot(bonded, le(overlap, zero));  // unbonded, not overlapping
  const V mufn = mul(mu, fn);
  M m_tensile = mask_of(false), m_break = mask_of(false), m_hold = mask_of(false);
  M now_bonded = mask_of(false);
  V fs2 = fs1, slip1 = zero;
  if constexpr (kBonds) {
    const V cn = mul(an, rmin);
    m_tensile = band(bonded, band(lt(fn, zero), gt(neg(fn), cn)));
    const V cs = mul(as, rmin);
    // std::max(cs, mu fn) and std::max(0, cs + mu fn): vmax(a, b) is a > b ? a : b
    const V limit = sel(max_form, vmax(mufn, cs), vmax(add(cs, mufn), zero));
    const M m_bond = andnot(m_tensile, bonded);  // bonded past the tension test
    const M exceed = band(m_bond, gt(vabs(fs1), limit));
    m_break = band(exceed, breaks);   // pfc, law1: bond lost in shear
    m_hold = andnot(breaks, exceed);  // law2, law3: held at the limit
    // The rarer branches (a bond held at its limit or broken, a sliding contact) only
    // where a lane takes them: their divisions cost more than the rest of the law.
    if (any(m_hold)) {
      const V held_b = mul(sel(lt(fs1, zero), mone, one), limit);
      const V slip_b = sel(ks_pos, dvd(mul(limit, vabs(sub(fs1, held_b))), ks), zero);
      fs2 = sel(m_hold, held_b, fs1);
      slip1 = sel(m_hold, slip_b, zero);
    }
    now_bonded = andnot(m_break, m_bond);
  }
  const M unbonded = andnot(now_bonded, andnot(bor(m_open, m_tensile), live));
  const M fn_le0 = le(fn, zero);
  const M m_free = band(unbonded, fn_le0);    // lost in shear across a gap
  const M m_fric = andnot(fn_le0, unbonded);  // Coulomb friction
  V rel_out = zero;
  if (any(bor(m_tensile, m_free))) {
    const V half_fn2_kn = dvd(mul(mul(half, fn), fn), kn);
    const V rel_tensile = add(half_fn2_kn, sel(ks_pos, dvd(mul(mul(half, fs1), fs1), ks), zero));
    const V rel_free =
        add(sel(kn_pos, half_fn2_kn, zero), sel(ks_pos, dvd(mul(mul(half, fs2), fs2), ks), zero));
    rel_out = sel(m_tensile, rel_tensile, sel(m_free, rel_free, zero));
  }
  const V flim = mufn;
  const M slide = band(m_fric, gt(vabs(fs2), flim));
  V slip2 = slip1, fs3 = fs2;
  if (any(slide)) {
    const V held_f = mul(sel(lt(fs2, zero), mone, one), flim);
    const V slip_f = add(slip1, sel(ks_pos, dvd(mul(flim, vabs(sub(fs2, held_f))), ks), zero));
    slip2 = sel(slide, slip_f, slip1);
    fs3 = sel(slide, held_f, fs2);
  }
  V ftot = fn, vwork = zero;
  if constexpr (kBeta) {
    const V mi = load_first(a.mass_eff, fi), mj = loadj(a.mass_eff, jk);
    const V meff = dvd(mul(mi, mj), add(mi, mj));
    V ft = add(fn, mul(mul(mul(splat(2.0), beta), vsqrt(mul(meff, kn))), closing));
    ft = sel(andnot(now_bonded, lt(ft, zero)), zero, ft);
    const V vv = mul(mul(sub(ft, fn), closing), splat(a.dt));
    const M beta_pos = gt(beta, zero);
    ftot = sel(beta_pos, ft, fn);
    vwork = sel(beta_pos, vv, zero);
  }
  // the results: an open, broken-in-tension or freely separating pair carries nothing
  const M nothing = bor(bor(m_open, m_tensile), bor(m_free, dead));
  const V fs_out = sel(nothing, zero, fs3);
  const V fn_el = sel(bor(m_open, dead), zero, fn);
  const V f_app = sel(nothing, zero, ftot);
  const V fx = sel(dead, zero, add(mul(neg(f_app), nx), mul(fs_out, tx)));
  const V fy = sel(dead, zero, add(mul(neg(f_app), ny), mul(fs_out, ty)));
  V ti_l = mul(li, fs_out), tj_l = mul(lj, fs_out);
  // flags
  VI fl_c = fl;
  if constexpr (kBonds)
    fl_c = seli(m_break, ior(iand(fl, ~int64_t{kBonded}), kEventShear),
                seli(m_hold, ior(fl, kYielded), fl));
  VI fl_out = ior(fl_c, kTouching);
  fl_out = seli(m_free, iand(fl_c, ~int64_t{kTouching}), fl_out);
  if constexpr (kBonds)
    fl_out = seli(m_tensile, ior(iand(fl, ~int64_t{kBonded | kTouching}), kEventTensile), fl_out);
  fl_out = seli(bor(m_open, dead), iand(fl, ~int64_t{kTouching}), fl_out);
  events += count(band(has_bits(fl_out, kEventTensile | kEventShear), live));
  // the lane term (its moment_step, every branch a mask)
  V term_slip = zero, term_rel = zero;
  if constexpr (kTerm) {
    const TermLanesIn in{ri, rj, kn, an, rmin, fn_el, wi, wj, fl_out, live, a.dt, m_row};
    TermLanesOut out{zero, zero, m_row, ti_l, tj_l};
    term.apply(in, out);
    term_slip = out.slip;
    term_rel = out.released;
    ti_l = out.ti;
    tj_l = out.tj;
    storeu(a.moment + k, out.moment);
  }
  const V ti = sel(dead, zero, ti_l);
  const V tj = sel(dead, zero, tj_l);
  // stores
  storeu(a.fs + k, fs_out);
  storeu(a.fn + k, fn_el);
  store_flags(a.flags + k, fl_out);
  store_forces(a.force + k, fx, fy, ti, tj);
  // the block's sums, in pair order
  if constexpr (kTerm) {
    add_lanes(slip, add(sel(nothing, zero, slip2), term_slip));
    if constexpr (kBeta) add_lanes(visc, sel(nothing, zero, vwork));
    add_lanes(released, add(rel_out, term_rel));
  } else {
    add_lanes(slip, sel(nothing, zero, slip2));
    if constexpr (kBeta) add_lanes(visc, sel(nothing, zero, vwork));
    add_lanes(released, rel_out);
  }
}

// Pairs [lo, end) kLanes at a time, end the last multiple of kLanes from lo not past hi;
// returns end.
template <bool kOneLaw, bool kBeta, bool kTerm>
CLAYDEM_SIMD_OUTER int64_t pair_groups(const PairArgs& a, int64_t lo, int64_t hi, PairSums& s) {
  OneLaw L1;
  const PairLaw& L0 = a.laws[0];
  L1.kn = splat(L0.kn);
  L1.ks = splat(L0.ks);
  L1.mu = splat(L0.mu);
  L1.an = splat(L0.an);
  L1.as = splat(L0.as);
  L1.beta = splat(L0.beta);
  L1.max_form = mask_of(L0.max_form());
  L1.breaks = mask_of(L0.breaks_in_shear());
  L1.term = Lanes<LaneTerm>::one(L0.lane_term());
  double slip = s.slip, visc = s.visc, released = s.released;
  int64_t live_n = 0, events = 0;
  int64_t k = lo;
  for (; k + kLanes <= hi; k += kLanes) {
    const int32_t* ik = a.ci + k;
    const int32_t* jk = a.cj + k;
    const First fi = first_members(ik, a.n_particles);
    const V xi = load_first(a.x, fi), xj = loadj(a.x, jk);
    const V yi = load_first(a.y, fi), yj = loadj(a.y, jk);
    const V ri = load_first(a.r, fi), rj = loadj(a.r, jk);
    const V dx = sub(xj, xi), dy = sub(yj, yi);
    const V d2 = add(mul(dx, dx), mul(dy, dy)), rsum = add(ri, rj);
    const VI fl = load_flags(a.flags + k);
    const M bonded = has_bits(fl, kBonded);
    M live = bor(bonded, lt(d2, mul(rsum, rsum)));
    // a moment still loaded keeps its pair live (to be released)
    V m_row = vzero();
    if constexpr (kTerm) {
      m_row = loadu(a.moment + k);
      live = bor(live, mnot(band(le(m_row, vzero()), le(neg(m_row), vzero()))));
    }
    if (!any(live)) {  // no live pair: cleared, as the scalar first pass does
      storeu(a.fs + k, vzero());
      storeu(a.fn + k, vzero());
      store_flags(a.flags + k, iand(fl, ~int64_t{kTouching}));
      store_forces(a.force + k, vzero(), vzero(), vzero(), vzero());
      continue;
    }
    live_n += count(live);
    if (any(bonded))
      law_group<true, kOneLaw, kBeta, kTerm>(a, L1, k, fi, dx, dy, d2, rsum, ri, rj, fl, bonded,
                                             live, m_row, slip, visc, released, events);
    else
      law_group<false, kOneLaw, kBeta, kTerm>(a, L1, k, fi, dx, dy, d2, rsum, ri, rj, fl, bonded,
                                              live, m_row, slip, visc, released, events);
  }
  s.slip = slip;
  s.visc = visc;
  s.released = released;
  s.live += static_cast<int32_t>(live_n);
  s.events += events;
  return k;
}
