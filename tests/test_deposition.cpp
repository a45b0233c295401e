// Deposition (spec §6, eqs (8)-(11)): exact volume, direction of the bulldozed soil, and a
// symmetric rim under pure vertical pressing.
#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "kernels/deposition.hpp"

using scm::kernels::DepositionScratch;
using scm::kernels::Window;

namespace {

struct Footprint {
  Window w;
  std::vector<std::uint8_t> lowered, room;
  std::vector<std::int64_t> removed, deposit;
  std::vector<Eigen::Vector3d> normal;
};

// A disc of footprint nodes of radius r (in nodes) centred on node (c, c).
Footprint disc(int n, double r, const Eigen::Vector3d& nu, std::int64_t units) {
  Footprint s;
  s.w.nx = s.w.ny = n;
  s.w.d = 0.01;
  s.lowered.assign(s.w.size(), 0);
  s.room.assign(s.w.size(), 1);
  s.removed.assign(s.w.size(), 0);
  s.deposit.assign(s.w.size(), 0);
  s.normal.assign(s.w.size(), nu.normalized());
  const int c = n / 2;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if ((i - c) * (i - c) + (j - c) * (j - c) <= r * r) {
        s.lowered[s.w.index(i, j)] = 1;
        s.removed[s.w.index(i, j)] = units;
      }
  return s;
}

}  // namespace

TEST(Deposition, DepositEqualsRemovalExactlyOnRandomFootprints) {
  std::mt19937 rng(7);
  DepositionScratch scratch;
  for (int trial = 0; trial < 20; ++trial) {
    Footprint s = disc(41, 4 + trial % 9, Eigen::Vector3d(0, 0, -1), 0);
    std::uniform_int_distribution<std::int64_t> u(0, 3000000);
    std::normal_distribution<double> g(0, 1);
    for (std::size_t k = 0; k < s.w.size(); ++k)
      if (s.lowered[k]) {
        s.removed[k] = u(rng);
        s.normal[k] = Eigen::Vector3d(g(rng), g(rng), -std::abs(g(rng)) - 0.1).normalized();
      }
    const std::int64_t removed = std::accumulate(s.removed.begin(), s.removed.end(), std::int64_t(0));
    const std::int64_t given = scm::kernels::depositDisplaced(s.w, s.lowered, s.room, s.removed, s.normal, 1 + 2 * (trial % 3),
                                                              scratch, s.deposit);
    EXPECT_EQ(given, removed);
    EXPECT_EQ(std::accumulate(s.deposit.begin(), s.deposit.end(), std::int64_t(0)), removed);
    for (std::size_t k = 0; k < s.w.size(); ++k) {
      if (s.lowered[k]) EXPECT_EQ(s.deposit[k], 0) << "deposit inside the footprint";
      EXPECT_GE(s.deposit[k], 0);
    }
  }
}

TEST(Deposition, VerticalPressingCentredOnANodeGivesASymmetricRim) {
  Footprint s = disc(31, 7, Eigen::Vector3d(0, 0, -1), 1000003);
  DepositionScratch scratch;
  scm::kernels::depositDisplaced(s.w, s.lowered, s.room, s.removed, s.normal, 3, scratch, s.deposit);
  const int n = s.w.nx;
  std::int64_t rim = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::int64_t v = s.deposit[s.w.index(i, j)];
      rim += v;
      // Mirror and transpose images of a node get the same deposit to within the one unit
      // of cumulative rounding per donor.
      const std::int64_t tol = 2 * 145;  // donors in the disc: rounding of at most 1 unit each
      EXPECT_NEAR(double(v), double(s.deposit[s.w.index(n - 1 - i, j)]), tol);
      EXPECT_NEAR(double(v), double(s.deposit[s.w.index(i, n - 1 - j)]), tol);
      EXPECT_NEAR(double(v), double(s.deposit[s.w.index(j, i)]), tol);
    }
  EXPECT_GT(rim, 0);
}

TEST(Deposition, RakedBladeWithSharpExponentPutsMostBulldozedSoilAhead) {
  // A strip of footprint nodes across x = c whose normal leans 60 degrees towards +x (a
  // blade raked and pushed along +x): with m = 5 most soil lands at x > c.
  const Eigen::Vector3d nu(std::sin(1.047), 0, -std::cos(1.047));
  for (int m : {1, 3, 5}) {
    Footprint s = disc(41, 0, nu, 0);
    const int c = 20;
    for (int j = 10; j <= 30; ++j)
      for (int i = c - 1; i <= c; ++i) {
        s.lowered[s.w.index(i, j)] = 1;
        s.removed[s.w.index(i, j)] = 1000000;
      }
    DepositionScratch scratch;
    scm::kernels::depositDisplaced(s.w, s.lowered, s.room, s.removed, s.normal, m, scratch, s.deposit);
    std::int64_t ahead = 0, behind = 0;
    for (int j = 0; j < s.w.ny; ++j)
      for (int i = 0; i < s.w.nx; ++i) (i > c ? ahead : behind) += s.deposit[s.w.index(i, j)];
    const double share = double(ahead) / double(ahead + behind);
    std::printf("m = %d: %.1f %% of the displaced soil ahead of the blade\n", m, 100 * share);
    EXPECT_GT(share, 0.6) << "m = " << m;
    if (m == 5) EXPECT_GT(share, 0.7);
  }
}

TEST(Deposition, NoBorderNodesDepositsNothing) {
  Footprint s = disc(5, 10, Eigen::Vector3d(0, 0, -1), 10);  // the whole window is footprint
  DepositionScratch scratch;
  EXPECT_EQ(scm::kernels::depositDisplaced(s.w, s.lowered, s.room, s.removed, s.normal, 3, scratch, s.deposit), 0);
}
