// The C++ API (api/scm/scm.hpp): a Simulation gives what the engine gives when driven the
// same way, refuses bad calls with InputError, and its queries agree with the engine's state.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <scm/scm.hpp>

#include "engine/errors.hpp"
#include "engine/step.hpp"
#include "engine/world.hpp"
#include "test_support.hpp"

namespace {

using scm::testing::contains;
using scm::testing::inputErrorOf;

scm::Soil drySand() { return scm::Simulation::readSoil(SCM_SOURCE_DIR "/datasets/soils/dry-sand.json"); }

const scm::TerrainOptions kTerrain{.spacing = 0.01, .size = {0.8, 0.4}, .origin = {-0.4, -0.2}};

TEST(Api, APressedWheelCarriesItsLoadAndLeavesARut) {
  scm::Simulation sim(drySand(), kTerrain);
  const int wheel = sim.addBody("wheel", scm::makeWheel(0.15, 0.1, 360, 10));
  EXPECT_EQ(sim.wrench(wheel).force.norm(), 0.0);  // no step yet
  for (int k = 1; k <= 20; ++k) {  // down to 2 cm at 1 mm a step
    sim.setPose(wheel, {0.0, 0.0, 0.15 - 0.001 * k}, Eigen::Quaterniond::Identity());
    sim.setTwist(wheel, {0.0, 0.0, -0.1}, {0.0, 0.0, 0.0});
    sim.step(0.01);
  }
  const scm::BodyWrench w = sim.wrench(wheel);
  EXPECT_GT(w.force.z(), 50.0);                       // the soil pushes up
  EXPECT_LT(std::abs(w.force.x()), 0.05 * w.force.z());  // symmetric contact: no net drag
  EXPECT_NEAR(w.maxSinkage, 0.02, 0.002);
  EXPECT_GT(w.area, 0.0);
  EXPECT_NEAR(sim.time(), 0.2, 1e-12);
  EXPECT_NEAR(sim.height(0.0, 0.0), -0.02, 0.002);  // the rut under the wheel's lowest point
  EXPECT_DOUBLE_EQ(sim.height(-0.35, 0.15), 0.0);   // untouched far away
}

TEST(Api, GivesTheSameForcesAsTheEngineDrivenDirectly) {
  scm::Simulation sim(drySand(), kTerrain);
  const int wheel = sim.addBody("wheel", scm::makeWheel(0.15, 0.1, 360, 10));
  scm::Model m = sim.model();
  scm::World w;
  scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 360, 10), 0.5, 0.01));
  for (int k = 1; k <= 30; ++k) {
    const Eigen::Vector3d p(0.002 * k, 0.0, 0.15 - 0.0008 * k);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.02 * k, Eigen::Vector3d::UnitY()));
    sim.setPose(wheel, p, q);
    sim.setTwist(wheel, {0.2, 0.0, -0.08}, {0.0, 2.0, 0.0});
    sim.step(0.01);
    w.bodies[0].setPose(scm::Pose{p, q});
    w.bodies[0].setTwist(scm::Twist{{0.2, 0.0, -0.08}, {0.0, 2.0, 0.0}});
    scm::step(m, w, 0.01);
    ASSERT_EQ(sim.wrench(wheel).force, w.contacts[0].contact.total.force) << k;
    ASSERT_EQ(sim.wrench(wheel).moment, w.contacts[0].contact.total.moment) << k;
  }
  EXPECT_GT(sim.wrench(wheel).force.z(), 0.0);
}

TEST(Api, RefusesBadCallsNamingWhatIsWrong) {
  std::string e = inputErrorOf([] { scm::Simulation(drySand(), {.spacing = 0.0}); });
  EXPECT_TRUE(contains(e, "terrain.spacing")) << e;
  e = inputErrorOf([] { scm::Simulation(drySand(), {.spacing = 0.01, .size = {-1.0, 1.0}}); });
  EXPECT_TRUE(contains(e, "terrain.size[0]")) << e;
  scm::Soil bad = drySand();
  bad.n = -1.0;
  e = inputErrorOf([&] { scm::Simulation(bad, kTerrain); });
  EXPECT_TRUE(contains(e, "soil.n")) << e;
  e = inputErrorOf([] { scm::Simulation(drySand(), {.spacing = 0.01, .dem = "/nonexistent/dem.tif"}); });
  EXPECT_TRUE(contains(e, "dem.tif") && contains(e, "not found")) << e;

  scm::Simulation sim(drySand(), kTerrain);
  e = inputErrorOf([&] { sim.setPose(3, {0, 0, 0}, Eigen::Quaterniond::Identity()); });
  EXPECT_TRUE(contains(e, "no such body")) << e;
  const int b = sim.addBody("probe", scm::makeProbe(0.1, 0.05, 64, 0.01));
  e = inputErrorOf([&] { sim.setPose(b, {std::nan(""), 0, 0}, Eigen::Quaterniond::Identity()); });
  EXPECT_TRUE(contains(e, "pose")) << e;
  e = inputErrorOf([&] { sim.step(0.0); });
  EXPECT_TRUE(contains(e, "dt")) << e;
  e = inputErrorOf([&] { sim.addBody("p2", scm::makeProbe(0.1, 0.05, 64, 0.01), -1.0); });
  EXPECT_TRUE(contains(e, "mu")) << e;
}

TEST(Api, ABaseFromAGeoTiffIsTheSurfaceBeforeAnyContact) {
  scm::Simulation sim(drySand(), {.spacing = 0.01, .size = {1.0, 1.0}, .origin = {-0.5, -0.5},
                                  .dem = SCM_SOURCE_DIR "/datasets/dem/ridge-utm33n.tif",
                                  .demOffset = {-431001.0, -4582001.0}, .demZOffset = -1350.0});
  // scripts/make_geotiff.py's ridge, 6 cm high at x = 0.3 m (Float32 pixels: ~1e-4 m).
  const double top = 0.06 + 0.005 * std::sin(2 * std::numbers::pi * 0.3 / 0.35);
  EXPECT_NEAR(sim.height(0.3, 0.0), top, 1e-3);
  EXPECT_LT(sim.height(-0.4, 0.0), 0.01);
}

}  // namespace

TEST(Api, SoilMapsLayASoilThatCarriesTheSameWheelHigher) {
  // The same wheel pressed with the same force path on dry sand and on LETE sand laid by a
  // polygon under it: on the stiffer soil it carries more at the same depth.
  const scm::Soil lete = scm::Simulation::readSoil(SCM_SOURCE_DIR "/datasets/soils/lete-sand.json");
  double fz[2];
  for (int mapped = 0; mapped < 2; ++mapped) {
    scm::Simulation sim(drySand(), kTerrain);
    if (mapped) {
      const int s = sim.addSoil("lete", lete);
      EXPECT_EQ(s, 1);
      sim.laySoil(s, {{-0.2, -0.1}, {0.2, -0.1}, {0.2, 0.1}, {-0.2, 0.1}});
      EXPECT_EQ(sim.soilAt(0.0, 0.0), 1);
      EXPECT_EQ(sim.soilAt(0.3, 0.0), 0);
    }
    const int wheel = sim.addBody("wheel", scm::makeWheel(0.15, 0.1, 360, 10));
    for (int k = 1; k <= 10; ++k) {
      sim.setPose(wheel, {0.0, 0.0, 0.15 - 0.001 * k}, Eigen::Quaterniond::Identity());
      sim.step(0.01);
    }
    fz[mapped] = sim.wrench(wheel).force.z();
  }
  EXPECT_GT(fz[1], 2.0 * fz[0]);
  scm::Simulation sim(drySand(), kTerrain);
  EXPECT_TRUE(contains(inputErrorOf([&] { sim.addSoil("x", lete, 0.01, 3); }), "soils['x'].over"));
  scm::Soil bad = lete;
  bad.n = 7;
  EXPECT_TRUE(contains(inputErrorOf([&] { sim.addSoil("bad", bad); }), "soils['bad'].n"));
  EXPECT_TRUE(contains(inputErrorOf([&] { sim.laySoil(0, {{0, 0}, {1, 0}}); }), "laySoil.polygon"));
  EXPECT_TRUE(contains(inputErrorOf([&] { sim.laySoil(5, {{0, 0}, {1, 0}, {1, 1}}); }), "laySoil.soil"));
}
