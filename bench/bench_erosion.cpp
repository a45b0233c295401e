// Erosion (spec §6, (12)-(13)) as the engine runs it -- gather the region from the sparse
// VDB tree, relax it in dense Jacobi passes, write back the changed nodes -- against the
// same passes on a dense array that is already in memory; and a wheel-rut step with the
// deformation parts switched on and off (a switched-off part must cost nothing).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "bench_common.hpp"
#include "engine/press.hpp"
#include "kernels/erosion.hpp"

namespace scm::bench {
namespace {

constexpr int kPasses = 10;

// A region of n x n nodes at 5 mm holding a 20 mm rut with steep walls and rough soil.
struct RutRegion {
  kernels::Window w;
  std::vector<std::int64_t> units;
  std::vector<double> h0;
  std::vector<std::uint8_t> frozen;
  explicit RutRegion(int n) {
    w.nx = w.ny = n;
    w.d = 0.005;
    units.resize(w.size());
    h0.assign(w.size(), 0.0);
    frozen.assign(w.size(), 0);
    std::mt19937 rng(5);
    std::uniform_int_distribution<std::int64_t> rough(-100000, 100000);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const bool rut = std::abs(j - n / 2) < n / 8;
        units[w.index(i, j)] = (rut ? -2000000 : 0) + rough(rng);
      }
  }
};

kernels::ErosionOptions passes() {
  kernels::ErosionOptions o;
  o.dzLimit = 0.005 * std::tan(24.8 * M_PI / 180);
  o.tolerance = 0.0;
  o.maxIterations = kPasses;
  return o;
}

void BM_ErosionDense(benchmark::State& state) {
  auto limit = threadLimit(state.range(1));
  const RutRegion start(int(state.range(0)));
  RutRegion r = start;
  kernels::ErosionScratch s;
  for (auto _ : state) {
    state.PauseTiming();
    r.units = start.units;
    state.ResumeTiming();
    benchmark::DoNotOptimize(kernels::erode(r.w, r.units, r.h0, r.frozen, HeightField::kUnit, passes(), s));
  }
  state.counters["node_passes/s"] = rate(state, double(r.w.size()) * kPasses);
}

void BM_ErosionSparse(benchmark::State& state) {
  auto limit = threadLimit(state.range(1));
  const RutRegion start(int(state.range(0)));
  RutRegion r = start;
  HeightField field;
  auto load = [&] {
    for (std::size_t k = 0; k < start.w.size(); ++k)
      field.setOffset(start.w.li(k), start.w.lj(k), std::int32_t(start.units[k]));
  };
  load();
  kernels::ErosionScratch s;
  std::vector<std::int64_t> before(r.w.size());
  for (auto _ : state) {
    state.PauseTiming();
    load();
    state.ResumeTiming();
    field.readWindow(0, 0, r.w.nx, r.w.ny, r.units.data());  // gather from the tree
    before = r.units;
    benchmark::DoNotOptimize(kernels::erode(r.w, r.units, r.h0, r.frozen, HeightField::kUnit, passes(), s));
    for (std::size_t k = 0; k < r.w.size(); ++k)  // write back what changed
      if (r.units[k] != before[k]) field.setOffset(r.w.li(k), r.w.lj(k), std::int32_t(r.units[k]));
  }
  state.counters["node_passes/s"] = rate(state, double(r.w.size()) * kPasses);
}

// One wheel-rut step (r 0.15 m, b 0.1 m, 20 mm deep, slip 0.2, 5 mm grid) after 1 s of
// rolling; arg 2: 0 displacement only, 1 + deposition, 2 + deposition + erosion.
void BM_WheelRutStep(benchmark::State& state) {
  auto limit = threadLimit(state.range(1));
  Model m = flatModel(0.005, 0.8, kernels::FootprintMethod::Subcell);
  m.options.soil.deposition = state.range(0) >= 1;
  m.options.soil.erosion = state.range(0) >= 2;
  World w;
  w.addBody(Body("wheel", wheelMesh(0.005), 0.46, 0.005));
  Pose p;
  p.position = {-0.5, 0, 0.15};
  const Trajectory path = Trajectory::lowered(p, {0.1, 0, 0}, {0, drivenWheelOmega(0.15, 0.1, 0.2), 0}, 0.13, 0.05);
  runPress(m, w, {path}, 0.01, 100);
  for (auto _ : state) {
    const double t = w.time + 0.01;
    w.bodies[0].setPose(path.pose(t));
    w.bodies[0].setTwist(path.twist(t));
    step(m, w, 0.01);
  }
  state.counters["steps/s"] = rate(state, 1.0);
  state.SetLabel(state.range(0) == 0 ? "displacement" : state.range(0) == 1 ? "+deposition" : "+deposition+erosion");
}

BENCHMARK(BM_ErosionDense)->ArgsProduct({{128, 512}, {1, 2}})->ArgNames({"n", "threads"})->UseRealTime();
BENCHMARK(BM_ErosionSparse)->ArgsProduct({{128, 512}, {1, 2}})->ArgNames({"n", "threads"})->UseRealTime();
BENCHMARK(BM_WheelRutStep)->ArgsProduct({{0, 1, 2}, {1, 2}})->ArgNames({"parts", "threads"})->UseRealTime();

}  // namespace
}  // namespace scm::bench
