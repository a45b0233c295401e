// kernels::contactForces (docs/equations.md §4 eq (4), §5 eqs (5)-(7)) on hand-built footprints whose
// area, height, normal, undisturbed level and centrality are known, against the formulas
// evaluated here; and a rigid wheel pressed into flat soil through the engine, against the
// Bekker integral over the chord.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <vector>

#include "tests/test_models.hpp"
#include "engine/body_state.hpp"
#include "engine/mesh_generators.hpp"
#include "engine/model.hpp"
#include "engine/step.hpp"
#include "engine/world.hpp"
#include "kernels/contact_forces.hpp"
#include "kernels/footprint.hpp"
#include "kernels/patches.hpp"

namespace scm::kernels {
namespace {

constexpr double kPi = std::numbers::pi;

// DLR soil simulant A (datasets/soils/dlr-a.json) with its cohesion, mu = tan phi.
ContactSoil dlrA() {
  const Soil soil = scm::testing::dlrA();
  return contactSoil(soil, std::tan(soil.phi), 0.005);
}

ContactSwitches only(bool bulldozing, bool friction, PressureDirection dir = PressureDirection::Normal) {
  ContactSwitches sw;
  sw.direction = dir;
  sw.bulldozing = bulldozing;
  sw.friction = friction;
  return sw;
}

// A hand-built footprint: nodes with given area, body height, normal and h0.
struct Scene {
  FootprintField f;
  PatchSet ps;
  std::vector<double> gamma, pressure;
  std::vector<Eigen::Vector3d> force;

  Scene(int nx, int ny, double d, double x0 = 0.3, double y0 = -0.2) {
    Window w;
    w.nx = nx;
    w.ny = ny;
    w.d = d;
    w.x0 = x0;
    w.y0 = y0;
    f.resize(w);
    std::fill(f.area.begin(), f.area.end(), 0.0);
    std::fill(f.contour.begin(), f.contour.end(), 0.0);
    std::fill(f.h0.begin(), f.h0.end(), 0.0);
    std::fill(f.h.begin(), f.h.end(), 0.0);
    std::fill(f.zcell.begin(), f.zcell.end(), 1.0);
    std::fill(f.ncell.begin(), f.ncell.end(), Eigen::Vector3d(0, 0, -1));
    gamma.assign(w.size(), 1.0);
    pressure.assign(w.size(), -1.0);
    force.assign(w.size(), Eigen::Vector3d::Constant(-1.0));
  }
  std::size_t at(int li, int lj) const { return f.win.index(li, lj); }
  void node(int li, int lj, double area, double zcell, const Eigen::Vector3d& nu, double contour = 0.0) {
    const std::size_t k = at(li, lj);
    f.area[k] = area;
    f.zcell[k] = zcell;
    f.ncell[k] = nu;
    f.contour[k] = contour;
  }
  // A full rectangle of nodes [li0, li0+nx) x [lj0, lj0+ny) whose boundary cells carry the
  // rectangle's edges, so U = 2 (lx + ly) and b* = lx ly / (lx + ly).
  template <class Z>
  void rectangle(int li0, int lj0, int nx, int ny, Z zcell, const Eigen::Vector3d& nu) {
    const double d = f.win.d;
    for (int lj = lj0; lj < lj0 + ny; ++lj)
      for (int li = li0; li < li0 + nx; ++li) {
        double c = 0.0;
        if (li == li0) c += d;
        if (li == li0 + nx - 1) c += d;
        if (lj == lj0) c += d;
        if (lj == lj0 + ny - 1) c += d;
        node(li, lj, d * d, zcell(f.win.x(li), f.win.y(lj)), nu, c);
      }
  }
  Eigen::Vector3d position(std::size_t k) const { return {f.win.x(f.win.li(k)), f.win.y(f.win.lj(k)), f.zcell[k]}; }
  ContactResult run(const ContactSoil& s, const ContactSwitches& sw, const BodyMotion& m = BodyMotion{}) {
    labelPatches(f, ps);
    return contactForces(f, ps, gamma, s, sw, m, pressure, force);
  }
};

double bekker(const ContactSoil& s, double b, double z) { return z > 0 ? (s.kc / b + s.kphi) * std::pow(z, s.n) : 0.0; }

void expectVecNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol, const char* what) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], tol) << what << " component " << k;
}

TEST(ContactForces, FlatPlateIsVerticalBekker) {
  const double d = 0.01, z = 0.03;
  Scene sc(10, 8, d);
  sc.rectangle(2, 1, 6, 4, [&](double, double) { return -z; }, {0, 0, -1});
  const ContactSoil soil = dlrA();
  const double lx = 0.06, ly = 0.04, A = lx * ly, bstar = lx * ly / (lx + ly);  // 0.024 > b_min
  const double p = (soil.kc / bstar + soil.kphi) * std::pow(z, soil.n);          // eq (1)/(4), gamma = 1
  for (PressureDirection dir : {PressureDirection::Normal, PressureDirection::Vertical}) {
    const ContactResult r = sc.run(soil, only(true, true, dir));
    ASSERT_EQ(sc.ps.patches.size(), 1u);
    EXPECT_NEAR(sc.ps.patches[0].bstar, bstar, 1e-12);
    EXPECT_EQ(r.clampedPatches, 0u);
    EXPECT_NEAR(r.total.force.z(), p * A, 1e-9 * p * A);
    EXPECT_NEAR(r.total.force.x(), 0.0, 1e-12 * p * A);
    EXPECT_NEAR(r.total.force.y(), 0.0, 1e-12 * p * A);
    // At rest: no bulldozing, no friction.
    EXPECT_EQ(r.bulldozing.force.norm(), 0.0);
    EXPECT_EQ(r.friction.force.norm(), 0.0);
    for (std::uint32_t k : sc.ps.order) {
      EXPECT_NEAR(sc.pressure[k], p, 1e-9 * p);
      expectVecNear(sc.force[k], {0, 0, p * d * d}, 1e-9 * p * d * d, "node force");
    }
  }
}

TEST(ContactForces, CentralityScalesPressure) {
  const double d = 0.01;
  Scene sc(8, 8, d);
  sc.rectangle(1, 1, 5, 5, [&](double x, double y) { return -0.01 - 0.1 * (x - 0.3) - 0.05 * (y + 0.2); }, {0, 0, -1});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  for (double& g : sc.gamma) g = u(rng);
  const ContactSoil soil = dlrA();
  const ContactResult r = sc.run(soil, only(false, false));
  const double b = sc.ps.patches[0].bstar;
  ASSERT_NEAR(b, 0.05 * 0.05 / 0.1, 1e-12);
  double Fz = 0.0;
  for (std::uint32_t k : sc.ps.order) {
    const double p = sc.gamma[k] * bekker(soil, b, -sc.f.zcell[k]);  // eq (4)
    EXPECT_NEAR(sc.pressure[k], p, 1e-12 * p);
    Fz += p * d * d;
  }
  EXPECT_NEAR(r.total.force.z(), Fz, 1e-12 * Fz);
}

// Sinkage is measured from the undisturbed level h0 (docs/equations.md §4), not from the current soil;
// a node at or above h0 carries no pressure.
TEST(ContactForces, SinkageFromUndisturbedLevel) {
  const double d = 0.01;
  Scene sc(6, 3, d);
  const Eigen::Vector3d down(0, 0, -1);
  for (int li = 0; li < 6; ++li) sc.node(li, 1, d * d, -0.02, down, 0.01);
  sc.f.h0[sc.at(0, 1)] = 0.01;    // sinkage 0.03
  sc.f.h0[sc.at(1, 1)] = -0.005;  // 0.015
  sc.f.h0[sc.at(2, 1)] = -0.02;   // 0: no pressure
  sc.f.h0[sc.at(3, 1)] = -0.03;   // body above h0 (in deposited soil): none
  sc.f.h[sc.at(3, 1)] = 0.05;     // the current surface does not enter
  const ContactSoil soil = dlrA();
  const ContactResult r = sc.run(soil, only(false, false));
  const double b = sc.ps.patches[0].bstar;
  EXPECT_NEAR(sc.pressure[sc.at(0, 1)], bekker(soil, b, 0.03), 1e-9);
  EXPECT_NEAR(sc.pressure[sc.at(1, 1)], bekker(soil, b, 0.015), 1e-9);
  EXPECT_EQ(sc.pressure[sc.at(2, 1)], 0.0);
  EXPECT_EQ(sc.pressure[sc.at(3, 1)], 0.0);
  EXPECT_EQ(sc.force[sc.at(3, 1)].norm(), 0.0);
  const double expected = (bekker(soil, b, 0.03) + bekker(soil, b, 0.015) + 2 * bekker(soil, b, 0.02)) * d * d;
  EXPECT_NEAR(r.total.force.z(), expected, 1e-9 * expected);
}

// A plate tilted by beta: normal into the soil (sin b, 0, -cos b). Along the normal (eq 5)
// the pressure acts on the surface area a / cos b: vertical part p a, horizontal -p a tan b.
TEST(ContactForces, TiltedPlateCompactionComponent) {
  const double d = 0.01;
  const ContactSoil soil = dlrA();
  for (double betaDeg : {10.0, 30.0, 55.0, 85.0}) {
    const double beta = betaDeg * kPi / 180;
    const Eigen::Vector3d nu(std::sin(beta), 0, -std::cos(beta));
    Scene sc(9, 7, d);
    sc.rectangle(1, 1, 7, 5, [&](double x, double) { return -0.02 - 0.2 * (x - 0.3); }, nu);
    const ContactResult rn = sc.run(soil, only(false, false, PressureDirection::Normal));
    const double b = sc.ps.patches[0].bstar;
    // cos 85 < cos 80: the surface area is capped at a / cos 80 (docs/equations.md §5).
    const double asOverA = 1.0 / std::max(std::cos(beta), std::cos(80 * kPi / 180));
    double sumPA = 0.0;
    for (std::uint32_t k : sc.ps.order) sumPA += bekker(soil, b, -sc.f.zcell[k]) * d * d;
    ASSERT_GT(sumPA, 0.0);
    const Eigen::Vector3d expectedN = -sumPA * asOverA * nu;
    expectVecNear(rn.total.force, expectedN, 1e-9 * sumPA * asOverA, "normal direction");
    if (betaDeg < 80) {
      EXPECT_NEAR(rn.total.force.z(), sumPA, 1e-9 * sumPA) << betaDeg;
      EXPECT_NEAR(rn.total.force.x(), -sumPA * std::tan(beta), 1e-9 * sumPA * std::tan(beta)) << betaDeg;
    } else {
      EXPECT_LT(rn.total.force.z(), sumPA) << "capped area carries less than p a";
    }
    EXPECT_NEAR(rn.total.force.y(), 0.0, 1e-12 * sumPA);

    const ContactResult rv = sc.run(soil, only(false, false, PressureDirection::Vertical));
    expectVecNear(rv.total.force, {0, 0, sumPA}, 1e-9 * sumPA, "vertical direction");
  }
}

// Eq (6): bulldozing only where the surface point moves horizontally into the soil
// (v_h . nu_h > 0), with magnitude (c + p tan phi) as |nu_h|, against nu_h.
TEST(ContactForces, BulldozingOnlyIntoTheSoil) {
  const double d = 0.01, beta = 35 * kPi / 180;
  const Eigen::Vector3d nu(std::sin(beta), 0, -std::cos(beta));
  const ContactSoil soil = dlrA();
  Scene sc(8, 6, d);
  sc.rectangle(1, 1, 6, 4, [&](double x, double) { return -0.03 - 0.3 * (x - 0.3); }, nu);
  labelPatches(sc.f, sc.ps);
  const double b = sc.ps.patches[0].bstar;
  double expectedMag = 0.0;
  for (std::uint32_t k : sc.ps.order) {
    const double p = bekker(soil, b, -sc.f.zcell[k]);
    expectedMag += (soil.c + p * soil.tanPhi) * (d * d / std::cos(beta)) * std::sin(beta);
  }
  struct Case {
    Eigen::Vector3d v;
    bool bulldozes;
  } const cases[] = {
      {{0.1, 0, 0}, true},       // forwards, into the slanted face
      {{0.1, 0.3, -0.2}, true},  // still v_h . nu_h > 0
      {{-0.1, 0, 0}, false},     // away from it
      {{0, 0.2, 0}, false},      // sideways: v_h . nu_h = 0
      {{0, 0, -0.2}, false},     // straight down: no horizontal motion
  };
  for (const Case& c : cases) {
    BodyMotion m;
    m.velocity = c.v;
    const ContactResult r = sc.run(soil, only(true, false), m);
    if (c.bulldozes) {
      expectVecNear(r.bulldozing.force, {-expectedMag, 0, 0}, 1e-9 * expectedMag, "bulldozing");
    } else {
      EXPECT_EQ(r.bulldozing.force.norm(), 0.0) << c.v.transpose();
    }
    EXPECT_EQ(r.friction.force.norm(), 0.0);
    // The total includes the sinkage part unchanged.
    expectVecNear(r.total.force, r.sinkage.force + r.bulldozing.force, 1e-12 * expectedMag, "total");
  }
  // Switched off: none even when moving into the soil.
  BodyMotion m;
  m.velocity = {0.1, 0, 0};
  EXPECT_EQ(sc.run(soil, only(false, false), m).bulldozing.force.norm(), 0.0);

  // A flat plate has no horizontal normal: no bulldozing whatever the motion.
  Scene flat(6, 6, d);
  flat.rectangle(1, 1, 4, 4, [&](double, double) { return -0.02; }, {0, 0, -1});
  EXPECT_EQ(flat.run(soil, only(true, false), m).bulldozing.force.norm(), 0.0);
}

// The surface-point velocity includes omega x arm: spinning about z, only the nodes on one
// side of the reference move into the slanted face.
TEST(ContactForces, BulldozingUsesSurfacePointVelocity) {
  const double d = 0.01, beta = 40 * kPi / 180;
  const Eigen::Vector3d nu(std::sin(beta), 0, -std::cos(beta));
  const ContactSoil soil = dlrA();
  Scene sc(8, 9, d);
  sc.rectangle(1, 1, 6, 7, [&](double, double) { return -0.02; }, nu);
  BodyMotion m;
  m.reference = {sc.f.win.x(4), sc.f.win.y(4) + 0.5 * d, 0.1};  // between rows 4 and 5
  m.omega = {0, 0, 2.0};  // v = omega x arm = 2 (-arm_y, arm_x, 0): v_x > 0 where y < y_ref
  const ContactResult r = sc.run(soil, only(true, false), m);
  const double b = sc.ps.patches[0].bstar;
  const double p = bekker(soil, b, 0.02);
  const double per = (soil.c + p * soil.tanPhi) * d * d / std::cos(beta) * std::sin(beta);
  int pushing = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (std::uint32_t k : sc.ps.order) {
    const bool into = sc.f.win.y(sc.f.win.lj(k)) < m.reference.y();
    pushing += into;
    const Eigen::Vector3d Fb = into ? Eigen::Vector3d(-per, 0, 0) : Eigen::Vector3d::Zero();
    moment += (sc.position(k) - m.reference).cross(Fb);
  }
  EXPECT_EQ(pushing, 6 * 4);  // rows 1..4 (y below the reference) of the 6-wide rectangle
  expectVecNear(r.bulldozing.force, {-per * pushing, 0, 0}, 1e-9 * per * pushing, "bulldozing force");
  expectVecNear(r.bulldozing.moment, moment, 1e-9 * per * pushing, "bulldozing moment");
}

// Eq (7): friction min(mu p, c + p tan phi) as against the sliding direction, regularised
// by min(1, |v_t| / v_eps).
TEST(ContactForces, FrictionCoulombCappedAndRegularised) {
  const double d = 0.01, z = 0.025;
  Scene sc(7, 7, d);
  sc.rectangle(1, 1, 5, 5, [&](double, double) { return -z; }, {0, 0, -1});
  ContactSoil soil = dlrA();
  labelPatches(sc.f, sc.ps);
  const double p = bekker(soil, sc.ps.patches[0].bstar, z), A = 25 * d * d;
  const double shear = soil.c + p * soil.tanPhi;
  for (double mu : {0.2, 5.0}) {  // Coulomb below the Mohr-Coulomb cap, then capped by it
    soil.mu = mu;
    const double traction = std::min(mu * p, shear);
    if (mu == 0.2) {
      ASSERT_LT(mu * p, shear);
    } else {
      ASSERT_GT(mu * p, shear);
    }
    struct Case {
      Eigen::Vector3d v, dir;
      double scale;
    } const cases[] = {
        {{0.3, -0.4, 0}, {0.6, -0.8, 0}, 1.0},
        {{0.3, 0, -0.2}, {1, 0, 0}, 1.0},                 // the normal part of v does not slide
        {{0.001, 0.002, 0}, {1 / std::sqrt(5.0), 2 / std::sqrt(5.0), 0}, std::sqrt(5.0) * 0.001 / 0.005},
        {{0, 0, 0.1}, {0, 0, 0}, 0.0},                    // lifting off: no sliding
    };
    for (const Case& c : cases) {
      BodyMotion m;
      m.velocity = c.v;
      const ContactResult r = sc.run(soil, only(false, true), m);
      const Eigen::Vector3d expected = -traction * c.scale * A * c.dir;
      expectVecNear(r.friction.force, expected, 1e-9 * traction * A, "friction");
      EXPECT_EQ(r.bulldozing.force.norm(), 0.0);
      expectVecNear(r.total.force, r.sinkage.force + r.friction.force, 1e-9 * p * A, "total");
    }
  }
  // Off: none.
  BodyMotion m;
  m.velocity = {0.3, 0, 0};
  EXPECT_EQ(sc.run(soil, only(false, false), m).friction.force.norm(), 0.0);
}

// Friction on a slanted face: the sliding direction is v minus its normal part, |t*| = as.
TEST(ContactForces, FrictionOnSlantedFace) {
  const double d = 0.01, beta = 25 * kPi / 180;
  const Eigen::Vector3d nu(std::sin(beta), 0, -std::cos(beta));
  ContactSoil soil = dlrA();
  soil.mu = 0.3;
  Scene sc(6, 6, d);
  sc.rectangle(1, 1, 4, 4, [&](double, double) { return -0.02; }, nu);
  BodyMotion m;
  m.velocity = {0.2, 0.1, 0.05};
  const ContactResult r = sc.run(soil, only(false, true), m);
  const double p = bekker(soil, sc.ps.patches[0].bstar, 0.02);
  const Eigen::Vector3d vt = m.velocity - m.velocity.dot(nu) * nu;
  const double as = 16 * d * d / std::cos(beta);
  const Eigen::Vector3d expected = -std::min(soil.mu * p, soil.c + p * soil.tanPhi) * as * vt.normalized();
  expectVecNear(r.friction.force, expected, 1e-9 * expected.norm(), "slanted friction");
  EXPECT_NEAR(r.friction.force.dot(nu), 0.0, 1e-9 * expected.norm());  // tangential
}

// b* below b_min is raised to b_min (docs/equations.md §4) and counted.
TEST(ContactForces, BMinClampIsCounted) {
  const double d = 0.005, z = 0.02;
  Scene sc(12, 6, d);
  const ContactSoil soil = dlrA();
  // Patch 0: a 2 x 1 sliver, b* = 0.01 * 0.005 / 0.015 = 0.00333 < 0.02: clamped.
  sc.rectangle(1, 1, 2, 1, [&](double, double) { return -z; }, {0, 0, -1});
  // Patch 1: 8 x 4, b* = 0.04 * 0.02 / 0.06 = 0.01333: clamped too.
  sc.rectangle(1, 3, 8, 3, [&](double, double) { return -z; }, {0, 0, -1});
  ContactResult r = sc.run(soil, only(false, false));
  ASSERT_EQ(sc.ps.patches.size(), 2u);
  EXPECT_EQ(r.clampedPatches, 2u);
  for (std::uint32_t k : sc.ps.order) EXPECT_NEAR(sc.pressure[k], bekker(soil, 0.02, z), 1e-9);

  // With b_min below both, only the sliver is clamped.
  ContactSoil low = soil;
  low.bMin = 0.005;
  r = sc.run(low, only(false, false));
  EXPECT_EQ(r.clampedPatches, 1u);
  const double b1 = sc.ps.patches[1].bstar;
  ASSERT_GT(b1, low.bMin);
  EXPECT_NEAR(sc.pressure[sc.at(1, 1)], bekker(low, 0.005, z), 1e-9);
  EXPECT_NEAR(sc.pressure[sc.at(4, 4)], bekker(low, b1, z), 1e-9);

  // No patch below b_min: none counted.
  low.bMin = 0.001;
  EXPECT_EQ(sc.run(low, only(false, false)).clampedPatches, 0u);
}

// DLR-D's negative kc: on a tiny patch kc/b + kphi < 0 and the pressure is clamped at 0
// instead of pulling the body into the soil; with the default b_min it stays positive.
TEST(ContactForces, NegativeKcClampsPressureAtZero) {
  const Soil soilD = scm::testing::dlrD();
  ContactSoil dlrD = contactSoil(soilD, std::tan(soilD.phi), 0.005);
  const double d = 0.002, z = 0.01;
  Scene sc(6, 6, d);
  sc.rectangle(2, 2, 1, 1, [&](double, double) { return -z; }, {0, 0, -1});  // one cell: b* = d/2 = 0.001
  ASSERT_LT(dlrD.kc / 0.001 + dlrD.kphi, 0.0);

  dlrD.bMin = 0.0005;  // below the patch: kc/b* + kphi < 0
  ContactResult r = sc.run(dlrD, only(true, true));
  EXPECT_EQ(r.clampedPatches, 0u);
  const std::size_t k = sc.at(2, 2);
  EXPECT_EQ(sc.pressure[k], 0.0);
  EXPECT_EQ(r.sinkage.force.norm(), 0.0);
  EXPECT_GE(r.total.force.z(), 0.0);

  dlrD.bMin = 0.02;  // the default clamp: kc/0.02 + kphi > 0
  r = sc.run(dlrD, only(false, false));
  EXPECT_EQ(r.clampedPatches, 1u);
  const double p = (dlrD.kc / 0.02 + dlrD.kphi) * std::pow(z, dlrD.n);
  ASSERT_GT(p, 0.0);
  EXPECT_NEAR(sc.pressure[k], p, 1e-9 * p);
  EXPECT_NEAR(r.total.force.z(), p * d * d, 1e-9 * p * d * d);
}

// Resultant moment about the reference point: sum of (x_i - x_ref) x F_i with x_i the
// node's horizontal position at the body height; parts add up to the total.
TEST(ContactForces, MomentsAboutReferencePoint) {
  const double d = 0.01;
  ContactSoil soil = dlrA();
  soil.mu = 0.4;
  Scene sc(10, 9, d, -1.7, 2.3);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // An irregular footprint: partly covered cells, varying normals, sinkage and centrality.
  for (int lj = 1; lj < 8; ++lj)
    for (int li = 1; li < 9; ++li) {
      if (u(rng) < 0.15) continue;
      const double beta = 0.6 * u(rng), az = 2 * kPi * u(rng);
      const Eigen::Vector3d nu(std::sin(beta) * std::cos(az), std::sin(beta) * std::sin(az), -std::cos(beta));
      sc.node(li, lj, d * d * (0.2 + 0.8 * u(rng)), -0.005 - 0.04 * u(rng), nu, 0.5 * d * u(rng));
      sc.gamma[sc.at(li, lj)] = 0.5 + u(rng);
    }
  BodyMotion m;
  m.reference = {-1.66, 2.31, 0.12};
  m.velocity = {0.05, -0.02, -0.01};
  m.omega = {0.3, -1.1, 0.4};
  const ContactResult r = sc.run(soil, only(true, true), m);

  // Independent evaluation of eqs (4)-(7) per node.
  Wrench sink, bull, fric;
  for (std::size_t pi = 0; pi < sc.ps.patches.size(); ++pi) {
    const Patch& patch = sc.ps.patches[pi];
    const double b = std::max(patch.bstar, soil.bMin);
    for (std::uint32_t q = patch.begin; q < patch.end; ++q) {
      const std::size_t k = sc.ps.order[q];
      const Eigen::Vector3d nu = sc.f.ncell[k];
      const double a = sc.f.area[k], p = sc.gamma[k] * bekker(soil, b, sc.f.h0[k] - sc.f.zcell[k]);
      const double as = a / std::max(-nu.z(), std::cos(80 * kPi / 180));
      const Eigen::Vector3d arm = sc.position(k) - m.reference;
      const Eigen::Vector3d v = m.velocity + m.omega.cross(arm);
      const Eigen::Vector3d Fs = -p * as * nu;
      const Eigen::Vector3d nuh(nu.x(), nu.y(), 0);
      const Eigen::Vector3d Fb = v.x() * nu.x() + v.y() * nu.y() > 0 ? Eigen::Vector3d(-(soil.c + p * soil.tanPhi) * as * nuh)
                                                                     : Eigen::Vector3d::Zero();
      const Eigen::Vector3d vt = v - v.dot(nu) * nu;
      const Eigen::Vector3d Ff = -std::min(soil.mu * p, soil.c + p * soil.tanPhi) *
                                 std::min(1.0, vt.norm() / soil.vEps) * as * vt.normalized();
      EXPECT_NEAR(sc.pressure[k], p, 1e-9 * p + 1e-12);
      expectVecNear(sc.force[k], Fs + Fb + Ff, 1e-9 * (Fs.norm() + Fb.norm() + Ff.norm()), "node force");
      sink.force += Fs;
      sink.moment += arm.cross(Fs);
      bull.force += Fb;
      bull.moment += arm.cross(Fb);
      fric.force += Ff;
      fric.moment += arm.cross(Ff);
    }
  }
  ASSERT_GT(bull.force.norm(), 0.0);  // the case exercises every part
  ASSERT_GT(fric.force.norm(), 0.0);
  const double scale = sink.force.norm() + bull.force.norm() + fric.force.norm();
  expectVecNear(r.sinkage.force, sink.force, 1e-9 * scale, "sinkage force");
  expectVecNear(r.sinkage.moment, sink.moment, 1e-9 * scale, "sinkage moment");
  expectVecNear(r.bulldozing.force, bull.force, 1e-9 * scale, "bulldozing force");
  expectVecNear(r.bulldozing.moment, bull.moment, 1e-9 * scale, "bulldozing moment");
  expectVecNear(r.friction.force, fric.force, 1e-9 * scale, "friction force");
  expectVecNear(r.friction.moment, fric.moment, 1e-9 * scale, "friction moment");
  expectVecNear(r.total.force, sink.force + bull.force + fric.force, 1e-9 * scale, "total force");
  expectVecNear(r.total.moment, sink.moment + bull.moment + fric.moment, 1e-9 * scale, "total moment");

  // Moving the reference point by delta changes the moment by -delta x F.
  BodyMotion m2 = m;
  const Eigen::Vector3d delta(0.2, -0.1, 0.3);
  m2.reference += delta;
  m2.velocity = m.velocity + m.omega.cross(delta);  // the same rigid motion
  const ContactResult r2 = sc.run(soil, only(true, true), m2);
  expectVecNear(r2.total.force, r.total.force, 1e-9 * scale, "force independent of the reference");
  expectVecNear(r2.total.moment, r.total.moment - delta.cross(r.total.force), 1e-9 * scale, "moment transfer");
}

// A flat plate with a reference point off its centre: the moment is A p (y_c - y_r, x_r - x_c, 0).
TEST(ContactForces, FlatPlateMomentByHand) {
  const double d = 0.01, z = 0.02;
  Scene sc(10, 10, d, 0.0, 0.0);
  sc.rectangle(2, 3, 5, 4, [&](double, double) { return -z; }, {0, 0, -1});  // x 0.02..0.06, y 0.03..0.06
  const ContactSoil soil = dlrA();
  BodyMotion m;
  m.reference = {0.1, -0.05, 0.2};
  const ContactResult r = sc.run(soil, only(false, false));
  const ContactResult rm = sc.run(soil, only(false, false), m);
  const double A = 20 * d * d, F = bekker(soil, 0.05 * 0.04 / 0.09, z) * A;
  const double xc = 0.04, yc = 0.045;
  expectVecNear(r.total.moment, {F * yc, -F * xc, 0}, 1e-9 * F, "about the origin");
  expectVecNear(rm.total.moment, {F * (yc - m.reference.y()), -F * (xc - m.reference.x()), 0}, 1e-9 * F,
                "about the reference");
}

}  // namespace
}  // namespace scm::kernels

namespace scm {
namespace {

// Bekker integral over the chord of a rigid cylinder sunk z0 into flat soil:
// F = b * int (kc/b* + kphi) z(x)^n dx, z(x) = z0 - (r - sqrt(r^2 - x^2)).
double cylinderBekker(double r, double width, double z0, double n, double kc, double kphi, double bstar) {
  const double half = std::sqrt(r * r - (r - z0) * (r - z0));
  // Composite Simpson in x = half sin(t), t in [-pi/2, pi/2] (smooth at the chord ends).
  const int N = 20000;
  const double pi = std::numbers::pi, h = pi / N;
  double s = 0.0;
  for (int k = 0; k <= N; ++k) {
    const double t = -0.5 * pi + k * h;
    const double x = half * std::sin(t);
    const double z = std::max(0.0, z0 - (r - std::sqrt(r * r - x * x)));
    const double f = std::pow(z, n) * half * std::cos(t);
    s += (k == 0 || k == N) ? f : (k % 2 ? 4 * f : 2 * f);
  }
  return width * (kc / bstar + kphi) * s * h / 3.0;
}

struct WheelSoil {
  const char* name;
  double n, kc, kphi, c, phiDeg;
};

// A wheel (r 0.15 m, b 0.1 m, 512 segments) sunk z0 = 0.02 m into flat soil on a 2.5 mm
// grid, through the engine (detectFootprint, contactForces): friction and bulldozing off,
// uniform centrality, vertical pressure. The vertical force is the Bekker integral over
// the chord with the b* the engine reports, within 1 %; the area is chord x width within 1 %.
TEST(ContactForces, CylinderMatchesBekkerIntegral) {
  const double r = 0.15, width = 0.1, z0 = 0.02, d = 0.0025;
  const double chord = 2.0 * std::sqrt(r * r - (r - z0) * (r - z0));
  const WheelSoil soils[] = {
      {"dry sand", 1.1, 990, 1528430, 1040, 28},
      {"DLR-A", 0.63, 2370, 63000, 880, 24.8},
  };
  for (const WheelSoil& ws : soils) {
    Model m;
    m.soil.name = ws.name;
    m.soil.n = ws.n;
    m.soil.kc = ws.kc;
    m.soil.kphi = ws.kphi;
    m.soil.c = ws.c;
    m.soil.phi = ws.phiDeg * std::numbers::pi / 180;
    m.soil.repose = m.soil.phi;
    m.soil.bMin = 0.02;
    m.grid.spacing = d;
    m.grid.x0 = -0.5;
    m.grid.y0 = -0.5;
    m.grid.nx = 401;
    m.grid.ny = 401;
    m.base = BaseSurface::flat(0.0);
    m.options.footprint = kernels::FootprintMethod::Subcell;
    m.options.centrality = kernels::Centrality::Uniform;
    m.options.contact.direction = kernels::PressureDirection::Vertical;
    m.options.contact.bulldozing = false;
    m.options.contact.friction = false;
    m.options.deformation.enabled = false;

    World w;
    addBody(m, w, BodyModel("wheel", makeWheel(r, width, 512, 4), std::tan(m.soil.phi), 0.005));
    Pose pose;
    pose.position = {0.0011, 0.0007, r - z0};  // axis off the grid nodes; lowest point at -z0
    w.bodies[0].setPose(pose);
    detectFootprint(m, w, 0);
    contactForces(m, w, 0);
    const BodyContact& c = w.contacts[0];

    ASSERT_EQ(c.patches, 1u) << ws.name;
    ASSERT_GT(c.bstar, 0.0);
    const double F = cylinderBekker(r, width, z0, ws.n, ws.kc, ws.kphi, std::max(c.bstar, m.soil.bMin));
    const double Fz = c.contact.total.force.z();
    std::cout << "[cylinder " << ws.name << "] Fz " << Fz << " N, Bekker integral " << F << " N, rel "
              << (Fz - F) / F << "; area " << c.area << " vs " << chord * width << " rel "
              << (c.area - chord * width) / (chord * width) << "; b* " << c.bstar << " vs lb/(l+b) "
              << chord * width / (chord + width) << "\n";
    EXPECT_NEAR(Fz, F, 0.01 * F) << ws.name;
    EXPECT_NEAR(c.area, chord * width, 0.01 * chord * width) << ws.name;
    // The footprint is a chord x width rectangle: b* = 2A/U = l b / (l + b).
    const double bRect = chord * width / (chord + width);
    EXPECT_NEAR(c.bstar, bRect, 0.02 * bRect) << ws.name;
    EXPECT_EQ(c.contact.total.force.x(), 0.0);  // vertical pressure direction, no friction
    EXPECT_EQ(c.contact.total.force.y(), 0.0);
    EXPECT_EQ(c.contact.clampedPatches, 0u);
    EXPECT_NEAR(c.maxSinkage, z0, 0.002 * z0);
  }
}

}  // namespace
}  // namespace scm
