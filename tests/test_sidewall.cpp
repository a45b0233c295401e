// Sidewall bulldozing (kernels/sidewall.hpp): Hegedus' passive pressure on faces the vertical
// rays cannot see, against its closed form on a vertical blade pushed sideways into flat soil.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kernels/sidewall.hpp"

namespace {

using scm::kernels::SidewallFace;

// A flat soil window: nx x ny nodes at spacing d from (x0, y0), all at height h.
scm::kernels::Window flatWindow(int nx, int ny, double d, double x0, double y0) {
  scm::kernels::Window w;
  w.nx = nx, w.ny = ny, w.d = d, w.x0 = x0, w.y0 = y0;
  return w;
}

// A vertical blade in the plane y = 0 from x = 0 to L, from z = -H up to z = top, its outward
// normal +y (it pushes soil toward +y): two triangles.
std::vector<SidewallFace> blade(double L, double H, double top) {
  const Eigen::Vector3d a(0, 0, -H), b(L, 0, -H), c(L, 0, top), e(0, 0, top), n(0, 1, 0);
  return {SidewallFace{{a, b, c}, n}, SidewallFace{{a, c, e}, n}};
}

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

TEST(Sidewall, HegedusCoefficientsForAFrictionlessClayAreTwoAndOne) {
  // phi = 0: Xc = 45 deg, D1 = cot 45 + tan 45 = 2, D2 = cot 45 + cot^2 45 / cot 0 = 1.
  const scm::kernels::SidewallSoil s = scm::kernels::sidewallSoil(1000, 0.0, 15000, 0.01);
  EXPECT_DOUBLE_EQ(s.d1, 2.0);
  EXPECT_DOUBLE_EQ(s.d2, 1.0);
  // phi = 30 deg: Xc = 30 deg, D1 = sqrt 3 + tan 60 = 2 sqrt 3, D2 = sqrt 3 + 3 tan 30 = 2 sqrt 3.
  const scm::kernels::SidewallSoil t = scm::kernels::sidewallSoil(1000, 30 * kDeg, 15000, 0.01);
  EXPECT_NEAR(t.d1, 2 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(t.d2, 2 * std::sqrt(3.0), 1e-12);
}

TEST(Sidewall, ABladePushedSidewaysCarriesHegedusForceAsItsDisplacementBuildsUp) {
  const double L = 0.08, H = 0.02, c = 1040, gamma = 15700, K = 0.025, phi = 28 * kDeg;
  const double v = 0.01, dt = 0.01;
  const scm::kernels::SidewallSoil soil = scm::kernels::sidewallSoil(c, phi, gamma, K);
  const scm::kernels::Window win = flatWindow(20, 12, 0.01, -0.05, -0.05);
  const std::vector<double> h(win.size(), 0.0);
  const std::vector<SidewallFace> faces = blade(L, H, 0.05);
  scm::kernels::BodyMotion motion;
  motion.reference = Eigen::Vector3d(0, 0, 0.05);
  motion.velocity = Eigen::Vector3d(0, v, 0);
  scm::kernels::SidewallState state;
  scm::kernels::SidewallScratch scratch;
  // Hegedus per unit width, over the blade's length: R L = D1 (c H + D2 gamma H^2 / 2) L.
  const double full = soil.d1 * (c * H + soil.d2 * gamma * H * H / 2) * L;
  // The centre of pressure's depth below the surface: int p z dz / int p dz.
  const double zp = (c * H * H / 2 + soil.d2 * gamma * H * H * H / 3) / (c * H + soil.d2 * gamma * H * H / 2);
  for (int step = 1; step <= 30; ++step) {
    const scm::kernels::SidewallResult r = scm::kernels::sidewallForces(faces, win, h, soil, motion, dt, state, scratch);
    const double expected = full * (1 - std::exp(-step * v * dt / K));
    EXPECT_NEAR(r.total.force.y(), -expected, 1e-12 * full) << step;
    EXPECT_NEAR(r.total.force.x(), 0.0, 1e-12 * full);
    EXPECT_NEAR(r.total.force.z(), 0.0, 1e-12 * full);
    EXPECT_NEAR(r.area, L * H, 1e-15);
    EXPECT_EQ(r.faces, 2u);
    // Moment about the reference 0.05 m above the surface: (x_p - ref) x F with F along -y,
    // x_p = (L/2, 0, -zp): M_x = (z_p - z_ref) ... = -(-zp - 0.05) * F_y, M_z = (L/2) F_y.
    EXPECT_NEAR(r.total.moment.x(), -(-zp - 0.05) * r.total.force.y(), 1e-12 * full);
    EXPECT_NEAR(r.total.moment.z(), 0.5 * L * r.total.force.y(), 1e-12 * full);
  }
}

TEST(Sidewall, ABladeDrawingBackOrSlidingAlongItsFaceCarriesNothing) {
  const scm::kernels::SidewallSoil soil = scm::kernels::sidewallSoil(1040, 28 * kDeg, 15700, 0.025);
  const scm::kernels::Window win = flatWindow(20, 12, 0.01, -0.05, -0.05);
  const std::vector<double> h(win.size(), 0.0);
  const std::vector<SidewallFace> faces = blade(0.08, 0.02, 0.05);
  scm::kernels::BodyMotion motion;
  scm::kernels::SidewallState state;
  scm::kernels::SidewallScratch scratch;
  // Sliding along its own plane and sinking: nothing pushes the soil beside it.
  motion.velocity = Eigen::Vector3d(0.1, 0, -0.01);
  for (int k = 0; k < 5; ++k)
    EXPECT_EQ(scm::kernels::sidewallForces(faces, win, h, soil, motion, 0.01, state, scratch).total.force.norm(), 0.0);
  // Pushed for 10 steps, then drawn back at the same speed: the force falls as j does and is
  // gone after 10 steps back.
  motion.velocity = Eigen::Vector3d(0, 0.01, 0);
  double pushed = 0;
  for (int k = 0; k < 10; ++k)
    pushed = scm::kernels::sidewallForces(faces, win, h, soil, motion, 0.01, state, scratch).total.force.norm();
  ASSERT_GT(pushed, 0.0);
  motion.velocity = Eigen::Vector3d(0, -0.01, 0);
  double last = pushed;
  for (int k = 1; k <= 10; ++k) {
    const double f = scm::kernels::sidewallForces(faces, win, h, soil, motion, 0.01, state, scratch).total.force.norm();
    EXPECT_LT(f, last) << k;
    last = f;
  }
  EXPECT_NEAR(last, 0.0, 1e-12 * pushed);
  // A blade held out of the soil: no face below the soil beside it.
  motion.velocity = Eigen::Vector3d(0, 0.01, 0);
  const std::vector<SidewallFace> above = blade(0.08, -0.01, 0.05);  // its lowest edge 1 cm above the surface
  const scm::kernels::SidewallResult r = scm::kernels::sidewallForces(above, win, h, soil, motion, 0.01, state, scratch);
  EXPECT_EQ(r.faces, 0u);
  EXPECT_EQ(r.total.force.norm(), 0.0);
}

TEST(Sidewall, TheSoilBesideTheFaceSetsItsDepthNotTheRutUnderIt) {
  // Soil at 0 for y > 0 and lowered by 1.5 cm for y <= 0 (a rut the body sits in): a blade at
  // y = 0 facing +y meets the soil at 0 beside it, a blade facing -y the rut's floor.
  const scm::kernels::SidewallSoil soil = scm::kernels::sidewallSoil(1040, 28 * kDeg, 15700, 0.025);
  const scm::kernels::Window win = flatWindow(20, 12, 0.01, -0.05, -0.055);
  std::vector<double> h(win.size(), 0.0);
  for (int lj = 0; lj < win.ny; ++lj)
    for (int li = 0; li < win.nx; ++li)
      if (win.y(lj) <= 0) h[win.index(li, lj)] = -0.015;
  scm::kernels::BodyMotion motion;
  scm::kernels::SidewallState s1, s2;
  scm::kernels::SidewallScratch scratch;
  std::vector<SidewallFace> out = blade(0.08, 0.02, 0.05), in = out;
  for (SidewallFace& f : in) f.n = -f.n;
  motion.velocity = Eigen::Vector3d(0, 0.01, 0);
  const double a = scm::kernels::sidewallForces(out, win, h, soil, motion, 0.01, s1, scratch).area;
  motion.velocity = -motion.velocity;
  const double b = scm::kernels::sidewallForces(in, win, h, soil, motion, 0.01, s2, scratch).area;
  EXPECT_NEAR(a, 0.08 * 0.02, 1e-12);
  EXPECT_NEAR(b, 0.08 * 0.005, 1e-12);
}

TEST(Sidewall, TheSoilABladePushesMovesWithItWhateverTheGrid) {
  // The blade advances through the soil (its faces moved each step, not only given a speed):
  // the force follows j = v t on any grid, not restarting when the blade reaches the next row.
  const double L = 0.08, H = 0.02, K = 0.025, v = 0.1, dt = 0.01;
  const scm::kernels::SidewallSoil soil = scm::kernels::sidewallSoil(1040, 28 * kDeg, 15700, K);
  const double full = soil.d1 * (1040 * H + soil.d2 * 15700 * H * H / 2) * L;
  for (double d : {0.005, 0.002, 0.0013}) {
    const int nx = int(0.2 / d), ny = int(0.1 / d);
    const scm::kernels::Window win = flatWindow(nx, ny, d, -0.05, -0.0303);
    const std::vector<double> h(win.size(), 0.0);
    scm::kernels::BodyMotion motion;
    motion.velocity = Eigen::Vector3d(0, v, 0);
    scm::kernels::SidewallState state;
    scm::kernels::SidewallScratch scratch;
    for (int step = 1; step <= 40; ++step) {  // 4 cm: up to 30 rows of nodes
      std::vector<SidewallFace> faces = blade(L, H, 0.05);
      for (SidewallFace& f : faces)
        for (Eigen::Vector3d& p : f.p) p.y() += step * v * dt;
      const scm::kernels::SidewallResult r = scm::kernels::sidewallForces(faces, win, h, soil, motion, dt, state, scratch);
      EXPECT_NEAR(r.total.force.y(), -full * (1 - std::exp(-step * v * dt / K)), 1e-12 * full) << d << " " << step;
    }
  }
}
