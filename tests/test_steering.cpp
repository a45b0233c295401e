// The single-wheel rig at a slip angle (issue 12): the wheel's heading turned from its travel,
// the lateral force along its axle and the moment about the vertical, against the steering
// model of Ishigami et al. (the seed paper's reference [4]; computed here, not in the engine).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/mesh_generators.hpp"
#include "scenarios/slip_sweep.hpp"
#include "test_models.hpp"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Ishigami {
  double sinkage;       // [m]
  double lateralShear;  // the shear part of the lateral force, integral of r b tau_y [N]
  double lateralTotal;  // ... with Hegedus' sidewall bulldozing added [N]
  double sidewall;      // that sidewall term, F_s = integral R_b (r - h cos theta) dtheta [N]
};

// Hegedus' bulldozing per unit width of a blade of depth h [m] (Ishigami et al.'s R_b):
// D1 (c h + D2 gamma h^2 / 2) [N/m], Xc = 45 deg - phi / 2.
double hegedus(const scm::Soil& s, double h) {
  const double xc = std::numbers::pi / 4 - s.phi / 2, cotX = 1 / std::tan(xc);
  const double d1 = cotX + std::tan(xc + s.phi), d2 = cotX + cotX * cotX * std::tan(s.phi);
  return d1 * (s.c * h + d2 * s.unitWeight * h * h / 2);
}

// The same law fully mobilised over the whole segment of a side wall below flat soil at
// sinkage z0 (ahead of and behind the axle: the soil beside a rut is not lowered),
// integral R_b(h(x)) dx with h(x) = sqrt(r^2 - x^2) - (r - z0).
double hegedusSegment(const scm::Soil& s, double r, double z0) {
  const double xf = std::sqrt(std::max(0.0, r * r - (r - z0) * (r - z0)));
  const int n = 4000;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double x = -xf + (k + 0.5) * 2 * xf / n;
    sum += hegedus(s, std::sqrt(r * r - x * x) - (r - z0)) * 2 * xf / n;
  }
  return sum;
}

// Ishigami, Miwa, Nagatani and Yoshida's steering model for a rigid wheel on loose soil, as
// Wong-Reece for the normal stress (theta_m = (0.4 + 0.15 s) theta_f, theta_r = 0) with the
// shear split into the wheel's two directions, each with its own displacement along the rim:
//   j_x = r [theta_f - theta - (1 - s)(sin theta_f - sin theta) cos beta],
//   j_y = r (1 - s)(theta_f - theta) tan beta,
//   tau_x,y = (c + sigma tan phi)(1 - exp(-j_x,y / K)),
// the sinkage from F_z = r b integral (sigma cos theta + tau_x sin theta) = W, and the lateral
// force F_y = r b integral tau_y dtheta + F_s, the sidewall's bulldozing
// F_s = integral_0^theta_f R_b(h(theta)) (r - h(theta) cos theta) dtheta, h(theta) =
// r (cos theta - cos theta_f), R_b Hegedus' (above), on the side the wheel slides toward
// whatever the angle. s is the slip along the heading, s = 1 - v cos beta / (r omega).
// groundJ: j_y of a ground-fixed soil element instead (as scm integrates it per node): it
// passes under the wheel at v cos beta along the heading while sliding sideways at v sin beta,
// j_y = r (sin theta_f - sin theta) tan beta, about 1 / (1 - s) times the rim-following one.
Ishigami ishigami(const scm::Soil& s, double W, double r, double b, double slip, double beta, bool groundJ = false) {
  const double Kb = s.kc / b + s.kphi;
  auto integrals = [&](double tf, double& fz, double& fy) {
    const double tm = (0.4 + 0.15 * slip) * tf;
    const int n = 2000;
    fz = fy = 0;
    for (int k = 0; k < n; ++k) {
      const double th = (k + 0.5) * tf / n, dth = tf / n;
      const double arg = th >= tm ? std::cos(th) - std::cos(tf) : std::cos(tf - th / tm * (tf - tm)) - std::cos(tf);
      const double sigma = Kb * std::pow(r, s.n) * std::pow(std::max(arg, 0.0), s.n);
      const double strength = s.c + sigma * std::tan(s.phi);
      const double jx = r * ((tf - th) - (1 - slip) * (std::sin(tf) - std::sin(th)) * std::cos(beta));
      const double jy = groundJ ? r * (std::sin(tf) - std::sin(th)) * std::tan(beta)
                                : r * (1 - slip) * (tf - th) * std::tan(beta);
      const double taux = strength * (1 - std::exp(-std::max(jx, 0.0) / s.shearK));
      const double tauy = strength * (1 - std::exp(-std::abs(jy) / s.shearK)) * (beta < 0 ? -1.0 : 1.0);
      fz += r * b * (sigma * std::cos(th) + taux * std::sin(th)) * dth;
      fy += r * b * tauy * dth;
    }
  };
  double lo = 1e-4, hi = 1.2, fz, fy;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    integrals(mid, fz, fy);
    (fz < W ? lo : hi) = mid;
  }
  const double tf = 0.5 * (lo + hi);
  integrals(tf, fz, fy);
  double side = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const double th = (k + 0.5) * tf / n, h = r * (std::cos(th) - std::cos(tf));
    side += hegedus(s, h) * (r - h * std::cos(th)) * tf / n;
  }
  side *= beta == 0 ? 0.0 : (beta < 0 ? -1.0 : 1.0);
  return {r * (1 - std::cos(tf)), fy, fy + side, side};
}

scm::SweepPoint steered(double slipAngle, bool sidewall = false, bool deposition = true) {
  const scm::Soil sand = scm::testing::drySand();
  scm::Model m = scm::testing::drySandTerrain(0.005, 241, 121, -0.3, -0.3);
  m.options.contact.frictionModel = scm::kernels::FrictionModel::JanosiHanamoto;
  m.options.contact.sidewall = sidewall;
  m.options.deformation.deposition = deposition;
  scm::RigSpec rig;
  rig.mass = 100 / 9.81;
  rig.speed = 0.1;
  rig.startX = -0.1;
  rig.slipAngle = slipAngle;
  const scm::WheelSpec wheel{scm::makeWheel(0.15, 0.1, 720, 20), std::tan(sand.phi), 0.005};
  return scm::runSlipSweep(m, wheel, rig, {0.2}, 0.01, 600, 4.0).at(0);
}

}  // namespace

TEST(Steering, LateralForceFollowsTheSlipAngleAndActsAheadOfTheAxle) {
  const scm::Soil sand = scm::testing::drySand();
  const std::vector<double> degrees{-10, 0, 5, 10, 20, 30};
  std::vector<scm::SweepPoint> p;
  std::printf("| slip angle [deg] | scm lateral [N] | Ishigami, shear part [N] | ... ground-fixed j_y [N] | "
              "scm aligning [N m] | lever [mm] | scm sinkage [mm] | Ishigami sinkage [mm] | scm pull [N] |\n");
  for (double d : degrees) {
    p.push_back(steered(d * kDeg));
    const Ishigami ref = ishigami(sand, 100, 0.15, 0.1, 0.2, d * kDeg);
    const Ishigami ground = ishigami(sand, 100, 0.15, 0.1, 0.2, d * kDeg, true);
    const scm::SweepPoint& q = p.back();
    std::printf("| %.0f | %.2f | %.2f | %.2f | %.4f | %.1f | %.2f | %.2f | %.2f |\n", d, q.lateralForce, ref.lateralShear,
                ground.lateralShear, q.aligningMoment, q.lateralForce != 0 ? 1e3 * q.aligningMoment / q.lateralForce : 0.0,
                1e3 * q.sinkage, 1e3 * ref.sinkage, q.drawbarPull);
    EXPECT_EQ(q.contactLostShare, 0.0) << d;
    // The reference: the soil pushes back against the side slip, more at a larger angle.
    if (d != 0) {
      EXPECT_GT(ref.lateralShear * d, 0.0) << d;
    }
  }
  const auto at = [&](double d) { return p[std::size_t(std::find(degrees.begin(), degrees.end(), d) - degrees.begin())]; };
  const double f10 = at(10).lateralForce;
  ASSERT_GT(f10, 1.0);
  // Mirror images: turned the other way, the same force the other way (the grid is symmetric
  // about the wheel's travel).
  EXPECT_NEAR(at(-10).lateralForce, -f10, 0.02 * f10);
  EXPECT_NEAR(at(0).lateralForce, 0.0, 0.02 * f10);
  // It rises with the slip angle, as the reference's does.
  for (double d : {10.0, 20.0, 30.0}) {
    const std::size_t k = std::size_t(std::find(degrees.begin(), degrees.end(), d) - degrees.begin());
    EXPECT_GT(p[k].lateralForce, p[k - 1].lateralForce) << d;
    EXPECT_GT(ishigami(sand, 100, 0.15, 0.1, 0.2, d * kDeg).lateralShear,
              ishigami(sand, 100, 0.15, 0.1, 0.2, degrees[k - 1] * kDeg).lateralShear)
        << d;
  }
  // The contact lies on the front arc: the lateral force acts ahead of the axle, so the moment
  // about the vertical has its sign (it turns the wheel further from its travel).
  for (double d : {-10.0, 5.0, 10.0, 20.0, 30.0}) EXPECT_GT(at(d).aligningMoment * at(d).lateralForce, 0.0) << d;
}

// Sidewall bulldozing on (docs/model.md, "Sidewall bulldozing"): the side wall the wheel slides
// toward pushes the soil beside it, with Hegedus' passive pressure mobilised by how far it has
// pushed; against Ishigami et al.'s full lateral force, shear and sidewall term.
TEST(Steering, SidewallBulldozingAddsTheSideWallsPushToTheLateralForce) {
  const scm::Soil sand = scm::testing::drySand();
  ASSERT_GT(sand.unitWeight, 0.0);
  const std::vector<double> degrees{-10, 0, 5, 10, 20, 30};
  std::vector<scm::SweepPoint> on, off, bare;
  std::printf("| slip angle [deg] | scm lateral, sidewall on [N] | its side walls' part [N] | scm, shear only [N] | "
              "Ishigami total [N] | Ishigami sidewall term [N] | scm lateral, no deposition [N] | its side walls' part [N] | "
              "Hegedus over the whole segment, at that sinkage [N] | scm sinkage [mm] | scm aligning [N m] |\n");
  for (double d : degrees) {
    on.push_back(steered(d * kDeg, true));
    off.push_back(steered(d * kDeg, false));
    bare.push_back(steered(d * kDeg, true, false));
    const Ishigami ref = ishigami(sand, 100, 0.15, 0.1, 0.2, d * kDeg);
    const scm::SweepPoint& q = on.back();
    const double segment = hegedusSegment(sand, 0.15, bare.back().sinkage);
    std::printf("| %.0f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.4f |\n", d, q.lateralForce,
                q.sidewallForce, off.back().lateralForce, ref.lateralTotal, ref.sidewall, bare.back().lateralForce,
                bare.back().sidewallForce, segment, 1e3 * q.sinkage, q.aligningMoment);
    EXPECT_EQ(q.contactLostShare, 0.0) << d;
    EXPECT_EQ(off.back().sidewallForce, 0.0) << d;
    // Without deposition nothing rises above the undisturbed surface: the walls reach no deeper
    // than the wheel's sinkage, and mobilised at most fully they carry no more than Hegedus'
    // force over the whole submerged segment.
    EXPECT_LE(std::abs(bare.back().sidewallForce), segment) << d;
  }
  const auto at = [&](const std::vector<scm::SweepPoint>& p, double d) {
    return p[std::size_t(std::find(degrees.begin(), degrees.end(), d) - degrees.begin())];
  };
  const double s10 = at(on, 10).sidewallForce;
  ASSERT_GT(s10, 0.1);
  // Nothing pushes sideways at 0: the side walls carry (almost) nothing; mirror images at +-10.
  EXPECT_NEAR(at(on, 0).sidewallForce, 0.0, 0.02 * s10);
  EXPECT_NEAR(at(on, -10).sidewallForce, -s10, 0.02 * s10);
  for (double d : {5.0, 10.0, 20.0, 30.0}) {
    // The side walls push back against the side slip, harder the larger the angle: the soil
    // beside them is pushed further (x tan beta) while it passes along them.
    const double sw = at(on, d).sidewallForce;
    EXPECT_GT(sw, 0.0) << d;
    if (d > 5.0) {
      EXPECT_GT(sw, at(on, d == 10.0 ? 5.0 : d == 20.0 ? 10.0 : 20.0).sidewallForce) << d;
    }
    // The lateral force is the shear's and the side walls': more than the shear-only run's.
    EXPECT_GT(at(on, d).lateralForce, at(off, d).lateralForce) << d;
  }
}
