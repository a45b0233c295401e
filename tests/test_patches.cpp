// kernels::labelPatches: 4-connected footprint patches numbered in scan order, with their
// area A, contour U and b* = 2A/U (docs/equations.md §3, §4).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include "kernels/footprint.hpp"
#include "kernels/patches.hpp"

namespace scm::kernels {
namespace {

FootprintField makeField(int nx, int ny, double d) {
  Window w;
  w.nx = nx;
  w.ny = ny;
  w.d = d;
  w.x0 = 1.0;
  w.y0 = -2.0;
  FootprintField f;
  f.resize(w);
  std::fill(f.area.begin(), f.area.end(), 0.0);
  std::fill(f.contour.begin(), f.contour.end(), 0.0);
  std::fill(f.label.begin(), f.label.end(), 1234);  // stale values the kernel must overwrite
  return f;
}

void set(FootprintField& f, int li, int lj, double area, double contour = 0.0) {
  f.area[f.win.index(li, lj)] = area;
  f.contour[f.win.index(li, lj)] = contour;
}

std::int32_t label(const FootprintField& f, int li, int lj) { return f.label[f.win.index(li, lj)]; }

// Independent reference: breadth-first flood fill started from each unlabelled node in
// scan order, so the k-th patch found is the one whose first node comes k-th.
std::vector<std::int32_t> floodLabels(const FootprintField& f) {
  const Window& w = f.win;
  std::vector<std::int32_t> lab(w.size(), -1);
  std::int32_t next = 0;
  for (std::size_t s = 0; s < w.size(); ++s) {
    if (!(f.area[s] > 0.0) || lab[s] >= 0) continue;
    std::queue<std::size_t> q;
    q.push(s);
    lab[s] = next;
    while (!q.empty()) {
      const std::size_t k = q.front();
      q.pop();
      const int li = w.li(k), lj = w.lj(k);
      const int nb[4][2] = {{li - 1, lj}, {li + 1, lj}, {li, lj - 1}, {li, lj + 1}};
      for (const auto& p : nb) {
        if (p[0] < 0 || p[1] < 0 || p[0] >= w.nx || p[1] >= w.ny) continue;
        const std::size_t m = w.index(p[0], p[1]);
        if (f.area[m] > 0.0 && lab[m] < 0) {
          lab[m] = next;
          q.push(m);
        }
      }
    }
    ++next;
  }
  return lab;
}

TEST(Patches, EmptyFieldHasNoPatches) {
  FootprintField f = makeField(5, 4, 0.01);
  PatchSet ps;
  EXPECT_EQ(labelPatches(f, ps), 0u);
  EXPECT_TRUE(ps.patches.empty());
  EXPECT_EQ(ps.nodeCount(), 0u);
  for (std::int32_t l : f.label) EXPECT_EQ(l, -1);
}

TEST(Patches, DiagonalNeighboursAreSeparatePatches) {
  FootprintField f = makeField(5, 5, 0.01);
  set(f, 1, 1, 1e-4);
  set(f, 2, 2, 1e-4);
  set(f, 3, 1, 1e-4);  // diagonal to (2, 2) as well
  PatchSet ps;
  ASSERT_EQ(labelPatches(f, ps), 3u);
  EXPECT_EQ(label(f, 1, 1), 0);
  EXPECT_EQ(label(f, 3, 1), 1);
  EXPECT_EQ(label(f, 2, 2), 2);
  for (const Patch& p : ps.patches) EXPECT_EQ(p.end - p.begin, 1u);
}

TEST(Patches, EdgeNeighboursJoin) {
  FootprintField f = makeField(5, 5, 0.01);
  set(f, 1, 1, 1e-4);
  set(f, 2, 1, 1e-4);  // x neighbour
  set(f, 2, 2, 1e-4);  // y neighbour of (2, 1)
  PatchSet ps;
  ASSERT_EQ(labelPatches(f, ps), 1u);
  EXPECT_EQ(label(f, 1, 1), 0);
  EXPECT_EQ(label(f, 2, 1), 0);
  EXPECT_EQ(label(f, 2, 2), 0);
  EXPECT_EQ(label(f, 0, 0), -1);
  EXPECT_EQ(ps.nodeCount(), 3u);
}

TEST(Patches, ZeroAreaNodesAreNotFootprint) {
  FootprintField f = makeField(4, 3, 0.01);
  set(f, 0, 1, 1e-4);
  set(f, 1, 1, 0.0, 0.5);  // zero area: not in the footprint even with a contour
  set(f, 2, 1, 1e-4);
  f.inside[f.win.index(1, 1)] = 1;  // the label follows the area, not the centre ray
  PatchSet ps;
  ASSERT_EQ(labelPatches(f, ps), 2u);
  EXPECT_EQ(label(f, 1, 1), -1);
  EXPECT_EQ(ps.patches[0].contour, 0.0);
}

// An inverted U: its two arms are separate until the bar on the last row joins them, so
// the union-find must merge late and still number by the first node. A single node between
// the arms comes second in scan order, a node right of the U third.
TEST(Patches, LabelsFollowScanOrderOfFirstNode) {
  const double d = 0.01, cell = d * d;
  FootprintField f = makeField(8, 5, d);
  for (int lj = 0; lj <= 3; ++lj) {
    set(f, 1, lj, cell, 0.001 * (lj + 1));
    set(f, 5, lj, cell, 0.002);
  }
  for (int li = 2; li <= 4; ++li) set(f, li, 3, 0.5 * cell, 0.003);
  set(f, 3, 0, 0.25 * cell, 0.004);  // inside the U, not touching it (3, 1) is empty
  set(f, 7, 2, 0.75 * cell, 0.0);    // right of the U, no contour: b* falls back to sqrt(A)
  PatchSet ps;
  ASSERT_EQ(labelPatches(f, ps), 3u);
  for (int lj = 0; lj <= 3; ++lj) {
    EXPECT_EQ(label(f, 1, lj), 0);
    EXPECT_EQ(label(f, 5, lj), 0);
  }
  for (int li = 2; li <= 4; ++li) EXPECT_EQ(label(f, li, 3), 0);
  EXPECT_EQ(label(f, 3, 0), 1);
  EXPECT_EQ(label(f, 7, 2), 2);

  // Sums by hand.
  const double A0 = 8 * cell + 3 * 0.5 * cell;
  const double U0 = 0.001 * (1 + 2 + 3 + 4) + 4 * 0.002 + 3 * 0.003;
  EXPECT_NEAR(ps.patches[0].area, A0, 1e-18);
  EXPECT_NEAR(ps.patches[0].contour, U0, 1e-15);
  EXPECT_NEAR(ps.patches[0].bstar, 2.0 * A0 / U0, 1e-15);
  EXPECT_NEAR(ps.patches[1].area, 0.25 * cell, 1e-18);
  EXPECT_NEAR(ps.patches[1].contour, 0.004, 1e-15);
  EXPECT_NEAR(ps.patches[1].bstar, 2.0 * 0.25 * cell / 0.004, 1e-15);
  EXPECT_NEAR(ps.patches[2].area, 0.75 * cell, 1e-18);
  EXPECT_EQ(ps.patches[2].contour, 0.0);
  EXPECT_NEAR(ps.patches[2].bstar, std::sqrt(0.75 * cell), 1e-15);

  // Node ranges: contiguous, in patch order, ascending window index inside each patch.
  EXPECT_EQ(ps.patches[0].begin, 0u);
  EXPECT_EQ(ps.patches[0].end, 11u);
  EXPECT_EQ(ps.patches[1].begin, 11u);
  EXPECT_EQ(ps.patches[1].end, 12u);
  EXPECT_EQ(ps.patches[2].begin, 12u);
  EXPECT_EQ(ps.patches[2].end, 13u);
  EXPECT_EQ(ps.nodeCount(), 13u);
  ASSERT_EQ(ps.order.size(), 13u);
  for (std::size_t p = 0; p < ps.patches.size(); ++p)
    for (std::uint32_t k = ps.patches[p].begin; k < ps.patches[p].end; ++k) {
      EXPECT_EQ(f.label[ps.order[k]], std::int32_t(p));
      if (k > ps.patches[p].begin) {
        EXPECT_LT(ps.order[k - 1], ps.order[k]);
      }
    }
  EXPECT_EQ(ps.order[11], f.win.index(3, 0));
  EXPECT_EQ(ps.order[12], f.win.index(7, 2));
}

// A checkerboard (every node only diagonal to the others) gives one patch per node.
TEST(Patches, CheckerboardGivesOnePatchPerNode) {
  FootprintField f = makeField(9, 7, 0.005);
  std::size_t expected = 0;
  for (int lj = 0; lj < 7; ++lj)
    for (int li = 0; li < 9; ++li)
      if ((li + lj) % 2 == 0) {
        set(f, li, lj, 1e-6 * (1 + li + 10 * lj), 1e-3);
        ++expected;
      }
  PatchSet ps;
  ASSERT_EQ(labelPatches(f, ps), expected);
  // Scan order: label increases with window index.
  std::int32_t last = -1;
  for (std::size_t k = 0; k < f.win.size(); ++k)
    if (f.label[k] >= 0) {
      EXPECT_EQ(f.label[k], last + 1);
      last = f.label[k];
      EXPECT_EQ(ps.patches[std::size_t(f.label[k])].area, f.area[k]);
    }
}

TEST(Patches, RandomFieldsMatchFloodFillAndSums) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const int nx = 5 + int(rng() % 60), ny = 5 + int(rng() % 60);
    const double d = 0.0025 + 0.01 * u(rng);
    FootprintField f = makeField(nx, ny, d);
    const double fill = 0.3 + 0.4 * u(rng);  // near the percolation threshold: many shapes
    for (std::size_t k = 0; k < f.win.size(); ++k)
      if (u(rng) < fill) {
        f.area[k] = d * d * (u(rng) < 0.3 ? u(rng) : 1.0);
        if (f.area[k] == 0.0) f.area[k] = d * d;
        f.contour[k] = u(rng) < 0.5 ? d * u(rng) : 0.0;
      }
    PatchSet ps;
    const std::size_t np = labelPatches(f, ps);
    const std::vector<std::int32_t> ref = floodLabels(f);
    std::int32_t refCount = 0;
    for (std::int32_t l : ref) refCount = std::max(refCount, l + 1);
    ASSERT_EQ(np, std::size_t(refCount)) << "trial " << trial;
    ASSERT_EQ(f.label, ref) << "trial " << trial;

    std::vector<double> A(np, 0.0), U(np, 0.0);
    std::vector<std::uint32_t> cnt(np, 0);
    for (std::size_t k = 0; k < f.win.size(); ++k)
      if (ref[k] >= 0) {
        A[std::size_t(ref[k])] += f.area[k];
        U[std::size_t(ref[k])] += f.contour[k];
        ++cnt[std::size_t(ref[k])];
      }
    std::uint32_t begin = 0;
    for (std::size_t p = 0; p < np; ++p) {
      EXPECT_EQ(ps.patches[p].begin, begin);
      EXPECT_EQ(ps.patches[p].end - ps.patches[p].begin, cnt[p]);
      begin = ps.patches[p].end;
      EXPECT_NEAR(ps.patches[p].area, A[p], 1e-12 * A[p]);
      EXPECT_NEAR(ps.patches[p].contour, U[p], 1e-12 * U[p] + 1e-300);
      const double bstar = U[p] > 0.0 ? 2.0 * A[p] / U[p] : std::sqrt(A[p]);
      EXPECT_NEAR(ps.patches[p].bstar, bstar, 1e-12 * bstar);
    }
    EXPECT_EQ(ps.nodeCount(), std::size_t(begin));
  }
}

// A window of tens of thousands of nodes is labelled in stripes of rows (in parallel on 2
// threads) joined along their borders: the same labels as the flood fill, and each patch's
// sums exactly as summed in scan order, on 1 and on 2 threads. Near the percolation
// threshold (thousands of patches, merging late across many stripe borders) and well above
// it (a few patches: their nodes are also sorted stripe by stripe).
TEST(Patches, LargeWindowsLabelledInStripesMatchFloodFillOnAnyThreadCount) {
  for (const double fill : {0.6, 0.9}) {
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double d = 0.005;
    FootprintField f = makeField(301, 233, d);  // ~27 rows per stripe: 9 stripes
    for (std::size_t k = 0; k < f.win.size(); ++k)
      if (u(rng) < fill) {
        f.area[k] = d * d * (0.05 + 0.95 * u(rng));
        f.contour[k] = u(rng) < 0.5 ? d * u(rng) : 0.0;
      }
    const std::vector<std::int32_t> ref = floodLabels(f);
    std::int32_t np = 0;
    for (std::int32_t l : ref) np = std::max(np, l + 1);
    if (fill < 0.7) {
      EXPECT_GT(np, 256) << "many patches";
    } else {
      EXPECT_LE(np, 256) << "a few patches";
    }
    std::vector<double> A(std::size_t(np), 0.0), U(std::size_t(np), 0.0);
    for (std::size_t k = 0; k < f.win.size(); ++k)
      if (ref[k] >= 0) A[std::size_t(ref[k])] += f.area[k], U[std::size_t(ref[k])] += f.contour[k];
    std::size_t largest = 0;
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
      std::fill(f.label.begin(), f.label.end(), 1234);
      PatchSet ps;
      ASSERT_EQ(labelPatches(f, ps), std::size_t(np)) << threads << " threads, fill " << fill;
      ASSERT_EQ(f.label, ref) << threads << " threads, fill " << fill;
      std::uint32_t begin = 0;
      std::size_t misplaced = 0, unsorted = 0, offSums = 0;
      ASSERT_EQ(ps.order.size(), std::size_t(std::count_if(ref.begin(), ref.end(), [](std::int32_t l) { return l >= 0; })));
      for (std::size_t p = 0; p < std::size_t(np); ++p) {
        ASSERT_EQ(ps.patches[p].begin, begin);
        begin = ps.patches[p].end;
        offSums += ps.patches[p].area != A[p] || ps.patches[p].contour != U[p];
        largest = std::max<std::size_t>(largest, ps.patches[p].end - ps.patches[p].begin);
        for (std::uint32_t q = ps.patches[p].begin; q < ps.patches[p].end; ++q) {
          misplaced += f.label[ps.order[q]] != std::int32_t(p);
          unsorted += q > ps.patches[p].begin && !(ps.order[q - 1] < ps.order[q]);
        }
      }
      EXPECT_EQ(offSums, 0u) << threads << " threads, fill " << fill;
      EXPECT_EQ(misplaced, 0u) << threads << " threads, fill " << fill;
      EXPECT_EQ(unsorted, 0u) << threads << " threads, fill " << fill;
      EXPECT_EQ(ps.nodeCount(), std::size_t(begin));
    }
    EXPECT_GT(largest, std::size_t(301 * 233 / 4)) << "a patch spanning many stripes";
  }
}

TEST(Patches, DeterministicAndReusableScratch) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  FootprintField f = makeField(40, 30, 0.01);
  for (std::size_t k = 0; k < f.win.size(); ++k)
    if (u(rng) < 0.55) {
      f.area[k] = 1e-4 * (0.1 + 0.9 * u(rng));
      f.contour[k] = 0.01 * u(rng);
    }
  PatchSet first;
  const std::size_t n1 = labelPatches(f, first);
  const std::vector<std::int32_t> labels1 = f.label;
  ASSERT_GT(n1, 1u);

  // Reuse a PatchSet that holds a bigger, different result: nothing may leak through.
  FootprintField big = makeField(60, 60, 0.01);
  std::fill(big.area.begin(), big.area.end(), 1e-4);
  PatchSet reused;
  labelPatches(big, reused);
  const std::size_t n2 = labelPatches(f, reused);
  EXPECT_EQ(n1, n2);
  EXPECT_EQ(f.label, labels1);
  EXPECT_EQ(first.order, reused.order);
  ASSERT_EQ(first.patches.size(), reused.patches.size());
  for (std::size_t p = 0; p < n1; ++p) {
    EXPECT_EQ(first.patches[p].begin, reused.patches[p].begin);
    EXPECT_EQ(first.patches[p].end, reused.patches[p].end);
    // Bit-identical sums: the order of summation is fixed.
    EXPECT_EQ(first.patches[p].area, reused.patches[p].area);
    EXPECT_EQ(first.patches[p].contour, reused.patches[p].contour);
    EXPECT_EQ(first.patches[p].bstar, reused.patches[p].bstar);
  }
}

TEST(Patches, WholeWindowIsOnePatchWithExactSums) {
  const int nx = 13, ny = 9;
  const double d = 0.004;
  FootprintField f = makeField(nx, ny, d);
  // A full rectangle: border cells carry the contour of their outer edges.
  for (int lj = 0; lj < ny; ++lj)
    for (int li = 0; li < nx; ++li) {
      double c = 0.0;
      if (li == 0 || li == nx - 1) c += d;
      if (lj == 0 || lj == ny - 1) c += d;
      set(f, li, lj, d * d, c);
    }
  PatchSet ps;
  ASSERT_EQ(labelPatches(f, ps), 1u);
  const double A = nx * ny * d * d, U = 2.0 * (nx + ny) * d;
  EXPECT_NEAR(ps.patches[0].area, A, 1e-12 * A);
  EXPECT_NEAR(ps.patches[0].contour, U, 1e-12 * U);
  EXPECT_NEAR(ps.patches[0].bstar, 2.0 * A / U, 1e-12);
  EXPECT_EQ(ps.nodeCount(), std::size_t(nx * ny));
  for (std::size_t k = 0; k < ps.order.size(); ++k) EXPECT_EQ(ps.order[k], k);
}

}  // namespace
}  // namespace scm::kernels
