// Deposition (spec §6, (8)-(11)): a disc footprint's displaced soil spread over its border
// ring, against the footprint's size.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "bench_common.hpp"
#include "kernels/deposition.hpp"

namespace scm::bench {
namespace {

// Deposition cost against footprint size: a disc footprint of radius `r_nodes` with a
// raked normal (both the sinkage and the bulldozing split), its border ring receiving.
// O(footprint x border) work: nodes/s falls as the disc grows.
void BM_Deposition(benchmark::State& state) {
  auto limit = threadLimit(state.range(1));
  const int r = int(state.range(0)), n = 2 * r + 5;
  kernels::Window w;
  w.nx = w.ny = n;
  w.d = 0.005;
  std::vector<std::uint8_t> lowered(w.size(), 0), room(w.size(), 1);
  std::vector<std::int64_t> removed(w.size(), 0), deposit(w.size(), 0);
  std::vector<Eigen::Vector3d> normal(w.size(), Eigen::Vector3d(0.4, 0.1, -0.9).normalized());
  std::size_t footprint = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if ((i - n / 2) * (i - n / 2) + (j - n / 2) * (j - n / 2) <= r * r) {
        lowered[w.index(i, j)] = 1;
        removed[w.index(i, j)] = 100000;
        ++footprint;
      }
  kernels::DepositionScratch s;
  for (auto _ : state) {
    std::fill(deposit.begin(), deposit.end(), 0);
    benchmark::DoNotOptimize(kernels::depositDisplaced(w, lowered, room, removed, normal, 3, s, deposit));
  }
  state.counters["footprint_nodes"] = double(footprint);
  state.counters["border_nodes"] = double(s.border.size());
  state.counters["footprint_nodes/s"] = rate(state, double(footprint));
}

BENCHMARK(BM_Deposition)->ArgsProduct({{5, 10, 20, 40}, {1, 2}})->ArgNames({"r_nodes", "threads"})->UseRealTime();

}  // namespace
}  // namespace scm::bench
