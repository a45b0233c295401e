// The sparse soil grid (docs/equations.md §1): fixed-point offsets in OpenVDB, memory that follows the
// touched area, and a 10 km x 10 km terrain at 1 cm that costs what one probe touches.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "tests/test_models.hpp"
#include "engine/mesh_generators.hpp"
#include "engine/step.hpp"
#include "engine/world.hpp"

namespace {

std::size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * std::size_t(sysconf(_SC_PAGESIZE));
}

scm::Soil dlrA() { return scm::testing::dlrA(); }  // datasets/soils/dlr-a.json

}  // namespace

TEST(HeightField, UntouchedNodesReadZeroAndOffsetsRoundTrip) {
  scm::HeightField f;
  EXPECT_EQ(f.offset(123, -456), 0);
  f.setOffset(-7, -9, -12345);
  f.setOffset(1000000, 63, 42);
  EXPECT_EQ(f.offset(-7, -9), -12345);
  EXPECT_EQ(f.offset(1000000, 63), 42);
  EXPECT_EQ(f.offset(1000000, 64), 0);  // the next node, in the next 8 x 8 leaf
  EXPECT_EQ(f.touchedNodes(), 2u);
  EXPECT_EQ(f.sumUnits(), -12345 + 42);
  std::vector<std::int64_t> w(3 * 4);
  f.readWindow(-8, -10, 3, 4, w.data());
  EXPECT_EQ(w[1 * 3 + 1], -12345);
  EXPECT_EQ(w[0], 0.0);
  EXPECT_THROW(scm::HeightField::toUnits(30.0), std::range_error);  // past +-21 m
  EXPECT_EQ(scm::HeightField::toUnits(-0.02), -2000000);
}

TEST(HeightField, DenseBlockCostsAFewBytesPerNode) {
  scm::HeightField f;
  const std::uint64_t before = f.memoryBytes();
  const int n = 1024;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) f.setOffset(i, j, -1);
  const double perNode = double(f.memoryBytes() - before) / double(n * n);
  std::printf("dense 1024^2 block: %.2f bytes per touched node\n", perNode);
  RecordProperty("bytes_per_node_dense_block", std::to_string(perNode));
  EXPECT_LT(perNode, 8.0);  // int32 value + masks + tables; the plane z = 0 layout would be ~36
}

TEST(Terrain, TenKilometresAtOneCentimetreCostsWhatTheProbeTouches) {
  scm::Model model;
  model.soil = dlrA();
  model.grid.spacing = 0.01;
  model.grid.nx = model.grid.ny = 1000001;  // 10 km x 10 km: 1e12 nodes, 4 TB as a dense float grid
  model.grid.x0 = model.grid.y0 = -5000.0;
  // Displacement only, so the touched nodes are exactly the probe's footprint.
  model.options.deformation.deposition = false;
  model.options.deformation.erosion = false;
  scm::World world;
  scm::addBody(model, world, scm::BodyModel("probe", scm::makeProbe(0.15, 0.05, 256, 0.005), 0.46, 0.005));
  scm::Pose pose;
  pose.position = {4321.0013, -3210.0007, 0.0};  // far from the origin: precision must hold
  const std::size_t rssBefore = residentBytes();
  for (int k = 1; k <= 20; ++k) {
    pose.position.z() = -0.001 * k;
    world.bodies[0].setPose(pose);
    scm::step(model, world, 0.01);
  }
  const std::size_t rssAfter = residentBytes();
  const double r = 0.075, d = model.grid.spacing;
  const double expectedNodes = std::numbers::pi * r * r / (d * d);
  const std::uint64_t touched = world.terrain.touchedNodes();
  const double perNode = double(world.terrain.memoryBytes()) / double(touched);
  std::printf("10 km terrain: %llu touched nodes (disc %.0f), tree %llu bytes = %.0f bytes per touched node "
              "(leaf edges and internal-node tables dominate at this size), RSS growth %.2f MiB\n",
              (unsigned long long)touched, expectedNodes, (unsigned long long)world.terrain.memoryBytes(), perNode,
              double(rssAfter - std::min(rssAfter, rssBefore)) / (1 << 20));
  RecordProperty("touched_nodes", std::to_string(touched));
  RecordProperty("bytes_per_touched_node", std::to_string(perNode));
  EXPECT_NEAR(double(touched), expectedNodes, 0.1 * expectedNodes);
  EXPECT_LT(world.terrain.memoryBytes(), 4u << 20);  // a few MiB at most, not terabytes
  EXPECT_LT(rssAfter, rssBefore + (64u << 20));
  // The force is as accurate out here as at the origin.
  const double ideal = std::numbers::pi * r * r * (model.soil.kc / r + model.soil.kphi) * std::pow(0.02, model.soil.n);
  EXPECT_NEAR(world.contacts[0].contact.total.force.z() / ideal, 1.0, 0.01);
}

TEST(HeightField, ForEachTouchedVisitsEveryStoredNodeWithItsIndex) {
  scm::HeightField f;
  f.setOffset(-3, -70, 11);
  f.setOffset(5, 129, -22);
  f.setOffset(5, 130, 33);
  std::int64_t sum = 0, count = 0;
  f.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) {
    EXPECT_EQ(f.offset(i, j), u);
    sum += u;
    ++count;
  });
  EXPECT_EQ(count, 3);
  EXPECT_EQ(sum, 11 - 22 + 33);
}

namespace {

// A band of nodes `width` wide (perpendicular) and `length` long along direction theta
// [rad], starting near (i0, j0): a rut.
std::vector<std::pair<std::int64_t, std::int64_t>> band(double theta, double width, double length, std::int64_t i0,
                                                        std::int64_t j0) {
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  const double c = std::cos(theta), s = std::sin(theta);
  const auto lo = [&](double a) { return std::int64_t(std::floor(std::min(0.0, a) - width)); };
  const auto hi = [&](double a) { return std::int64_t(std::ceil(std::max(0.0, a) + width)); };
  for (std::int64_t j = lo(length * s); j <= hi(length * s); ++j)
    for (std::int64_t i = lo(length * c); i <= hi(length * c); ++i) {
      const double along = double(i) * c + double(j) * s, across = double(j) * c - double(i) * s;
      if (along >= 0.0 && along < length && across >= -0.5 * width && across < 0.5 * width)
        out.emplace_back(i0 + i, j0 + j);
    }
  return out;
}

}  // namespace

// The target of issue 8: a long rut costs <= 8 bytes per touched node whichever way it runs.
// 24 nodes: a 0.12 m wheel's rut at 5 mm, or at 1 cm with its rims. The old layout (8 x 64
// leaves along j) cost ~20 along x; a plane of 8 x 8 x 8 leaves would cost ~36.
TEST(HeightField, LongRutAlongXYOrDiagonalCostsAtMostEightBytesPerNode) {
  for (double theta : {0.0, 0.5 * std::numbers::pi, 0.25 * std::numbers::pi, 0.1 * std::numbers::pi}) {
    for (std::int64_t shift : {0, 3, 5}) {  // placements relative to the leaves
      scm::HeightField f;
      const auto nodes = band(theta, 24.0, 4000.0, 200 + shift, 470 + 2 * shift);
      for (const auto& [i, j] : nodes) f.setOffset(i, j, -1500000);
      ASSERT_EQ(f.touchedNodes(), nodes.size());
      const double perNode = double(f.memoryBytes()) / double(f.touchedNodes());
      std::printf("rut 24 x 4000 nodes at %.0f deg, shift %lld: %.2f bytes per touched node\n",
                  theta * 180 / std::numbers::pi, (long long)shift, perNode);
      EXPECT_LE(perNode, 8.0) << "theta " << theta << " shift " << shift;
    }
  }
}

TEST(HeightField, ValuesRoundTripAtNegativeAndLargeIndices) {
  scm::HeightField f;
  const std::int64_t big = std::int64_t(1) << 30;  // past the 1e6 nodes of a 10 km terrain at 1 cm
  const std::vector<std::pair<std::int64_t, std::int64_t>> at = {
      {0, 0}, {-1, -1}, {-1, 0}, {0, -1}, {7, 8}, {8, 7}, {-8, -9}, {2047, 1023}, {2048, 1024}, {-2049, -1025},
      {1000000, -1000000}, {-1000001, 999999}, {big, -big}, {-big, big + 12345}, {big - 1, big - 1}};
  auto valueOf = [](std::size_t k) { return std::int32_t(k + 1) * (k % 2 ? -100003 : 100003); };
  for (std::size_t k = 0; k < at.size(); ++k) f.setOffset(at[k].first, at[k].second, valueOf(k));
  std::int64_t sum = 0;
  for (std::size_t k = 0; k < at.size(); ++k) {
    const auto [i, j] = at[k];
    const std::int32_t expected = valueOf(k);
    EXPECT_EQ(f.offset(i, j), expected) << i << ", " << j;
    sum += expected;
    // The neighbours stay untouched.
    EXPECT_EQ(f.offset(i + 1, j + 3), 0) << i << ", " << j;
  }
  EXPECT_EQ(f.touchedNodes(), at.size());
  EXPECT_EQ(f.sumUnits(), sum);
  // forEachTouched gives back exactly the written nodes and values.
  std::map<std::pair<std::int64_t, std::int64_t>, std::int32_t> seen;
  f.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) { seen[{i, j}] = u; });
  ASSERT_EQ(seen.size(), at.size());
  for (const auto& [i, j] : at) {
    ASSERT_TRUE(seen.count(std::make_pair(i, j))) << i << ", " << j;
    EXPECT_EQ(seen[std::make_pair(i, j)], f.offset(i, j));
  }
}

// readWindow (leaf by leaf) equals per-node offset() for windows of every size and place,
// over leaf and internal-node boundaries and negative indices, with holes in the field.
TEST(HeightField, ReadWindowEqualsPerNodeOffset) {
  scm::HeightField f;
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::int32_t> value(-3000000, 3000000);
  for (std::int64_t j = -70; j < 90; ++j)
    for (std::int64_t i = -2100; i < -1900; ++i)
      if ((i * 7 + j * 3) % 5 != 0) f.setOffset(i, j, value(rng));
  for (std::int64_t j = 1000; j < 1030; ++j)
    for (std::int64_t i = 2040; i < 2060; ++i) f.setOffset(i, j, value(rng));
  std::uniform_int_distribution<int> size(1, 70);
  std::uniform_int_distribution<std::int64_t> corner(-2120, 2080);
  std::uniform_int_distribution<std::int64_t> cornerJ(-90, 1040);
  std::vector<std::int64_t> w;
  for (int trial = 0; trial < 400; ++trial) {
    const int nx = size(rng), ny = size(rng);
    // Half the windows over the first patch, half anywhere (mostly empty soil).
    const std::int64_t i0 = trial % 2 ? corner(rng) : -2120 + trial % 190, j0 = trial % 2 ? cornerJ(rng) : -80 + trial % 150;
    w.assign(std::size_t(nx * ny), 99);
    f.readWindow(i0, j0, nx, ny, w.data());
    for (int lj = 0; lj < ny; ++lj)
      for (int li = 0; li < nx; ++li)
        ASSERT_EQ(w[std::size_t(lj * nx + li)], f.offset(i0 + li, j0 + lj)) << i0 + li << ", " << j0 + lj;
  }
}

// Several threads reading windows of one const field at once see what one thread sees.
TEST(HeightField, ConcurrentReadWindowsAgree) {
  scm::HeightField f;
  for (const auto& [i, j] : band(0.3, 30.0, 600.0, -100, 50)) f.setOffset(i, j, std::int32_t(i * 31 + j));
  const scm::HeightField& cf = f;
  const int nx = 60, ny = 25, windows = 512;
  auto corner = [](int k) { return std::pair<std::int64_t, std::int64_t>{-120 + 3 * k % 640, 40 + 7 * k % 200}; };
  std::vector<std::int64_t> serial(std::size_t(windows) * nx * ny), parallel(serial.size());
  for (int k = 0; k < windows; ++k)
    cf.readWindow(corner(k).first, corner(k).second, nx, ny, serial.data() + std::size_t(k) * nx * ny);
  tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
  tbb::parallel_for(0, windows, [&](int k) {
    cf.readWindow(corner(k).first, corner(k).second, nx, ny, parallel.data() + std::size_t(k) * nx * ny);
  });
  EXPECT_EQ(serial, parallel);
}

TEST(NodeGrid, CostsNothingUntilWrittenAndHoldsWideValues) {
  scm::NodeGrid<std::int64_t> g;
  EXPECT_EQ(g.memoryBytes(), 0u);
  EXPECT_EQ(g.get(5, -5), 0);
  EXPECT_EQ(g.memoryBytes(), 0u);  // reading makes no tree
  const std::int64_t wide = (std::int64_t(1) << 40) + 3;  // past int32
  g.set(-3, 4, wide);
  EXPECT_EQ(g.add(-3, 4, -wide - 10), -10);
  EXPECT_EQ(g.add(100000, -7, 9), 9);
  EXPECT_EQ(g.get(-3, 4), -10);
  EXPECT_EQ(g.get(100000, -7), 9);
  EXPECT_EQ(g.get(-3, 5), 0);
  EXPECT_EQ(g.touchedNodes(), 2u);
  EXPECT_GT(g.memoryBytes(), 0u);
}

// The rut ledger in its sparse grids gives what the hash maps it replaced gave (the
// algorithm of RutLedger::added/lowered, kept here in std::map form) for a random mix of
// deposits, erosion and three bodies lowering overlapping nodes.
TEST(RutLedger, SparseLedgerMatchesTheMapLedgerItReplaced) {
  scm::Model m;
  scm::World w;
  for (int b = 0; b < 3; ++b)
    scm::addBody(m, w, scm::BodyModel("wheel", scm::makeProbe(0.05, 0.02, 16, 0.01), 1.0, 0.01));
  std::map<std::pair<std::int64_t, std::int64_t>, std::uint32_t> owner;
  std::map<std::pair<std::int64_t, std::int64_t>, std::int64_t> pending;
  std::vector<std::int64_t> refillOnto(3, 0), removed(3, 0);
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::int64_t> node(-40, 40), units(-5000, 20000), lower(1, 30000);
  std::uniform_int_distribution<int> what(0, 3);
  for (int k = 0; k < 20000; ++k) {
    const std::int64_t i = node(rng), j = node(rng) / 4;
    if (what(rng) == 0) {
      const std::int64_t u = units(rng);
      w.ruts.added(i, j, u);
      pending[{i, j}] += u;
      if (const auto it = owner.find({i, j}); it != owner.end()) refillOnto[it->second] += u;
    } else {
      const std::size_t b = std::size_t(k % 3);
      const std::int64_t u = lower(rng);
      w.ruts.lowered(b, i, j, u);
      if (const auto p = pending.find({i, j}); p != pending.end() && p->second > 0) {
        const std::int64_t refill = std::min(u, p->second);
        p->second -= refill;
        removed[b] += refill;
      }
      owner[{i, j}] = std::uint32_t(b);
    }
  }
  EXPECT_EQ(w.ruts.refillOnto, refillOnto);
  EXPECT_EQ(w.ruts.removedFromRuts, removed);
  EXPECT_EQ(w.ruts.refillStep, refillOnto);  // no step() ran, so "this step" is all of it
  EXPECT_EQ(w.ruts.removedStep, removed);
  for (const auto& [key, v] : pending) EXPECT_EQ(w.ruts.pending.get(key.first, key.second), v);
  for (const auto& [key, b] : owner) EXPECT_EQ(w.ruts.owner.get(key.first, key.second), std::int32_t(b + 1));
  EXPECT_GT(removed[1], 0);  // the mix did take refill out of ruts
}

// A world that does not track ruts keeps no ledger state at all.
TEST(RutLedger, OffCostsNothing) {
  scm::Model model;
  model.soil = dlrA();
  model.grid.spacing = 0.01;
  model.grid.nx = model.grid.ny = 201;
  model.grid.x0 = model.grid.y0 = -1.0;
  scm::World world;
  scm::addBody(model, world, scm::BodyModel("probe", scm::makeProbe(0.15, 0.05, 64, 0.01), 0.46, 0.005));
  scm::Pose pose;
  for (int k = 1; k <= 5; ++k) {
    pose.position.z() = -0.002 * k;
    world.bodies[0].setPose(pose);
    scm::step(model, world, 0.01);
  }
  EXPECT_GT(world.terrain.touchedNodes(), 0u);
  EXPECT_EQ(world.ruts.memoryBytes(), 0u);
}
