// Erosion to the angle of repose (spec §6, eqs (12)-(13)): exact volume, converged slopes
// within the limit, frozen nodes untouched, deterministic over threads.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numeric>
#include <random>

#include "kernels/erosion.hpp"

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
