// The sparse soil grid (spec §1): fixed-point offsets in OpenVDB, memory that follows the
// touched area, and a 10 km x 10 km terrain at 1 cm that costs what one probe touches.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "engine/mesh_generators.hpp"
#include "engine/step.hpp"

namespace {

std::size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * std::size_t(sysconf(_SC_PAGESIZE));
}

scm::Soil dlrA() {
  scm::Soil s;
  s.n = 0.63;
  s.kc = 2370;
  s.kphi = 63000;
  s.c = 880;
  s.phi = s.repose = 24.8 * std::numbers::pi / 180;
  return s;
}

}  // namespace

TEST(HeightField, UntouchedNodesReadZeroAndOffsetsRoundTrip) {
  scm::HeightField f;
  EXPECT_EQ(f.offset(123, -456), 0);
  f.setOffset(-7, -9, -12345);
  f.setOffset(1000000, 63, 42);
  EXPECT_EQ(f.offset(-7, -9), -12345);
  EXPECT_EQ(f.offset(1000000, 63), 42);
  EXPECT_EQ(f.offset(1000000, 64), 0);  // the next node of the j-packed leaf layout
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
  EXPECT_LT(perNode, 8.0);  // int32 value + masks; the plane z = 0 layout would be ~36
}

TEST(Terrain, TenKilometresAtOneCentimetreCostsWhatTheProbeTouches) {
  scm::Model model;
  model.soil = dlrA();
  model.grid.spacing = 0.01;
  model.grid.nx = model.grid.ny = 1000001;  // 10 km x 10 km: 1e12 nodes, 4 TB as a dense float grid
  model.grid.x0 = model.grid.y0 = -5000.0;
  // Displacement only, so the touched nodes are exactly the probe's footprint.
  model.options.soil.deposition = false;
  model.options.soil.erosion = false;
  scm::World world;
  world.addBody(scm::Body("probe", scm::makeProbe(0.15, 0.05, 256, 0.005), 0.46, 0.005));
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
  const std::uint64_t touched = world.soil.touchedNodes();
  const double perNode = double(world.soil.memoryBytes()) / double(touched);
  std::printf("10 km terrain: %llu touched nodes (disc %.0f), tree %llu bytes = %.0f bytes per touched node "
              "(VDB's fixed internal-node tables dominate at this size), RSS growth %.2f MiB\n",
              (unsigned long long)touched, expectedNodes, (unsigned long long)world.soil.memoryBytes(), perNode,
              double(rssAfter - std::min(rssAfter, rssBefore)) / (1 << 20));
  RecordProperty("touched_nodes", std::to_string(touched));
  RecordProperty("bytes_per_touched_node", std::to_string(perNode));
  EXPECT_NEAR(double(touched), expectedNodes, 0.1 * expectedNodes);
  EXPECT_LT(world.soil.memoryBytes(), 4u << 20);  // a few MiB at most, not terabytes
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
