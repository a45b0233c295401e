// The single-wheel rig (issue 4): rig steps/s at 10, 5 and 2.5 mm, 1 and 2 threads. Each
// iteration is one more rig step of a wheel already rolling in steady state (W 100 N,
// slip 0.2, dry sand, Janosi-Hanamoto shear, deposition and erosion on).
#include <benchmark/benchmark.h>

#include <numbers>

#include "bench_common.hpp"
#include "engine/rig.hpp"

namespace scm::bench {
namespace {

void BM_RigStep(benchmark::State& state) {
  auto limit = threadLimit(state.range(1));
  const double d = metres(state.range(0));
  Model m = flatModel(d, 0.6, kernels::FootprintMethod::Subcell);
  m.soil.n = 1.1;
  m.soil.kc = 990;
  m.soil.kphi = 1528430;
  m.soil.c = 1040;
  m.soil.phi = m.soil.repose = 28 * std::numbers::pi / 180;
  m.soil.shearK = 0.025;
  m.options.soil.deposition = true;
  m.options.soil.erosion = true;
  m.options.contact.frictionModel = kernels::FrictionModel::JanosiHanamoto;
  World w;
  w.addBody(Body("wheel", wheelMesh(d), 0.53, 0.005));
  RigSpec rig;
  rig.mass = 100 / 9.81;
  rig.speed = 0.1;
  rig.slip = 0.2;
  rig.startX = -0.5;
  RigSample last = runRig(m, w, rig, 0.01, 150).back();  // 1.5 s: load ramped, rolling
  for (auto _ : state) {
    // Continue from the last state: one rig step per iteration.
    rig.startX = last.x + 0.1 * 0.01 - rig.speed * (w.time + 0.01);
    rig.startZ = last.z;
    rig.rampTime = 1e-9;
    last = runRig(m, w, rig, 0.01, 1).back();
  }
  state.counters["steps/s"] = rate(state, 1.0);
  state.counters["sinkage_mm"] = 1e3 * last.sinkage;
}

BENCHMARK(BM_RigStep)->ArgsProduct({{10000, 5000, 2500}, {1, 2}})->ArgNames({"d_um", "threads"})->UseRealTime();

}  // namespace
}  // namespace scm::bench
