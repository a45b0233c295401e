// Slip sweeps on the single-wheel rig (issue 4): drawbar pull rises with slip and levels
// off and torque rises, for a cylindrical and a grousered wheel; the grousers' force
// oscillation shows in the min-max band.
#include <gtest/gtest.h>

#include <numbers>

#include "engine/mesh_generators.hpp"
#include "scenarios/slip_sweep.hpp"
#include "test_models.hpp"

namespace {

scm::Model drySandModel() {
  scm::Model m = scm::testing::drySandTerrain(0.005, 241, 81, -0.3, -0.2);
  m.options.contact.frictionModel = scm::kernels::FrictionModel::JanosiHanamoto;
  return m;
}

std::vector<scm::SweepPoint> sweep(const scm::TriangleMesh& mesh) {
  scm::RigSpec rig;
  rig.mass = 100 / 9.81;
  rig.speed = 0.1;
  rig.startX = -0.1;
  return scm::runSlipSweep(drySandModel(), {mesh, 0.53, 0.005}, rig, {0.05, 0.2, 0.5, 0.8}, 0.01, 600, 4.0);
}

void expectRiseAndLevel(const std::vector<scm::SweepPoint>& s, const char* what) {
  for (std::size_t k = 1; k < s.size(); ++k) {
    EXPECT_GT(s[k].drawbarPull, s[k - 1].drawbarPull) << what << " slip " << s[k].slip;
    // The torque rises while the shear builds up (j ~ K); once it saturates (j >> K at high
    // slip, Janosi-Hanamoto) it levels off: from 0.5 to 0.8 the grousered wheel's changes by
    // about 1 %, either way.
    if (s[k].slip <= 0.5)
      EXPECT_GT(s[k].torque, s[k - 1].torque) << what << " slip " << s[k].slip;
    else
      EXPECT_GT(s[k].torque, 0.97 * s[k - 1].torque) << what << " slip " << s[k].slip;
  }
  const double first = (s[1].drawbarPull - s[0].drawbarPull) / (s[1].slip - s[0].slip);
  const double last = (s[3].drawbarPull - s[2].drawbarPull) / (s[3].slip - s[2].slip);
  EXPECT_LT(last, first) << what << ": pull does not level off";
}

}  // namespace

TEST(SlipSweep, CylindricalAndGrouseredWheelsRiseAndLevelOff) {
  const auto plain = sweep(scm::makeWheel(0.15, 0.1, 720, 20));
  // 12 grousers 10 mm high and 10 mm thick: at least 2 grid spacings (thinner ones alias, §3).
  const auto grousered = sweep(scm::makeGrouserWheel(0.15, 0.1, 720, 20, 12, 0.01, 0.01));
  for (std::size_t k = 0; k < plain.size(); ++k)
    std::printf("slip %.2f: cylinder pull %.2f N [%.2f, %.2f], torque %.3f; grousers pull %.2f N [%.2f, %.2f], "
                "torque %.3f\n",
                plain[k].slip, plain[k].drawbarPull, plain[k].drawbarPullMin, plain[k].drawbarPullMax, plain[k].torque,
                grousered[k].drawbarPull, grousered[k].drawbarPullMin, grousered[k].drawbarPullMax,
                grousered[k].torque);
  expectRiseAndLevel(plain, "cylinder");
  expectRiseAndLevel(grousered, "grousers");
  // The grousers make the pull oscillate: a wider band than the cylinder's at every slip.
  for (std::size_t k = 0; k < plain.size(); ++k)
    EXPECT_GT(grousered[k].drawbarPullMax - grousered[k].drawbarPullMin,
              plain[k].drawbarPullMax - plain[k].drawbarPullMin) << plain[k].slip;
}
