// The host itself: is each core as fast as the other at reaching memory? On a virtual
// machine the two cores can sit beside different neighbours, and a core whose shared cache
// is crowded makes every two-thread figure depend on which thread ran what. A dependent
// pointer chase over a random cycle of `MB` megabytes, pinned to core `cpu`: ns per load.
// Run it before and after a two-thread measurement (bench/README.md, "Fourth round").
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <cstdint>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

namespace {

void BM_HostMemoryLatency(benchmark::State& state) {
  const int cpu = int(state.range(0));
  if (cpu >= int(std::thread::hardware_concurrency())) {
    state.SkipWithError("no such core");
    return;
  }
  cpu_set_t want, had;
  pthread_getaffinity_np(pthread_self(), sizeof(had), &had);
  CPU_ZERO(&want);
  CPU_SET(cpu, &want);
  pthread_setaffinity_np(pthread_self(), sizeof(want), &want);
  // One random cycle through every slot (Sattolo's shuffle): no prefetcher can follow it.
  const std::size_t n = std::size_t(state.range(1)) * (std::size_t(1) << 20) / sizeof(std::uint64_t);
  std::vector<std::uint64_t> next(n);
  std::iota(next.begin(), next.end(), std::uint64_t(0));
  std::mt19937_64 rng(1);
  for (std::size_t k = n - 1; k > 0; --k) std::swap(next[k], next[std::uniform_int_distribution<std::size_t>(0, k - 1)(rng)]);
  constexpr int kLoads = 1 << 20;
  std::uint64_t p = 0;
  for (auto _ : state) {
    for (int k = 0; k < kLoads; ++k) p = next[p];
    benchmark::DoNotOptimize(p);
  }
  pthread_setaffinity_np(pthread_self(), sizeof(had), &had);
  state.counters["ns_per_load"] =
      benchmark::Counter(double(state.iterations()) * kLoads, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_HostMemoryLatency)->ArgsProduct({{0, 1}, {1, 4, 16}})->ArgNames({"cpu", "MB"})->UseRealTime();
