// The vertical force the footprint predicts for the next step (kernels/vertical_response.hpp)
// against the force the next step finds, on a wheel rolling on the rig.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/mesh_generators.hpp"
#include "scenarios/rig.hpp"
#include "engine/step.hpp"
#include "test_models.hpp"

namespace {

struct Case {
  double d, dt;
};

// Rolls a wheel (dry sand, Bekker's assumptions, 0.05 m/s) for `seconds`, then, on the terrain
// as it stands, poses the wheel one step on at heights dz about where it is, finds its
// footprint and forces there, and returns the largest gap between the predicted and the
// found vertical force [N] over dz.
double worstGap(const Case& c, double seconds, const std::vector<double>& moves, double* stiffness) {
  scm::Model m = scm::testing::bekkerWheelTerrain(c.d);
  scm::World w;
  scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 20), std::tan(m.soil.phi), 0.005));
  scm::RigSpec rig;
  rig.mass = 100.0 / 9.81;
  rig.speed = 0.05;
  rig.startX = -0.1;
  scm::RigRun run(m, w, rig, c.dt);
  for (int i = 0; i < int(std::lround(seconds / c.dt)); ++i) run.step();
  const double Fz = w.contacts[0].contact.total.force.z();
  const scm::kernels::VerticalResponse& resp = run.response(0);
  *stiffness = resp.stiffness();
  const scm::Pose now = w.bodies[0].pose();
  const scm::Twist twist = w.bodies[0].twist();
  double worst = 0.0;
  for (double dz : moves) {
    scm::Pose p = now;
    p.position += Eigen::Vector3d(twist.linear.x() * c.dt, 0.0, dz);
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(twist.angular.y() * c.dt, Eigen::Vector3d::UnitY())) * p.orientation;
    // The next step's footprint and forces at that pose (the terrain is only read).
    w.bodies[0].setPose(p);
    w.bodies[0].setTwist(twist);
    w.dt = c.dt;
    scm::detectFootprint(m, w, 0);
    scm::contactForces(m, w, 0);
    const double found = w.contacts[0].contact.total.force.z();
    const double predicted = std::max(0.0, Fz + resp.change(dz));
    std::printf("  d %.4f dt %.0e dz %+8.1f um: predicted %7.2f N, found %7.2f N\n", c.d, c.dt, 1e6 * dz, predicted, found);
    worst = std::max(worst, std::abs(predicted - found));
  }
  return worst;
}

}  // namespace

TEST(VerticalResponse, PredictsTheNextStepsForceOfARollingWheel) {
  // Over moves of a few times what a step takes (the slide moves ~1-30 um a step; the force
  // changes by up to the whole load over them), the force the next step finds is within 10 %
  // of the load of the prediction (1.7-8.2 N of 100 N when written). A stiffness from the
  // sinkage ((n + 1/2) W / z ~ 8 kN/m) misses the one-step stiffness (2-3e5 N/m) 25-fold:
  // the chatter that was.
  for (const Case c : {Case{0.005, 0.01}, Case{0.0025, 0.01}, Case{0.005, 0.001}}) {
    double k = 0.0;
    const double worst = worstGap(c, 6.0, {-40e-6, -10e-6, 0.0, 10e-6, 40e-6}, &k);
    std::printf("d %.4f dt %.0e: worst gap %.2f N, tangent stiffness %.3g N/m\n", c.d, c.dt, worst, k);
    EXPECT_LT(worst, 10.0);
    EXPECT_GT(k, 1e4);
  }
}
