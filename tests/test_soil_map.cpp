// Soil that varies over the terrain (issue 12, docs/model.md "Soil maps"): polygons and a label
// raster lay named soils, layers lie over softer soils, and each node's soil sets its
// pressure, strength, shear and angle of repose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <utility>

#include "engine/mesh_generators.hpp"
#include "engine/step.hpp"
#include "kernels/bekker.hpp"
#include "kernels/contact_forces.hpp"
#include "scenarios/prescribed.hpp"
#include "scenarios/rig.hpp"
#include "test_models.hpp"

namespace {

using scm::testing::drySand;
using scm::testing::shippedSoil;

scm::SoilPolygon rectangle(std::uint8_t soil, double x0, double y0, double x1, double y1) {
  scm::SoilPolygon p;
  p.soil = soil;
  p.vertices = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return p;
}

TEST(SoilMap, PolygonsLieOverTheRasterAndLaterOverEarlier) {
  scm::SoilMap map;
  scm::MappedSoil a{"a", drySand()}, b{"b", shippedSoil("lete-sand.json")};
  const std::uint8_t ia = map.addSoil(a), ib = map.addSoil(b);
  scm::SoilRaster r;
  r.nx = 4, r.ny = 2, r.x0 = 0.0, r.y0 = 0.0, r.cell = 1.0;
  r.soil = {ia, ia, scm::SoilRaster::kNone, ib, ia, ia, ia, ia};
  map.setRaster(r);
  EXPECT_EQ(map.at(0.2, 0.1), ia);
  EXPECT_EQ(map.at(2.0, 0.0), 0);   // a sample with no soil laid: the model's
  EXPECT_EQ(map.at(3.4, -0.4), ib);
  EXPECT_EQ(map.at(-0.6, 0.0), 0);  // beyond the raster's cells
  map.addPolygon(rectangle(ib, 0.5, -1.0, 1.5, 1.0));
  map.addPolygon(rectangle(0, 0.9, -1.0, 1.1, 1.0));  // a strip of the model's soil over it
  EXPECT_EQ(map.at(0.7, 0.0), ib);
  EXPECT_EQ(map.at(1.0, 0.0), 0);
  EXPECT_EQ(map.at(1.3, 0.0), ib);
  EXPECT_EQ(map.at(1.7, 0.0), 0);  // the raster's sample at x = 2 m lays none
  EXPECT_EQ(map.at(1.7, 0.9), ia);
}

TEST(SoilMap, FillOverAWindowAgreesWithEachNodesLookup) {
  scm::SoilMap map;
  const std::uint8_t ia = map.addSoil({"a", drySand()}), ib = map.addSoil({"b", shippedSoil("lete-sand.json")});
  scm::SoilPolygon tri;  // a triangle and a concave "L", edges through node rows and columns
  tri.soil = ia;
  tri.vertices = {{0.0, 0.0}, {0.5, 0.1}, {0.2, 0.4}};
  map.addPolygon(tri);
  scm::SoilPolygon ell;
  ell.soil = ib;
  ell.vertices = {{0.1, 0.1}, {0.4, 0.1}, {0.4, 0.2}, {0.2, 0.2}, {0.2, 0.35}, {0.1, 0.35}};
  map.addPolygon(ell);
  scm::kernels::Window w;
  w.nx = 61, w.ny = 51, w.d = 0.01, w.x0 = -0.05, w.y0 = -0.05;
  std::vector<std::uint8_t> out;
  std::vector<double> crossings;
  map.fill(w, out, crossings);
  std::size_t counts[3] = {0, 0, 0};
  for (int lj = 0; lj < w.ny; ++lj)
    for (int li = 0; li < w.nx; ++li) {
      const std::uint8_t s = out[w.index(li, lj)];
      ASSERT_EQ(s, map.at(w.x(li), w.y(lj))) << "node " << li << ", " << lj;
      ++counts[s];
    }
  // Both soils laid over about their areas (0.5 x 0.4 / 2 less the L's share; the L 0.045 m^2).
  EXPECT_NEAR(double(counts[ib]) * 1e-4, 0.045, 0.006);
  EXPECT_GT(counts[ia], 400u);
}

TEST(SoilMap, LayeredPressureIsEachSoilsLawAndContinuousAtTheInterface) {
  const scm::Soil crust = shippedSoil("lete-sand.json"), soft = drySand();
  std::vector<scm::kernels::ContactSoil> soils = {scm::contactSoil(soft, 0.5, 0.005), scm::contactSoil(crust, 0.5, 0.005)};
  const std::vector<double> thickness = {0.0, 0.02};
  const std::vector<std::uint8_t> below = {0, 0};
  const scm::kernels::SoilColumns col{soils.data(), thickness.data(), below.data(), nullptr};
  const double b = 0.1, gamma = 0.8;
  std::uint8_t layer = 9;
  auto bekker = [&](const scm::Soil& s, double z) {
    return gamma * scm::kernels::bekkerPressure(scm::kernels::bekkerModulus(s.kc, s.kphi, b), z, s.n);
  };
  // In the crust: the crust's law.
  EXPECT_DOUBLE_EQ(scm::kernels::layeredPressure(col, 1, b, gamma, 0.01, layer), bekker(crust, 0.01));
  EXPECT_EQ(layer, 1);
  // Across the interface: continuous (within a micrometre's change), and below it the soft
  // soil's law from the sinkage at which it alone carries the crust's pressure at 0.02 m.
  const double pi = bekker(crust, 0.02);
  const double above = scm::kernels::layeredPressure(col, 1, b, gamma, 0.02 - 1e-7, layer);
  const double under = scm::kernels::layeredPressure(col, 1, b, gamma, 0.02 + 1e-7, layer);
  EXPECT_EQ(layer, 0);
  EXPECT_NEAR(above, pi, 1e-4 * pi);
  EXPECT_NEAR(under, pi, 1e-4 * pi);
  const double zeq = std::pow(pi / bekker(soft, 1.0), 1.0 / soft.n);
  EXPECT_NEAR(scm::kernels::layeredPressure(col, 1, b, gamma, 0.05, layer), bekker(soft, 0.05 - 0.02 + zeq),
              1e-9 * pi);
  // The stiff crust carries more than the soft soil alone would at the same sinkage, less
  // than the crust alone below it.
  const double deep = scm::kernels::layeredPressure(col, 1, b, gamma, 0.05, layer);
  EXPECT_GT(deep, bekker(soft, 0.05));
  EXPECT_LT(deep, bekker(crust, 0.05));
  // A node of the soft soil: its own law.
  EXPECT_DOUBLE_EQ(scm::kernels::layeredPressure(col, 0, b, gamma, 0.05, layer), bekker(soft, 0.05));
}

// The rig's slow, straight, Bekker wheel (docs/model.md §8) over x in [-0.1, 0.9] m: dry sand
// everywhere, LETE sand everywhere, or dry sand with LETE from x = xb on.
struct Crossing {
  std::vector<scm::RigSample> samples;
  std::vector<double> contactLength;  // per step: footprint area / wheel width [m]
};

// dt [s], steps: the wheel starts at x = -0.1 m and runs at 0.1 m/s.
Crossing rigRun(const std::function<void(scm::Model&)>& soils, double dt = 0.01, int steps = 1000) {
  scm::Model m = scm::testing::drySandTerrain(0.005, 261, 81, -0.3, -0.2);
  m.options.centrality = scm::kernels::Centrality::Uniform;
  m.options.contact.friction = false;
  m.options.contact.bulldozing = false;
  m.options.deformation.deposition = false;
  m.options.deformation.erosion = false;
  soils(m);
  scm::RigSpec rig;
  rig.mass = 100 / 9.81;
  rig.speed = 0.1;
  rig.startX = -0.1;
  scm::World w;
  scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 20), 0.5, 0.005));
  Crossing c;
  scm::RigRun run(m, w, rig, dt);
  for (int k = 0; k < steps; ++k) {
    c.samples.push_back(run.step());
    c.contactLength.push_back(w.contacts[0].area / 0.1);
  }
  return c;
}

Crossing crossing(int which, double xb, double dt = 0.01, int steps = 1000) {
  return rigRun(
      [&](scm::Model& m) {
        const scm::Soil lete = shippedSoil("lete-sand.json");
        if (which == 1) m.soil = lete;
        if (which == 2) m.soilMap.addPolygon(rectangle(m.soilMap.addSoil({"lete", lete}), xb, -1.0, 2.0, 1.0));
      },
      dt, steps);
}

// The mean contact length (footprint area over the width) past x = 0.1 m [m].
double contactLength(const Crossing& c) {
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < c.samples.size(); ++k)
    if (c.samples[k].x > 0.1) sum += c.contactLength[k], ++n;
  return sum / n;
}

// Where the crossing's sinkage has gone 10 % and 90 % of the way from zDry to zLete [m].
std::pair<double, double> transition(const std::vector<scm::RigSample>& both, double zDry, double zLete) {
  double x10 = NAN, x90 = NAN;
  for (const scm::RigSample& s : both) {
    if (s.x < 0.1) continue;  // the load's ramp
    const double f = (zDry - s.sinkage) / (zDry - zLete);
    if (std::isnan(x10) && f >= 0.1) x10 = s.x;
    if (std::isnan(x90) && f >= 0.9) x90 = s.x;
  }
  return {x10, x90};
}

double meanSinkage(const std::vector<scm::RigSample>& s, double xa, double xb) {
  double sum = 0;
  int n = 0;
  for (const scm::RigSample& r : s)
    if (r.x >= xa && r.x <= xb) sum += r.sinkage, ++n;
  return n ? sum / n : std::nan("");
}

TEST(SoilMap, AWheelCrossingFromDrySandIntoLeteSinksAsEachSoilAlone) {
  const double xb = 0.4;  // the border [m]
  const Crossing cd = crossing(0, xb), cl = crossing(1, xb), cb = crossing(2, xb);
  const auto &dry = cd.samples, &lete = cl.samples, &both = cb.samples;
  const double zDry = meanSinkage(dry, 0.1, 0.85), zLete = meanSinkage(lete, 0.1, 0.85);
  ASSERT_GT(zDry, 1.5 * zLete);  // the two soils differ enough to see the crossing
  // The front of the wheel's contact ahead of its axle in dry sand, from its sinkage: the half
  // chord sqrt(2 r z - z^2) (a plastic rut holds no rear contact).
  const double r = 0.15, front = std::sqrt(2 * r * zDry - zDry * zDry);
  // Its contact length on each soil alone as the engine finds it: the footprint's area over
  // the width.
  const double length = contactLength(cd), lengthLete = contactLength(cl);
  // Until its front reaches the border the wheel is on dry sand alone: the same numbers.
  for (std::size_t k = 0; k < both.size(); ++k)
    if (both[k].x + front < xb - 0.01) {
      ASSERT_DOUBLE_EQ(both[k].sinkage, dry[k].sinkage) << "x " << both[k].x;
    }
  // Past it by a contact length, LETE sand alone's sinkage over the same stretch.
  const double xa = xb + front + 0.05;
  EXPECT_NEAR(meanSinkage(both, xa, 0.85), meanSinkage(lete, xa, 0.85), 0.01 * zLete);
  // The transition, from 10 % to 90 % of the way between them.
  const auto [x10, x90] = transition(both, zDry, zLete);
  std::printf("sinkage: dry sand %.3f mm, LETE %.3f mm; contact length: dry sand %.1f mm (half chord %.1f mm), LETE %.1f mm; "
              "10 %% of the change at x %.4f m, 90 %% at %.4f m: %.1f mm\n",
              1e3 * zDry, 1e3 * zLete, 1e3 * length, 1e3 * front, 1e3 * lengthLete, x10, x90, 1e3 * (x90 - x10));
  ASSERT_FALSE(std::isnan(x10) || std::isnan(x90));
  // It starts as the front of the contact meets the border and is over once the whole of
  // LETE's shorter contact is past it: no wider than the two contacts laid end to end.
  EXPECT_GT(x10, xb - length - 0.005);
  EXPECT_LT(x90, xb + lengthLete + 0.005);
  EXPECT_LT(x90 - x10, length + lengthLete);
}

TEST(SoilMap, OnceTheStepIsSmallTheCrossingIsNoWiderThanTheContactLength) {
  // At dt 0.01 s the 10-90 % transition is 5 % wider than the dry-sand contact (the test above):
  // each step moves the wheel 1 mm and its carriage lags the climb. At 1 ms, over x up to 0.6 m,
  // it is no wider than the contact length, the criterion.
  const double xb = 0.4, dt = 0.001;
  const int steps = 7000;
  const Crossing cd = crossing(0, xb, dt, steps), cl = crossing(1, xb, dt, steps), cb = crossing(2, xb, dt, steps);
  const double zDry = meanSinkage(cd.samples, 0.1, 0.6), zLete = meanSinkage(cl.samples, 0.1, 0.6);
  const double length = contactLength(cd);
  const auto [x10, x90] = transition(cb.samples, zDry, zLete);
  std::printf("dt 1 ms: sinkage dry sand %.3f mm, LETE %.3f mm; dry-sand contact length %.1f mm; 10 %% at x %.4f m, "
              "90 %% at %.4f m: %.1f mm\n",
              1e3 * zDry, 1e3 * zLete, 1e3 * length, x10, x90, 1e3 * (x90 - x10));
  ASSERT_FALSE(std::isnan(x10) || std::isnan(x90));
  EXPECT_LT(x90 - x10, length);
  EXPECT_GT(x10, xb - length - 0.005);  // it starts as the contact's front meets the border
}

}  // namespace

TEST(SoilMap, AWheelOnACrustOverSandSinksBetweenTheTwoAndThroughTheCrust) {
  // Sandy loam alone, dry sand alone, and a crust of sandy loam over dry sand everywhere: 5 cm
  // (thicker than the wheel sinks: the crust alone) and 2.5 mm (it sinks through into the sand).
  const scm::Soil loam = shippedSoil("sandy-loam-15.json");
  auto crust = [&](double thickness) {
    return rigRun([&, thickness](scm::Model& m) {
      const std::uint8_t c = m.soilMap.addSoil({"crust", loam, thickness, 0});
      m.soilMap.addPolygon(rectangle(c, -1.0, -1.0, 2.0, 1.0));
    });
  };
  const Crossing alone = rigRun([&](scm::Model& m) { m.soil = loam; });
  const Crossing sand = rigRun([](scm::Model&) {});
  const Crossing thick = crust(0.05), thin = crust(0.0025);
  const double zLoam = meanSinkage(alone.samples, 0.3, 0.85), zSand = meanSinkage(sand.samples, 0.3, 0.85);
  const double zThick = meanSinkage(thick.samples, 0.3, 0.85), zThin = meanSinkage(thin.samples, 0.3, 0.85);
  std::printf("sinkage: sandy loam %.3f mm, 5 cm of it over dry sand %.3f mm, 2.5 mm of it %.3f mm, dry sand %.3f mm\n",
              1e3 * zLoam, 1e3 * zThick, 1e3 * zThin, 1e3 * zSand);
  ASSERT_LT(zLoam, 0.05);
  EXPECT_NEAR(zThick, zLoam, 1e-9);  // the sand under 5 cm is never reached
  EXPECT_GT(zThin, 0.0025);          // through the crust
  EXPECT_GT(zThin, zLoam * 1.01);    // softer than the crust alone ...
  EXPECT_LT(zThin, zSand);           // ... stiffer than the sand alone
}

namespace {

// The steepest 4-neighbour step between two nodes that are both of soil `soil`, away from
// the body's window, over the touched nodes [m].
double steepestOn(const scm::Model& m, const scm::World& w, std::uint8_t soil) {
  double worst = 0.0;
  const auto& f = w.scratch[0].field;
  w.terrain.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) {
    const std::int64_t li = i - f.win.i0, lj = j - f.win.j0;
    if (li >= -2 && lj >= -2 && li < f.win.nx + 2 && lj < f.win.ny + 2) return;  // near the body
    if (m.soilMap.at(m.grid.x(i), m.grid.y(j)) != soil) return;
    for (auto [di, dj] : {std::pair{1, 0}, std::pair{0, 1}, std::pair{-1, 0}, std::pair{0, -1}}) {
      if (m.soilMap.at(m.grid.x(i + di), m.grid.y(j + dj)) != soil) continue;
      const double dz = scm::HeightField::toMetres(u) - scm::HeightField::toMetres(w.terrain.offset(i + di, j + dj));
      worst = std::max(worst, dz);
    }
  });
  return worst;
}

}  // namespace

TEST(SoilMap, EachSoilsSlopesRelaxToItsOwnAngleOfRepose) {
  // A driven wheel along +x whose rut's berms lie on two soils: y < 0 repose 15 deg, y >= 0
  // repose 40 deg (otherwise DLR soil simulant A).
  constexpr double deg = std::numbers::pi / 180.0;
  scm::Model m = scm::testing::dlrATerrain(0.005, 1.2, 0.5);
  m.options.deformation.erosionMaxIterations = 400;
  scm::Soil loose = m.soil, steep = m.soil;
  loose.repose = 15 * deg;
  steep.repose = 40 * deg;
  const std::uint8_t a = m.soilMap.addSoil({"loose", loose}), b = m.soilMap.addSoil({"steep", steep});
  m.soilMap.addPolygon(rectangle(a, -1.0, -1.0, 1.0, 0.0));
  m.soilMap.addPolygon(rectangle(b, -1.0, 0.0, 1.0, 1.0));
  scm::World w;
  scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 10), 0.46, 0.005));
  scm::Pose p;
  p.position = {-0.4, 0.0, 0.15};
  const auto path = scm::Trajectory::lowered(p, {0.1, 0, 0}, {0, scm::drivenWheelOmega(0.15, 0.1, 0.2), 0}, 0.13, 0.05);
  scm::runPrescribed(m, w, {path}, 0.01, 500);
  const double tol = 1.0 + m.options.deformation.erosionTolerance;
  const double limA = m.grid.spacing * std::tan(loose.repose), limB = m.grid.spacing * std::tan(steep.repose);
  const double sa = steepestOn(m, w, a), sb = steepestOn(m, w, b);
  std::printf("steepest step on the 15 deg soil %.3f mm (limit %.3f mm), on the 40 deg soil %.3f mm (limit %.3f mm)\n",
              1e3 * sa, 1e3 * limA, 1e3 * sb, 1e3 * limB);
  EXPECT_LE(sa, limA * tol + 1e-7);
  EXPECT_LE(sb, limB * tol + 1e-7);
  EXPECT_GT(sb, 1.5 * limA);  // the steep soil keeps slopes the loose one could not hold
  EXPECT_GT(sa, 0.5 * limA);  // and the loose soil's berm is there, at its own limit
  EXPECT_EQ(w.erodedNetUnits, 0);
}
