// Erosion's cache of tiles' base heights (engine/base_tile_cache.hpp): each lookup gives the
// tile's own block, whatever was evicted before; a small working set stays; erosion over a
// DEM base, which goes through it every step, stays exact in volume and the same on 1 and 2
// threads; and a level DEM, read through the cache, erodes exactly as the flat base of that
// height, which does not use it (a block filled short, or read at the wrong place, would
// differ there by the whole height).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "engine/base_tile_cache.hpp"
#include "engine/mesh_generators.hpp"
#include "scenarios/prescribed.hpp"
#include "test_models.hpp"

namespace {

std::int64_t value(std::int64_t ti, std::int64_t tj, int k) { return ti * 1000003 + tj * 1009 + k; }

}  // namespace

TEST(BaseTileCache, EachLookupGivesTheTilesOwnBlockWhateverWasEvicted) {
  scm::BaseTileCache cache;
  int fills = 0;
  auto get = [&](std::int64_t ti, std::int64_t tj, int side) {
    return cache.get(ti, tj, side, [&](std::int64_t* u) {
      ++fills;
      for (int k = 0; k < side * side; ++k) u[k] = value(ti, tj, k);
    });
  };
  // 2000 tiles in a sweep, twice over: far more than it holds, so most are evicted and filled
  // again; every block must still be its tile's.
  for (int pass = 0; pass < 2; ++pass)
    for (int t = 0; t < 2000; ++t) {
      const std::int64_t ti = t % 50 - 25, tj = t / 50 - 20;
      const std::int64_t* b = get(ti, tj, 6);
      for (int k = 0; k < 36; ++k) ASSERT_EQ(b[k], value(ti, tj, k)) << "tile " << ti << ", " << tj;
    }
  EXPECT_GT(fills, 2000);
  // A working set the size of a rover's (a few dozen tiles next to each other) is filled once.
  fills = 0;
  for (int rep = 0; rep < 10; ++rep)
    for (int t = 0; t < 32; ++t) get(t % 8 + 300, t / 8 - 7, 6);
  EXPECT_EQ(fills, 32);
  // Another tile size starts over.
  const std::int64_t* b = get(301, -7, 4);
  for (int k = 0; k < 16; ++k) EXPECT_EQ(b[k], value(301, -7, k));
}

TEST(BaseTileCache, ErosionOverADemBaseIsExactAndTheSameOnOneAndTwoThreads) {
  auto run = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    scm::Model m = scm::testing::drySandTerrain(0.005, 241, 121, -0.6, -0.3);
    // An undulating DEM on a 3 cm grid (not a multiple of erosion's tiles), a few cm high.
    scm::ElevationGrid g;
    g.nx = 45, g.ny = 25, g.x0 = -0.65, g.y0 = -0.35, g.cell = 0.03;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        g.z.push_back(0.02 * std::sin((g.x0 + i * g.cell) / 0.07) * std::cos((g.y0 + j * g.cell) / 0.05));
    m.base = scm::BaseSurface::dem(g);
    scm::World w;
    scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 180, 1), 0.5, 0.005));
    scm::Pose p;
    p.position = {-0.35, 0.0, 0.15 + 0.02 - 0.03};  // below the DEM's crests: it presses from the start
    w.bodies[0].setPose(p);
    w.bodies[0].setTwist({Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 4.0, 0)});
    std::vector<scm::Trajectory> paths{scm::Trajectory::constant(p, w.bodies[0].twist().linear, w.bodies[0].twist().angular)};
    scm::runPrescribed(m, w, paths, 0.005, 200);  // 0.5 m across the undulations
    std::vector<std::int64_t> soil;
    w.terrain.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) { soil.insert(soil.end(), {i, j, u}); });
    return std::make_tuple(soil, w.erodedNetUnits, w.erodedMovedTotal);
  };
  const auto [one, net1, moved1] = run(1);
  const auto [two, net2, moved2] = run(2);
  EXPECT_EQ(net1, 0);  // erosion moves soil, never makes or loses it
  EXPECT_GT(moved1, 0.0);
  EXPECT_EQ(one, two);
  EXPECT_EQ(net2, 0);
  EXPECT_GT(one.size(), 1000u);
}

TEST(BaseTileCache, ALevelDemErodesExactlyAsTheFlatBaseOfItsHeight) {
  static constexpr double kHeight = 0.013;  // [m]
  auto run = [](bool dem) {
    scm::Model m = scm::testing::drySandTerrain(0.005, 241, 121, -0.6, -0.3);
    if (dem) {
      scm::ElevationGrid g;
      g.nx = 45, g.ny = 25, g.x0 = -0.65, g.y0 = -0.35, g.cell = 0.03;
      g.z.assign(std::size_t(g.nx) * std::size_t(g.ny), kHeight);
      m.base = scm::BaseSurface::dem(g);
    } else {
      m.base = scm::BaseSurface::flat(kHeight);
    }
    scm::World w;
    scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 180, 1), 0.5, 0.005));
    scm::Pose p;
    p.position = {-0.35, 0.0, 0.15 + kHeight - 0.01};
    w.bodies[0].setPose(p);
    w.bodies[0].setTwist({Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 4.0, 0)});
    std::vector<scm::Trajectory> paths{scm::Trajectory::constant(p, w.bodies[0].twist().linear, w.bodies[0].twist().angular)};
    scm::runPrescribed(m, w, paths, 0.005, 200);
    std::vector<std::int64_t> soil;
    w.terrain.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) { soil.insert(soil.end(), {i, j, u}); });
    return std::make_pair(soil, w.erodedMovedTotal);
  };
  const auto [dem, movedDem] = run(true);
  const auto [flat, movedFlat] = run(false);
  EXPECT_GT(movedFlat, 0.0);  // erosion did work
  EXPECT_EQ(movedDem, movedFlat);
  EXPECT_EQ(dem, flat);
}
