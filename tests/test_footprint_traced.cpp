// The traced sub-cell footprint (kernels/footprint_traced.cpp, issue 8): the contour followed
// through the mesh is the body's section exactly, so a bevameter probe's footprint area and
// contour length are its mesh polygon's (not pi r^2, which a 256-gon misses by 1e-4) at any
// offset from the grid and any turn; a wheel's area agrees with brute-force sampling of the
// same definition; where a part of the body hides another (a deep grouser wheel) the trace
// gives way to the sampled lattice; and the identification bar holds for every soil.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "scenarios/bevameter.hpp"
#include "engine/body_state.hpp"
#include "engine/mesh_generators.hpp"
#include "engine/model.hpp"
#include "engine/step.hpp"
#include "engine/terrain.hpp"
#include "engine/world.hpp"
#include "io/soil_json.hpp"

namespace scm {
namespace {

constexpr double kPi = std::numbers::pi;

Model flatGrid(double d, double half = 0.6) {
  Model m;
  m.grid.spacing = d;
  m.grid.x0 = m.grid.y0 = -half;
  m.grid.nx = m.grid.ny = std::int64_t(std::llround(2 * half / d)) + 1;
  m.options.deformation.enabled = false;
  return m;
}

struct Traced {
  kernels::TraceReport report;
  double area = 0.0, contour = 0.0;
};

// The footprint stage (node rays, then the trace) for one pose of one body on the world's soil.
Traced trace(const Model& m, World& w) {
  detectFootprint(m, w, 0);
  Traced t;
  t.report = kernels::tracedAreas(m.bodies[0].caster(), w.bodies[0].rayFrame(), m.bodies[0].surface(),
                                  w.scratch[0].field, w.scratch[0].trace);
  for (std::size_t n = 0; n < w.scratch[0].field.win.size(); ++n) {
    t.area += w.scratch[0].field.area[n];
    t.contour += w.scratch[0].field.contour[n];
  }
  return t;
}

// The same definition of the footprint, {zb < h} with h bilinear between the nodes, sampled
// at S x S points per dual cell with one ray each: the reference for curved bodies [m^2].
double sampledArea(const Model& m, const World& w, int S) {
  const kernels::FootprintField& f = w.scratch[0].field;
  const kernels::Window& W = f.win;
  const BodyModel& body = m.bodies[0];
  const kernels::RayFrame fr = w.bodies[0].rayFrame();
  const float oz = fr.originZ(), tfar = fr.tfar();
  double area = 0.0;
  for (int lj = 0; lj < W.ny; ++lj)
    for (int li = 0; li < W.nx; ++li)
      for (int b = 0; b < S; ++b)
        for (int a = 0; a < S; ++a) {
          const double x = W.x(li) + ((a + 0.5) / S - 0.5) * W.d, y = W.y(lj) + ((b + 0.5) / S - 0.5) * W.d;
          std::int32_t prim;
          const float t = body.caster().castUp1(fr.rotation, float(x - fr.position.x()), float(y - fr.position.y()), oz, tfar, &prim);
          if (prim < 0) continue;
          const double u = std::clamp((x - W.x0) / W.d, 0.0, W.nx - 1.0), v = std::clamp((y - W.y0) / W.d, 0.0, W.ny - 1.0);
          const int i = std::min(int(u), W.nx - 2), j = std::min(int(v), W.ny - 2);
          const double fu = u - i, fv = v - j;
          const double h = (1 - fv) * ((1 - fu) * f.h[W.index(i, j)] + fu * f.h[W.index(i + 1, j)]) +
                           fv * ((1 - fu) * f.h[W.index(i, j + 1)] + fu * f.h[W.index(i + 1, j + 1)]);
          if (fr.position.z() + double(oz) + double(t) < h) area += W.d * W.d / (S * S);
        }
  return area;
}

TEST(FootprintTraced, ProbeIsItsMeshPolygonAtAnyOffsetAndTurn) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int rim = 256;
  double worstArea = 0.0, worstContour = 0.0;
  for (double D : {0.10, 0.15, 0.30})
    for (double d : {0.005, 0.0075, 0.01}) {
      // The 256-gon's own area and perimeter, the section of the probe at the soil surface.
      const double R = 0.5 * D, area = 0.5 * rim * R * R * std::sin(2 * kPi / rim), length = 2 * rim * R * std::sin(kPi / rim);
      Model m = flatGrid(d);
      for (int k = 0; k < 8; ++k) {
        World w;
        addBody(m, w, BodyModel("probe", makeProbe(D, 0.05, rim, d), 0.5, 0.005));
        Pose p;
        p.position = {d * unit(random), d * unit(random), -0.02};
        p.orientation = Eigen::AngleAxisd(kPi * unit(random), Eigen::Vector3d::UnitZ());
        w.bodies[0].setPose(p);
        const Traced t = trace(m, w);
        ASSERT_TRUE(t.report.ok) << "D " << D << " d " << d << " pose " << k << " failure " << t.report.failure;
        EXPECT_EQ(t.report.loops, 1);
        worstArea = std::max(worstArea, std::abs(t.area / area - 1));
        worstContour = std::max(worstContour, std::abs(t.contour / length - 1));
        EXPECT_LT(std::abs(t.area / area - 1), 1e-5) << "D " << D << " d " << d;
        EXPECT_LT(std::abs(t.contour / length - 1), 1e-5) << "D " << D << " d " << d;
      }
    }
  std::printf("probe 0.10-0.30 m at 5-10 mm, 72 poses: worst relative error area %.2g, contour %.2g\n", worstArea,
              worstContour);
}

// Centred on a node at a spacing that puts rim vertices right above nodes: the contour passes
// through nodes, whose rays are in or out by a rounding.
TEST(FootprintTraced, ProbeCentredOnANodeWithRimVerticesOnNodes) {
  for (double d : {0.005, 0.0025}) {
    Model m = flatGrid(d);
    World w;
    addBody(m, w, BodyModel("probe", makeProbe(0.10, 0.05, 256, d), 0.5, 0.005));
    Pose p;
    p.position = {0.0, 0.0, -0.02};
    w.bodies[0].setPose(p);
    const Traced t = trace(m, w);
    ASSERT_TRUE(t.report.ok) << d << " failure " << t.report.failure;
    const double R = 0.05, area = 0.5 * 256 * R * R * std::sin(2 * kPi / 256);
    EXPECT_LT(std::abs(t.area / area - 1), 1e-9) << d;
  }
}

// A probe tilted so that its rim leaves the soil on one side: the contour mixes silhouette
// runs (the rim under the soil) and zero lines (the bottom face crossing the surface).
TEST(FootprintTraced, TiltedProbeAgreesWithSampling) {
  const double d = 0.01;
  Model m = flatGrid(d);
  World w;
  addBody(m, w, BodyModel("probe", makeProbe(0.20, 0.05, 256, d), 0.5, 0.005));
  Pose p;
  p.position = {0.0031, -0.0017, -0.004};
  p.orientation = Eigen::AngleAxisd(0.08, Eigen::Vector3d(1, 2, 0).normalized());
  w.bodies[0].setPose(p);
  const Traced t = trace(m, w);
  ASSERT_TRUE(t.report.ok) << t.report.failure;
  const double reference = sampledArea(m, w, 60);
  std::printf("tilted probe: traced %.7g m^2, sampled %.7g m^2 (%+.2g)\n", t.area, reference, t.area / reference - 1);
  EXPECT_GT(t.area, 0.2 * kPi * 0.01);  // partly out of the soil: not the whole face
  EXPECT_LT(t.area, 0.9 * kPi * 0.01);
  EXPECT_NEAR(t.area / reference, 1.0, 2e-3);  // 60 x 60 samples per cell: the sampling's own error
}

// A wheel (curved: zero lines across its width, silhouettes along its sides), rolled to any
// angle and cambered, on flat and on rough soil.
TEST(FootprintTraced, WheelAgreesWithSamplingOnFlatAndRoughSoil) {
  std::mt19937 random(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (double rough : {0.0, 0.0005}) {
    const double d = 0.01;
    Model m = flatGrid(d);
    for (int k = 0; k < 3; ++k) {
      World w;
      addBody(m, w, BodyModel("wheel", makeWheel(0.15, 0.1, 360, 10), 0.5, 0.005));
      if (rough > 0)
        for (std::int64_t j = 0; j < m.grid.ny; ++j)
          for (std::int64_t i = 0; i < m.grid.nx; ++i)
            if (std::abs(m.grid.x(i)) < 0.25 && std::abs(m.grid.y(j)) < 0.12)
              w.terrain.setOffset(i, j, HeightField::toUnits(rough * unit(random)));
      Pose p;
      p.position = {0.01 * unit(random), 0.01 * unit(random), 0.13};
      p.orientation = Eigen::AngleAxisd(3.0 * unit(random), Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(0.1 * unit(random), Eigen::Vector3d::UnitX());
      w.bodies[0].setPose(p);
      const Traced t = trace(m, w);
      ASSERT_TRUE(t.report.ok) << "rough " << rough << " pose " << k << " failure " << t.report.failure;
      const double reference = sampledArea(m, w, 40);
      std::printf("wheel, rough %.4f m, pose %d: traced %.7g m^2, sampled %.7g m^2 (%+.2g)\n", rough, k, t.area,
                  reference, t.area / reference - 1);
      EXPECT_NEAR(t.area / reference, 1.0, 1e-3);
    }
  }
}

// On twisted soil the zero line is a hyperbola and f = zT - h is quadratic along a triangle's
// edge (linear only along a grid axis). A horizontal plate at height z0 over the saddle
// h = c x y (bilinear in every cell, so the model's soil is exactly it) covers {x y > z0 / c}
// within its square, whose area is an integral over x of a closed-form length.
struct Saddle {
  static constexpr double d = 0.01, c = 2.0, z0 = 0.002, L = 0.1;
  Model m = flatGrid(d);
  World w;
  Saddle() {
    addBody(m, w, BodyModel("plate", makePlate(2 * L, 2 * L, 0.02, 0.0125), 0.5, 0.005));
    for (std::int64_t j = 0; j < m.grid.ny; ++j)
      for (std::int64_t i = 0; i < m.grid.nx; ++i)
        if (std::abs(m.grid.x(i)) < 0.2 && std::abs(m.grid.y(j)) < 0.2)
          w.terrain.setOffset(i, j, HeightField::toUnits(c * m.grid.x(i) * m.grid.y(j)));
  }
  // The plate's bottom face at z0, centred at (x, y); the area it covers [m^2]: for each x the
  // part of [y0, y1] with x y > z0 / c (Simpson, kinks resolved finely).
  double place(double x, double y) {
    Pose p;
    p.position = {x, y, z0};
    w.bodies[0].setPose(p);
    const double k = z0 / c, x0 = x - L, x1 = x + L, y0 = y - L, y1 = y + L;
    auto length = [&](double u) {
      if (u > 0) return std::max(0.0, y1 - std::max(y0, k / u));
      if (u < 0) return std::max(0.0, std::min(y1, k / u) - y0);
      return 0.0;
    };
    const int N = 400000;
    double exact = length(x0) + length(x1);
    for (int q = 1; q < N; ++q) exact += (q % 2 ? 4.0 : 2.0) * length(x0 + (x1 - x0) * q / N);
    return exact * (x1 - x0) / (3.0 * N);
  }
};

TEST(FootprintTraced, PlateOverASaddleCoversTheExactHyperbolicArea) {
  Saddle sd;
  const double centres[3][2] = {{0.0013, 0.0007}, {-0.0041, 0.0029}, {0.0077, -0.0052}};
  for (const auto& ctr : centres) {
    const double exact = sd.place(ctr[0], ctr[1]);
    const Traced t = trace(sd.m, sd.w);
    ASSERT_TRUE(t.report.ok) << "failure " << t.report.failure;
    std::printf("plate over a saddle at (%.4f, %.4f): traced %.9g m^2, exact %.9g m^2 (%+.2g)\n", ctr[0], ctr[1], t.area,
                exact, t.area / exact - 1);
    // The bound: chords of the (convex) hyperbola stay within 1e-4 d of it (the refinement's
    // sagitta), so they miss at most (2/3) 1e-4 d over its ~0.4 m: 2.7e-7 m^2, 2e-5 of the area.
    // Interpolating f linearly along triangle edges instead gave +6e-5 to +1.6e-4.
    EXPECT_NEAR(t.area / exact, 1.0, 2e-5);
  }
}

// subcell_sagitta: a coarser refinement of the same hyperbola keeps the area within its own
// bound, (2/3) sagitta d over the curve's ~0.4 m, with fewer contour points.
TEST(FootprintTraced, CoarserSagittaStaysWithinItsBoundWithFewerPoints) {
  Saddle sd;
  const double exact = sd.place(0.0013, 0.0007);
  int lastPoints = 0;
  for (double sagitta : {1e-4, 1e-3, 1e-2}) {
    kernels::FootprintField& f = sd.w.scratch[0].field;
    detectFootprint(sd.m, sd.w, 0);
    const kernels::TraceReport r = kernels::tracedAreas(sd.m.bodies[0].caster(), sd.w.bodies[0].rayFrame(),
                                                        sd.m.bodies[0].surface(), f, sd.w.scratch[0].trace, sagitta);
    ASSERT_TRUE(r.ok) << "failure " << r.failure;
    double area = 0.0;
    for (double a : f.area) area += a;
    const double bound = (2.0 / 3.0) * sagitta * Saddle::d * 0.4 / exact;
    std::printf("sagitta %g d: %d points, area %+.2g (bound %.2g)\n", sagitta, r.points, area / exact - 1, bound);
    EXPECT_NEAR(area / exact, 1.0, bound) << "sagitta " << sagitta;
    if (lastPoints > 0) {
      EXPECT_LT(r.points, lastPoints) << "sagitta " << sagitta;
    }
    lastPoints = r.points;
  }
}

// Grousers deep in the soil: beyond a grouser's flank the rim between grousers is under the
// soil too, hidden from the grouser's surface. The trace says so, and the engine falls back to
// the sampled lattice, giving exactly what the lattice gives.
TEST(FootprintTraced, HiddenPartsFallBackToTheSampledLattice) {
  const double d = 0.01;
  Model m = flatGrid(d);
  World w;
  addBody(m, w, BodyModel("grousers", makeGrouserWheel(0.15, 0.1, 360, 1, 8, 0.01, 0.02), 0.5, 0.005));
  Pose p;
  p.position = {0.0013, 0.0007, 0.15 - 0.005};  // rim 5 mm deep, grouser tips 15 mm
  w.bodies[0].setPose(p);
  const Traced t = trace(m, w);
  EXPECT_FALSE(t.report.ok);
  detectFootprint(m, w, 0);
  const std::vector<double> engine = w.scratch[0].field.area;
  EXPECT_EQ(w.scratch[0].footprintFallbacks, 2u);  // both detectFootprint calls
  m.options.subcell.traced = false;
  detectFootprint(m, w, 0);
  EXPECT_EQ(engine, w.scratch[0].field.area);
}

// The identification bar of the issue: n, kc and kphi back within 0.1 % for every soil of
// datasets/soils/, pairs of probe diameters from 0.10 to 0.30 m, at 5, 7.5 and 10 mm.
TEST(FootprintTraced, IdentificationWithinATenthOfAPercentForEverySoil) {
  const std::filesystem::path soils = std::filesystem::path(SCM_SOURCE_DIR) / "datasets" / "soils";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(soils))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 8u);
  double worst = 0.0;
  for (const auto& file : files) {
    const Soil soil = io::readSoilFile(file.string()).soil;
    for (const auto& pair : {std::vector<double>{0.10, 0.30}, std::vector<double>{0.10, 0.15}, std::vector<double>{0.20, 0.30}}) {
      BevameterSpec spec;
      spec.diameters = pair;
      spec.methods = {kernels::FootprintMethod::Subcell};
      spec.probes = {ProbeMesh::Fine};
      spec.sinkageStep = 0.004;
      const BevameterResult r = runBevameter(soil, ModelOptions{}, spec);
      ASSERT_EQ(r.identification.size(), 3u);
      for (const auto& id : r.identification) {
        const BekkerFit& f = id.identified;
        const double en = f.n / soil.n - 1, ekc = f.kc / soil.kc - 1, ekphi = f.kphi / soil.kphi - 1;
        worst = std::max({worst, std::abs(en), std::abs(ekc), std::abs(ekphi)});
        EXPECT_LT(std::abs(en), 1e-3) << file.filename() << " D " << pair[0] << "/" << pair[1] << " d " << id.resolution;
        EXPECT_LT(std::abs(ekc), 1e-3) << file.filename() << " D " << pair[0] << "/" << pair[1] << " d " << id.resolution;
        EXPECT_LT(std::abs(ekphi), 1e-3) << file.filename() << " D " << pair[0] << "/" << pair[1] << " d " << id.resolution;
      }
    }
  }
  std::printf("identification over %zu soils x 3 probe pairs x 3 spacings: worst relative error %.3g\n",
              files.size(), worst);
}

}  // namespace
}  // namespace scm

namespace scm {
namespace {

TEST(FootprintWindow, HoldsEveryNodeTheBodyPressesAtAnyTurnOnARollingBase) {
  // The window is cut from 64 turned cluster boxes at the soil's highest under each: it must
  // still hold every node whose ray finds the body below the soil (checked against every
  // grid node under the body's whole box), and be smaller than that box.
  Model m = flatGrid(0.01, 1.0);
  ElevationGrid g;
  g.nx = g.ny = 5;
  g.x0 = g.y0 = -1.0;
  g.cell = 0.5;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) g.z.push_back(0.03 * std::sin(1.3 * i + 0.7 * j));
  m.base = BaseSurface::dem(g);
  World w;
  addBody(m, w, BodyModel("wheel", makeWheel(0.15, 0.1, 360, 1), 0.5, 0.005));
  std::size_t smaller = 0;
  for (int k = 0; k < 24; ++k) {
    Pose p;
    p.position = {-0.3 + 0.025 * k, 0.01 * k - 0.1, 0.15 + m.base.height(-0.3 + 0.025 * k, 0.0) - 0.02};
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.37 * k, Eigen::Vector3d::UnitY())) *
                    Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * (k % 5), Eigen::Vector3d::UnitZ()));
    w.bodies[0].setPose(p);
    detectFootprint(m, w, 0);
    const kernels::Window win = w.scratch[0].field.win;
    std::vector<std::uint8_t> inside(w.scratch[0].field.inside.begin(), w.scratch[0].field.inside.end());
    // The whole box, every node cast.
    const Eigen::Vector3d lo = w.bodies[0].worldLower(), hi = w.bodies[0].worldUpper();
    kernels::FootprintField full;
    full.resize(windowFor(m.grid, lo.x(), lo.y(), hi.x(), hi.y(), 1));
    gatherHeights(m.grid, m.base, w.terrain, full.win, w.scratch[0].units, full.h, full.h0);
    kernels::castNodeRays(m.bodies[0].caster(), w.bodies[0].rayFrame(), full);
    std::size_t pressed = 0;
    for (int lj = 0; lj < full.win.ny; ++lj)
      for (int li = 0; li < full.win.nx; ++li) {
        if (!full.inside[full.win.index(li, lj)]) continue;
        ++pressed;
        const std::int64_t a = full.win.i0 + li - win.i0, b = full.win.j0 + lj - win.j0;
        ASSERT_TRUE(a >= 1 && b >= 1 && a < win.nx - 1 && b < win.ny - 1) << "pose " << k << " node " << li << "," << lj;
        EXPECT_TRUE(inside[win.index(int(a), int(b))]);
      }
    EXPECT_GT(pressed, 0u);
    if (win.size() < full.win.size()) ++smaller;
  }
  EXPECT_EQ(smaller, 24u);
}

}  // namespace
}  // namespace scm
