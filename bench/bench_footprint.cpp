// Footprint detection (docs/model.md §3): scm::detectFootprint per method, the node-ray pass
// alone, and raw Embree ray throughput (RayCaster::castUp packets and castUp1 singles).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <vector>

#include "bench/bench_common.hpp"
#include "kernels/footprint.hpp"
#include "kernels/ray_caster.hpp"

namespace scm::bench {
namespace {

enum Shape : std::int64_t { kProbe = 0, kWheel = 1 };
constexpr double kPress = 0.02;  // [m] into flat soil

struct Scene {
  Model model;
  World world;
};

// A flat soil with the probe or the wheel pressed kPress into it (nothing lowered yet).
std::unique_ptr<Scene> pressedScene(std::int64_t shape, double d, kernels::FootprintMethod method) {
  auto s = std::make_unique<Scene>();
  s->model = flatModel(d, 0.2, method);
  const bool probe = shape == kProbe;
  addBody(s->model, s->world, BodyModel(probe ? "probe" : "wheel", probe ? probeMesh(d) : wheelMesh(d), 0.5, 0.005));
  s->world.bodies[0].setPose(probe ? probePose(kPress) : wheelPose(kPress));
  return s;
}

// Args: shape, d [um], method, threads.
void BM_Footprint(benchmark::State& state) {
  const auto threads = threadLimit(state.range(3));
  const double d = metres(state.range(1));
  const auto method = kernels::FootprintMethod(state.range(2));
  auto s = pressedScene(state.range(0), d, method);
  scm::detectFootprint(s->model, s->world, 0);  // sizes the scratch buffers
  const OtherLoad other;
  for (auto _ : state) {
    scm::detectFootprint(s->model, s->world, 0);
    benchmark::ClobberMemory();
  }
  other.report(state);
  const kernels::FootprintField& f = s->world.scratch[0].field;
  const double nodes = double(f.win.size());
  state.counters["nodes/s"] = rate(state, nodes);
  // Exactly one ray per window node; only the rays method casts no other ray.
  if (method == kernels::FootprintMethod::Rays) state.counters["rays/s"] = rate(state, nodes);
  state.counters["win_nodes"] = nodes;
  state.counters["fp_nodes"] = double(footprintNodes(f));
  state.counters["tris"] = double(s->model.bodies[0].mesh().triangles.size());
  state.SetLabel(std::string(state.range(0) == kProbe ? "probe0.30" : "wheel") + "/" + methodLabel(method));
}

// The node-ray pass alone (kernels::castNodeRays): one ray per window node. Args: shape, d [um], threads.
void BM_NodeRays(benchmark::State& state) {
  const auto threads = threadLimit(state.range(2));
  const double d = metres(state.range(1));
  auto s = pressedScene(state.range(0), d, kernels::FootprintMethod::Rays);
  scm::detectFootprint(s->model, s->world, 0);  // window, heights
  const BodyModel& body = s->model.bodies[0];
  const kernels::RayFrame frame = s->world.bodies[0].rayFrame();
  kernels::FootprintField& f = s->world.scratch[0].field;
  const OtherLoad other;
  for (auto _ : state) {
    kernels::castNodeRays(body.caster(), frame, f);
    benchmark::ClobberMemory();
  }
  other.report(state);
  state.counters["rays/s"] = rate(state, double(f.win.size()));
  state.counters["rays"] = double(f.win.size());
  state.counters["tris"] = double(body.mesh().triangles.size());
  state.SetLabel(state.range(0) == kProbe ? "probe0.30" : "wheel");
}

// Raw RayCaster throughput: vertical rays from every node of a grid spacing g over the wheel's
// 0.30 x 0.10 m projection (TOOLCHAIN.md's set-up), rows split over TBB as castNodeRays does.
// The wheel has ~2k (500 segments, 1 width segment) or ~20k (720, 13) triangles.
struct RayGrid {
  BodyModel wheel;
  kernels::RayRotation upright;  // the wheel unturned
  int nx, ny;
  double g;
  float oz, tfar;
  std::vector<float> t;
  std::vector<std::int32_t> prim;

  RayGrid(std::int64_t kTris, double spacing)
      : wheel("wheel", kTris >= 20 ? makeWheel(0.15, 0.1, 720, 13) : makeWheel(0.15, 0.1, 500, 1), 0.5, 0.005),
        nx(int(std::lround(0.30 / spacing)) + 1),
        ny(int(std::lround(0.10 / spacing)) + 1),
        g(spacing),
        oz(-0.16f),
        tfar(0.32f),
        t(std::size_t(nx) * std::size_t(ny)),
        prim(t.size()) {}
  float x(int i) const { return float(-0.15 + 0.0001 + i * g); }  // slightly off the mesh's symmetry lines
  float y(int j) const { return float(-0.05 + 0.0001 + j * g); }
  std::size_t rays() const { return t.size(); }
  double hitFraction() const {
    return double(std::count_if(prim.begin(), prim.end(), [](std::int32_t p) { return p >= 0; })) / double(rays());
  }
};

// Args: triangles [k] (2 or 20), grid spacing [um], threads.
void BM_RayPackets(benchmark::State& state) {
  const auto threads = threadLimit(state.range(2));
  RayGrid rg(state.range(0), metres(state.range(1)));
  const kernels::RayCaster& rc = rg.wheel.caster();
  const OtherLoad other;
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<int>(0, rg.ny), [&](const tbb::blocked_range<int>& rows) {
      alignas(64) float ox[kernels::RayCaster::kPacket], oy[kernels::RayCaster::kPacket];
      for (int j = rows.begin(); j != rows.end(); ++j)
        for (int i0 = 0; i0 < rg.nx; i0 += kernels::RayCaster::kPacket) {
          const int count = std::min(kernels::RayCaster::kPacket, rg.nx - i0);
          for (int k = 0; k < count; ++k) {
            ox[k] = rg.x(i0 + k);
            oy[k] = rg.y(j);
          }
          const std::size_t at = std::size_t(j) * std::size_t(rg.nx) + std::size_t(i0);
          rc.castUp(rg.upright, count, ox, oy, rg.oz, rg.tfar, rg.t.data() + at, rg.prim.data() + at);
        }
    });
    benchmark::ClobberMemory();
  }
  other.report(state);
  state.counters["rays/s"] = rate(state, double(rg.rays()));
  state.counters["rays"] = double(rg.rays());
  state.counters["hit_frac"] = rg.hitFraction();
  state.counters["tris"] = double(rg.wheel.mesh().triangles.size());
}

// Same rays, one rtcIntersect1 each. Args: triangles [k], grid spacing [um], threads.
void BM_RaySingle(benchmark::State& state) {
  const auto threads = threadLimit(state.range(2));
  RayGrid rg(state.range(0), metres(state.range(1)));
  const kernels::RayCaster& rc = rg.wheel.caster();
  const OtherLoad other;
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<int>(0, rg.ny), [&](const tbb::blocked_range<int>& rows) {
      for (int j = rows.begin(); j != rows.end(); ++j)
        for (int i = 0; i < rg.nx; ++i) {
          const std::size_t at = std::size_t(j) * std::size_t(rg.nx) + std::size_t(i);
          rg.t[at] = rc.castUp1(rg.upright, rg.x(i), rg.y(j), rg.oz, rg.tfar, &rg.prim[at]);
        }
    });
    benchmark::ClobberMemory();
  }
  other.report(state);
  state.counters["rays/s"] = rate(state, double(rg.rays()));
  state.counters["rays"] = double(rg.rays());
  state.counters["hit_frac"] = rg.hitFraction();
  state.counters["tris"] = double(rg.wheel.mesh().triangles.size());
}

void footprintArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"shape", "d_um", "method", "threads"});
  for (std::int64_t method : {0, 1, 2})
    for (std::int64_t threads : {1, 2}) {
      for (std::int64_t d : {5000, 10000}) b->Args({kProbe, d, method, threads});
      for (std::int64_t d : {2500, 5000, 10000}) b->Args({kWheel, d, method, threads});
    }
}

void nodeRayArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"shape", "d_um", "threads"});
  for (std::int64_t threads : {1, 2}) {
    for (std::int64_t d : {5000, 10000}) b->Args({kProbe, d, threads});
    for (std::int64_t d : {2500, 5000, 10000}) b->Args({kWheel, d, threads});
  }
}

void rayArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"ktris", "grid_um", "threads"});
  for (std::int64_t tris : {2, 20})
    for (std::int64_t grid : {1000, 5000})
      for (std::int64_t threads : {1, 2}) b->Args({tris, grid, threads});
}

BENCHMARK(BM_Footprint)->Apply(footprintArgs)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NodeRays)->Apply(nodeRayArgs)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RayPackets)->Apply(rayArgs)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RaySingle)->Apply(rayArgs)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scm::bench
