// The Wong-Reece rigid-wheel model (docs/equations.md §8; reference in the test, not the engine) beside
// scm's single-wheel rig with Janosi-Hanamoto shear, on dry sand: both must agree on sign,
// a monotonic rise of drawbar pull and torque with slip, and the levelling off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include "engine/mesh_generators.hpp"
#include "scenarios/slip_sweep.hpp"
#include "test_models.hpp"

namespace {

struct WongReece {
  double sinkage, pull, torque;
};

// How the reference is set up: Wong-Reece's own (c1 0.4, c2 0.15, j along the rim), or with
// SCM's choices swapped in one at a time to attribute the differences (reported, not asserted):
// c1 = c2 = 0 puts the stress peak at the bottom (Bekker on the front arc, as SCM), and
// groundJ integrates j over a ground-fixed soil element as SCM does per node.
struct Variant {
  double c1 = 0.4, c2 = 0.15;
  bool groundJ = false;
};

// theta_m = (c1 + c2 s) theta_f, theta_r = 0; sigma from Bekker on the front and mirrored
// behind theta_m; tau = (c + sigma tan phi)(1 - exp(-j/K)). The slip velocity of the rim
// against the soil is r omega - v cos theta. Wong-Reece follow the rim (dt = dtheta / omega):
// j(theta) = r [(theta_f - theta) - (1 - s)(sin theta_f - sin theta)]. A ground-fixed element
// passes under the wheel at the carriage speed (dt = r cos theta dtheta / v), so
// j(theta) = r [(sin theta_f - sin theta) / (1 - s) - (theta_f - theta) / 2
//              - (sin 2 theta_f - sin 2 theta) / 4], about 1 / (1 - s) times the former.
WongReece wongReece(const scm::Soil& s, double W, double r, double b, double slip, const Variant& v = {}) {
  const double Kb = s.kc / b + s.kphi;
  auto integrals = [&](double tf, double& fz, double& fx, double& T) {
    const double tm = (v.c1 + v.c2 * slip) * tf;
    const int n = 2000;
    fz = fx = T = 0;
    for (int k = 0; k < n; ++k) {
      const double th = (k + 0.5) * tf / n, dth = tf / n;
      const double arg = th >= tm || tm <= 0 ? std::cos(th) - std::cos(tf)
                                  : std::cos(tf - th / tm * (tf - tm)) - std::cos(tf);
      const double sigma = Kb * std::pow(r, s.n) * std::pow(std::max(arg, 0.0), s.n);
      const double j = v.groundJ ? r * ((std::sin(tf) - std::sin(th)) / (1 - slip) - 0.5 * (tf - th) -
                                        0.25 * (std::sin(2 * tf) - std::sin(2 * th)))
                                 : r * ((tf - th) - (1 - slip) * (std::sin(tf) - std::sin(th)));
      const double tau = (s.c + sigma * std::tan(s.phi)) * (1 - std::exp(-std::max(j, 0.0) / s.shearK));
      fz += r * b * (sigma * std::cos(th) + tau * std::sin(th)) * dth;
      fx += r * b * (tau * std::cos(th) - sigma * std::sin(th)) * dth;
      T += r * r * b * tau * dth;
    }
  };
  double lo = 1e-4, hi = 1.2, fz, fx, T;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    integrals(mid, fz, fx, T);
    (fz < W ? lo : hi) = mid;
  }
  integrals(0.5 * (lo + hi), fz, fx, T);
  return {r * (1 - std::cos(0.5 * (lo + hi))), fx, T};
}

}  // namespace

TEST(WongReece, ShareSignRiseAndLevellingWithScm) {
  const scm::Soil sand = scm::testing::drySand();
  const std::vector<double> slips{0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9};
  scm::Model m = scm::testing::drySandTerrain(0.005, 241, 81, -0.3, -0.2);
  m.options.contact.frictionModel = scm::kernels::FrictionModel::JanosiHanamoto;
  scm::RigSpec rig;
  rig.mass = 100 / 9.81;
  rig.speed = 0.1;
  rig.startX = -0.1;
  const scm::WheelSpec wheel{scm::makeWheel(0.15, 0.1, 720, 20), std::tan(sand.phi), 0.005};
  const auto sweep = scm::runSlipSweep(m, wheel, rig, slips, 0.01, 600, 4.0);
  std::printf("| slip | scm pull [N] | W-R pull [N] | scm torque [N m] | W-R torque [N m] | scm sinkage [mm] | W-R sinkage [mm] |\n");
  std::vector<WongReece> wr;
  for (std::size_t k = 0; k < slips.size(); ++k) {
    wr.push_back(wongReece(sand, 100, 0.15, 0.1, slips[k]));
    std::printf("| %.2f | %.2f | %.2f | %.3f | %.3f | %.2f | %.2f |\n", slips[k], sweep[k].drawbarPull, wr[k].pull,
                sweep[k].torque, wr[k].torque, 1e3 * sweep[k].sinkage, 1e3 * wr[k].sinkage);
  }
  // Attribution: W-R with the stress peak at the bottom, then also with ground-fixed j; and
  // scm without deposition (no bulldozed soil ahead of the wheel, in which j would grow early).
  scm::Model bare = m;
  bare.options.deformation.deposition = false;
  bare.options.deformation.erosion = false;
  const auto noDeposit = scm::runSlipSweep(bare, wheel, rig, slips, 0.01, 600, 4.0);
  bare.options.contact.bulldozing = false;  // W-R has no bulldozing term (6)
  const auto noBulldozing = scm::runSlipSweep(bare, wheel, rig, slips, 0.01, 600, 4.0);
  std::printf("| slip | W-R theta_m = 0: pull [N] / torque [N m] / sinkage [mm] | ... and ground-fixed j | scm, deposition "
              "off | scm, deposition and bulldozing off |\n");
  for (std::size_t k = 0; k < slips.size(); ++k) {
    const double s = slips[k];
    const WongReece a = wongReece(sand, 100, 0.15, 0.1, s, {0.0, 0.0, false});
    const WongReece b = wongReece(sand, 100, 0.15, 0.1, s, {0.0, 0.0, true});
    std::printf("| %.2f | %.2f / %.3f / %.2f | %.2f / %.3f / %.2f | %.2f / %.3f / %.2f | %.2f / %.3f / %.2f |\n", s,
                a.pull, a.torque, 1e3 * a.sinkage, b.pull, b.torque, 1e3 * b.sinkage, noDeposit[k].drawbarPull,
                noDeposit[k].torque, 1e3 * noDeposit[k].sinkage, noBulldozing[k].drawbarPull, noBulldozing[k].torque,
                1e3 * noBulldozing[k].sinkage);
  }
  // The series for scripts/plot_wong_reece.py, into the file SCM_WONG_REECE_CSV names (not
  // written when it is unset: a test writes nothing outside its temporary folders).
  if (const char* csvPath = std::getenv("SCM_WONG_REECE_CSV")) {
    std::ofstream csv(csvPath);
    csv << "slip,scm_pull_N,scm_torque_Nm,scm_sinkage_m,wr_pull_N,wr_torque_Nm,wr_sinkage_m,"
           "wr_peak_at_bottom_ground_j_pull_N,wr_peak_at_bottom_ground_j_torque_Nm,"
           "scm_no_deposition_no_bulldozing_pull_N,scm_no_deposition_no_bulldozing_torque_Nm\n";
    csv.precision(10);
    for (std::size_t k = 0; k < slips.size(); ++k) {
      const WongReece b = wongReece(sand, 100, 0.15, 0.1, slips[k], {0.0, 0.0, true});
      csv << slips[k] << ',' << sweep[k].drawbarPull << ',' << sweep[k].torque << ',' << sweep[k].sinkage << ','
          << wr[k].pull << ',' << wr[k].torque << ',' << wr[k].sinkage << ',' << b.pull << ',' << b.torque << ','
          << noBulldozing[k].drawbarPull << ',' << noBulldozing[k].torque << '\n';
    }
  }
  for (std::size_t k = 1; k < slips.size(); ++k) {
    // Both rise with slip (monotonic, to 1 % of the range)...
    EXPECT_GE(sweep[k].drawbarPull, sweep[k - 1].drawbarPull - 0.01 * sweep.back().drawbarPull) << slips[k];
    EXPECT_GE(wr[k].pull, wr[k - 1].pull) << slips[k];
    EXPECT_GE(sweep[k].torque, sweep[k - 1].torque - 0.01 * sweep.back().torque) << slips[k];
    EXPECT_GE(wr[k].torque, wr[k - 1].torque) << slips[k];
  }
  // ... from the same sign at high slip (traction) ...
  EXPECT_GT(sweep.back().drawbarPull, 0);
  EXPECT_GT(wr.back().pull, 0);
  // ... and level off: the last slip interval adds less than the first per unit slip.
  auto gain = [](double a0, double a1, double s0, double s1) { return (a1 - a0) / (s1 - s0); };
  const std::size_t e = slips.size() - 1;
  EXPECT_LT(gain(sweep[e - 1].drawbarPull, sweep[e].drawbarPull, slips[e - 1], slips[e]),
            gain(sweep[0].drawbarPull, sweep[1].drawbarPull, slips[0], slips[1]));
  EXPECT_LT(gain(wr[e - 1].pull, wr[e].pull, slips[e - 1], slips[e]), gain(wr[0].pull, wr[1].pull, slips[0], slips[1]));
}

TEST(WongReece, ScmShearDisplacementFollowsAGroundFixedElement) {
  // Per node, SCM grows j by the rim's slip speed while the node passes under the wheel at the
  // carriage speed: along the wheel's centre line j must follow the ground-fixed formula
  // (wongReece's groundJ), not W-R's rim-following one, once no bulldozed soil lies ahead.
  const scm::Soil sand = scm::testing::drySand();
  const double r = 0.15, slip = 0.05;
  for (bool deposition : {false, true}) {
    scm::Model m = scm::testing::drySandTerrain(0.005, 241, 81, -0.3, -0.2);
    m.options.contact.frictionModel = scm::kernels::FrictionModel::JanosiHanamoto;
    m.options.deformation.deposition = m.options.deformation.erosion = deposition;
    scm::World w;
    scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(r, 0.1, 720, 20), std::tan(sand.phi), 0.005));
    scm::RigSpec rig;
    rig.mass = 100 / 9.81;
    rig.speed = 0.1;
    rig.slip = slip;
    rig.startX = -0.1;
    scm::RigRun run(m, w, rig, 0.01);
    scm::RigSample last;
    for (int i = 0; i < 500; ++i) last = run.step();
    const scm::BodyScratch& sc = w.scratch[0];
    const scm::kernels::Window& win = sc.shearWindow;
    const double axle = w.bodies[0].pose().position.x();
    const double tf = std::acos(1 - last.sinkage / r);
    const int row = int(std::lround((0.0 - win.y0) / win.d));
    double worst = 0, front = 0, frontX = -1;
    for (int li = 0; li < win.nx; ++li) {
      const double x = win.x0 + li * win.d - axle;
      if (x < 0 || x > r * std::sin(tf)) continue;  // the pressure zone, bottom to front
      const double th = std::asin(x / r);
      const double ground = r * ((std::sin(tf) - std::sin(th)) / (1 - slip) - 0.5 * (tf - th) -
                                 0.25 * (std::sin(2 * tf) - std::sin(2 * th)));
      const double j = sc.shearLast[win.index(li, row)];
      worst = std::max(worst, std::abs(j - ground));
      if (x > frontX) frontX = x, front = j - ground;
    }
    std::printf("deposition %s: j along the centre line differs from the ground-fixed formula by at most %.2f mm; "
                "at the front of the pressure zone (x %.3f m) by %+.2f mm\n",
                deposition ? "on " : "off", 1e3 * worst, frontX, 1e3 * front);
    if (!deposition) {
      EXPECT_LT(worst, 0.001);  // 1 mm, 4 % of K: the kinematics agree
    }
  }
}

