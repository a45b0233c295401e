// The MuJoCo rover's suspension (scenarios/mujoco_rover.hpp): its MJCF is MuJoCo's to load,
// it weighs what the spec says, and standing on soil it loads its six wheels alike.
#ifdef SCM_HAVE_MUJOCO
#include "scenarios/mujoco_rover.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "engine/mesh_generators.hpp"
#include "test_models.hpp"

namespace scm {
namespace {

// The tethered rover's layout (rover-drawbar-dlr-d.json): 100 kg, wheels 0.285 m x 0.12 m.
MujocoRoverSpec exoMarsLike() {
  MujocoRoverSpec s;
  s.rig.mass = 100.0;
  s.rig.radius = 0.1425;
  s.rig.width = 0.12;
  s.rig.wheelOffsets = {{0.35, -0.3}, {0.0, -0.3}, {-0.35, -0.3}, {0.35, 0.3}, {0.0, 0.3}, {-0.35, 0.3}};
  s.rig.startX = -0.2;
  s.rig.startZ = s.rig.radius;
  return s;
}

// DLR-D on a 10 mm grid around the rover (y shifted a quarter cell: no wheel side on a grid line).
// Standing still, with compaction memory: a wheel at rest on purely plastic soil meets a
// force that falls from its load to nothing when it rises by a micrometre, which no explicit
// coupling holds (docs/model.md, "MuJoCo rover"); Wong's elastic reloading (A_u assumed,
// 5e9 Pa/m^2, as in test_compaction.cpp) gives it a finite unloading stiffness. Pressure only:
// the geometry's load sharing is the point here.
Model roverGround() {
  Model m;
  m.soil = testing::dlrD();
  m.soil.reloadAu = 5e9;
  m.grid = gridOver(0.01, {1.6, 1.0}, {-1.0, -0.5025});
  m.options.deformation.compactionMemory = true;
  m.options.contact.friction = false;
  m.options.contact.bulldozing = false;
  m.options.deformation.deposition = false;
  m.options.deformation.erosion = false;
  for (int k = 0; k < 6; ++k) m.bodies.emplace_back("wheel", makeWheel(0.1425, 0.12, 360, 12), 0.58, 0.005);
  return m;
}

TEST(MujocoRover, StandingOnSoilItsWeightIsCarriedBySixEqualLoads) {
  MujocoRoverSpec spec = exoMarsLike();
  spec.rig.speed = 0.0;  // held still by the tether, the wheels not turning
  spec.rig.rampTime = 0.3;
  const Model m = roverGround();
  World w = makeWorld(m);
  MujocoRoverRun run(m, w, spec, 0.001);
  std::vector<RigWheelSample> wheels, mean(6);
  const int steps = 1500, window = 300;
  for (int i = 0; i < steps; ++i) {
    run.step(&wheels);
    if (i >= steps - window)
      for (std::size_t k = 0; k < 6; ++k) mean[k].verticalForce += wheels[k].verticalForce / window;
  }
  const double weight = spec.rig.mass * spec.rig.gravity;
  double total = 0.0;
  for (const auto& wk : mean) total += wk.verticalForce;
  EXPECT_NEAR(total / weight, 1.0, 0.005);  // the MJCF's masses add up to rig.mass, at rest
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(mean[k].verticalForce / (weight / 6), 1.0, 0.01) << "wheel " << k;
  EXPECT_NEAR(run.state().pitch, 0.0, 1e-3);
  EXPECT_NEAR(run.state().roll, 0.0, 1e-3);
}

TEST(MujocoRover, TheMjcfNamesEveryWheelAndIsRefusedForAnythingButThreeWheelsASide) {
  MujocoRoverSpec spec = exoMarsLike();
  const std::string xml = roverMjcf(spec, 0.001);
  for (int k = 0; k < 6; ++k) EXPECT_NE(xml.find("name=\"wheel_" + std::to_string(k) + "\""), std::string::npos) << k;
  EXPECT_NE(xml.find("polycoef=\"0 -1 0 0 0\""), std::string::npos);  // the differential
  EXPECT_EQ(xml.find("steer_"), std::string::npos);                  // straight: no steering joints
  spec.drive = RoverDrive::Free;
  spec.turnRadius = 1.5;
  EXPECT_NE(roverMjcf(spec, 0.001).find("joint=\"steer_0\""), std::string::npos);
  spec.rig.wheelOffsets.pop_back();
  EXPECT_THROW(roverMjcf(spec, 0.001), std::invalid_argument);
  spec = exoMarsLike();
  spec.rig.wheelOffsets[5].y() = -0.3;  // four on one side
  EXPECT_THROW(roverMjcf(spec, 0.001), std::invalid_argument);
  spec = exoMarsLike();
  spec.wheelMass = 20.0;  // the links weigh more than the rover
  EXPECT_THROW(roverMjcf(spec, 0.001), std::invalid_argument);
}

}  // namespace
}  // namespace scm
#endif
