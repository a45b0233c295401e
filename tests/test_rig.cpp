// The single-wheel rig against Bekker's static sinkage of a rigid wheel (docs/equations.md §8), and the
// stability of the carriage integration across time steps.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "engine/mesh_generators.hpp"
#include "scenarios/rig.hpp"
#include "engine/step.hpp"
#include "test_models.hpp"

namespace {

using scm::testing::drySand;

// Reference (in the test, not the engine): the sinkage z0 at which the front arc of a rigid
// wheel carries W under Bekker's law with the exact circular geometry,
// W = b \int_0^{x_f} (kc/b + kphi) z(x)^n dx, z(x) = z0 - (r - sqrt(r^2 - x^2)).
double bekkerExactSinkage(const scm::Soil& s, double W, double r, double b) {
  auto load = [&](double z0) {
    const double xf = std::sqrt(r * r - (r - z0) * (r - z0));
    const int n = 4000;
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {  // midpoint rule
      const double x = (k + 0.5) * xf / n;
      const double z = z0 - (r - std::sqrt(r * r - x * x));
      sum += std::pow(std::max(z, 0.0), s.n) * xf / n;
    }
    return b * (s.kc / b + s.kphi) * sum;
  };
  double lo = 1e-6, hi = 0.5 * r;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (load(mid) < W ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Bekker's closed form (small sinkage): z0 = [3W / ((3 - n)(kc + b kphi) sqrt(D))]^(2/(2n+1)).
double bekkerFormulaSinkage(const scm::Soil& s, double W, double r, double b) {
  return std::pow(3 * W / ((3 - s.n) * (s.kc + b * s.kphi) * std::sqrt(2 * r)), 2 / (2 * s.n + 1));
}

struct Settled {
  double sinkage, spread, verticalForce;
  double rearShare;          // share of the vertical force from nodes behind the axle [-]
  double fzMin, fzMax;       // vertical force over the window [N]
  std::size_t lostSteps;     // steps of the window without contact
  double firstContact;       // time of the first step with contact [s]
  std::size_t lostAfterContact;  // steps without contact after the first with it
};

struct Roll {
  double d = 0.005, dt = 0.01;
  bool bekkerAssumptions = true;
  double duration = 12.0;
  double startZ = 0.15;    // axle height above the surface at t = 0 (the radius: touching) [m]
  double mass = 100.0 / 9.81;
};

Settled roll(const Roll& o) {
  const double d = o.d;
  scm::Model m = scm::testing::bekkerWheelTerrain(d, o.bekkerAssumptions);
  scm::World w;
  scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 20), std::tan(m.soil.phi), 0.005));
  scm::RigSpec rig;
  rig.mass = o.mass;
  rig.gravity = 9.81;
  rig.speed = 0.05;
  rig.slip = 0.0;
  rig.startX = -0.1;
  rig.startZ = o.startZ;
  scm::RigRun run(m, w, rig, o.dt);
  const int steps = int(std::lround(o.duration / o.dt));
  // Steady: the last quarter.
  double sum = 0, lo = 1e9, hi = -1e9, fz = 0, behind = 0, total = 0, fzMin = 1e300, fzMax = -1e300, first = -1;
  std::size_t count = 0, lost = 0, lostAfter = 0;
  for (int i = 0; i < steps; ++i) {
    const scm::RigSample s = run.step();
    if (first < 0 && s.verticalForce > 0) first = s.time;
    if (first >= 0 && !(s.verticalForce > 0)) ++lostAfter;
    if (s.time < o.duration - 0.25 * o.duration) continue;
    sum += s.sinkage;
    fz += s.verticalForce;
    lo = std::min(lo, s.sinkage);
    hi = std::max(hi, s.sinkage);
    fzMin = std::min(fzMin, s.verticalForce);
    fzMax = std::max(fzMax, s.verticalForce);
    lost += s.verticalForce > 0 ? 0 : 1;
    ++count;
    const scm::BodyScratch& sc = w.scratch[0];
    const double axle = w.bodies[0].pose().position.x();
    for (std::size_t k = 0; k < sc.field.win.size(); ++k) {
      if (!(sc.field.area[k] > 0)) continue;
      total += sc.force[k].z();
      if (sc.field.win.x0 + sc.field.win.li(k) * d < axle) behind += sc.force[k].z();
    }
  }
  return {sum / double(count), hi - lo, fz / double(count), behind / total, fzMin, fzMax, lost, first, lostAfter};
}

Settled rollSlowly(double d, double dt, bool bekkerAssumptions, double duration = 12.0) {
  Roll o;
  o.d = d, o.dt = dt, o.bekkerAssumptions = bekkerAssumptions, o.duration = duration;
  return roll(o);
}

}  // namespace

TEST(Rig, ReferenceSinkagesAreTheSpecValues) {
  // docs/equations.md §8: z0 = 19.75 mm by the formula, 19.69 mm with the exact circular geometry.
  EXPECT_NEAR(bekkerFormulaSinkage(drySand(), 100, 0.15, 0.1), 0.01975, 0.00005);
  EXPECT_NEAR(bekkerExactSinkage(drySand(), 100, 0.15, 0.1), 0.01969, 0.00005);
}

TEST(Rig, SlowlyRollingWheelSettlesAtBekkersSinkage) {
  const double exact = bekkerExactSinkage(drySand(), 100, 0.15, 0.1);
  const Settled s = rollSlowly(0.005, 0.01, true);
  std::printf("d 5 mm: steady sinkage %.3f mm (band %.3f mm, Fz %.1f N) against Bekker %.3f mm: %+.2f %%\n",
              1e3 * s.sinkage, 1e3 * s.spread, s.verticalForce, 1e3 * exact, 100 * (s.sinkage / exact - 1));
  EXPECT_NEAR(s.verticalForce, 100.0, 1.0);
  EXPECT_NEAR(s.sinkage / exact, 1.0, 0.03);
}

TEST(Rig, SinkageAgainstBekkerAtThreeSpacings) {
  const double exact = bekkerExactSinkage(drySand(), 100, 0.15, 0.1);
  for (double d : {0.01, 0.005, 0.0025}) {
    const Settled s = rollSlowly(d, 0.01, true);
    std::printf("d %.4f: Bekker assumptions %.3f mm (%+.2f %%, %.2f %% of F_z behind the axle)", d, 1e3 * s.sinkage,
                100 * (s.sinkage / exact - 1), 100 * s.rearShare);
    const Settled full = rollSlowly(d, 0.01, false);
    std::printf("; with friction, paper centrality, bulldozing %.3f mm (%+.2f %%)\n", 1e3 * full.sinkage,
                100 * (full.sinkage / exact - 1));
    EXPECT_GT(s.sinkage, 0.5 * exact);  // reported, asserted only at 5 mm (above)
  }
}


TEST(Rig, CarriageIsStableAcrossTimeSteps) {
  // The slide is integrated against the force the footprint predicts for the next step
  // (kernels/vertical_response.hpp): steady at dt 1e-2 and 1e-3 s alike, every step of the
  // window in contact, the force within a few per cent of the load, and the same sinkage.
  // (The approach to it takes ~0.5 s, a rolling distance of about the contact's length: a
  // wheel that sinks re-loads the soil behind its lowest point, which acts as a damper of
  // p b r / v; so 12 s, not 4.)
  double ref = 0;
  for (double dt : {1e-2, 1e-3}) {
    const Settled s = rollSlowly(0.005, dt, true, 12.0);
    std::printf("dt %.0e: steady sinkage %.3f mm, band %.3f mm, Fz %.1f..%.1f N, %zu steps without contact\n", dt,
                1e3 * s.sinkage, 1e3 * s.spread, s.fzMin, s.fzMax, s.lostSteps);
    EXPECT_TRUE(std::isfinite(s.sinkage));
    EXPECT_EQ(s.lostSteps, 0u);
    EXPECT_GT(s.fzMin, 95.0);
    EXPECT_LT(s.fzMax, 105.0);
    EXPECT_LT(s.spread, 0.01 * s.sinkage);
    if (ref == 0) ref = s.sinkage;
    EXPECT_NEAR(s.sinkage / ref, 1.0, 0.015);
  }
}

TEST(Rig, FineGridAtALargeStepDoesNotChatter) {
  // 1.25 mm at dt 0.01 s: a wheel advances 0.5 mm a step, less than half a cell, and the
  // contact's one-step stiffness (~p b r / (v dt), 2e5 N/m) exceeds m / dt^2 (1e5 N/m). With
  // a stiffness guessed from the sinkage the force alternated between 0 and 200 N; now every
  // step is in contact, and the sinkage is closer to Bekker's than at 5 mm (first order in d).
  const double exact = bekkerExactSinkage(drySand(), 100, 0.15, 0.1);
  const Settled fine = rollSlowly(0.00125, 0.01, true);
  const Settled coarse = rollSlowly(0.005, 0.01, true);
  std::printf("1.25 mm: %.3f mm (%+.2f %%), Fz %.1f..%.1f N, %zu steps without contact; 5 mm: %.3f mm (%+.2f %%)\n",
              1e3 * fine.sinkage, 100 * (fine.sinkage / exact - 1), fine.fzMin, fine.fzMax, fine.lostSteps,
              1e3 * coarse.sinkage, 100 * (coarse.sinkage / exact - 1));
  EXPECT_EQ(fine.lostSteps, 0u);
  EXPECT_GT(fine.fzMin, 95.0);
  EXPECT_LT(fine.fzMax, 105.0);
  EXPECT_LT(std::abs(fine.sinkage / exact - 1), std::abs(coarse.sinkage / exact - 1));
}

TEST(Rig, DroppedWheelFallsLandsAndSettlesWithoutBouncing) {
  // Started 0.1 m above the soil: it falls freely under its (ramped) weight, lands when the
  // ballistic fall says, never leaves the soil again, and rolls on at Bekker's sinkage.
  Roll o;
  o.startZ = 0.25;
  const Settled s = roll(o);
  const double g = 9.81, ramp = 0.5;  // the rig's default load ramp [s]
  const double touch = std::cbrt(6.0 * ramp * 0.1 / g);  // z0 - g t^3 / (6 T) = surface, t < T
  const Settled touching = rollSlowly(0.005, 0.01, true);
  std::printf("first contact at %.3f s (ballistic %.3f s); steady %.3f mm against %.3f mm started touching, %zu "
              "steps without contact after it\n",
              s.firstContact, touch, 1e3 * s.sinkage, 1e3 * touching.sinkage, s.lostAfterContact);
  EXPECT_GE(s.firstContact, touch - 1e-9);
  EXPECT_LE(s.firstContact, touch + 0.02);
  EXPECT_EQ(s.lostAfterContact, 0u);
  EXPECT_NEAR(s.sinkage / touching.sinkage, 1.0, 0.005);
}

TEST(Rig, TowedWheelFindsItsSpinAndNeedsPulling) {
  // A free-rolling (towed) wheel: its spin is solved implicitly each step; the soil's torque
  // about the axle then vanishes on average and the carriage must pull it (negative drawbar pull).
  for (auto model : {scm::kernels::FrictionModel::Coulomb, scm::kernels::FrictionModel::JanosiHanamoto}) {
    scm::Model m = scm::testing::drySandTerrain(0.005, 241, 81, -0.3, -0.2);
    m.options.contact.frictionModel = model;
    scm::World w;
    scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 20), std::tan(m.soil.phi), 0.005));
    scm::RigSpec rig;
    rig.mass = 100 / 9.81;
    rig.speed = 0.1;
    rig.startX = -0.1;
    rig.spin = scm::RigSpin::Towed;
    for (double dt : {0.01, 0.001}) {
      scm::Model fm = m;  // the same terrain, with a body of its own
      fm.bodies.clear();
      scm::World fresh;
      scm::addBody(fm, fresh, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 20), std::tan(m.soil.phi), 0.005));
      const auto series = scm::runRig(fm, fresh, rig, dt, int(std::lround(6.0 / dt)));
      double pull = 0, torque = 0, slip = 0, count = 0;
      for (const auto& s : series)
        if (s.time >= 4.0) {
          pull += s.drawbarPull;
          torque += s.torque;
          slip += s.slip;
          ++count;
        }
      pull /= count;
      torque /= count;
      slip /= count;
      std::printf("towed (%s, dt %g): pull %.2f N, soil torque %.4f N m, slip %.4f\n",
                  model == scm::kernels::FrictionModel::Coulomb ? "coulomb" : "janosi", dt, pull, torque, slip);
      EXPECT_LT(pull, -1.0);
      EXPECT_LT(std::abs(torque), 0.05);  // no driving torque: the soil's moment balances out
      EXPECT_LT(std::abs(slip), 0.1);
    }
  }
}

TEST(Rig, WheelPressedWithoutRollingSinksLessThanARollingOne) {
  // A wheel only pressed down (quasi-static, no rolling) has two-sided contact: front and
  // rear arcs both carry load, so it needs less sinkage than the rolling wheel, whose rear
  // arc meets soil it has already pressed (docs/equations.md §8). Its reference is Bekker's law on both
  // arcs: each carries W/2. Bekker's assumptions as above; lowered 0.02 mm per step.
  const double W = 100, r = 0.15, b = 0.1, d = 0.005;
  scm::Model m = scm::testing::drySandTerrain(d, 121, 81, -0.3, -0.2);
  m.options.centrality = scm::kernels::Centrality::Uniform;
  m.options.contact.friction = false;
  m.options.contact.bulldozing = false;
  m.options.deformation.deposition = false;
  m.options.deformation.erosion = false;
  scm::World w;
  scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(r, b, 720, 20), std::tan(m.soil.phi), 0.005));
  const double dz = 2e-5, dt = 0.01;
  double pressed = -1, before = 0, fzBefore = 0;
  for (int k = 1; k <= 2000 && pressed < 0; ++k) {
    scm::Pose p;
    p.position = Eigen::Vector3d(0.0013, 0.0007, r - k * dz);  // off the nodes, as the bevameter
    w.bodies[0].setPose(p);
    w.bodies[0].setTwist({Eigen::Vector3d(0, 0, -dz / dt), Eigen::Vector3d::Zero()});
    scm::step(m, w, dt);
    const double fz = w.contacts[0].contact.total.force.z(), z = k * dz;
    if (fz >= W) pressed = before + (z - before) * (W - fzBefore) / (fz - fzBefore);
    before = z;
    fzBefore = fz;
  }
  const double twoSided = bekkerExactSinkage(drySand(), W / 2, r, b);
  const double rolling = rollSlowly(d, 0.01, true).sinkage;
  std::printf("pressed without rolling: %.3f mm (two-sided Bekker %.3f mm, %+.2f %%); rolling %.3f mm; "
              "one-sided Bekker %.3f mm\n",
              1e3 * pressed, 1e3 * twoSided, 100 * (pressed / twoSided - 1), 1e3 * rolling,
              1e3 * bekkerExactSinkage(drySand(), W, r, b));
  ASSERT_GT(pressed, 0);
  EXPECT_LT(pressed, 0.8 * rolling);
  EXPECT_NEAR(pressed / twoSided, 1.0, 0.03);
}

TEST(Rig, TorqueDrivenWheelFindsTheSlipOfItsTorque) {
  // Driven at the torque a wheel needs at slip 0.2, a free spin settles at that slip and pull.
  scm::Model m = scm::testing::drySandTerrain(0.005, 441, 81, -0.3, -0.2);  // 2.2 m: room for 14 s at 0.1 m/s
  m.options.contact.frictionModel = scm::kernels::FrictionModel::JanosiHanamoto;
  scm::RigSpec rig;
  rig.mass = 100 / 9.81;
  rig.speed = 0.1;
  rig.startX = -0.1;
  auto steady = [&](const scm::RigSpec& r) {
    scm::World w;
    scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 20), std::tan(m.soil.phi), 0.005));
    double pull = 0, torque = 0, slip = 0, count = 0, early[2] = {1, -1}, late[2] = {1, -1};
    // A torque-driven wheel's slip oscillates slowly about its mean (the shear answers a change
    // of slip only once the soil has passed under the contact), so a long window.
    for (const auto& s : scm::runRig(m, w, r, 0.01, 1400)) {
      double* range = s.time < 1.0 ? nullptr : s.time < 4.0 ? early : late;
      if (range) range[0] = std::min(range[0], s.slip), range[1] = std::max(range[1], s.slip);
      if (s.time >= 4.0) {
        pull += s.drawbarPull;
        torque += s.torque;
        slip += s.slip;
        ++count;
      }
    }
    if (r.spin == scm::RigSpin::Torque)
      std::printf("torque-driven slip: %.3f..%.3f over 1-4 s, %.3f..%.3f over 4-14 s\n", early[0], early[1], late[0],
                  late[1]);
    return std::array<double, 3>{pull / count, torque / count, slip / count};
  };
  rig.slip = 0.2;
  const auto prescribed = steady(rig);
  rig.slip = 0.0;  // the spin starts rolling freely
  rig.spin = scm::RigSpin::Torque;
  rig.driveTorque = prescribed[1];
  const auto driven = steady(rig);
  std::printf("prescribed slip 0.2: pull %.2f N, torque %.3f N m; driven at that torque: slip %.4f, pull %.2f N, "
              "torque %.3f N m\n",
              prescribed[0], prescribed[1], driven[2], driven[0], driven[1]);
  EXPECT_NEAR(driven[2], 0.2, 0.03);
  EXPECT_NEAR(driven[1], prescribed[1], 0.02 * prescribed[1]);  // the soil balances the drive
  EXPECT_NEAR(driven[0], prescribed[0], 0.1 * prescribed[0]);
}
