// Plastic soil deformation end to end (docs/equations.md §6): exact volume over long runs, the switches
// really switch, bulldozed soil goes ahead of a raked blade.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/mesh_generators.hpp"
#include "scenarios/prescribed.hpp"
#include "test_models.hpp"

namespace {

scm::Model dlrA(double d, double lx, double ly) { return scm::testing::dlrATerrain(d, lx, ly); }

// A wheel (r 0.15 m, b 0.1 m) driven at slip 0.2, lowered to 20 mm below touching, rolling
// along +x from x0.
scm::Trajectory rollingWheel(double x0, double speed) {
  scm::Pose p;
  p.position = {x0, 0.0, 0.15};
  return scm::Trajectory::lowered(p, {speed, 0, 0}, {0, scm::drivenWheelOmega(0.15, speed, 0.2), 0}, 0.13, 0.05);
}

scm::World wheelWorld(scm::Model& m) {
  scm::World w;
  scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 10), 0.46, 0.005));
  return w;
}

double cellVolume(const scm::Model& m) { return m.grid.spacing * m.grid.spacing * scm::HeightField::kUnit; }

// Largest 4-neighbour height difference among touched nodes not under the body.
double steepestSlope(const scm::Model& m, const scm::World& w) {
  double worst = 0.0;
  const auto& f = w.scratch[0].field;
  w.terrain.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) {
    const std::int64_t li = i - f.win.i0, lj = j - f.win.j0;
    if (li >= -2 && lj >= -2 && li < f.win.nx + 2 && lj < f.win.ny + 2) return;  // near the body
    for (auto [di, dj] : {std::pair{1, 0}, std::pair{0, 1}}) {
      const double dz = scm::HeightField::toMetres(u) - scm::HeightField::toMetres(w.terrain.offset(i + di, j + dj));
      worst = std::max(worst, std::abs(dz));
    }
  });
  (void)m;
  return worst;
}

}  // namespace

TEST(SoilDeformation, VolumeIsExactOverTenThousandSteps) {
  // 10 000 steps: a wheel rolling 10 m on a 1 cm grid with deposition and erosion on.
  scm::Model m = dlrA(0.01, 11.0, 0.6);
  scm::World w = wheelWorld(m);
  const scm::PrescribedResult r = scm::runPrescribed(m, w, {rollingWheel(-5.2, 0.1)}, 0.01, 10000);
  ASSERT_EQ(r.series[0].size(), 10000u);
  const double change = double(w.terrain.sumUnits()) * cellVolume(m);
  std::printf("10 000 steps: displaced %.6g m^3, deposited %.6g m^3, eroded (moved) %.6g m^3, total change %.3g m^3\n",
              w.displacedTotal, w.depositedTotal, w.erodedMovedTotal, change);
  EXPECT_GT(w.displacedTotal, 0.01);
  EXPECT_GT(w.erodedMovedTotal, 0.0);
  EXPECT_EQ(w.erodedNetUnits, 0);
  EXPECT_DOUBLE_EQ(w.depositedTotal, w.displacedTotal);
  EXPECT_LE(std::abs(change), 1e-6 * w.displacedTotal);
}

TEST(SoilDeformation, DeformationOffLeavesTheTerrainUntouched) {
  scm::Model m = dlrA(0.005, 1.2, 0.5);
  m.options.deformation.enabled = false;
  scm::World w = wheelWorld(m);
  const scm::PrescribedResult r = scm::runPrescribed(m, w, {rollingWheel(-0.4, 0.1)}, 0.01, 300);
  EXPECT_GT(r.series[0].back().wrench.force.z(), 0.0);  // the wheel still carries load
  EXPECT_EQ(w.terrain.touchedNodes(), 0u);
  EXPECT_EQ(w.displacedTotal, 0.0);
}

TEST(SoilDeformation, ErosionOffLeavesSteeperSlopes) {
  double slope[2];
  for (int on = 0; on < 2; ++on) {
    scm::Model m = dlrA(0.005, 1.2, 0.5);
    m.options.deformation.erosion = on == 1;
    m.options.deformation.erosionMaxIterations = 400;
    scm::World w = wheelWorld(m);
    scm::runPrescribed(m, w, {rollingWheel(-0.4, 0.1)}, 0.01, 500);
    slope[on] = steepestSlope(m, w);
    if (on == 1) {
      const double limit = m.grid.spacing * std::tan(m.soil.repose);
      std::printf("steepest 4-neighbour step away from the wheel: %.2f mm without erosion, %.2f mm with "
                  "(limit %.2f mm)\n", 1e3 * slope[0], 1e3 * slope[1], 1e3 * limit);
      EXPECT_GT(slope[0], 2 * limit);
      EXPECT_LT(slope[1], slope[0]);
    }
  }
}

TEST(SoilDeformation, RakedBladePushesMostSoilAhead) {
  // A blade 40 degrees from vertical pushed along +x, 30 mm deep, m = 5.
  scm::Model m = dlrA(0.005, 1.2, 0.6);
  m.options.deformation.exponent = 5;
  m.options.deformation.erosion = false;
  scm::World w;
  scm::addBody(m, w, scm::BodyModel("blade", scm::makePlate(0.02, 0.3, 0.2, 0.005), 0.46, 0.005));
  std::vector<scm::Keyframe> keys(3);
  const Eigen::Quaterniond rake(Eigen::AngleAxisd(40 * std::numbers::pi / 180, Eigen::Vector3d::UnitY()));
  keys[0] = {0.0, {-0.3, 0, 0.0}, rake};
  keys[1] = {1.0, {-0.25, 0, -0.03}, rake};
  keys[2] = {6.0, {0.0, 0, -0.03}, rake};
  scm::runPrescribed(m, w, {scm::Trajectory::keyframes(keys)}, 0.01, 600);
  const double front = w.bodies[0].worldUpper().x();
  std::int64_t ahead = 0, behind = 0;
  // Heaped soil in the blade's own lane (|y| < 0.12 m; the side berms are not bulldozed soil).
  w.terrain.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) {
    if (u > 0 && std::abs(m.grid.y(j)) < 0.12) (m.grid.x(i) > front - 0.05 ? ahead : behind) += u;
  });
  std::printf("blade: %.1f %% of the heaped soil in its lane ahead of it\n", 100.0 * double(ahead) / double(ahead + behind));
  EXPECT_GT(ahead, 2 * behind);
}

TEST(SoilDeformation, ProbePressedOnANodeLeavesASymmetricRim) {
  // Pure vertical pressing of a probe centred on a node: the deposited rim is the same under
  // the mirror images x -> -x, y -> -y and the transpose, up to the cumulative rounding
  // (at most one 10 nm unit per footprint node).
  scm::Model m = dlrA(0.01, 0.6, 0.6);  // node (30, 30) at the origin
  m.options.deformation.erosion = false;
  scm::World w;
  scm::addBody(m, w, scm::BodyModel("probe", scm::makeProbe(0.15, 0.05, 256, 0.005), 0.46, 0.005));
  scm::Pose p;
  p.position = {0, 0, 0};
  const scm::PrescribedResult r =
      scm::runPrescribed(m, w, {scm::Trajectory::constant(p, {0, 0, -0.1}, Eigen::Vector3d::Zero())}, 0.1, 3);
  const double tol = double(r.series[0].back().nodes) + 1;
  std::int64_t rim = 0;
  w.terrain.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) {
    if (u <= 0) return;
    rim += u;
    const std::int64_t a = i - 30, b = j - 30;
    EXPECT_NEAR(u, w.terrain.offset(30 - a, j), tol) << a << "," << b;
    EXPECT_NEAR(u, w.terrain.offset(i, 30 - b), tol) << a << "," << b;
    EXPECT_NEAR(u, w.terrain.offset(30 + b, 30 + a), tol) << a << "," << b;
  });
  EXPECT_GT(rim, 0);
  EXPECT_EQ(w.terrain.sumUnits(), 0);
}

TEST(DepositionRoomCap, TheDrawbarPullNoLongerDependsOnTheStep) {
  // A wheel at a prescribed axle height on dry sand (r 0.15 m, b 0.1 m, slip 0.2, 0.1 m/s,
  // Janosi-Hanamoto, deposition and erosion), mean Fx over 3-5 s at dt 1e-2 and 1e-3 s. The
  // paper's rule lets one step's deposit fill a border node past the room the wheel leaves,
  // and the next step finds that soil in contact: more area, more shear, a larger pull the
  // longer the step (about 1.7x here). Capped at the room, the two steps agree.
  auto pull = [](bool cap, double dt) {
    scm::Model m = scm::testing::drySandTerrain(0.005, 241, 81, -0.6, -0.2);
    m.options.contact.frictionModel = scm::kernels::FrictionModel::JanosiHanamoto;
    m.options.deformation.depositionRoomCap = cap;
    scm::World w;
    scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 20), 0.46, 0.005));
    scm::Pose p;
    p.position = {-0.4, 0.0, 0.15};
    const int steps = int(std::lround(5.0 / dt));
    const scm::PrescribedResult r = scm::runPrescribed(
        m, w, {scm::Trajectory::lowered(p, {0.1, 0, 0}, {0, scm::drivenWheelOmega(0.15, 0.1, 0.2), 0}, 0.132, 0.05)}, dt,
        steps);
    double sum = 0.0;
    int count = 0;
    for (const scm::PrescribedSample& s : r.series[0])
      if (s.time >= 3.0 - 1e-9) sum += s.wrench.force.x(), ++count;
    return sum / count;
  };
  const double capped10 = pull(true, 1e-2), capped1 = pull(true, 1e-3);
  const double paper10 = pull(false, 1e-2), paper1 = pull(false, 1e-3);
  std::printf("pull at dt 1e-2 / 1e-3 s: room cap %.2f / %.2f N, the paper's rule %.2f / %.2f N\n", capped10, capped1,
              paper10, paper1);
  EXPECT_GT(paper10 / paper1, 1.3);  // the case shows the effect
  EXPECT_NEAR(capped10 / capped1, 1.0, 0.15);
  EXPECT_GT(capped1, 0.0);
}
