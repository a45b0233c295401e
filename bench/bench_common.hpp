#pragma once
// Shared set-up for the scm benchmarks: soil, flat terrain, the bevameter probe and the
// wheel of the brief, a TBB thread limit per benchmark, and counter helpers.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>

#include "engine/body_state.hpp"
#include "engine/mesh_generators.hpp"
#include "engine/model.hpp"
#include "engine/step.hpp"
#include "engine/world.hpp"
#include "io/soil_json.hpp"

namespace scm::bench {

// Every benchmark takes its TBB thread count as an argument and limits TBB with this for
// its whole run (set-up included).
inline tbb::global_control threadLimit(std::int64_t threads) {
  return tbb::global_control(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
}

// The shipped soil files (datasets/soils/), never their values typed again here.
inline Soil shippedSoil(const std::string& file) {
  const std::filesystem::path soils = std::filesystem::path(__FILE__).parent_path().parent_path() / "datasets" / "soils";
  return io::readSoilFile((soils / file).string()).soil;
}
inline Soil dlrA() { return shippedSoil("dlr-a.json"); }       // DLR soil simulant A
inline Soil drySand() { return shippedSoil("dry-sand.json"); }  // dry sand (Wong), K 0.025 m
inline Soil dlrD() { return shippedSoil("dlr-d.json"); }        // DLR soil simulant D, K the default 0.01 m

// Grid spacing arguments are given in micrometres so that they stay integers.
inline double metres(std::int64_t micrometres) { return double(micrometres) * 1e-6; }

// Flat terrain (h0 = 0) of spacing d, node (half, half) at the origin, reaching `reach`
// metres from it in x and y (plus 8 nodes).
inline Model flatModel(double d, double reach, kernels::FootprintMethod method) {
  Model m;
  m.soil = dlrA();
  m.options.footprint = method;
  // As in the bevameter scene: displacement only (deposition and erosion are switched off
  // there and cost nothing; bench_erosion measures them).
  m.options.deformation.deposition = false;
  m.options.deformation.erosion = false;
  const std::int64_t half = std::int64_t(std::ceil(reach / d)) + 8;
  m.grid.spacing = d;
  m.grid.nx = m.grid.ny = 2 * half + 1;
  m.grid.x0 = m.grid.y0 = -double(half) * d;
  return m;
}

// The bodies of the brief.
inline TriangleMesh probeMesh(double d) { return makeProbe(0.30, 0.05, 256, 0.5 * d); }
inline TriangleMesh wheelMesh(double d) { return makeWheel(0.15, 0.1, 720, int(std::ceil(0.1 / d - 1e-9))); }

// Probe centre off the grid nodes, as in the bevameter runs (bevameter.hpp).
constexpr double kOffsetX = 0.0013, kOffsetY = 0.0007;

// Probe: bottom face at z = -sinkage. Wheel (axis along y, radius 0.15 m): lowest point at -sinkage.
inline Pose probePose(double sinkage) {
  Pose p;
  p.position = Eigen::Vector3d(kOffsetX, kOffsetY, -sinkage);
  return p;
}
inline Pose wheelPose(double sinkage) {
  Pose p;
  p.position = Eigen::Vector3d(kOffsetX, kOffsetY, 0.15 - sinkage);
  return p;
}

inline const char* methodLabel(kernels::FootprintMethod m) {
  switch (m) {
    case kernels::FootprintMethod::Columns: return "columns";
    case kernels::FootprintMethod::Rays: return "rays";
    case kernels::FootprintMethod::Subcell: return "subcell";
  }
  return "?";
}

// A rate counter: `perIteration` items each iteration, reported per second of real time.
inline benchmark::Counter rate(benchmark::State& state, double perIteration) {
  return benchmark::Counter(perIteration * double(state.iterations()), benchmark::Counter::kIsRate);
}

// Window nodes whose dual cell the footprint covers (area > 0).
inline std::size_t footprintNodes(const kernels::FootprintField& f) {
  std::size_t n = 0;
  for (double a : f.area) n += a > 0.0;
  return n;
}

// CPU used by other processes while a benchmark ran, in cores (Linux /proc; the counter is
// left out elsewhere). This machine is shared: a run with other_cpu above ~0.1 was competing
// for the two cores, and its 2-thread figures in particular are not to be trusted.
class OtherLoad {
 public:
  OtherLoad() { ok_ = sample(busy0_, total0_, own0_); }
  void report(benchmark::State& state) const {
    std::uint64_t busy1, total1, own1;
    if (!ok_ || !sample(busy1, total1, own1) || total1 <= total0_) return;
    const double cpus = double(std::max(1u, std::thread::hardware_concurrency()));
    const double elapsed = double(total1 - total0_) / cpus;  // ticks per CPU
    const double other = (double(busy1 - busy0_) - double(own1 - own0_)) / elapsed;
    state.counters["other_cpu"] = std::max(0.0, other);
  }

 private:
  static bool sample(std::uint64_t& busy, std::uint64_t& total, std::uint64_t& own) {
    std::ifstream st("/proc/stat");
    std::string cpu;
    std::uint64_t v[8] = {};  // user nice system idle iowait irq softirq steal
    if (!(st >> cpu) || cpu != "cpu") return false;
    for (auto& x : v)
      if (!(st >> x)) return false;
    busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];
    total = busy + v[3] + v[4];
    std::ifstream self("/proc/self/stat");
    std::string line;
    if (!std::getline(self, line)) return false;
    const auto paren = line.rfind(')');  // the command name may hold spaces
    if (paren == std::string::npos) return false;
    std::istringstream rest(line.substr(paren + 2));
    std::string field;
    std::uint64_t utime = 0, stime = 0;
    for (int k = 3; k <= 15; ++k) {  // fields 3.. after "pid (comm)"; utime is 14, stime 15
      if (!(rest >> field)) return false;
      if (k == 14) utime = std::stoull(field);
      if (k == 15) stime = std::stoull(field);
    }
    own = utime + stime;
    return true;
  }
  bool ok_ = false;
  std::uint64_t busy0_ = 0, total0_ = 0, own0_ = 0;
};

}  // namespace scm::bench
