// The same scene gives bit-identical forces and terrain on 1 and on 2 threads: every
// reduction is ordered (docs/equations.md §4-5, DEVELOPERS.md).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <numbers>
#include <tuple>

#include "engine/mesh_generators.hpp"
#include "scenarios/prescribed.hpp"
#include "test_models.hpp"

namespace {

struct Trace {
  std::vector<double> values;  // every force and moment component of every step
  std::vector<std::int64_t> soil;  // (i, j, units) of every touched node
};

Trace dragPlateAndRollWheel(int threads, scm::kernels::FootprintMethod method) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  scm::Model m = scm::testing::drySandTerrain(0.005, 401, 401, -1.0, -1.0);
  m.options.footprint = method;
  scm::World w;
  // A plate tilted 20 degrees, dragged sideways and pressed down (friction, bulldozing).
  scm::addBody(m, w, scm::BodyModel("plate", scm::makePlate(0.2, 0.1, 0.03, 0.005), 0.5, 0.005));
  scm::Pose p;
  p.position = {-0.5, -0.4, 0.01};
  p.orientation = Eigen::AngleAxisd(20 * std::numbers::pi / 180, Eigen::Vector3d::UnitY());
  w.bodies[0].setPose(p);
  w.bodies[0].setTwist({Eigen::Vector3d(0.2, 0.05, -0.1), Eigen::Vector3d::Zero()});
  // A grousered wheel rolling at slip (several patches per step).
  scm::addBody(m, w, scm::BodyModel("wheel", scm::makeGrouserWheel(0.15, 0.1, 360, 20, 12, 0.012, 0.012), 0.5, 0.005));
  scm::Pose q;
  q.position = {0.2, 0.3, 0.15};
  w.bodies[1].setPose(q);
  w.bodies[1].setTwist({Eigen::Vector3d(0.1, 0, -0.05), Eigen::Vector3d(0, 1.0, 0)});
  std::vector<scm::Trajectory> paths;
  for (const auto& b : w.bodies) paths.push_back(scm::Trajectory::constant(b.pose(), b.twist().linear, b.twist().angular));
  const scm::PrescribedResult r = scm::runPrescribed(m, w, paths, 0.02, 25);
  Trace out;
  for (const auto& series : r.series)
    for (const auto& s : series)
      for (int k = 0; k < 3; ++k) {
        out.values.push_back(s.wrench.force[k]);
        out.values.push_back(s.wrench.moment[k]);
      }
  w.terrain.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) {
    out.soil.insert(out.soil.end(), {i, j, u});
  });
  return out;
}

}  // namespace

TEST(Determinism, OneAndTwoThreadsGiveBitIdenticalForcesAndTerrain) {
  for (auto method : {scm::kernels::FootprintMethod::Subcell, scm::kernels::FootprintMethod::Rays,
                      scm::kernels::FootprintMethod::Columns}) {
    const Trace a = dragPlateAndRollWheel(1, method), b = dragPlateAndRollWheel(2, method);
    ASSERT_EQ(a.values.size(), b.values.size());
    bool anyForce = false;
    for (std::size_t k = 0; k < a.values.size(); ++k) {
      EXPECT_EQ(a.values[k], b.values[k]) << "component " << k;  // exact, not near
      anyForce = anyForce || a.values[k] != 0.0;
    }
    EXPECT_TRUE(anyForce);
    EXPECT_EQ(a.soil, b.soil);
    EXPECT_GT(a.soil.size(), 300u);
  }
}

TEST(Determinism, BodiesFarApartStepAsIfAlone) {
  // Bodies that share no soil (docs/equations.md §7) must each get exactly what they get alone in the
  // world, force for force and node for node.
  auto run = [](std::vector<int> which) {
    scm::Model m = scm::testing::drySandTerrain(0.005, 401, 401, -1.0, -1.0);
    m.options.deformation.erosion = false;  // erosion runs over the union of regions afterwards
    scm::World w;
    std::vector<scm::Trajectory> paths;
    for (int k : which) {
      scm::addBody(m, w, scm::BodyModel("wheel", scm::makeGrouserWheel(0.15, 0.1, 360, 20, 12, 0.012, 0.012), 0.5, 0.005));
      scm::Pose p;
      p.position = {-0.4 + 0.8 * k, 0.1 * k, 0.15};
      w.bodies.back().setPose(p);
      w.bodies.back().setTwist({Eigen::Vector3d(0.1, 0, -0.05), Eigen::Vector3d(0, 1.0 + k, 0)});
      paths.push_back(scm::Trajectory::constant(p, w.bodies.back().twist().linear, w.bodies.back().twist().angular));
    }
    const scm::PrescribedResult r = scm::runPrescribed(m, w, paths, 0.02, 20);
    std::vector<std::vector<double>> forces(r.series.size());
    for (std::size_t b = 0; b < r.series.size(); ++b)
      for (const auto& s : r.series[b])
        for (int c = 0; c < 3; ++c) forces[b].insert(forces[b].end(), {s.wrench.force[c], s.wrench.moment[c]});
    std::int64_t units = 0, nodes = 0;
    w.terrain.forEachTouched([&](std::int64_t, std::int64_t, std::int32_t u) {
      units += u;
      ++nodes;
    });
    return std::make_tuple(forces, units, nodes);
  };
  const auto [both, unitsBoth, nodesBoth] = run({0, 1});
  const auto [first, units0, nodes0] = run({0});
  const auto [second, units1, nodes1] = run({1});
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0], first[0]);
  EXPECT_EQ(both[1], second[0]);
  EXPECT_EQ(unitsBoth, units0 + units1);
  EXPECT_EQ(nodesBoth, nodes0 + nodes1);
  EXPECT_GT(nodes0, 0);
}

TEST(Determinism, BodiesAndErosionGroupsWritingFromTheirOwnThreadsGiveTheSameTerrain) {
  // On 2 threads each independent body commits its soil changes from its own thread, and two
  // wheels far apart relax as two erosion groups, each writing its changes back from its own
  // thread; with a rut ledger (written with the offsets) both happen on one thread. The
  // terrain and every force must be the same either way: wheels 0.8 m apart, and 0.35 m
  // apart along x (their windows a few nodes apart, sharing leaves of the terrain, whose
  // flags of stored nodes both set at once; one erosion group).
  auto run = [](bool ruts, double dx) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    scm::Model m = scm::testing::drySandTerrain(0.005, 401, 401, -1.0, -1.0);
    m.options.deformation.trackRuts = ruts;
    scm::World w;
    std::vector<scm::Trajectory> paths;
    for (int k : {0, 1}) {
      scm::addBody(m, w, scm::BodyModel("wheel", scm::makeGrouserWheel(0.15, 0.1, 360, 20, 12, 0.012, 0.012), 0.5, 0.005));
      scm::Pose p;
      p.position = {-0.39 + dx * k, dx > 0.5 ? 0.1 * k : 0.0, 0.15};
      w.bodies.back().setPose(p);
      w.bodies.back().setTwist({Eigen::Vector3d(0.1, 0, -0.05), Eigen::Vector3d(0, 1.0 + k, 0)});
      paths.push_back(scm::Trajectory::constant(p, w.bodies.back().twist().linear, w.bodies.back().twist().angular));
    }
    const scm::PrescribedResult r = scm::runPrescribed(m, w, paths, 0.02, 20);
    EXPECT_EQ(w.independent, (std::vector<std::uint8_t>{1, 1}));
    if (dx < 0.5) {  // the last step's windows: disjoint, the first body's last column in the second's first leaf
      const scm::kernels::Window &a = w.bodyWindows[0], &b = w.bodyWindows[1];
      EXPECT_LT(a.i0 + a.nx, b.i0);
      EXPECT_EQ(scm::HeightField::patchOf(a.i0 + a.nx - 1), scm::HeightField::patchOf(b.i0));
    }
    Trace out;
    for (const auto& series : r.series)
      for (const auto& s : series)
        for (int c = 0; c < 3; ++c) out.values.insert(out.values.end(), {s.wrench.force[c], s.wrench.moment[c]});
    w.terrain.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) { out.soil.insert(out.soil.end(), {i, j, u}); });
    out.soil.push_back(w.terrain.maxOffsetBound());
    return std::make_pair(out, std::make_pair(w.erosion.groups.size(), w.erodedMovedTotal));
  };
  for (double dx : {0.8, 0.35}) {
    const auto [own, ownErosion] = run(false, dx);
    const auto [one, oneErosion] = run(true, dx);
    EXPECT_EQ(ownErosion.first, dx > 0.5 ? 2u : 1u) << dx;  // erosion groups
    EXPECT_GT(ownErosion.second, 0.0) << dx;                // erosion moved soil
    EXPECT_EQ(own.values, one.values) << dx;
    EXPECT_EQ(own.soil, one.soil) << dx;
    EXPECT_EQ(ownErosion.second, oneErosion.second) << dx;
  }
}
