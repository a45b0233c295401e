// Erosion to the angle of repose (docs/equations.md §6, eqs (12)-(13)): exact volume, converged slopes
// within the limit, frozen nodes untouched, deterministic over threads; the active set of
// tiles (only what changed is looked at, what is left carries over) in the kernel and in the
// engine behind a rolling wheel.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include "engine/mesh_generators.hpp"
#include "engine/step.hpp"
#include "scenarios/prescribed.hpp"
#include "kernels/erosion.hpp"
#include "test_models.hpp"

using scm::kernels::ErosionOptions;
using scm::kernels::Window;

namespace {

constexpr double kUnit = 1e-8;

struct Field {
  Window w;
  std::vector<std::int64_t> units;
  std::vector<double> h0;
  std::vector<std::uint8_t> frozen;
};

Field field(int n, double d) {
  Field f;
  f.w.nx = f.w.ny = n;
  f.w.d = d;
  f.units.assign(f.w.size(), 0);
  f.h0.assign(f.w.size(), 0.0);
  f.frozen.assign(f.w.size(), 0);
  return f;
}

double steepest(const Field& f) {
  double worst = 0.0;
  for (int j = 0; j < f.w.ny; ++j)
    for (int i = 0; i < f.w.nx; ++i) {
      const std::size_t k = f.w.index(i, j);
      if (f.frozen[k]) continue;
      const double h = f.h0[k] + f.units[k] * kUnit;
      if (i + 1 < f.w.nx && !f.frozen[k + 1]) worst = std::max(worst, std::abs(h - f.h0[k + 1] - f.units[k + 1] * kUnit));
      if (j + 1 < f.w.ny && !f.frozen[k + std::size_t(f.w.nx)])
        worst = std::max(worst, std::abs(h - f.h0[k + std::size_t(f.w.nx)] - f.units[k + std::size_t(f.w.nx)] * kUnit));
    }
  return worst;
}

ErosionOptions options(double d, double reposeDeg, int cap) {
  ErosionOptions o;
  o.dzLimit = d * std::tan(reposeDeg * M_PI / 180);
  o.tolerance = 0.01 * o.dzLimit;
  o.maxIterations = cap;
  return o;
}

// A 20 mm rut with steep walls across an n x n region of rough soil.
Field rut(int n, double d) {
  Field f = field(n, d);
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::int64_t> rough(-100000, 100000);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) f.units[f.w.index(i, j)] = (std::abs(j - n / 2) < n / 8 ? -2000000 : 0) + rough(rng);
  return f;
}

// The field as a tile source for kernels::relax (nodes beyond it held), and the writing back.
struct FieldSource final : scm::kernels::ErosionSource {
  const Field& f;
  int tile;
  bool parallel = false;  // let relax fill the seeds' tiles in parallel
  FieldSource(const Field& field, int t, bool concurrentLoads = false) : f(field), tile(t), parallel(concurrentLoads) {}
  bool concurrent() const override { return parallel; }
  bool inDomain(std::int64_t ti, std::int64_t tj) const override {
    return !(ti < 0 || tj < 0 || ti * tile >= f.w.nx || tj * tile >= f.w.ny);
  }
  bool load(std::int64_t ti, std::int64_t tj, std::int64_t* h, std::uint8_t* held) override {
    if (!inDomain(ti, tj)) return false;
    const int S = tile + 2;
    for (int y = 0; y < S; ++y)
      for (int x = 0; x < S; ++x) {
        const std::int64_t i = ti * tile - 1 + x, j = tj * tile - 1 + y;
        const bool in = i >= 0 && j >= 0 && i < f.w.nx && j < f.w.ny;
        h[y * S + x] = in ? f.units[f.w.index(int(i), int(j))] : 0;
        held[y * S + x] = !in;
      }
    return true;
  }
};

void writeBack(const scm::kernels::ErosionTiles& tiles, Field& f) {
  const int T = tiles.tile();
  for (std::size_t t = 0; t < tiles.size(); ++t)
    for (int y = 0; y < T; ++y)
      for (int x = 0; x < T; ++x) {
        const std::int64_t i = tiles.key(t).ti * T + x, j = tiles.key(t).tj * T + y;
        if (i < f.w.nx && j < f.w.ny) f.units[f.w.index(int(i), int(j))] += tiles.change(t, x, y);
      }
}

std::int64_t total(const Field& f) { return std::accumulate(f.units.begin(), f.units.end(), std::int64_t(0)); }

}  // namespace

TEST(Erosion, AHeapSettlesToTheReposeSlopeWithoutLosingVolume) {
  Field f = field(64, 0.005);
  // A 40 mm heap of 3 x 3 nodes and a random rough patch.
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::int64_t> rough(-200000, 200000);
  for (std::size_t k = 0; k < f.w.size(); ++k) f.units[k] = rough(rng);
  for (int j = 30; j < 33; ++j)
    for (int i = 30; i < 33; ++i) f.units[f.w.index(i, j)] = 4000000;
  const std::int64_t before = std::accumulate(f.units.begin(), f.units.end(), std::int64_t(0));
  const ErosionOptions o = options(f.w.d, 30, 100000);
  ASSERT_GT(steepest(f), o.dzLimit * 10);
  scm::kernels::ErosionScratch s;
  const auto rep = scm::kernels::erode(f.w, f.units, f.h0, f.frozen, kUnit, o, s);
  EXPECT_TRUE(rep.converged);
  EXPECT_EQ(std::accumulate(f.units.begin(), f.units.end(), std::int64_t(0)), before);
  // Every 4-neighbour difference within the limit plus the tolerance (and one unit).
  EXPECT_LE(steepest(f), o.dzLimit + o.tolerance + kUnit);
  std::printf("heap settled in %d passes, %.3g m^3 per m^2 moved\n", rep.iterations, rep.movedUnits * kUnit);
}

TEST(Erosion, TheIterationCapCarriesTheRestOver) {
  Field f = field(48, 0.005);
  for (int j = 20; j < 28; ++j)
    for (int i = 20; i < 28; ++i) f.units[f.w.index(i, j)] = -4000000;  // a 40 mm pit
  scm::kernels::ErosionScratch s;
  const ErosionOptions capped = options(f.w.d, 30, 5);
  const auto first = scm::kernels::erode(f.w, f.units, f.h0, f.frozen, kUnit, capped, s);
  EXPECT_EQ(first.iterations, 5);
  EXPECT_FALSE(first.converged);
  const double mid = steepest(f);
  EXPECT_GT(mid, capped.dzLimit);
  const auto rest = scm::kernels::erode(f.w, f.units, f.h0, f.frozen, kUnit, options(f.w.d, 30, 100000), s);
  EXPECT_TRUE(rest.converged);
  EXPECT_LT(steepest(f), mid);
}

TEST(Erosion, FrozenNodesNeitherGiveNorReceive) {
  Field f = field(32, 0.01);
  for (int i = 0; i < 32; ++i) f.units[f.w.index(i, 16)] = 3000000;  // a ridge
  for (int i = 0; i < 32; ++i) f.frozen[f.w.index(i, 15)] = 1;       // held by a body
  const auto frozenBefore = f.units[f.w.index(5, 15)];
  scm::kernels::ErosionScratch s;
  scm::kernels::erode(f.w, f.units, f.h0, f.frozen, kUnit, options(f.w.d, 30, 10000), s);
  EXPECT_EQ(f.units[f.w.index(5, 15)], frozenBefore);
  for (int i = 0; i < 32; ++i) EXPECT_EQ(f.units[f.w.index(i, 14)], 0) << "soil crossed the frozen row";
  EXPECT_LT(f.units[f.w.index(5, 16)], 3000000);  // the ridge did relax, away from the body
}

TEST(Erosion, SlopesOfTheBaseSurfaceCountWithTheOffsets) {
  // A base surface already at the repose slope does not erode; on a steeper one it does.
  for (double slopeDeg : {20.0, 40.0}) {
    Field f = field(24, 0.01);
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 24; ++i) f.h0[f.w.index(i, j)] = 0.01 * i * std::tan(slopeDeg * M_PI / 180);
    scm::kernels::ErosionScratch s;
    const auto rep = scm::kernels::erode(f.w, f.units, f.h0, f.frozen, kUnit, options(f.w.d, 30, 50), s);
    if (slopeDeg < 30) EXPECT_EQ(rep.movedUnits, 0);
    else EXPECT_GT(rep.movedUnits, 0);
  }
}

TEST(Erosion, OneAndTwoThreadsGiveTheSameTerrain) {
  auto run = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    Field f = field(200, 0.005);
    std::mt19937 rng(11);
    std::uniform_int_distribution<std::int64_t> u(-3000000, 3000000);
    for (auto& v : f.units) v = u(rng);
    scm::kernels::ErosionScratch s;
    scm::kernels::erode(f.w, f.units, f.h0, f.frozen, kUnit, options(f.w.d, 30, 40), s);
    return f.units;
  };
  EXPECT_EQ(run(1), run(2));
}

TEST(Erosion, TilesFilledInParallelGiveTheSameSlotsAndTerrain) {
  // A source that may be read for several tiles at once lets relax claim the seeds' tiles in
  // order and fill them in parallel: the same slots, heights and report as one by one, on 2
  // threads, from whole-tile seeds and from node seeds (some outside the domain).
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  auto run = [](bool parallel, bool nodes) {
    Field f = rut(200, 0.005);
    ErosionOptions o = options(f.w.d, 30, 25);
    o.tile = 8;
    scm::kernels::ErosionTiles tiles;
    scm::kernels::ErosionSeeds seeds;
    if (nodes) {
      for (int j = -1; j <= 200; j += 3)
        for (int i = -1; i <= 200; i += 5) seeds.nodes.push_back({i, j});
    } else {
      for (std::int64_t tj = 25; tj >= -1; --tj)  // out of order, and a row outside
        for (std::int64_t ti = 0; ti < 25; ++ti) seeds.tiles.push_back({ti, tj});
    }
    FieldSource source(f, o.tile, parallel);
    const auto rep = scm::kernels::relax(tiles, seeds, source, kUnit, o);
    std::vector<std::int64_t> keys;
    for (std::size_t t = 0; t < tiles.size(); ++t) keys.push_back(tiles.key(t).ti * 1000 + tiles.key(t).tj);
    writeBack(tiles, f);
    return std::make_tuple(keys, f.units, rep.iterations, rep.movedUnits, rep.nodeVisits, tiles.unsettled().size());
  };
  for (bool nodes : {false, true}) {
    const auto serial = run(false, nodes), parallel = run(true, nodes);
    EXPECT_GE(std::get<0>(serial).size(), 600u) << "enough tiles to fill in parallel";
    EXPECT_EQ(std::get<0>(serial), std::get<0>(parallel)) << (nodes ? "node seeds" : "tile seeds");
    EXPECT_EQ(std::get<1>(serial), std::get<1>(parallel));
    EXPECT_EQ(std::get<2>(serial), std::get<2>(parallel));
    EXPECT_EQ(std::get<3>(serial), std::get<3>(parallel));
    EXPECT_EQ(std::get<4>(serial), std::get<4>(parallel));
    EXPECT_EQ(std::get<5>(serial), std::get<5>(parallel));
    EXPECT_GT(std::get<3>(serial), 0);
  }
}

TEST(Erosion, RedBlackSettlesARutInFewerPassesThanJacobi) {
  // The same rut relaxed to the same tolerance by the reference Jacobi passes and by the
  // tiled red-black passes: both exact, both within the limit, red-black in fewer passes.
  const ErosionOptions o = options(0.005, 24.8, 100000);
  Field jacobi = rut(96, 0.005), redBlack = jacobi;
  const std::int64_t before = total(jacobi);
  scm::kernels::ErosionScratch s;
  const auto rj = scm::kernels::erodeJacobi(jacobi.w, jacobi.units, jacobi.h0, jacobi.frozen, kUnit, o, s);
  const auto rb = scm::kernels::erode(redBlack.w, redBlack.units, redBlack.h0, redBlack.frozen, kUnit, o, s);
  std::printf("rut settled: Jacobi %d passes, red-black %d passes (%zu node visits)\n", rj.iterations, rb.iterations,
              rb.nodeVisits);
  ASSERT_TRUE(rj.converged);
  ASSERT_TRUE(rb.converged);
  EXPECT_EQ(total(jacobi), before);
  EXPECT_EQ(total(redBlack), before);
  EXPECT_LE(steepest(jacobi), o.dzLimit + o.tolerance + kUnit);
  EXPECT_LE(steepest(redBlack), o.dzLimit + o.tolerance + kUnit);
  EXPECT_LT(rb.iterations, rj.iterations);
}

TEST(Erosion, EveryTileSizeSettlesTheRut) {
  for (int tile : {2, 4, 8, 16, 32, 64}) {
    ErosionOptions o = options(0.005, 24.8, 100000);
    o.tile = tile;
    Field f = rut(70, 0.005);  // not a multiple of the tile: partial tiles at the far edges
    const std::int64_t before = total(f);
    scm::kernels::ErosionScratch s;
    const auto rep = scm::kernels::erode(f.w, f.units, f.h0, f.frozen, kUnit, o, s);
    EXPECT_TRUE(rep.converged) << "tile " << tile;
    EXPECT_EQ(total(f), before) << "tile " << tile;
    EXPECT_LE(steepest(f), o.dzLimit + o.tolerance + kUnit) << "tile " << tile;
  }
}

TEST(Erosion, OnlyTheTilesAroundAChangeAreLoaded) {
  // A settled (flat) 256 x 256 field and one 40 mm spike, seeded as a changed node: the heap
  // it leaves settles, and only the tiles it reaches are loaded, not the 256 of the field.
  Field f = field(256, 0.005);
  f.units[f.w.index(100, 150)] = 4000000;
  ErosionOptions o = options(f.w.d, 30, 100000);
  o.tile = 16;
  scm::kernels::ErosionTiles tiles;
  scm::kernels::ErosionSeeds seeds;
  seeds.nodes.push_back({100, 150});
  FieldSource source(f, o.tile);
  const auto rep = scm::kernels::relax(tiles, seeds, source, kUnit, o);
  writeBack(tiles, f);
  EXPECT_TRUE(rep.converged);
  EXPECT_EQ(total(f), 4000000);
  EXPECT_LE(steepest(f), o.dzLimit + o.tolerance + kUnit);
  EXPECT_LE(rep.tiles, 9u);  // the spike's tile and its neighbours: the heap is ~12 nodes across
  EXPECT_LT(rep.nodeVisits, std::size_t(rep.iterations) * 9 * 256);  // not every node of every tile, every pass
}

// The engine relaxes groups of bodies whose domains cannot meet as separate problems, in
// parallel (stage_erosion.cpp). That rests on this: with a domain of two tile blocks more
// than a tile apart, one relaxation over both and one per block give the same heights,
// passes and carry-over, also when the pass cap cuts both short.
TEST(Erosion, DomainsMoreThanATileApartRelaxAsSeparateProblems) {
  struct Blocks final : scm::kernels::ErosionSource {
    FieldSource inner;
    Blocks(const Field& f, int t) : inner(f, t) {}
    bool load(std::int64_t ti, std::int64_t tj, std::int64_t* h, std::uint8_t* held) override {
      const bool left = ti >= 0 && ti <= 3, right = ti >= 5 && ti <= 8;  // tile 4 is no one's
      return (left || right) && tj >= 0 && tj <= 3 && inner.load(ti, tj, h, held);
    }
  };
  for (int cap : {5, 100000}) {
    Field f = rut(144, 0.005);  // 9 x 9 tiles of 16
    ErosionOptions o = options(f.w.d, 30, cap);
    o.tile = 16;
    scm::kernels::ErosionSeeds all, left, right;
    for (int j = 0; j < 64; j += 3)
      for (int i = 0; i < 144; i += 5) {
        all.nodes.push_back({i, j});
        (i < 72 ? left : right).nodes.push_back({i, j});
      }
    Field together = f, apart = f;
    scm::kernels::ErosionTiles one, a, b;
    Blocks s1(together, 16), s2(apart, 16), s3(apart, 16);
    const auto r1 = scm::kernels::relax(one, all, s1, kUnit, o);
    const auto ra = scm::kernels::relax(a, left, s2, kUnit, o);
    const auto rb = scm::kernels::relax(b, right, s3, kUnit, o);
    writeBack(one, together);
    writeBack(a, apart);
    writeBack(b, apart);
    EXPECT_EQ(together.units, apart.units) << "cap " << cap;
    EXPECT_NE(together.units, f.units);  // it did relax something
    EXPECT_EQ(r1.iterations, std::max(ra.iterations, rb.iterations));
    EXPECT_EQ(r1.movedUnits, ra.movedUnits + rb.movedUnits);
    EXPECT_EQ(r1.nodeVisits, ra.nodeVisits + rb.nodeVisits);
    EXPECT_EQ(r1.converged, ra.converged && rb.converged);
    EXPECT_EQ(one.unsettled().size(), a.unsettled().size() + b.unsettled().size());
    if (cap == 5) {
      EXPECT_FALSE(r1.converged);
    }
  }
}

TEST(Erosion, WhatTheCapLeavesCarriesOverToTheNextCall) {
  Field f = field(128, 0.005);
  for (int j = 60; j < 64; ++j)
    for (int i = 60; i < 64; ++i) f.units[f.w.index(i, j)] = 3000000;  // a 30 mm block
  ErosionOptions o = options(f.w.d, 30, 3);
  scm::kernels::ErosionTiles tiles;
  scm::kernels::ErosionSeeds seeds;
  for (int j = 60; j < 64; ++j)
    for (int i = 60; i < 64; ++i) seeds.nodes.push_back({i, j});
  FieldSource source(f, o.tile);
  int calls = 0;
  for (bool converged = false; !converged && calls < 10000; ++calls) {
    const auto rep = scm::kernels::relax(tiles, seeds, source, kUnit, o);
    writeBack(tiles, f);
    converged = rep.converged;
    if (!converged) {
      EXPECT_EQ(rep.iterations, 3);
      EXPECT_FALSE(tiles.unsettled().empty());
    }
    seeds.nodes.assign(tiles.unsettled().begin(), tiles.unsettled().end());
  }
  EXPECT_GT(calls, 1);
  EXPECT_TRUE(tiles.unsettled().empty());
  EXPECT_EQ(total(f), 16 * 3000000);
  EXPECT_LE(steepest(f), o.dzLimit + o.tolerance + kUnit);
}

namespace {

scm::Model wheelModel(double d) { return scm::testing::dlrATerrain(d, 1.2, 0.5); }

// A wheel (r 0.15 m, b 0.1 m) at slip 0.2, lowered 20 mm below touching, rolling along +x.
scm::World rollWheel(scm::Model& m, int steps) {  // adds the wheel to m
  scm::World w;
  scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 10), 0.46, 0.005));
  scm::Pose p;
  p.position = {-0.4, 0.0, 0.15};
  scm::runPrescribed(m, w, {scm::Trajectory::lowered(p, {0.1, 0, 0}, {0, scm::drivenWheelOmega(0.15, 0.1, 0.2), 0}, 0.13, 0.05)},
                0.01, steps);
  return w;
}

// Largest 4-neighbour difference [m] between nodes the body does not hold (over the touched
// nodes and their neighbours).
double steepestFree(const scm::Model& m, const scm::World& w) {
  const scm::ErosionState& e = w.erosion;
  auto held = [&](std::int64_t i, std::int64_t j) {
    for (std::size_t b = 0; b < e.held.size(); ++b) {
      const scm::kernels::Window& hw = e.heldWindow[b];
      if (i >= hw.i0 && j >= hw.j0 && i < hw.i0 + hw.nx && j < hw.j0 + hw.ny &&
          e.held[b][hw.index(int(i - hw.i0), int(j - hw.j0))])
        return true;
    }
    return false;
  };
  double worst = 0.0;
  w.terrain.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) {
    if (held(i, j)) return;
    for (auto [di, dj] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const std::int64_t ni = i + di, nj = j + dj;
      if (ni < 0 || nj < 0 || ni >= m.grid.nx || nj >= m.grid.ny || held(ni, nj)) continue;
      worst = std::max(worst, std::abs(scm::HeightField::toMetres(u) - scm::HeightField::toMetres(w.terrain.offset(ni, nj))));
    }
  });
  return worst;
}

}  // namespace

TEST(Erosion, EverySlopeTheWheelLeavesIsWithinTheLimit) {
  // With a cap it never reaches, erosion converges every step: then no two free neighbours,
  // near the wheel or far behind it, differ by more than dz_limit plus the tolerance. Only
  // seeding what changed (deposits, nodes let go of) must find every slope that needs it.
  scm::Model m = wheelModel(0.005);
  m.options.deformation.erosionMaxIterations = 1000000;
  const scm::World w = rollWheel(m, 300);
  const double limit = m.grid.spacing * std::tan(m.soil.repose);
  EXPECT_TRUE(w.erosion.converged);
  EXPECT_GT(w.erodedMovedTotal, 0.0);
  EXPECT_EQ(w.erodedNetUnits, 0);
  const double worst = steepestFree(m, w);
  std::printf("steepest free step %.4f mm, limit %.4f mm + tolerance %.4f mm\n", 1e3 * worst, 1e3 * limit, 10 * limit);
  EXPECT_LE(worst, 1.01 * limit + scm::HeightField::kUnit);
}

TEST(Erosion, WhatAWheelLeavesUnsettledKeepsRelaxingAfterItLeaves) {
  // Two passes per step leave the rut walls unsettled; the wheel then rises clear of the soil
  // and the soil goes on settling from step to step, by itself, until nothing is over.
  scm::Model m = wheelModel(0.005);
  m.options.deformation.erosionMaxIterations = 2;
  m.options.deformation.erosionMargin = 1.0;  // reach the whole terrain
  scm::World w = rollWheel(m, 200);
  ASSERT_FALSE(w.erosion.converged);
  const double limit = m.grid.spacing * std::tan(m.soil.repose);
  scm::Pose up = w.bodies[0].pose();
  up.position.z() += 1.0;
  int steps = 0;
  while (!w.erosion.converged && steps < 20000) {
    scm::runPrescribed(m, w, {scm::Trajectory::constant(up, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero())}, 0.01, 1);
    ++steps;
  }
  std::printf("settled %d steps after the wheel rose\n", steps);
  EXPECT_TRUE(w.erosion.converged);
  EXPECT_GT(steps, 1);
  EXPECT_EQ(w.erodedNetUnits, 0);
  EXPECT_LE(steepestFree(m, w), 1.01 * limit + scm::HeightField::kUnit);
}

TEST(Erosion, OneAndTwoThreadsGiveTheSameRut) {
  // The engine's erosion behind a rolling wheel, with tiles small enough that the passes run
  // as parallel tasks: the same terrain and the same passes, step by step.
  auto run = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    scm::Model m = wheelModel(0.005);
    m.options.deformation.erosionTile = 2;
    scm::World w;
    scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 10), 0.46, 0.005));
    scm::Pose p;
    p.position = {-0.4, 0.0, 0.15};
    const scm::PrescribedResult r = scm::runPrescribed(
        m, w, {scm::Trajectory::lowered(p, {0.1, 0, 0}, {0, scm::drivenWheelOmega(0.15, 0.1, 0.2), 0}, 0.13, 0.05)},
        0.01, 150);
    std::vector<std::int64_t> soil;
    w.terrain.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) { soil.insert(soil.end(), {i, j, u}); });
    return std::pair{soil, r.erosionPasses};
  };
  const auto one = run(1), two = run(2);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
  EXPECT_GT(*std::max_element(one.second.begin(), one.second.end()), 0);
}

TEST(Erosion, TheStageCalledAloneAfterEachStepGivesTheStepsTerrain) {
  // step() records what each body holds and the seeds it gives with the body's own stages
  // (holdAndSeed, in parallel); erodeSoil called by itself after a step run without erosion
  // (as the erosion benchmark does) records them itself. Both must leave the same soil,
  // node for node, and move the same volume: a seed lost or left over from an earlier step
  // in either path would change it.
  auto rut = [](bool alone) {
    scm::Model m = wheelModel(0.005);
    m.options.deformation.erosionMaxIterations = 3;  // leave some unsettled: carry-over too
    scm::Model rest = m;
    rest.options.deformation.erosion = !alone;
    scm::World w;
    scm::addBody(m, w, scm::BodyModel("wheel", scm::makeWheel(0.15, 0.1, 720, 10), 0.46, 0.005));
    rest.bodies = m.bodies;
    scm::Pose p;
    p.position = {-0.4, 0.0, 0.15};
    scm::runPrescribed(
        rest, w, {scm::Trajectory::lowered(p, {0.1, 0, 0}, {0, scm::drivenWheelOmega(0.15, 0.1, 0.2), 0}, 0.13, 0.05)},
        0.01, 120, [&](std::size_t, double) {
          if (alone) scm::erodeSoil(m, w);
        });
    std::vector<std::int64_t> soil;
    w.terrain.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) { soil.insert(soil.end(), {i, j, u}); });
    return std::pair{soil, w.erodedMovedTotal};
  };
  const auto inStep = rut(false), alone = rut(true);
  EXPECT_GT(inStep.second, 0.0);
  EXPECT_EQ(inStep.first, alone.first);
  EXPECT_EQ(inStep.second, alone.second);
}
