// Deposition (docs/equations.md §6, (8)-(11)): a disc footprint's displaced soil spread over its border
// ring, against the footprint's size, by direct sums and by FFT.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "bench_common.hpp"
#include "kernels/deposition.hpp"

namespace scm::bench {
namespace {

// A disc footprint of radius r nodes in a (2r + 5)^2 window at 5 mm, every node lowered by
// 1 mm, its border ring receiving. Normal: raked (0.4, 0.1, -0.9) everywhere (sinkage and
// bulldozing parts at every donor) or vertical (a plate pressed flat: sinkage only).
struct DiscFootprint {
  kernels::Window w;
  std::vector<std::uint8_t> lowered, room;
  std::vector<std::int64_t> removed, deposit;
  std::vector<Eigen::Vector3d> normal;
  std::size_t footprint = 0;

  DiscFootprint(int r, bool raked) {
    const int n = 2 * r + 5;
    w.nx = w.ny = n;
    w.d = 0.005;
    lowered.assign(w.size(), 0);
    room.assign(w.size(), 1);
    removed.assign(w.size(), 0);
    deposit.assign(w.size(), 0);
    normal.assign(w.size(), raked ? Eigen::Vector3d(0.4, 0.1, -0.9).normalized() : Eigen::Vector3d(0, 0, -1));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if ((i - n / 2) * (i - n / 2) + (j - n / 2) * (j - n / 2) <= r * r) {
          lowered[w.index(i, j)] = 1;
          removed[w.index(i, j)] = 100000;
          ++footprint;
        }
  }
};

void run(benchmark::State& state, DiscFootprint& f, kernels::DepositionPath path) {
  kernels::DepositionScratch s;
  const OtherLoad other;
  for (auto _ : state) {
    std::fill(f.deposit.begin(), f.deposit.end(), 0);
    benchmark::DoNotOptimize(kernels::depositDisplaced(f.w, f.lowered, f.room, f.removed, f.normal, 3, s, f.deposit, path));
  }
  other.report(state);
  state.counters["footprint_nodes"] = double(f.footprint);
  state.counters["border_nodes"] = double(s.border.size());
  state.counters["fft"] = s.usedFft ? 1.0 : 0.0;
  state.counters["footprint_nodes/s"] = rate(state, double(f.footprint));
}

// Args: r_nodes, threads. Raked normal, the automatic choice of path (counter `fft`).
void BM_Deposition(benchmark::State& state) {
  auto limit = threadLimit(state.range(1));
  DiscFootprint f(int(state.range(0)), true);
  run(state, f, kernels::DepositionPath::Automatic);
}

// Args: r_nodes, path (0 direct, 1 FFT), raked (0 vertical normal, 1 raked), threads: the
// two paths side by side, for the crossover in fftIsCheaper (deposition.cpp).
void BM_DepositionPath(benchmark::State& state) {
  auto limit = threadLimit(state.range(3));
  DiscFootprint f(int(state.range(0)), state.range(2) != 0);
  run(state, f, state.range(1) ? kernels::DepositionPath::Fft : kernels::DepositionPath::Direct);
}

BENCHMARK(BM_Deposition)->ArgsProduct({{5, 10, 20, 40, 60, 80}, {1, 2}})->ArgNames({"r_nodes", "threads"})->UseRealTime();
BENCHMARK(BM_DepositionPath)
    ->ArgsProduct({{10, 15, 20, 30, 40, 60, 80}, {0, 1}, {0, 1}, {1}})
    ->ArgNames({"r_nodes", "path", "raked", "threads"})
    ->UseRealTime();

}  // namespace
}  // namespace scm::bench
