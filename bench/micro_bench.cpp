// claydem_bench -- Google Benchmark micro benchmarks on the peers' P3 10k dense bed
// (p3_N10000.xyr, the peers' common model, see peers_problems.h).
//
//   BM_ContactForcePass  the particle-particle contact force pass over the flat contact
//                        array. Simulation::contact_forces() is private, so this is a
//                        MIRROR of its loop (same arrays, same apply_law, same block
//                        layout); keep it in step with src/claydem/step/contact_pass.cpp.
//   BM_Step              one full engine step (Simulation::step) on the warmed bed: the
//                        real pass + walls + reduction/integration (+ a rare rebuild).
//   BM_NeighbourBuild    NeighbourFinder::build: cell binning + candidate pairs.
//   BM_Rebuild           Simulation::rebuild() without reordering: build + history merge
//                        + contact indexing + wall candidates.
//   BM_PairKernel        the engine's own pair kernel (contact::pair_block, one thread) on
//                        the bed, per variant: 0 the paper's law (vector kernel), 1 the
//                        same forced scalar, 2 rolling resistance on every contact
//                        (extended_law.h), 3 the bed bonded (PFC bonds on touching pairs),
//                        4 the bonded bed with flat joints of 4 elements; time per contact
//                        in the counter s_per_contact.
//   BM_RenderFrame       io::render_png of the 10k bed (a crack frame of the cap cover:
//                        drawing, PNG compression, the write), into the temporary folder.
// Every benchmark takes the OpenMP thread count as its argument (1, 2).
// Data folder: $CLAYDEM_PEERS_DIR, else the compiled-in CLAYDEM_PEERS_DIR.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "claydem/contact/pair_kernel.h"
#include "claydem/io/render_png.h"
#include "peers_problems.h"

using namespace claydem;

namespace {

std::string p3_file() {
  const char* env = std::getenv("CLAYDEM_PEERS_DIR");
  return std::string(env ? env : CLAYDEM_PEERS_DIR) + "/p3_N10000.xyr";
}

// The P3 10k bed after 200 steps: shear histories and small velocities present.
bench::Problem warmed_p3() {
  bench::Problem pb = bench::make_box_problem(p3_file(), bench::Damping::kLocal);
  pb.sim.rebuild();
  pb.sim.run(200);
  return pb;
}

constexpr int64_t kBlock = 1024;  // as the engine's contact pass

// Mirror of the engine's first, single-pass Simulation::contact_forces() (the engine now
// lists the live contacts of a block in a branch-free first pass, then applies the law).
double contact_force_pass(step::Simulation& s) {
  auto& p = s.particles;
  auto& c = s.contacts;
  const int64_t nc = static_cast<int64_t>(c.size());
  const int64_t nb = (nc + kBlock - 1) / kBlock;
  const double dt = s.settings.dt;
  const size_t nm = s.materials.size();
  const contact::PairLaw* laws_ptr = s.laws.data();
  double slip_total = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : slip_total)
  for (int64_t b = 0; b < nb; ++b) {
    double slip_work = 0.0;
    const int64_t hi = std::min(nc, (b + 1) * kBlock);
    for (int64_t k = b * kBlock; k < hi; ++k) {
      const int32_t i = c.i[k], j = c.j[k];
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
      const double d2 = dx * dx + dy * dy, rsum = p.r[i] + p.r[j];
      uint8_t flags = c.flags[k];
      if (!(flags & contact::kBonded) && d2 >= rsum * rsum) {
        c.fs[k] = 0.0;
        c.fn[k] = 0.0;
        c.flags[k] = static_cast<uint8_t>(flags & ~contact::kTouching);
        c.force[k] = {};
        continue;
      }
      const double dist = std::sqrt(d2);
      const double nx = dx / dist, ny = dy / dist;
      const double tx = -ny, ty = nx;
      const double overlap = rsum - dist;
      const double li = p.r[i] - 0.5 * overlap, lj = p.r[j] - 0.5 * overlap;
      const double spin = -lj * p.omega[j] - li * p.omega[i];
      const double rvx = p.vx[j] - p.vx[i] + spin * tx;
      const double rvy = p.vy[j] - p.vy[i] + spin * ty;
      const double closing = -(rvx * nx + rvy * ny);
      const double vs = rvx * tx + rvy * ty;
      const double mi = p.mass_eff[i], mj = p.mass_eff[j];
      const contact::PairLaw& L = laws_ptr[p.material[i] * nm + p.material[j]];
      double fs = c.fs[k];
      const contact::LawResult res = contact::apply_law(
          L, overlap, closing, vs, dt, mi * mj / (mi + mj), std::min(p.r[i], p.r[j]), fs, flags);
      slip_work += res.slip_work;
      c.fs[k] = fs;
      c.fn[k] = res.fn_elastic;
      c.flags[k] = flags;
      c.force[k].fx = -res.fn * nx + fs * tx;
      c.force[k].fy = -res.fn * ny + fs * ty;
      c.force[k].ti = li * fs;
      c.force[k].tj = lj * fs;
    }
    slip_total += slip_work;
  }
  return slip_total;
}

void set_counters(benchmark::State& st, const step::Simulation& s) {
  st.counters["contacts"] = static_cast<double>(s.contacts.size());
  st.counters["touching"] = static_cast<double>(s.contacts_touching());
  st.counters["contacts_per_s"] = benchmark::Counter(
      static_cast<double>(s.contacts.size()) * st.iterations(), benchmark::Counter::kIsRate);
  st.counters["particles_per_s"] = benchmark::Counter(
      static_cast<double>(s.particles.size()) * st.iterations(), benchmark::Counter::kIsRate);
}

void BM_ContactForcePass(benchmark::State& st) {
  omp_set_num_threads(static_cast<int>(st.range(0)));
  auto pb = warmed_p3();
  for (auto _ : st) benchmark::DoNotOptimize(contact_force_pass(pb.sim));
  set_counters(st, pb.sim);
}

void BM_Step(benchmark::State& st) {
  omp_set_num_threads(static_cast<int>(st.range(0)));
  auto pb = warmed_p3();
  const int64_t r0 = pb.sim.rebuilds;
  for (auto _ : st) pb.sim.step();
  set_counters(st, pb.sim);
  st.counters["rebuilds"] = static_cast<double>(pb.sim.rebuilds - r0);
}

void BM_NeighbourBuild(benchmark::State& st) {
  omp_set_num_threads(static_cast<int>(st.range(0)));
  auto pb = warmed_p3();
  contact::NeighbourFinder finder;
  std::vector<int32_t> ni, nj;
  for (auto _ : st) {
    finder.build(pb.sim.particles, pb.sim.settings.skin, ni, nj);
    benchmark::DoNotOptimize(ni.data());
  }
  st.counters["pairs"] = static_cast<double>(ni.size());
  st.counters["particles_per_s"] = benchmark::Counter(
      static_cast<double>(pb.sim.particles.size()) * st.iterations(), benchmark::Counter::kIsRate);
}

void BM_Rebuild(benchmark::State& st) {
  omp_set_num_threads(static_cast<int>(st.range(0)));
  auto pb = warmed_p3();
  pb.sim.settings.reorder_every = 0;
  for (auto _ : st) pb.sim.rebuild();
  set_counters(st, pb.sim);
}

// The pair kernel's arguments as Simulation::contact_prepare() builds them.
struct KernelArgs {
  contact::LawColumns columns;
  contact::PairArgs args{};
};
void prepare(step::Simulation& s, KernelArgs& k) {
  auto& p = s.particles;
  auto& c = s.contacts;
  k.columns.assign(s.laws);
  k.args = contact::PairArgs{p.x.data(),
                             p.y.data(),
                             p.r.data(),
                             p.vx.data(),
                             p.vy.data(),
                             p.omega.data(),
                             p.mass_eff.data(),
                             p.material.data(),
                             static_cast<int64_t>(p.size()),
                             c.i.data(),
                             c.j.data(),
                             c.fs.data(),
                             c.fn.data(),
                             c.flags.data(),
                             c.force.data(),
                             s.laws.data(),
                             &k.columns,
                             static_cast<int32_t>(s.materials.size()),
                             s.settings.dt,
                             c.law.empty() ? nullptr : c.law.data(),
                             c.ext.empty() ? nullptr : c.ext.data(),
                             c.ext_stride,
                             c.moment.empty() ? nullptr : c.moment.data()};
}

void BM_PairKernel(benchmark::State& st) {
  omp_set_num_threads(1);
  const int variant = static_cast<int>(st.range(0));
  auto pb = warmed_p3();
  auto& s = pb.sim;
  contact::PairLaw& L = s.law(0, 0);
  if (variant == 2) L.rolling.friction = 0.1;
  if (variant >= 3) {
    L.rule = contact::BondRule::kPfc;
    L.an = L.as = 1e12;  // (the bed does not break within the benchmark)
    if (variant == 4) L.flat_joint.elements = 4;
    s.install_bonds(0, 0, 0.0);
  }
  s.run(20);  // the extended rows sized and filled by the engine's own pass
  if (variant == 1) contact::set_vector_lanes(0);
  KernelArgs k;
  prepare(s, k);
  const int64_t nc = static_cast<int64_t>(s.contacts.size());
  for (auto _ : st) {
    contact::PairSums sums;
    for (int64_t lo = 0; lo < nc; lo += kBlock)
      contact::pair_block(k.args, lo, std::min(nc, lo + kBlock), sums);
    benchmark::DoNotOptimize(sums.slip);
  }
  contact::set_vector_lanes(8);
  st.counters["contacts"] = static_cast<double>(nc);
  st.counters["live"] = static_cast<double>(s.contacts_touching());
  st.counters["s_per_contact"] =
      benchmark::Counter(static_cast<double>(nc) * st.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

void BM_RenderFrame(benchmark::State& st) {
  bench::Problem pb = warmed_p3();
  const char* tmp = std::getenv("TMPDIR");
  const std::string path = std::string(tmp ? tmp : "/tmp") + "/claydem_bench_frame.png";
  for (auto _ : st) io::render_png(pb.sim, path, "P3 10k bed");
  std::remove(path.c_str());
  st.counters["discs"] = static_cast<double>(pb.sim.particles.size());
}

BENCHMARK(BM_ContactForcePass)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NeighbourBuild)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Rebuild)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_PairKernel)->DenseRange(0, 4)->UseRealTime()->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_RenderFrame)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
