// Pressure and contact forces (docs/model.md §4-5): kernels::contactForces on the footprint
// of a rolling, slipping wheel (r 0.15 m, b 0.1 m) pressed 0.02 m into flat DLR-A soil, at
// grid spacings giving ~10k and ~100k footprint nodes; and the engine's contact stage
// (patches + b* + centrality + forces) on the same footprint.
#include <vector>

#include "bench/bench_common.hpp"
#include "kernels/centrality.hpp"
#include "kernels/contact_forces.hpp"
#include "kernels/patches.hpp"

namespace scm::bench {
namespace {

struct WheelContact {
  Model model;
  World world;
  kernels::ContactSoil soil;
  kernels::BodyMotion motion;

  // kNodes: 10 -> d = 1.25 mm (~9.6k footprint nodes), 100 -> d = 0.4 mm (~94k).
  explicit WheelContact(std::int64_t kNodes) {
    const double d = kNodes >= 100 ? 0.0004 : 0.00125;
    model = flatModel(d, 0.2, kernels::FootprintMethod::Rays);
    addBody(model, world, BodyModel("wheel", wheelMesh(0.005), 0.5, 0.005));
    world.bodies[0].setPose(wheelPose(0.02));
    // Rolling along +x at 0.1 m/s with 20 % slip: friction and bulldozing are both active.
    Twist tw;
    tw.linear = Eigen::Vector3d(0.1, 0.0, 0.0);
    tw.angular = Eigen::Vector3d(0.0, 0.1 / (0.8 * 0.15), 0.0);
    world.bodies[0].setTwist(tw);
    scm::detectFootprint(model, world, 0);
    scm::contactForces(model, world, 0);  // patches, centrality and buffers
    soil = contactSoil(model.soil, model.bodies[0].mu(), model.bodies[0].vEps());
    motion.reference = world.bodies[0].pose().position;
    motion.velocity = tw.linear;
    motion.omega = tw.angular;
  }
  BodyScratch& s() { return world.scratch[0]; }
};

// kernels::contactForces alone. Args: footprint size [k nodes], threads.
void BM_ContactForces(benchmark::State& state) {
  const auto threads = threadLimit(state.range(1));
  WheelContact c(state.range(0));
  BodyScratch& s = c.s();
  kernels::ContactResult r;
  const OtherLoad other;
  for (auto _ : state) {
    r = kernels::contactForces(s.field, s.patches, s.gamma, c.soil, c.model.options.contact, c.motion, s.pressure,
                               s.force);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  other.report(state);
  const double nodes = double(s.patches.nodeCount());
  state.counters["nodes/s"] = rate(state, nodes);
  state.counters["fp_nodes"] = nodes;
  state.counters["patches"] = double(s.patches.patches.size());
  state.counters["Fz_N"] = r.total.force.z();
  state.counters["Fx_N"] = r.total.force.x();
}

// The engine's contact stage, scm::contactForces (labelPatches, b*, centralityMoments per
// patch, kernels::contactForces, the non-finite check). Args: footprint size [k nodes], threads.
void BM_ContactStage(benchmark::State& state) {
  const auto threads = threadLimit(state.range(1));
  WheelContact c(state.range(0));
  const OtherLoad other;
  for (auto _ : state) {
    scm::contactForces(c.model, c.world, 0);
    benchmark::ClobberMemory();
  }
  other.report(state);
  const double nodes = double(c.s().patches.nodeCount());
  state.counters["nodes/s"] = rate(state, nodes);
  state.counters["fp_nodes"] = nodes;
  state.counters["win_nodes"] = double(c.s().field.win.size());
  state.counters["Fz_N"] = c.world.contacts[0].contact.total.force.z();
}

BENCHMARK(BM_ContactForces)
    ->ArgNames({"knodes", "threads"})
    ->ArgsProduct({{10, 100}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ContactStage)
    ->ArgNames({"knodes", "threads"})
    ->ArgsProduct({{10, 100}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scm::bench
