// Erosion (docs/equations.md §6, (12)-(13)) as the engine runs it -- gather the region from the sparse
// VDB tree, relax it in dense Jacobi passes, write back the changed nodes -- against the
// same passes on a dense array that is already in memory; and a wheel-rut step with the
// deformation parts switched on and off (a switched-off part must cost nothing).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "bench_common.hpp"
#include "scenarios/prescribed.hpp"
#include "scenarios/rig.hpp"
#include "engine/step.hpp"
#include "io/scene.hpp"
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
  m.options.deformation.deposition = state.range(0) >= 1;
  m.options.deformation.erosion = state.range(0) >= 2;
  World w;
  addBody(m, w, BodyModel("wheel", wheelMesh(0.005), 0.46, 0.005));
  Pose p;
  p.position = {-0.5, 0, 0.15};
  const Trajectory path = Trajectory::lowered(p, {0.1, 0, 0}, {0, drivenWheelOmega(0.15, 0.1, 0.2), 0}, 0.13, 0.05);
  runPrescribed(m, w, {path}, 0.01, 100);
  for (auto _ : state) {
    const double t = w.time + 0.01;
    w.bodies[0].setPose(path.pose(t));
    w.bodies[0].setTwist(path.twist(t));
    step(m, w, 0.01);
  }
  state.counters["steps/s"] = rate(state, 1.0);
  state.SetLabel(state.range(0) == 0 ? "displacement" : state.range(0) == 1 ? "+deposition" : "+deposition+erosion");
}

// The full-physics wheel scenes (datasets/scenes/bench-wheel-full-{5,10}mm.json), run
// whole (10 000 steps of 1 ms) once: erosion's share of the step and its passes per step.
// Counters: erosion_us and step_us per step (the stage clocks), the median / mean / 90th
// percentile of the passes per step, the fraction of steps that stopped at the pass cap
// unconverged, the volume erosion moved, and the steady pull and sinkage (the physics).
// The active set's own counters (0 with the erosion of 2e41dea, which has none: this file
// builds against both, for before/after figures).
template <class E>
double loadedTiles(const E& e) {
  if constexpr (requires { e.tiles; }) return double(e.tiles);
  else return 0.0;
}
template <class E>
double tileSweeps(const E& e) {
  if constexpr (requires { e.tileSweeps; }) return double(e.tileSweeps);
  else return 0.0;
}
template <class E>
double nodeVisits(const E& e) {
  if constexpr (requires { e.nodeVisits; }) return double(e.nodeVisits);
  else return 0.0;
}

io::SceneSpec wheelScene(std::int64_t dUm) {
  const std::filesystem::path scenes = std::filesystem::path(__FILE__).parent_path().parent_path() / "datasets" / "scenes";
  return io::readScene((scenes / (dUm == 5000 ? "bench-wheel-full-5mm.json" : "bench-wheel-full-10mm.json")).string());
}

void BM_ErosionScene(benchmark::State& state) {
  auto limit = threadLimit(state.range(1));
  const io::SceneSpec scene = wheelScene(state.range(0));
  std::vector<int> passes;
  passes.reserve(std::size_t(scene.wheelRig().steps));
  int capped = 0;
  double pull = 0.0, sinkage = 0.0, steady = 0.0, moved = 0.0, tiles = 0.0, sweeps = 0.0;
  StageTimes times;
  const OtherLoad other;
  Model m = scene.model;
  m.bodies.emplace_back("wheel", scene.wheelRig().wheel.mesh, scene.wheelRig().wheel.mu, scene.wheelRig().wheel.vEps);
  for (auto _ : state) {
    World w = makeWorld(m);
    RigSpec rig = scene.wheelRig().rig;
    rig.slip = scene.wheelRig().slips[0];
    RigRun run(m, w, rig, scene.wheelRig().dt);
    passes.clear();
    capped = 0;
    pull = sinkage = steady = tiles = sweeps = 0.0;
    for (int k = 0; k < scene.wheelRig().steps; ++k) {
      const RigSample s = run.step();
      passes.push_back(w.erosion.iterations);
      capped += w.erosion.converged ? 0 : 1;
      tiles += loadedTiles(w.erosion);
      sweeps += tileSweeps(w.erosion);
      if (s.time < scene.wheelRig().steadyFrom) continue;
      pull += s.drawbarPull;
      sinkage += s.sinkage;
      steady += 1;
    }
    times = w.timing;
    moved = w.erodedMovedTotal;
  }
  other.report(state);
  const double steps = double(std::max<std::size_t>(passes.size(), 1));
  state.counters["erosion_us"] = 1e6 * times.erosion / steps;
  state.counters["step_us"] = 1e6 * times.total() / steps;
  std::vector<int> sorted = passes;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0.0;
  for (int p : sorted) sum += p;
  state.counters["passes_median"] = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
  state.counters["passes_p90"] = sorted.empty() ? 0.0 : sorted[sorted.size() * 9 / 10];
  state.counters["passes_mean"] = sum / steps;
  state.counters["capped_frac"] = double(capped) / steps;
  state.counters["moved_cm3"] = 1e6 * moved;
  state.counters["tiles"] = tiles / steps;        // loaded per step
  state.counters["tile_sweeps"] = sweeps / steps;  // swept per step, summed over the passes
  state.counters["pull_N"] = pull / std::max(steady, 1.0);
  state.counters["sinkage_mm"] = 1e3 * sinkage / std::max(steady, 1.0);
}

// The erosion stage alone in the same scenes: the rig runs the rest of each step with erosion
// switched off and erodeSoil follows it (what step() does), timed alone; after 2 s of rolling,
// 2000 steps (the wheel's rut walls let go row by row, its bulldozed soil keeps coming).
// Counters per step: passes (mean), the fraction of steps stopped at the cap, volume moved.
void BM_ErosionRig(benchmark::State& state) {
  auto limit = threadLimit(state.range(1));
  const io::SceneSpec scene = wheelScene(state.range(0));
  Model m = scene.model;
  World w;
  addBody(m, w, BodyModel("wheel", scene.wheelRig().wheel.mesh, scene.wheelRig().wheel.mu, scene.wheelRig().wheel.vEps));
  Model rest = m;
  rest.options.deformation.erosion = false;
  RigSpec rig = scene.wheelRig().rig;
  rig.slip = scene.wheelRig().slips[0];
  RigRun run(rest, w, rig, scene.wheelRig().dt);
  for (int k = 0; k < 2000; ++k) {
    run.step();
    erodeSoil(m, w);
  }
  double passes = 0, capped = 0, moved = 0, tiles = 0, sweeps = 0, visits = 0;
  const OtherLoad other;
  for (auto _ : state) {
    state.PauseTiming();
    run.step();
    state.ResumeTiming();
    erodeSoil(m, w);
    passes += w.erosion.iterations;
    capped += w.erosion.converged ? 0 : 1;
    moved += w.erosion.movedVolume;
    tiles += loadedTiles(w.erosion);
    sweeps += tileSweeps(w.erosion);
    visits += nodeVisits(w.erosion);
  }
  other.report(state);
  const double n = double(state.iterations());
  state.counters["passes"] = passes / n;
  state.counters["capped_frac"] = capped / n;
  state.counters["moved_mm3"] = 1e9 * moved / n;
  state.counters["tiles"] = tiles / n;          // loaded per step
  state.counters["tile_sweeps"] = sweeps / n;   // taking part per step, summed over the passes
  state.counters["node_visits"] = visits / n;   // looked at per step, summed over the passes
}

BENCHMARK(BM_ErosionDense)->ArgsProduct({{128, 512}, {1, 2}})->ArgNames({"n", "threads"})->UseRealTime();
BENCHMARK(BM_ErosionSparse)->ArgsProduct({{128, 512}, {1, 2}})->ArgNames({"n", "threads"})->UseRealTime();
BENCHMARK(BM_WheelRutStep)->ArgsProduct({{0, 1, 2}, {1, 2}})->ArgNames({"parts", "threads"})->UseRealTime();
BENCHMARK(BM_ErosionRig)
    ->ArgsProduct({{5000, 10000}, {1, 2}})
    ->ArgNames({"d_um", "threads"})
    ->Iterations(2000)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ErosionScene)
    ->ArgsProduct({{5000, 10000}, {1, 2}})
    ->ArgNames({"d_um", "threads"})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace scm::bench
