// One full step (docs/model.md §7) of the bevameter: the 0.30 m probe (256 rim segments,
// bottom meshed every d/2) at 0.05 m sinkage in DLR-A, timing scm::step with the model's
// default switches (whatever stages step() runs: footprint, contact, displacement and, where
// the engine has them switched on, deposition and erosion).
//
// Steady state: step() lowers the soil to the body, and a body re-posed at the same depth
// then sits exactly on the soil (h = zb to 10 nm), so its footprint degenerates into a
// rounding-noise checkerboard. So the probe is pressed quasi-statically in 1 mm steps (the
// bevameter's sinkage step) to 0.049 m once, the whole terrain's offsets are saved, and each
// timed iteration is the step to 0.050 m from that saved state; the terrain is put back to it
// between iterations with the timer paused.
#include <map>
#include <utility>
#include <vector>

#include "bench/bench_common.hpp"

namespace scm::bench {
namespace {

constexpr double kSinkage = 0.05, kIncrement = 0.001;  // [m]

struct PressedProbe {
  Model model;
  World world;
  std::vector<std::int32_t> saved;  // every terrain node's offset at 0.049 m [units]

  PressedProbe(double d, kernels::FootprintMethod method) {
    model = flatModel(d, 0.3, method);  // room for the deposition and erosion around the probe
    addBody(model, world, BodyModel("probe", probeMesh(d), std::tan(model.soil.phi), 0.005));
    const int steps = int(std::lround(kSinkage / kIncrement));
    for (int k = 1; k < steps; ++k) {
      world.bodies[0].setPose(probePose(k * kIncrement));
      scm::step(model, world, 1.0);
    }
    world.bodies[0].setPose(probePose(kSinkage));
    saved.resize(std::size_t(model.grid.nx * model.grid.ny));
    for (std::int64_t j = 0; j < model.grid.ny; ++j)
      for (std::int64_t i = 0; i < model.grid.nx; ++i) saved[index(i, j)] = world.terrain.offset(i, j);
  }
  std::size_t index(std::int64_t i, std::int64_t j) const { return std::size_t(j * model.grid.nx + i); }
  // Puts every terrain node back to its saved offset (only those that changed are written).
  void restore() {
    for (std::int64_t j = 0; j < model.grid.ny; ++j)
      for (std::int64_t i = 0; i < model.grid.nx; ++i) {
        const std::int32_t u = saved[index(i, j)];
        if (world.terrain.offset(i, j) != u) world.terrain.setOffset(i, j, u);
      }
  }
};

// The pre-pressed scenes are built once per process (49 steps each) and reused by every
// repetition; each run starts from the saved state.
PressedProbe& scene(std::int64_t dUm, std::int64_t method) {
  static std::map<std::pair<std::int64_t, std::int64_t>, std::unique_ptr<PressedProbe>> cache;
  auto& s = cache[{dUm, method}];
  if (!s) s = std::make_unique<PressedProbe>(metres(dUm), kernels::FootprintMethod(method));
  return *s;
}

// Args: d [um], method, threads.
void BM_Step(benchmark::State& state) {
  const auto threads = threadLimit(state.range(2));
  const auto method = kernels::FootprintMethod(state.range(1));
  PressedProbe& p = scene(state.range(0), state.range(1));
  p.restore();
  scm::step(p.model, p.world, 1.0);  // warm the scratch buffers at this thread count
  p.restore();
  double force = 0.0, area = 0.0, displaced = 0.0;
  std::size_t nodes = 0;
  const OtherLoad other;
  for (auto _ : state) {
    scm::step(p.model, p.world, 1.0);
    state.PauseTiming();
    const BodyContact& bc = p.world.contacts[0];
    force = bc.contact.total.force.z();
    area = bc.area;
    displaced = bc.displacedVolume;
    nodes = bc.footprintNodes;
    p.restore();
    state.ResumeTiming();
  }
  other.report(state);
  const double win = double(p.world.scratch[0].field.win.size());
  state.counters["steps/s"] = rate(state, 1.0);
  state.counters["nodes/s"] = rate(state, win);
  state.counters["win_nodes"] = win;
  state.counters["fp_nodes"] = double(nodes);
  state.counters["Fz_N"] = force;              // ideal 843.7 N at 0.05 m (docs/model.md §8)
  state.counters["area_m2"] = area;            // pi 0.15^2 = 0.0707 m^2
  state.counters["dV_cm3"] = displaced * 1e6;  // ~ 0.0707 m^2 x 1 mm = 70.7 cm^3
  state.SetLabel(std::string("probe0.30/") + methodLabel(method));
}

BENCHMARK(BM_Step)
    ->ArgNames({"d_um", "method", "threads"})
    ->ArgsProduct({{5000, 10000}, {0, 1, 2}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scm::bench
