// The touched-soil tree (docs/equations.md §1, engine/height_field.*): bytes per touched node for
// candidate OpenVDB layouts of the 2-D node grid on realistic touched sets, and the speed
// of the two calls the step makes on it: readWindow (every body's window, every step, and
// erosion's regions) and setOffset (every node a step changes).
//
// Layouts (benchmark argument `layout`):
//   0  legacy: standard tree 5-4-3, node (i, j) -> voxel (j >> 3, i, j & 7); a leaf holds an
//      8 (i) x 64 (j) strip and the internal nodes use 1/16 of their z range (the layout
//      before issue 8).
//   1  tree 5-4-3, 16 x 32-node leaves, internal nodes in one voxel plane (2 of 3 axes).
//   2  tree 5-4-3, 16 x 32-node leaves, every level's table filled by the 2-D grid.
//   3  tree 5-4-2, 8 x 8-node leaves, all levels filled.
//   4  tree 4-3-2, 8 x 8-node leaves, all levels filled.
//   5  tree 3-3-2, 8 x 8-node leaves, all levels filled.
//   6  tree 3-2-2, 8 x 8-node leaves, all levels filled (what HeightField uses).
//   7  tree 3-3-2-2 (five levels), 8 x 8-node leaves, all levels filled.
//   8  scm::HeightField itself (whatever layout the engine has).
// "All levels filled": at every level the 3 L bits of a node's child index (L its log2
// dimension) are a bits of i and 3 L - a bits of j, child index = (j bits << a) | i bits, so
// every node's table is a dense 2-D array of its children and a leaf's buffer is a
// row-major 2-D patch with i contiguous.
// The candidates' access functions are kept out of line, as HeightField's are (another
// translation unit), so that callgrind counts them per call alike.
#include <benchmark/benchmark.h>
#include <openvdb/openvdb.h>
#include <openvdb/tree/ValueAccessor.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <mutex>
#include <numbers>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "bench_common.hpp"
#include "engine/height_field.hpp"

namespace scm::bench {
namespace {

using Node = std::pair<std::int64_t, std::int64_t>;

// ---------------------------------------------------------------- layouts

// Legacy mapping (layout 0).
struct LegacyMap {
  static constexpr std::int64_t kLeafI = 8, kLeafJ = 64;
  static openvdb::Coord voxel(std::int64_t i, std::int64_t j) {
    return openvdb::Coord(openvdb::Int32(j >> 3), openvdb::Int32(i), openvdb::Int32(j & 7));
  }
  static unsigned leafOffset(unsigned il, unsigned jl) { return ((jl >> 3) << 6) | (il << 3) | (jl & 7); }
};

// Per level, leaf first: log2 dimension L, bits of i (a) and of j (b) in the child index;
// a + b = 3 L fills the level's table, a + b = 2 L leaves it in one voxel plane.
template <int N>
struct Levels {
  int L[N], a[N], b[N];
};

template <int N, Levels<N> V>
struct PlaneMap {
  static constexpr std::int64_t kLeafI = std::int64_t(1) << V.a[0], kLeafJ = std::int64_t(1) << V.b[0];
  static openvdb::Coord voxel(std::int64_t i, std::int64_t j) {
    std::uint32_t x = 0, y = 0, z = 0;
    int s = 0, si = 0, sj = 0;
    for (int k = 0; k < N; ++k) {
      const int L = V.L[k], a = V.a[k], b = V.b[k];
      const std::uint32_t mask = (1u << L) - 1;
      const std::uint32_t local = (std::uint32_t((j >> sj) & ((std::int64_t(1) << b) - 1)) << a) |
                                  std::uint32_t((i >> si) & ((std::int64_t(1) << a) - 1));
      z |= (local & mask) << s;
      y |= ((local >> L) & mask) << s;
      x |= ((local >> (2 * L)) & mask) << s;
      s += L;
      si += a;
      sj += b;
    }
    x |= std::uint32_t(i >> si) << s;  // above the top internal node: the root's map
    y |= std::uint32_t(j >> sj) << s;
    return openvdb::Coord(openvdb::Int32(x), openvdb::Int32(y), openvdb::Int32(z));
  }
  static unsigned leafOffset(unsigned il, unsigned jl) { return (jl << V.a[0]) | il; }
};

template <class TreeT, class Map>
class Field {
 public:
  using GridT = openvdb::Grid<TreeT>;
  using LeafT = typename TreeT::LeafNodeType;

  Field() : grid_(GridT::create(0)), acc_(grid_->tree()) {}
  [[gnu::noinline]] void set(std::int64_t i, std::int64_t j, std::int32_t v) { acc_.setValueOn(Map::voxel(i, j), v); }
  [[gnu::noinline]] void setUncached(std::int64_t i, std::int64_t j, std::int32_t v) {
    grid_->tree().setValueOn(Map::voxel(i, j), v);
  }
  // The leaf written last kept: no voxel() and no tree descent while writes stay in it.
  [[gnu::noinline]] void setInLeaf(std::int64_t i, std::int64_t j, std::int32_t v) {
    const std::int64_t oi = i & ~(Map::kLeafI - 1), oj = j & ~(Map::kLeafJ - 1);
    if (!leaf_ || oi != leafI_ || oj != leafJ_) {
      leaf_ = acc_.touchLeaf(Map::voxel(oi, oj));
      leafI_ = oi;
      leafJ_ = oj;
    }
    leaf_->setValueOn(Map::leafOffset(unsigned(i - oi), unsigned(j - oj)), v);
  }
  std::uint64_t bytes() const { return grid_->memUsage(); }
  std::uint64_t nodes() const { return grid_->activeVoxelCount(); }

  // The legacy readWindow: one accessor lookup per node, j innermost.
  [[gnu::noinline]] void readVoxels(std::int64_t i0, std::int64_t j0, int nx, int ny, std::int64_t* out) const {
    auto a = grid_->getConstAccessor();
    for (int li = 0; li < nx; ++li)
      for (int lj = 0; lj < ny; ++lj)
        out[std::size_t(lj) * std::size_t(nx) + std::size_t(li)] = a.getValue(Map::voxel(i0 + li, j0 + lj));
  }
  // One leaf lookup per leaf the window overlaps, then the leaf's buffer directly.
  [[gnu::noinline]] void readLeaves(std::int64_t i0, std::int64_t j0, int nx, int ny, std::int64_t* out) const {
    openvdb::tree::ValueAccessor<const TreeT, false> a(grid_->constTree());
    const std::int64_t I = Map::kLeafI, J = Map::kLeafJ;
    for (std::int64_t bj = j0 & ~(J - 1); bj < j0 + ny; bj += J) {
      const std::int64_t ja = std::max(bj, j0), jb = std::min(bj + J, j0 + ny);
      for (std::int64_t bi = i0 & ~(I - 1); bi < i0 + nx; bi += I) {
        const std::int64_t ia = std::max(bi, i0), ib = std::min(bi + I, i0 + nx);
        const LeafT* leaf = a.probeConstLeaf(Map::voxel(bi, bj));
        const std::int32_t* data = leaf ? leaf->buffer().data() : nullptr;
        const std::int32_t tile = leaf ? 0 : a.getValue(Map::voxel(bi, bj));
        for (std::int64_t j = ja; j < jb; ++j) {
          std::int64_t* row = out + (j - j0) * nx - i0;
          for (std::int64_t i = ia; i < ib; ++i)
            row[i] = data ? data[Map::leafOffset(unsigned(i - bi), unsigned(j - bj))] : tile;
        }
      }
    }
  }

 private:
  typename GridT::Ptr grid_;
  openvdb::tree::ValueAccessor<TreeT> acc_;
  LeafT* leaf_ = nullptr;
  std::int64_t leafI_ = 0, leafJ_ = 0;
};

using Legacy = Field<openvdb::Int32Tree, LegacyMap>;
using Plane543Flat = Field<openvdb::tree::Tree4<std::int32_t, 5, 4, 3>::Type,
                           PlaneMap<3, Levels<3>{{3, 4, 5}, {4, 4, 5}, {5, 4, 5}}>>;
using Plane543 = Field<openvdb::tree::Tree4<std::int32_t, 5, 4, 3>::Type,
                       PlaneMap<3, Levels<3>{{3, 4, 5}, {4, 6, 8}, {5, 6, 7}}>>;
using Plane542 = Field<openvdb::tree::Tree4<std::int32_t, 5, 4, 2>::Type,
                       PlaneMap<3, Levels<3>{{2, 4, 5}, {3, 6, 8}, {3, 6, 7}}>>;
using Plane432 = Field<openvdb::tree::Tree4<std::int32_t, 4, 3, 2>::Type,
                       PlaneMap<3, Levels<3>{{2, 3, 4}, {3, 4, 6}, {3, 5, 6}}>>;
using Plane332 = Field<openvdb::tree::Tree4<std::int32_t, 3, 3, 2>::Type,
                       PlaneMap<3, Levels<3>{{2, 3, 3}, {3, 4, 5}, {3, 5, 4}}>>;
using Plane322 = Field<openvdb::tree::Tree4<std::int32_t, 3, 2, 2>::Type,
                       PlaneMap<3, Levels<3>{{2, 2, 3}, {3, 3, 5}, {3, 3, 4}}>>;
using Plane3322 = Field<openvdb::tree::Tree5<std::int32_t, 3, 3, 2, 2>::Type,
                       PlaneMap<4, Levels<4>{{2, 2, 3, 3}, {3, 3, 4, 5}, {3, 3, 5, 4}}>>;

constexpr int kEngine = 8;

void initialiseVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

// Calls f(Field&) for the layout index, or f(HeightField&) for kEngine.
template <class F>
void withLayout(int layout, F&& f) {
  initialiseVdb();
  switch (layout) {
    case 0: { Legacy x; f(x); } break;
    case 1: { Plane543Flat x; f(x); } break;
    case 2: { Plane543 x; f(x); } break;
    case 3: { Plane542 x; f(x); } break;
    case 4: { Plane432 x; f(x); } break;
    case 5: { Plane332 x; f(x); } break;
    case 6: { Plane322 x; f(x); } break;
    case 7: { Plane3322 x; f(x); } break;
    default: { HeightField x; f(x); } break;
  }
}

// A common face for the candidate fields and HeightField.
template <class T>
void put(T& f, std::int64_t i, std::int64_t j, std::int32_t v) {
  if constexpr (std::is_same_v<T, HeightField>) f.setOffset(i, j, v);
  else f.set(i, j, v);
}
template <class T>
double bytesPerNode(const T& f) {
  if constexpr (std::is_same_v<T, HeightField>) return double(f.memoryBytes()) / double(f.touchedNodes());
  else return double(f.bytes()) / double(f.nodes());
}

// ---------------------------------------------------------------- touched sets

// Rut strips start near node (200, 470): the rover scene's left lane at 1 cm.
constexpr std::int64_t kI0 = 200, kJ0 = 470, kLength = 4000;

// A band of width w nodes (perpendicular) and length kLength along direction theta [rad].
std::vector<Node> band(double theta, double w, std::int64_t di = 0, std::int64_t dj = 0) {
  std::vector<Node> out;
  const double c = std::cos(theta), s = std::sin(theta);
  const double len = double(kLength);
  const std::int64_t lo_i = std::int64_t(std::floor(std::min(0.0, len * c) - w)),
                     hi_i = std::int64_t(std::ceil(std::max(0.0, len * c) + w));
  const std::int64_t lo_j = std::int64_t(std::floor(std::min(0.0, len * s) - w)),
                     hi_j = std::int64_t(std::ceil(std::max(0.0, len * s) + w));
  for (std::int64_t j = lo_j; j <= hi_j; ++j)
    for (std::int64_t i = lo_i; i <= hi_i; ++i) {
      const double along = double(i) * c + double(j) * s, across = -double(i) * s + double(j) * c;
      if (along >= 0.0 && along < len && across >= -0.5 * w && across < 0.5 * w)
        out.emplace_back(kI0 + di + i, kJ0 + dj + j);
    }
  return out;
}

std::vector<Node> disc(int r) {
  std::vector<Node> out;
  for (int j = -r; j <= r; ++j)
    for (int i = -r; i <= r; ++i)
      if (i * i + j * j <= r * r) out.emplace_back(kI0 + i, kJ0 + j);
  return out;
}

struct TouchedSet {
  std::string label;
  std::function<std::vector<Node>(std::int64_t, std::int64_t)> make;  // shifted by (di, dj)
};

const std::vector<TouchedSet>& touchedSets() {
  static const std::vector<TouchedSet> sets = [] {
    std::vector<TouchedSet> v;
    for (double w : {12.0, 24.0, 40.0}) {
      const std::string wide = " " + std::to_string(int(w)) + " wide";
      v.push_back({"x" + wide, [w](std::int64_t di, std::int64_t dj) { return band(0.0, w, di, dj); }});
      v.push_back({"y" + wide, [w](std::int64_t di, std::int64_t dj) { return band(0.5 * std::numbers::pi, w, di, dj); }});
      v.push_back({"diagonal" + wide, [w](std::int64_t di, std::int64_t dj) { return band(0.25 * std::numbers::pi, w, di, dj); }});
    }
    // A rover's left and right wheel ruts: two 24-node lanes along x, centres 60 nodes apart.
    v.push_back({"two lanes 24 wide, 60 apart", [](std::int64_t di, std::int64_t dj) {
                   auto a = band(0.0, 24.0, di, dj), b = band(0.0, 24.0, di, dj + 60);
                   a.insert(a.end(), b.begin(), b.end());
                   return a;
                 }});
    v.push_back({"disc r 15", [](std::int64_t di, std::int64_t dj) {
                   auto d = disc(15);
                   for (auto& n : d) n = {n.first + di, n.second + dj};
                   return d;
                 }});
    v.push_back({"disc r 30", [](std::int64_t di, std::int64_t dj) {
                   auto d = disc(30);
                   for (auto& n : d) n = {n.first + di, n.second + dj};
                   return d;
                 }});
    return v;
  }();
  return sets;
}

// ---------------------------------------------------------------- benchmarks

// Bytes per touched node of layout `layout` for touched set `set` (index into touchedSets():
// 0-2 strips 12 nodes wide along x, y and the diagonal, 3-5 24 wide, 6-8 40 wide, all 4000
// long; 9 two 24-node lanes 60 apart; 10-11 discs of radius 15 and 30 nodes), as the mean and the largest over 8 placements of the set relative to the
// leaf grid. The timed loop writes the set into a fresh field (setOffset on new nodes).
void BM_TerrainMemory(benchmark::State& state) {
  const int layout = int(state.range(0));
  const TouchedSet& set = touchedSets()[std::size_t(state.range(1))];
  const std::vector<Node> nodes = set.make(0, 0);
  OtherLoad load;
  withLayout(layout, [&](auto& proto) {
    using FieldT = std::remove_reference_t<decltype(proto)>;
    for (auto _ : state) {
      FieldT f;
      for (const auto& [i, j] : nodes) put(f, i, j, -1);
      benchmark::DoNotOptimize(&f);
    }
  });
  load.report(state);
  double sum = 0.0, worst = 0.0;
  for (int k = 0; k < 8; ++k) {
    const std::vector<Node> shifted = set.make(3 * k, 5 * k);
    withLayout(layout, [&](auto& f) {
      for (const auto& [i, j] : shifted) put(f, i, j, -1);
      const double b = bytesPerNode(f);
      sum += b;
      worst = std::max(worst, b);
    });
  }
  state.SetLabel(set.label);
  state.counters["touched"] = double(nodes.size());
  state.counters["bytes_per_node"] = sum / 8.0;
  state.counters["bytes_per_node_max"] = worst;
  state.counters["nodes/s"] = rate(state, double(nodes.size()));
}

// A field holding the two 24-node lanes (set 9) with rough offsets, and window corners
// along the lanes where a wheel's window lies (over a lane and its edges).
struct LaneWindows {
  std::vector<Node> nodes;
  std::vector<std::int32_t> values;
  std::vector<Node> corners;
  LaneWindows(int nx, int ny) {
    nodes = touchedSets()[9].make(0, 0);
    std::mt19937 rng(8);
    std::uniform_int_distribution<std::int32_t> u(-2000000, 100000);
    for (std::size_t k = 0; k < nodes.size(); ++k) values.push_back(u(rng));
    std::uniform_int_distribution<std::int64_t> along(kI0, kI0 + kLength - nx), across(-ny / 2, ny / 2);
    for (int k = 0; k < 256; ++k)
      corners.emplace_back(along(rng), kJ0 + (k % 2) * 60 + 12 - ny / 2 + across(rng) / 2);
  }
};

// readWindow of an nx x ny window (30 x 14, 60 x 25: a wheel's window at 1 cm and 5 mm;
// 128 x 128: an erosion region). `method` 0: per-node accessor lookups (legacy readWindow),
// 1: leaf by leaf; the engine (layout 8) has its own. nodes/s = window nodes per second.
void BM_TerrainReadWindow(benchmark::State& state) {
  const int layout = int(state.range(0)), method = int(state.range(1));
  const int nx = int(state.range(2)), ny = int(state.range(3));
  const LaneWindows lw(nx, ny);
  std::vector<std::int64_t> out(std::size_t(nx) * std::size_t(ny));
  OtherLoad load;
  std::int64_t check = 0;
  withLayout(layout, [&](auto& f) {
    using FieldT = std::remove_reference_t<decltype(f)>;
    for (std::size_t k = 0; k < lw.nodes.size(); ++k) put(f, lw.nodes[k].first, lw.nodes[k].second, lw.values[k]);
    std::size_t c = 0;
    for (auto _ : state) {
      const auto [i0, j0] = lw.corners[c++ & 255];
      if constexpr (std::is_same_v<FieldT, HeightField>) f.readWindow(i0, j0, nx, ny, out.data());
      else if (method == 0) f.readVoxels(i0, j0, nx, ny, out.data());
      else f.readLeaves(i0, j0, nx, ny, out.data());
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
    }
    for (const auto& [i0, j0] : lw.corners) {  // the same sum from every layout and method
      if constexpr (std::is_same_v<FieldT, HeightField>) f.readWindow(i0, j0, nx, ny, out.data());
      else if (method == 0) f.readVoxels(i0, j0, nx, ny, out.data());
      else f.readLeaves(i0, j0, nx, ny, out.data());
      for (auto v : out) check += v;
    }
  });
  load.report(state);
  state.counters["win_nodes"] = double(nx) * double(ny);
  state.counters["check_sum"] = double(check);
  state.counters["nodes/s"] = rate(state, double(nx) * double(ny));
}

// One window's writes, out of line so that callgrind can count them alone
// (--toggle-collect='*writeWindow*').
template <class FieldT>
[[gnu::noinline]] void writeWindow(FieldT& f, int method, std::int64_t i0, std::int64_t j0, int nx, int ny,
                                   std::int32_t v) {
  for (int lj = 0; lj < ny; ++lj)
    for (int li = 0; li < nx; ++li) {
      if constexpr (std::is_same_v<FieldT, HeightField>) f.setOffset(i0 + li, j0 + lj, v);
      else if (method == 0) f.setUncached(i0 + li, j0 + lj, v);
      else if (method == 1) f.set(i0 + li, j0 + lj, v);
      else f.setInLeaf(i0 + li, j0 + lj, v);
    }
}

// setOffset over a 30 x 14 window of nodes that already hold values (what displacement and
// erosion write back), at windows along the lanes. `method` 0: tree.setValueOn per node
// (legacy setOffset), 1: through one kept accessor, 2: into the leaf written last while the
// node is in it (else through the accessor); layout 8 is the engine's.
void BM_TerrainSetOffset(benchmark::State& state) {
  const int layout = int(state.range(0)), method = int(state.range(1));
  const int nx = 30, ny = 14;
  const LaneWindows lw(nx, ny);
  OtherLoad load;
  withLayout(layout, [&](auto& f) {
    for (std::size_t k = 0; k < lw.nodes.size(); ++k) put(f, lw.nodes[k].first, lw.nodes[k].second, lw.values[k]);
    std::size_t c = 0;
    std::int32_t v = 0;
    for (auto _ : state) {
      const auto [i0, j0] = lw.corners[c++ & 255];
      writeWindow(f, method, i0, j0, nx, ny, ++v);
    }
  });
  load.report(state);
  state.counters["nodes/s"] = rate(state, double(nx) * double(ny));
}

void memoryArgs(benchmark::internal::Benchmark* b) {
  for (int layout = 0; layout <= kEngine; ++layout)
    for (int set = 0; set < 12; ++set) b->Args({layout, set});
}
void windowArgs(benchmark::internal::Benchmark* b) {
  for (auto [nx, ny] : {std::pair{30, 14}, std::pair{60, 25}, std::pair{128, 128}}) {
    for (int layout : {0, 2, 4, 6})
      for (int method : {0, 1}) b->Args({layout, method, nx, ny});
    b->Args({kEngine, 1, nx, ny});
  }
}
void setArgs(benchmark::internal::Benchmark* b) {
  for (int layout = 0; layout < kEngine; ++layout)
    for (int method : {0, 1, 2}) b->Args({layout, method});
  b->Args({kEngine, 2});
}

BENCHMARK(BM_TerrainMemory)->Apply(memoryArgs)->ArgNames({"layout", "set"})->Iterations(3)->UseRealTime();
BENCHMARK(BM_TerrainReadWindow)->Apply(windowArgs)->ArgNames({"layout", "method", "nx", "ny"})->UseRealTime();
BENCHMARK(BM_TerrainSetOffset)->Apply(setArgs)->ArgNames({"layout", "method"})->UseRealTime();

}  // namespace
}  // namespace scm::bench
