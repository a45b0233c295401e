// Footprint geometry through the engine (docs/equations.md §3, §4, §8): a flat bevameter probe of
// diameter 0.15 m pressed 0.02 m into flat soil. With the subcell method the area is
// pi r^2 within 1 % and b* = r within 2 % at every grid offset and resolution; the columns
// and rays baselines are measured and reported, not held to that bar. A 1-thread and a
// 2-thread run give the same bits.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "scenarios/bevameter.hpp"  // methodName
#include "tests/test_models.hpp"
#include "engine/body_state.hpp"
#include "engine/mesh_generators.hpp"
#include "engine/model.hpp"
#include "engine/step.hpp"
#include "engine/world.hpp"
#include "engine/base_surface.hpp"
#include "io/dem.hpp"

namespace scm {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDiameter = 0.15, kRadius = 0.5 * kDiameter, kSink = 0.02;

Soil dlrA() { return scm::testing::dlrA(); }  // datasets/soils/dlr-a.json

Model probeModel(kernels::FootprintMethod method, double d) {
  Model m;
  m.soil = dlrA();
  m.grid.spacing = d;
  m.grid.x0 = -0.6;  // node at x = 0, y = 0 (within rounding)
  m.grid.y0 = -0.6;
  m.grid.nx = std::int64_t(std::llround(1.2 / d)) + 1;
  m.grid.ny = m.grid.nx;
  m.base = BaseSurface::flat(0.0);
  m.options.footprint = method;
  m.options.deformation.enabled = false;
  return m;
}

struct Measured {
  double area = 0, contour = 0, bstar = 0;
  std::size_t patches = 0, nodes = 0;
  kernels::Wrench total;
  std::vector<double> nodeArea, nodeContour;
};

// The probe (256 rim segments, interior spacing = grid spacing) with its bottom kSink below
// the soil surface z = 0 and its centre at (cx, cy).
Measured pressProbe(kernels::FootprintMethod method, double d, double cx, double cy) {
  Model m = probeModel(method, d);
  World w;
  addBody(m, w, BodyModel("probe", makeProbe(kDiameter, 0.05, 256, d), std::tan(m.soil.phi), 0.005));
  Pose pose;
  pose.position = {cx, cy, -kSink};
  w.bodies[0].setPose(pose);
  detectFootprint(m, w, 0);
  contactForces(m, w, 0);
  const BodyContact& c = w.contacts[0];
  Measured r;
  r.area = c.area;
  r.contour = c.contour;
  r.bstar = c.bstar;
  r.patches = c.patches;
  r.nodes = c.footprintNodes;
  r.total = c.contact.total;
  r.nodeArea = w.scratch[0].field.area;
  r.nodeContour = w.scratch[0].field.contour;
  return r;
}

double areaError(const Measured& r) { return (r.area - kPi * kRadius * kRadius) / (kPi * kRadius * kRadius); }
double bstarError(const Measured& r) { return (r.bstar - kRadius) / kRadius; }

std::string key(const char* method, const char* what, double d, int offset = -1) {
  std::ostringstream s;
  s << method << "_" << what << "_d" << d * 1000 << "mm";
  if (offset >= 0) s << "_offset" << offset;
  return s.str();
}

void report(const char* method, double d, int offset, double cx, double cy, const Measured& r) {
  std::ostringstream s;
  s.precision(4);
  s << "[footprint " << method << " d=" << d * 1000 << " mm offset (" << cx * 1000 << ", " << cy * 1000
    << ") mm] area err " << 100 * areaError(r) << " %, b* err " << 100 * bstarError(r) << " %, patches "
    << r.patches << ", Fz " << r.total.force.z() << " N\n";
  std::cout << s.str();
  ::testing::Test::RecordProperty(key(method, "area_err", d, offset), std::to_string(areaError(r)));
  ::testing::Test::RecordProperty(key(method, "bstar_err", d, offset), std::to_string(bstarError(r)));
}

// The ideal flat-probe force F = pi r^2 (kc/r + kphi) z^n (docs/equations.md §8; 142.2 N at 0.02 m).
double idealForce() {
  const Soil s = dlrA();
  return kPi * kRadius * kRadius * (s.kc / kRadius + s.kphi) * std::pow(kSink, s.n);
}

TEST(Footprint, SubcellProbeAreaAndBstar) {
  const double d = 0.01, cx = 0.0013, cy = 0.0007;
  const Measured r = pressProbe(kernels::FootprintMethod::Subcell, d, cx, cy);
  report("subcell", d, -1, cx, cy, r);
  ASSERT_EQ(r.patches, 1u);
  EXPECT_NEAR(areaError(r), 0.0, 0.01);
  EXPECT_NEAR(bstarError(r), 0.0, 0.02);
  // A flat probe: centrality has unit area-weighted mean, so F = A (kc/b* + kphi) z^n.
  const Soil s = dlrA();
  const double F = r.area * (s.kc / r.bstar + s.kphi) * std::pow(kSink, s.n);
  EXPECT_NEAR(r.total.force.z(), F, 1e-6 * F);
  EXPECT_NEAR(r.total.force.z(), idealForce(), 0.01 * idealForce());
  EXPECT_NEAR(r.total.force.x(), 0.0, 1e-9 * F);  // flat bottom: the normal is vertical
  EXPECT_NEAR(r.total.force.y(), 0.0, 1e-9 * F);
}

// The baselines: errors measured and reported; only sanity is asserted.
TEST(Footprint, ColumnsAndRaysReported) {
  const double d = 0.01, cx = 0.0013, cy = 0.0007;
  for (kernels::FootprintMethod method : {kernels::FootprintMethod::Columns, kernels::FootprintMethod::Rays}) {
    const Measured r = pressProbe(method, d, cx, cy);
    report(methodName(method), d, -1, cx, cy, r);
    EXPECT_TRUE(std::isfinite(r.area)) << methodName(method);
    EXPECT_TRUE(std::isfinite(r.bstar)) << methodName(method);
    EXPECT_TRUE(r.total.force.allFinite()) << methodName(method);
    EXPECT_GE(r.patches, 1u) << methodName(method);
    EXPECT_NEAR(areaError(r), 0.0, 0.30) << methodName(method);
  }
}

TEST(Footprint, SubcellAtManyOffsetsAndSpacings) {
  std::mt19937_64 rng(314159);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double d : {0.005, 0.0075, 0.01}) {
    double worstA = 0, worstB = 0;
    for (int k = 0; k < 6; ++k) {
      // Offsets of the probe centre from a grid node, anywhere in the cell.
      const double cx = k == 0 ? 0.0013 : d * u(rng), cy = k == 0 ? 0.0007 : d * u(rng);
      const Measured r = pressProbe(kernels::FootprintMethod::Subcell, d, cx, cy);
      report("subcell", d, k, cx, cy, r);
      ASSERT_EQ(r.patches, 1u) << "d " << d << " offset " << k;
      EXPECT_NEAR(areaError(r), 0.0, 0.01) << "d " << d << " offset (" << cx << ", " << cy << ")";
      EXPECT_NEAR(bstarError(r), 0.0, 0.02) << "d " << d << " offset (" << cx << ", " << cy << ")";
      worstA = std::max(worstA, std::abs(areaError(r)));
      worstB = std::max(worstB, std::abs(bstarError(r)));
    }
    std::cout << "[footprint subcell d=" << d * 1000 << " mm] worst |area err| " << 100 * worstA
              << " %, worst |b* err| " << 100 * worstB << " %\n";
    RecordProperty(key("subcell", "worst_area_err", d), std::to_string(worstA));
    RecordProperty(key("subcell", "worst_bstar_err", d), std::to_string(worstB));
  }
}

// The baselines at the other spacings, reported for the speed/accuracy trade.
TEST(Footprint, BaselinesAtSpacingsReported) {
  for (double d : {0.005, 0.0075}) {
    for (kernels::FootprintMethod method : {kernels::FootprintMethod::Columns, kernels::FootprintMethod::Rays}) {
      const Measured r = pressProbe(method, d, 0.0013, 0.0007);
      report(methodName(method), d, -1, 0.0013, 0.0007, r);
      EXPECT_TRUE(std::isfinite(r.area) && std::isfinite(r.bstar));
      EXPECT_NEAR(areaError(r), 0.0, 0.30) << methodName(method) << " d " << d;
    }
  }
}

// Far from the terrain origin the footprint is the same (docs/equations.md §3: rays are formed in the
// body's frame, cell areas about a local origin).
TEST(Footprint, SubcellFarFromOrigin) {
  const double d = 0.01;
  const Measured nearO = pressProbe(kernels::FootprintMethod::Subcell, d, 0.0013, 0.0007);
  Model m = probeModel(kernels::FootprintMethod::Subcell, d);
  m.grid.x0 = 20000.0 - 0.6;  // 20 km out: float32 would have 2 mm steps there
  m.grid.y0 = -15000.0 - 0.6;
  World w;
  addBody(m, w, BodyModel("probe", makeProbe(kDiameter, 0.05, 256, d), 0.5, 0.005));
  Pose pose;
  pose.position = {20000.0013, -14999.9993, -kSink};
  w.bodies[0].setPose(pose);
  detectFootprint(m, w, 0);
  contactForces(m, w, 0);
  const BodyContact& c = w.contacts[0];
  std::cout << "[footprint far] area rel diff " << (c.area - nearO.area) / nearO.area << ", b* rel diff "
            << (c.bstar - nearO.bstar) / nearO.bstar << "\n";
  EXPECT_NEAR(c.area, nearO.area, 1e-6 * nearO.area);
  EXPECT_NEAR(c.bstar, nearO.bstar, 1e-6 * nearO.bstar);
  EXPECT_NEAR(c.contact.total.force.z(), nearO.total.force.z(), 1e-6 * nearO.total.force.z());
}

TEST(Footprint, SameBitsOnOneAndTwoThreads) {
  const double d = 0.01;
  for (kernels::FootprintMethod method :
       {kernels::FootprintMethod::Subcell, kernels::FootprintMethod::Rays, kernels::FootprintMethod::Columns}) {
    Measured one, two;
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      one = pressProbe(method, d, 0.0013, 0.0007);
    }
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
      two = pressProbe(method, d, 0.0013, 0.0007);
    }
    const char* name = methodName(method);
    EXPECT_EQ(std::memcmp(&one.area, &two.area, sizeof(double)), 0) << name;
    EXPECT_EQ(std::memcmp(&one.contour, &two.contour, sizeof(double)), 0) << name;
    EXPECT_EQ(std::memcmp(&one.bstar, &two.bstar, sizeof(double)), 0) << name;
    EXPECT_EQ(std::memcmp(one.total.force.data(), two.total.force.data(), 3 * sizeof(double)), 0) << name;
    EXPECT_EQ(std::memcmp(one.total.moment.data(), two.total.moment.data(), 3 * sizeof(double)), 0) << name;
    ASSERT_EQ(one.nodeArea.size(), two.nodeArea.size());
    EXPECT_EQ(std::memcmp(one.nodeArea.data(), two.nodeArea.data(), one.nodeArea.size() * sizeof(double)), 0) << name;
    EXPECT_EQ(std::memcmp(one.nodeContour.data(), two.nodeContour.data(), one.nodeContour.size() * sizeof(double)), 0)
        << name;
    EXPECT_GT(one.area, 0.0);
  }
}

// A footprint window is cut cluster by cluster at the soil's highest over each cluster's box
// (BodyState::boundsBelow); clusters whose box starts above the cut over the whole body are
// skipped without a cut of their own. Over a rolling base, at random poses and offset
// bounds, that must give exactly the bounds of cutting every cluster, with fewer cuts.
// A 40 m rolling base, steeper than the traverse scenes' (wavelength 8 m): cuts differ more
// across a wheel.
BaseSurface steepRollingBase() {
  io::RollingDemOptions o;
  o.cell = 1.0;
  o.nx = o.ny = 41;
  o.x0 = o.y0 = -20.0;
  o.amplitude = 0.25;
  o.wavelength = 8.0;
  o.seed = 5;
  return BaseSurface::dem(io::makeRollingDem(o));
}

TEST(Footprint, WindowCutSkipsOnlyClustersAboveTheWholeBodysCut) {
  const BaseSurface base = steepRollingBase();
  const double r = 0.1425;
  const BodyModel wheel("wheel", makeWheel(r, 0.12, 360, 1), 0.5, 0.01);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t skipping = 0, every = 0, reaching = 0;
  for (int trial = 0; trial < 300; ++trial) {
    BodyState s;
    Pose p;
    const double x = -15.0 + 30.0 * u(rng), y = -15.0 + 30.0 * u(rng);
    p.position = Eigen::Vector3d(x, y, base.height(x, y) + r - 0.06 * u(rng) + 0.02);
    p.orientation = Eigen::AngleAxisd(6.3 * u(rng), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(0.2 * (u(rng) - 0.5), Eigen::Vector3d::UnitX()) *
                    Eigen::AngleAxisd(6.3 * u(rng), Eigen::Vector3d::UnitY());
    s.setPose(p);
    kinematics(wheel, s);
    const double offset = 0.03 * u(rng);
    auto cut = [&](double xlo, double ylo, double xhi, double yhi) {
      ++skipping;
      return base.maxOver(xlo, ylo, xhi, yhi) + offset;
    };
    // The whole body's cut made useless (+inf bounds every cluster's: nothing is skipped).
    auto cutEach = [&](double xlo, double ylo, double xhi, double yhi) {
      ++every;
      if (xlo == s.worldLower().x() && ylo == s.worldLower().y() && xhi == s.worldUpper().x() && yhi == s.worldUpper().y())
        return std::numeric_limits<double>::infinity();
      return base.maxOver(xlo, ylo, xhi, yhi) + offset;
    };
    Eigen::Vector2d lo, hi, loEach, hiEach;
    const bool any = s.boundsBelow(cut, lo, hi), anyEach = s.boundsBelow(cutEach, loEach, hiEach);
    ASSERT_EQ(any, anyEach) << "trial " << trial;
    if (!any) continue;
    ++reaching;
    EXPECT_EQ(lo, loEach) << "trial " << trial;
    EXPECT_EQ(hi, hiEach) << "trial " << trial;
  }
  EXPECT_GT(reaching, 150u);  // most poses reach below the soil
  EXPECT_LT(skipping, every * 3 / 4) << skipping << " " << every;
}

// Which bodies are independent, found first from their bounding spheres' windows (a body
// whose sphere window meets no other's waits for its own task for its bounds and window):
// the same flags as from every body's exact window, and the windows found later the same.
// Six wheels at random poses round a random point of a rolling base, close enough that
// some meet and some do not.
TEST(Footprint, SphereWindowsGiveTheSameIndependence) {
  Model m;
  m.base = steepRollingBase();
  m.grid.spacing = 0.01;
  m.grid.x0 = m.grid.y0 = -18.0;
  m.grid.nx = m.grid.ny = 3601;
  World w;
  const double r = 0.1425;
  for (int b = 0; b < 6; ++b) addBody(m, w, BodyModel("wheel", makeWheel(r, 0.12, 360, 1), 0.5, 0.01));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t later = 0, exact = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double cx = -15.0 + 30.0 * u(rng), cy = -15.0 + 30.0 * u(rng), spread = 0.3 + 1.2 * u(rng);
    for (std::size_t b = 0; b < 6; ++b) {
      Pose p;
      const double x = cx + spread * (u(rng) - 0.5), y = cy + spread * (u(rng) - 0.5);
      p.position = Eigen::Vector3d(x, y, m.base.height(x, y) + r - 0.06 * u(rng) + 0.02);
      p.orientation = Eigen::AngleAxisd(6.3 * u(rng), Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(0.2 * (u(rng) - 0.5), Eigen::Vector3d::UnitX()) *
                      Eigen::AngleAxisd(6.3 * u(rng), Eigen::Vector3d::UnitY());
      w.bodies[b].setPose(p);
    }
    const std::int32_t bound = HeightField::toUnits(0.03 * u(rng));
    std::vector<kernels::Window> all, first;
    std::vector<std::uint8_t> independentAll, independentFirst, wait;
    independentBodies(m, w, bound, all, independentAll);
    independentBodies(m, w, bound, first, independentFirst, &wait);
    ASSERT_EQ(independentAll, independentFirst) << "trial " << trial;
    for (std::size_t b = 0; b < 6; ++b) {
      if (!wait[b]) {
        ++exact;
        continue;
      }
      ++later;
      EXPECT_TRUE(independentFirst[b]) << "trial " << trial << " body " << b;
      kinematics(m.bodies[b], w.bodies[b]);
      const kernels::Window win = footprintWindow(m, w, b, bound);
      EXPECT_TRUE(win.i0 == all[b].i0 && win.j0 == all[b].j0 && win.nx == all[b].nx && win.ny == all[b].ny)
          << "trial " << trial << " body " << b;
    }
  }
  EXPECT_GT(later, 100u);  // both ways taken often
  EXPECT_GT(exact, 100u);
}

}  // namespace
// A probe centred exactly on a node, at a spacing where its rim and bottom-face vertices
// fall on grid nodes and sub-cell samples: every such ray passes through a mesh edge or
// vertex. Without watertight intersection those rays slip between triangles, the
// footprint gets holes and the contour grows (b* was 6 % low here).
TEST(Footprint, SubcellExactlyCentredOnANode) {
  for (double d : {0.005, 0.0025}) {
    const Measured r = pressProbe(kernels::FootprintMethod::Subcell, d, 0.0, 0.0);
    EXPECT_EQ(r.patches, 1u) << d;
    EXPECT_LT(std::abs(areaError(r)), 0.01) << d;
    EXPECT_LT(std::abs(bstarError(r)), 0.02) << d;
    std::printf("centred on a node, d %.4f: area %+.4f %%, b* %+.4f %%\n", d, 100 * areaError(r), 100 * bstarError(r));
  }
}

}  // namespace scm
