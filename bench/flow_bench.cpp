// claydem_flow_bench: the barrier flow model (analysis/barrier_flow.h, seal_ligament.h) on a
// crack pattern of the default cap cover's size (Google Benchmark): a 6 m x 0.7 m clay layer
// in cells of one (314 x 38) or two mean diameters (the default, 157 x 19) over 0.87 m of
// sand in rows four cells tall, 20 cracks from the top face (random walks
// of 60 segments of 1.1 cm), 1500 scattered open faces, apertures 43 micrometres -- about
// what the default run holds at its end. One reading of the cap-cover analysis is a network,
// a solve and a ligament (BM_Reading/0, on the default grid); with its `without` figure, one
// more solve (BM_Reading/1).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "claydem/analysis/barrier_flow.h"
#include "claydem/analysis/seal_ligament.h"

using namespace claydem::analysis;

namespace {
constexpr double kD = 0.0191;  // mean clay diameter, m
const FlowGrid kGrid{-3.0, 0.87, 3.0, 1.6, 314, 38};
// the grid of cells of f mean diameters (f = 1: kGrid), the rows under it four cells tall
FlowGrid grid(int f) {
  return {kGrid.x0, kGrid.y0, kGrid.x1, kGrid.y1, 314 / f, 38 / f};
}

std::vector<CrackSegment> pattern() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<CrackSegment> c;
  const double l = 0.6 * kD;
  for (int k = 0; k < 20; ++k) {
    double x = -2.8 + 5.6 * u(rng), y = kGrid.y1;
    for (int s = 0; s < 60 && y > kGrid.y0; ++s) {
      const double a = -0.5 * M_PI + (u(rng) - 0.5) * 1.4;
      const double nx = x + l * std::cos(a), ny = y + l * std::sin(a);
      c.push_back({0.5 * (x + nx), 0.5 * (y + ny), std::cos(a), std::sin(a), l, 43e-6});
      x = nx;
      y = ny;
    }
  }
  for (int k = 0; k < 1500; ++k) {
    const double a = M_PI * u(rng);
    c.push_back(
        {-2.95 + 5.9 * u(rng), kGrid.y0 + 0.01 + 0.7 * u(rng), std::cos(a), std::sin(a), l, 43e-6});
  }
  return c;
}

FlowOptions options(int f = 1) {
  FlowOptions o;
  o.below = {0.87, 1e-5, 0.0, std::max(2, 11 / f)};
  o.join_tolerance_m = 0.35 * kD;
  o.window_x0 = -1.0;
  o.window_x1 = 1.0;
  return o;
}

void BM_Solve(benchmark::State& st) {
  const auto c = pattern();
  const int f = static_cast<int>(st.range(0));
  const FlowOptions o = options(f);
  for (auto _ : st) benchmark::DoNotOptimize(solve_barrier_flow(grid(f), 1e-9, c, o).k_eq);
}

void BM_Network(benchmark::State& st) {
  const auto c = pattern();
  const FlowResult r = solve_barrier_flow(kGrid, 1e-9, c, options());
  for (auto _ : st)
    benchmark::DoNotOptimize(
        build_crack_network(c, kGrid.x0, kGrid.y0, kGrid.x1, kGrid.y1, r.cells, 0.35 * kD)
            .pieces.size());
}

void BM_Ligament(benchmark::State& st) {
  const auto c = pattern();
  const FlowOptions o = options();
  const FlowResult r = solve_barrier_flow(kGrid, 1e-9, c, o);
  for (auto _ : st)
    benchmark::DoNotOptimize(seal_ligament(r, kGrid, 1e-9, c, o, false, 6.0 * kD).length_m);
}

void BM_Reading(benchmark::State& st) {
  const auto c = pattern();
  const FlowOptions o = options(2);
  const FlowGrid g = grid(2);
  for (auto _ : st) {
    const FlowResult r = solve_barrier_flow(g, 1e-9, c, o);
    benchmark::DoNotOptimize(seal_ligament(r, g, 1e-9, c, o, st.range(0), 6.0 * kD));
  }
}
}  // namespace

BENCHMARK(BM_Solve)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Network)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ligament)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Reading)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
