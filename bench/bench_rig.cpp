// The wheel rig and the tethered rover (issue 4), at 10, 5 and 2.5 mm, 1 and 2 threads.
//  - BM_RigStep: one rig step of a single wheel already rolling in steady state (W 100 N,
//    slip 0.2, dry sand, Janosi-Hanamoto shear, deposition and erosion on): steps/s.
//  - BM_RoverStep: one step of the six-wheel tethered rover of rover-drawbar-dlr-d.json
//    (DLR-D, 100 kg on Earth, slip 0.5, dt 0.01 s), its rear wheels in the front wheels'
//    ruts: steps/s and the real-time factor (simulated seconds per wall-clock second).
#include <benchmark/benchmark.h>

#include <numbers>

#include "bench_common.hpp"
#include "scenarios/rig.hpp"

namespace scm::bench {
namespace {

void BM_RigStep(benchmark::State& state) {
  auto limit = threadLimit(state.range(1));
  const double d = metres(state.range(0));
  const double reach = 4.0;  // [m] room to roll for ~6000 steps
  Model m = flatModel(d, reach, kernels::FootprintMethod::Subcell);
  m.soil = drySand();
  m.options.deformation.deposition = true;
  m.options.deformation.erosion = true;
  m.options.contact.frictionModel = kernels::FrictionModel::JanosiHanamoto;
  World w;
  addBody(m, w, BodyModel("wheel", wheelMesh(d), 0.53, 0.005));
  RigSpec rig;
  rig.mass = 100 / 9.81;
  rig.speed = 0.1;
  rig.slip = 0.2;
  rig.startX = -reach + 0.3;
  RigRun run(m, w, rig, 0.01);
  RigSample last;
  for (int i = 0; i < 150; ++i) last = run.step();  // 1.5 s: load ramped in, rolling
  for (auto _ : state) {
    last = run.step();
    if (last.x > reach - 0.3) {
      state.SkipWithError("the wheel reached the end of the terrain");
      break;
    }
  }
  state.counters["steps/s"] = rate(state, 1.0);
  state.counters["sinkage_mm"] = 1e3 * last.sinkage;
}

BENCHMARK(BM_RigStep)->ArgsProduct({{10000, 5000, 2500}, {1, 2}})->ArgNames({"d_um", "threads"})->UseRealTime();

// The rover scene's set-up (datasets/scenes/rover-drawbar-dlr-d.json).
void BM_RoverStep(benchmark::State& state) {
  auto limit = threadLimit(state.range(1));
  const double d = metres(state.range(0));
  const double dt = 0.01;
  const double reach = 4.0;  // [m] room to roll for ~6000 steps
  Model m = flatModel(d, reach, kernels::FootprintMethod::Subcell);
  m.soil = dlrD();
  m.options.deformation.deposition = true;
  m.options.deformation.erosion = true;
  m.options.contact.frictionModel = kernels::FrictionModel::JanosiHanamoto;
  RigSpec rig;
  rig.mass = 100;
  rig.radius = 0.1425;
  rig.width = 0.12;
  rig.speed = 0.1;
  rig.slip = 0.5;
  rig.startX = -reach + 0.7;
  rig.startZ = rig.radius;
  rig.wheelOffsets = {{0.35, -0.3}, {0.0, -0.3}, {-0.35, -0.3}, {0.35, 0.3}, {0.0, 0.3}, {-0.35, 0.3}};
  World w;
  const TriangleMesh wheel = makeWheel(rig.radius, rig.width, 540, int(std::ceil(rig.width / d - 1e-9)));
  for (std::size_t k = 0; k < rig.wheelOffsets.size(); ++k) addBody(m, w, BodyModel("wheel", wheel, std::tan(m.soil.phi), 0.005));
  RigRun run(m, w, rig, dt);
  RigSample last;
  // 4 s: load ramped in, 0.4 m travelled, so the middle wheels run in the front wheels' ruts.
  for (int i = 0; i < 400; ++i) last = run.step();
  for (auto _ : state) {
    last = run.step();
    if (last.x + 0.35 > reach - 0.3) {
      state.SkipWithError("the rover reached the end of the terrain");
      break;
    }
  }
  state.counters["steps/s"] = rate(state, 1.0);
  state.counters["real_time_factor"] = rate(state, dt);
  state.counters["pull_N"] = last.drawbarPull;
}

BENCHMARK(BM_RoverStep)->ArgsProduct({{10000, 5000, 2500}, {1, 2}})->ArgNames({"d_um", "threads"})->UseRealTime();

}  // namespace
}  // namespace scm::bench
