// Centrality weights (docs/model.md §4, eq (3)): the engine's O(m) moment form against the
// O(m^2) pairwise reference, on disc-shaped patches of about m nodes.
#include <cmath>
#include <numbers>
#include <vector>

#include "bench/bench_common.hpp"
#include "kernels/centrality.hpp"

namespace scm::bench {
namespace {

// The grid nodes inside a disc of about m nodes (d = 5 mm), in ascending window index as
// labelPatches orders them; every node owns a full d x d cell.
struct DiscPatch {
  kernels::Window win;
  std::vector<double> area, gamma;
  std::vector<std::uint32_t> nodes;

  explicit DiscPatch(std::int64_t m) {
    const double d = 0.005;
    const double rNodes = std::sqrt(double(m) / std::numbers::pi);  // radius in nodes
    const int c = int(std::ceil(rNodes)) + 1;
    win.d = d;
    win.nx = win.ny = 2 * c + 1;
    win.x0 = win.y0 = -c * d;
    area.assign(win.size(), 0.0);
    gamma.assign(win.size(), 0.0);
    for (int lj = 0; lj < win.ny; ++lj)
      for (int li = 0; li < win.nx; ++li) {
        const double dx = li - c + 0.31, dy = lj - c + 0.17;  // centre off the nodes
        if (dx * dx + dy * dy > rNodes * rNodes) continue;
        const std::size_t n = win.index(li, lj);
        nodes.push_back(std::uint32_t(n));
        area[n] = d * d;
      }
  }
};

// Args: m, threads.
void BM_CentralityMoments(benchmark::State& state) {
  const auto threads = threadLimit(state.range(1));
  DiscPatch p(state.range(0));
  const OtherLoad other;
  for (auto _ : state) {
    kernels::centralityMoments(p.win, p.area, p.nodes.data(), p.nodes.size(), p.gamma);
    benchmark::ClobberMemory();
  }
  other.report(state);
  state.counters["nodes/s"] = rate(state, double(p.nodes.size()));
  state.counters["m"] = double(p.nodes.size());
  // Sanity: a disc's gamma runs from ~0.5 (centre) to ~1.5 (rim) with unit mean.
  double mean = 0.0;
  for (std::uint32_t n : p.nodes) mean += p.gamma[n];
  state.counters["gamma_mean"] = mean / double(p.nodes.size());
}

// Serial by design (the test reference); run at 1 and 2 TBB threads all the same.
void BM_CentralityPairwise(benchmark::State& state) {
  const auto threads = threadLimit(state.range(1));
  DiscPatch p(state.range(0));
  const OtherLoad other;
  for (auto _ : state) {
    kernels::centralityPairwise(p.win, p.area, p.nodes.data(), p.nodes.size(), p.gamma);
    benchmark::ClobberMemory();
  }
  other.report(state);
  state.counters["nodes/s"] = rate(state, double(p.nodes.size()));
  state.counters["m"] = double(p.nodes.size());
  double mean = 0.0;
  for (std::uint32_t n : p.nodes) mean += p.gamma[n];
  state.counters["gamma_mean"] = mean / double(p.nodes.size());
}

BENCHMARK(BM_CentralityMoments)
    ->ArgNames({"m", "threads"})
    ->ArgsProduct({{1000, 10000, 100000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CentralityPairwise)
    ->ArgNames({"m", "threads"})
    ->ArgsProduct({{1000, 10000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scm::bench
