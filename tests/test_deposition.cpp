// Deposition (docs/equations.md §6, eqs (8)-(11)): exact volume, agreement with a double-precision
// reference on both paths (direct sums and FFT), thread-count independence, direction of the
// bulldozed soil, and a symmetric rim under pure vertical pressing.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "kernels/deposition.hpp"

using scm::kernels::DepositionPath;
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

// Eqs (8)-(11) pair by pair in double precision: the real deposit on every window node.
std::vector<double> reference(const Footprint& s, int m) {
  const Window& w = s.w;
  auto lowered = [&](int i, int j) { return i >= 0 && j >= 0 && i < w.nx && j < w.ny && s.lowered[w.index(i, j)]; };
  auto nearFootprint = [&](int i, int j) {
    for (int b = -1; b <= 1; ++b)
      for (int a = -1; a <= 1; ++a)
        if ((a || b) && lowered(i + a, j + b)) return true;
    return false;
  };
  std::vector<int> border;
  for (bool needRoom : {true, false}) {
    for (int j = 0; j < w.ny; ++j)
      for (int i = 0; i < w.nx; ++i)
        if (!lowered(i, j) && nearFootprint(i, j) && (!needRoom || s.room[w.index(i, j)])) border.push_back(int(w.index(i, j)));
    if (!border.empty()) break;
  }
  std::vector<double> out(w.size(), 0.0), ws(border.size()), wb(border.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!s.lowered[i] || s.removed[i] <= 0) continue;
    const Eigen::Vector3d& nu = s.normal[i];
    const double cos2beta = nu.z() * nu.z() / nu.squaredNorm();         // eq (8)
    const double sink = double(s.removed[i]) * cos2beta, bull = double(s.removed[i]) - sink;
    const double horiz = std::hypot(nu.x(), nu.y());
    double sum = 0.0, bsum = 0.0;
    for (std::size_t k = 0; k < border.size(); ++k) {
      const double dx = w.li(border[k]) - w.li(i), dy = w.lj(border[k]) - w.lj(i);
      ws[k] = 1.0 / (dx * dx + dy * dy);                                 // eq (10)
      const double c = horiz > 0 ? (dx * nu.x() + dy * nu.y()) / (horiz * std::hypot(dx, dy)) : 0.0;
      // eq (11); "ahead" (cos alpha > 0) with the kernel's margin against rounding at right angles
      const bool ahead = c > 2e-13 * std::pow(dx * dx + dy * dy, 1.0 / m);
      wb[k] = ahead ? std::pow(c, m) * ws[k] : 0.0;
      sum += ws[k];
      bsum += wb[k];
    }
    for (std::size_t k = 0; k < border.size(); ++k)
      out[border[k]] += sink * ws[k] / sum + (bsum > 0 ? bull * wb[k] / bsum : bull * ws[k] / sum);
  }
  return out;
}

// Random removals and normals leaning up to ~80 degrees over the footprint; a few nodes
// vertical (sinkage only) and some border nodes without room.
void randomise(Footprint& s, std::mt19937& rng) {
  std::uniform_int_distribution<std::int64_t> u(0, 3000000);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> p(0, 1);
  for (std::size_t k = 0; k < s.w.size(); ++k) {
    s.room[k] = p(rng) < 0.8;
    if (!s.lowered[k]) continue;
    s.removed[k] = u(rng);
    s.normal[k] = p(rng) < 0.2 ? Eigen::Vector3d(0, 0, -1)
                               : Eigen::Vector3d(g(rng), g(rng), -std::abs(g(rng)) - 0.2).normalized();
  }
}

}  // namespace

TEST(Deposition, DepositEqualsRemovalExactlyOnRandomFootprints) {
  std::mt19937 rng(7);
  DepositionScratch scratch;
  for (int trial = 0; trial < 40; ++trial) {
    const DepositionPath path = trial % 2 ? DepositionPath::Fft : DepositionPath::Direct;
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
                                                              scratch, s.deposit, path);
    EXPECT_EQ(scratch.usedFft, path == DepositionPath::Fft);
    EXPECT_EQ(given, removed);
    EXPECT_EQ(std::accumulate(s.deposit.begin(), s.deposit.end(), std::int64_t(0)), removed);
    for (std::size_t k = 0; k < s.w.size(); ++k) {
      if (s.lowered[k]) {
        EXPECT_EQ(s.deposit[k], 0) << "deposit inside the footprint";
      }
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
      // Mirror and transpose images of a node have the same real deposit; each is rounded
      // once, by less than a unit.
      const std::int64_t tol = 1;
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
    if (m == 5) {
      EXPECT_GT(share, 0.7);
    }
  }
}

TEST(Deposition, NoBorderNodesDepositsNothing) {
  Footprint s = disc(5, 10, Eigen::Vector3d(0, 0, -1), 10);  // the whole window is footprint
  DepositionScratch scratch;
  EXPECT_EQ(scm::kernels::depositDisplaced(s.w, s.lowered, s.room, s.removed, s.normal, 3, scratch, s.deposit), 0);
}

// The kernel against eqs (10)-(11) pair by pair: within one unit on every border node (one
// rounding), nothing elsewhere, the total exact; small and large footprints, raked normals,
// all three exponents, a footprint at the window's edge, one in two pieces, and one whose
// faces point away from the only border nodes with room (the bulldozed part then spreads
// like the sinkage part), both paths.
TEST(Deposition, MatchesDoublePrecisionReferenceOnBothPaths) {
  std::mt19937 rng(11);
  struct Case {
    int n;
    double r;
    int shiftX;  // moves the disc towards the window's edge
    bool twoPieces;
    bool faceAway;  // room only at x < n/2, every normal leaning towards +x
  };
  for (const Case& c : {Case{15, 2, 0, false, false}, Case{25, 6, 0, false, false}, Case{30, 8, 9, false, false},
                        Case{61, 14, 0, true, false}, Case{101, 40, 0, false, false}, Case{31, 9, 0, false, true}}) {
    for (int m : {1, 3, 5}) {
      Footprint s = disc(c.n, c.r, Eigen::Vector3d(0, 0, -1), 0);
      if (c.shiftX) {
        std::vector<std::uint8_t> moved(s.w.size(), 0);
        for (int j = 0; j < c.n; ++j)
          for (int i = 0; i + c.shiftX < c.n; ++i) moved[s.w.index(i + c.shiftX, j)] = s.lowered[s.w.index(i, j)];
        s.lowered = moved;
      }
      if (c.twoPieces)
        for (int j = 0; j < c.n; ++j)
          for (int i = 0; i < 10; ++i) s.lowered[s.w.index(i, j)] = j % 7 != 3;  // a striped strip
      randomise(s, rng);
      if (c.faceAway)
        for (int j = 0; j < c.n; ++j)
          for (int i = 0; i < c.n; ++i) {
            s.room[s.w.index(i, j)] = i < c.n / 2;
            s.normal[s.w.index(i, j)] = Eigen::Vector3d(0.5, 0.1 * (j % 3 - 1), -0.8).normalized();
          }
      const std::vector<double> ref = reference(s, m);
      const std::int64_t removed = std::accumulate(s.removed.begin(), s.removed.end(), std::int64_t(0));
      for (DepositionPath path : {DepositionPath::Direct, DepositionPath::Fft}) {
        Footprint t = s;
        DepositionScratch scratch;
        EXPECT_EQ(scm::kernels::depositDisplaced(t.w, t.lowered, t.room, t.removed, t.normal, m, scratch, t.deposit, path),
                  removed);
        EXPECT_EQ(std::accumulate(t.deposit.begin(), t.deposit.end(), std::int64_t(0)), removed);
        double worst = 0.0, worstReal = 0.0;
        for (std::size_t k = 0; k < t.w.size(); ++k) worst = std::max(worst, std::abs(double(t.deposit[k]) - ref[k]));
        for (std::size_t k = 0; k < scratch.border.size(); ++k)
          worstReal = std::max(worstReal, std::abs(scratch.real[k] - ref[scratch.border[k]]));
        const std::string what = "n " + std::to_string(c.n) + " m " + std::to_string(m) + (path == DepositionPath::Fft ? " fft" : "");
        std::size_t faceless = 0;  // bulldozing donors with no border node ahead
        for (std::uint32_t slot : scratch.bullSlot) faceless += !(scratch.bullSum[slot] > 0);
        if (c.faceAway) {
          EXPECT_GT(faceless, 0u) << what;
        }
        EXPECT_LT(worst, 1.0) << what;
        // Before the rounding, the sums agree to floating-point accuracy (1e-7 units of ~1e10).
        EXPECT_LT(worstReal, 1e-13 * double(removed)) << what;
      }
    }
  }
}

// The same deposits, to the unit, on 1 and 2 threads, on both paths, large enough for the
// work to be split, with the bulldozing weights kept (r 12) and recomputed (r 35).
TEST(Deposition, OneAndTwoThreadsGiveIdenticalDeposits) {
  std::mt19937 rng(5);
  for (int r : {12, 35}) {
    Footprint s = disc(2 * r + 21, r, Eigen::Vector3d(0, 0, -1), 0);
    randomise(s, rng);
    for (DepositionPath path : {DepositionPath::Direct, DepositionPath::Fft}) {
      std::vector<std::int64_t> deposits[2];
      std::vector<double> reals[2];  // before rounding: bit for bit, not just to the unit
      for (int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
        Footprint t = s;
        DepositionScratch scratch;
        scm::kernels::depositDisplaced(t.w, t.lowered, t.room, t.removed, t.normal, 3, scratch, t.deposit, path);
        deposits[threads - 1] = t.deposit;
        reals[threads - 1] = scratch.real;
      }
      EXPECT_EQ(deposits[0], deposits[1]) << "r " << r << (path == DepositionPath::Fft ? " fft" : "");
      EXPECT_EQ(reals[0], reals[1]) << "r " << r << (path == DepositionPath::Fft ? " fft" : "");
    }
  }
}

// A scratch reused over footprints of changing size and path gives what a fresh one gives.
TEST(Deposition, ReusedScratchGivesWhatAFreshOneGives) {
  std::mt19937 rng(3);
  DepositionScratch reused;
  for (int trial = 0; trial < 8; ++trial) {
    Footprint s = disc(21 + 10 * (trial % 3), 3 + 3 * (trial % 4), Eigen::Vector3d(0, 0, -1), 0);
    randomise(s, rng);
    const DepositionPath path = trial % 2 ? DepositionPath::Fft : DepositionPath::Direct;
    Footprint a = s, b = s;
    DepositionScratch fresh;
    scm::kernels::depositDisplaced(a.w, a.lowered, a.room, a.removed, a.normal, 3, reused, a.deposit, path);
    scm::kernels::depositDisplaced(b.w, b.lowered, b.room, b.removed, b.normal, 3, fresh, b.deposit, path);
    EXPECT_EQ(a.deposit, b.deposit) << "trial " << trial;
  }
}

TEST(DepositionRoomCap, KeepsTheTotalExactAndNoNodeAboveItsRoomWhileThereIsRoom) {
  // Random deposits and capacities (some unlimited, some zero): the sum is unchanged to the
  // unit; while the receivers' capacity holds the total, no node ends above its capacity;
  // nodes that got nothing get nothing; a node under its capacity never loses deposit.
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 1 + rng() % 200;
    std::vector<std::int64_t> deposit(n, 0), capacity(n), original;
    std::int64_t room = 0, total = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (rng() % 3) deposit[k] = std::int64_t(rng() % 100000);
      const int kind = int(rng() % 5);
      capacity[k] = kind == 0 ? scm::kernels::kNoLimit : kind == 1 ? 0 : std::int64_t(rng() % 150000);
      total += deposit[k];
      if (deposit[k] > 0) room = capacity[k] == scm::kernels::kNoLimit || room == scm::kernels::kNoLimit
                                     ? scm::kernels::kNoLimit
                                     : room + capacity[k];
    }
    const std::vector<std::int64_t> before = deposit;
    scm::kernels::capDeposit(deposit, capacity, original);
    EXPECT_EQ(std::accumulate(deposit.begin(), deposit.end(), std::int64_t(0)), total) << "trial " << trial;
    for (std::size_t k = 0; k < n; ++k) {
      if (before[k] == 0) EXPECT_EQ(deposit[k], 0) << "trial " << trial << " node " << k;
      if (before[k] <= capacity[k]) EXPECT_GE(deposit[k], before[k]) << "trial " << trial << " node " << k;
      if (room >= total) EXPECT_LE(deposit[k], capacity[k]) << "trial " << trial << " node " << k;
    }
  }
}

TEST(DepositionRoomCap, TheExcessGoesInProportionToWhatTheReceiversGot) {
  // Node 0 may take 100 of its 1000; nodes 1 and 2 (unlimited) got 300 and 100: the 900
  // over goes 3:1, so 675 and 225 on top.
  std::vector<std::int64_t> deposit{1000, 300, 100, 0}, capacity{100, scm::kernels::kNoLimit, scm::kernels::kNoLimit, 5},
      original;
  EXPECT_EQ(scm::kernels::capDeposit(deposit, capacity, original), 900);
  EXPECT_EQ(deposit, (std::vector<std::int64_t>{100, 975, 325, 0}));
  // No room anywhere: spread as the deposit was, the total kept.
  std::vector<std::int64_t> full{40, 60}, none{0, 0};
  scm::kernels::capDeposit(full, none, original);
  EXPECT_EQ(full, (std::vector<std::int64_t>{40, 60}));
}
