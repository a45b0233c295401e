// kernels::centralityMoments / centralityPairwise (docs/equations.md §4, eq (3)): the O(m) moment form,
// its closed form gamma_i = 1/2 (1 + |r_i - r_c|^2 / sigma^2), unit area-weighted mean, the
// disc's 0.5 / 1.5, agreement with the O(m^2) reference and thread-count independence.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "kernels/centrality.hpp"
#include "kernels/window.hpp"

namespace scm::kernels {
namespace {

struct Shape {
  Window w;
  std::vector<double> area;         // window-indexed weights a_i
  std::vector<std::uint32_t> nodes;  // ascending window indices, as a patch lists them
};

Window makeWindow(int nx, int ny, double d) {
  Window w;
  w.nx = nx;
  w.ny = ny;
  w.d = d;
  w.x0 = 1234.5;  // far from the origin: positions must not lose precision
  w.y0 = -876.25;
  w.i0 = 123450;
  w.j0 = -87625;
  return w;
}

// Union of random ellipses in a window, cut to the first `target` nodes in scan order;
// random area weights in (0, d^2].
Shape randomShape(std::mt19937_64& rng, std::size_t target, double d) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int side = std::max(4, int(std::ceil(std::sqrt(double(target)) * 1.8)));
  Shape s;
  s.w = makeWindow(side + int(rng() % 7), side + int(rng() % 5), d);
  s.area.assign(s.w.size(), 0.0);
  std::vector<std::uint8_t> mask(s.w.size(), 0);
  std::size_t covered = 0;
  while (covered < target) {
    const double cx = u(rng) * s.w.nx, cy = u(rng) * s.w.ny;
    const double ra = 0.5 + u(rng) * 0.35 * s.w.nx, rb = 0.5 + u(rng) * 0.35 * s.w.ny;
    const double th = u(rng) * 3.14159, c = std::cos(th), sn = std::sin(th);
    for (int lj = 0; lj < s.w.ny; ++lj)
      for (int li = 0; li < s.w.nx; ++li) {
        const double dx = li - cx, dy = lj - cy;
        const double p = (c * dx + sn * dy) / ra, q = (-sn * dx + c * dy) / rb;
        const std::size_t k = s.w.index(li, lj);
        if (p * p + q * q <= 1.0 && !mask[k]) {
          mask[k] = 1;
          ++covered;
        }
      }
  }
  for (std::size_t k = 0; k < s.w.size() && s.nodes.size() < target; ++k)
    if (mask[k]) {
      s.nodes.push_back(std::uint32_t(k));
      double a = d * d * u(rng);
      if (!(a > 0.0)) a = d * d;
      s.area[k] = a;  // in (0, d^2]
    }
  return s;
}

// Closed form of eq (3) from world positions, in long double.
std::vector<double> closedForm(const Shape& s) {
  long double W = 0, cx = 0, cy = 0;
  for (std::uint32_t n : s.nodes) {
    const long double a = s.area[n];
    W += a;
    cx += a * (long double)s.w.x(s.w.li(n));
    cy += a * (long double)s.w.y(s.w.lj(n));
  }
  cx /= W;
  cy /= W;
  long double var = 0;
  for (std::uint32_t n : s.nodes) {
    const long double dx = (long double)s.w.x(s.w.li(n)) - cx, dy = (long double)s.w.y(s.w.lj(n)) - cy;
    var += (long double)s.area[n] * (dx * dx + dy * dy);
  }
  var /= W;  // sigma^2: area-weighted mean squared distance from the centroid
  std::vector<double> g(s.w.size(), -1.0);
  for (std::uint32_t n : s.nodes) {
    const long double dx = (long double)s.w.x(s.w.li(n)) - cx, dy = (long double)s.w.y(s.w.lj(n)) - cy;
    g[n] = double(0.5L * (1.0L + (dx * dx + dy * dy) / var));
  }
  return g;
}

TEST(Centrality, ClosedFormHolds) {
  std::mt19937_64 rng(11);
  for (std::size_t m : {2u, 3u, 7u, 50u, 400u, 3000u}) {
    const Shape s = randomShape(rng, m, 0.005);
    std::vector<double> g(s.w.size(), -1.0);
    centralityMoments(s.w, s.area, s.nodes.data(), s.nodes.size(), g);
    const std::vector<double> ref = closedForm(s);
    for (std::uint32_t n : s.nodes) EXPECT_NEAR(g[n], ref[n], 1e-9 * ref[n]) << "m " << m << " node " << n;
  }
}

TEST(Centrality, AreaWeightedMeanIsOne) {
  std::mt19937_64 rng(12);
  for (std::size_t m : {2u, 5u, 64u, 1000u, 8000u}) {
    const Shape s = randomShape(rng, m, 0.01);
    std::vector<double> g(s.w.size(), 0.0);
    centralityMoments(s.w, s.area, s.nodes.data(), s.nodes.size(), g);
    long double A = 0, sum = 0;
    for (std::uint32_t n : s.nodes) {
      A += s.area[n];
      sum += (long double)s.area[n] * g[n];
      EXPECT_GE(g[n], 0.5 - 1e-12);  // the closed form is >= 1/2
    }
    EXPECT_NEAR(double(sum / A), 1.0, 1e-12) << "m " << m;
  }
}

TEST(Centrality, UntouchedNodesAreNotWritten) {
  std::mt19937_64 rng(13);
  const Shape s = randomShape(rng, 200, 0.01);
  std::vector<double> g(s.w.size(), -7.0);
  centralityMoments(s.w, s.area, s.nodes.data(), s.nodes.size(), g);
  std::vector<std::uint8_t> in(s.w.size(), 0);
  for (std::uint32_t n : s.nodes) in[n] = 1;
  for (std::size_t k = 0; k < s.w.size(); ++k)
    if (!in[k]) {
      EXPECT_EQ(g[k], -7.0);
    }
}

TEST(Centrality, PatchMomentsAboutFirstNode) {
  Window w = makeWindow(10, 10, 0.02);
  std::vector<double> area(w.size(), 0.0);
  const std::uint32_t nodes[3] = {std::uint32_t(w.index(2, 1)), std::uint32_t(w.index(5, 1)),
                                  std::uint32_t(w.index(2, 4))};
  area[nodes[0]] = 1e-4;
  area[nodes[1]] = 2e-4;
  area[nodes[2]] = 3e-4;
  const Moments M = patchMoments(w, area, nodes, 3);
  // About node (2, 1): offsets (0, 0), (3d, 0), (0, 3d).
  const double d = 0.02;
  EXPECT_NEAR(M.w0, 6e-4, 1e-18);
  EXPECT_NEAR(M.w1x, 2e-4 * 3 * d, 1e-18);
  EXPECT_NEAR(M.w1y, 3e-4 * 3 * d, 1e-18);
  EXPECT_NEAR(M.w2, (2e-4 + 3e-4) * 9 * d * d, 1e-18);
  // gamma by hand: centroid (d, 1.5 d) about node 0, sigma^2 = sum a |r - rc|^2 / W.
  std::vector<double> g(w.size(), 0.0);
  centralityMoments(w, area, nodes, 3, g);
  const double rx[3] = {0, 3 * d, 0}, ry[3] = {0, 0, 3 * d}, a[3] = {1e-4, 2e-4, 3e-4};
  const double cx = d, cy = 1.5 * d;
  double var = 0;
  for (int i = 0; i < 3; ++i) var += a[i] * ((rx[i] - cx) * (rx[i] - cx) + (ry[i] - cy) * (ry[i] - cy));
  var /= 6e-4;
  for (int i = 0; i < 3; ++i) {
    const double e = 0.5 * (1 + ((rx[i] - cx) * (rx[i] - cx) + (ry[i] - cy) * (ry[i] - cy)) / var);
    EXPECT_NEAR(g[nodes[i]], e, 1e-12);
  }
}

TEST(Centrality, SingleNodeIsOne) {
  Window w = makeWindow(4, 4, 0.01);
  std::vector<double> area(w.size(), 0.0);
  const std::uint32_t node = std::uint32_t(w.index(2, 3));
  area[node] = 3e-5;
  std::vector<double> gm(w.size(), 0.0), gp(w.size(), 0.0);
  centralityMoments(w, area, &node, 1, gm);
  centralityPairwise(w, area, &node, 1, gp);
  EXPECT_EQ(gm[node], 1.0);
  EXPECT_EQ(gp[node], 1.0);
}

// A disc of radius R = 40 d with each node weighted by the covered fraction of its dual
// cell (as the subcell footprint gives): sigma^2 -> R^2/2, gamma -> 0.5 at the centre and
// 1.5 at the rim.
TEST(Centrality, DiscIsHalfAtCentreAndOneAndAHalfAtRim) {
  const double d = 0.005, R = 40 * d;
  const int nx = 2 * 40 + 5;
  Window w = makeWindow(nx, nx, d);
  const double cx = w.x(nx / 2) + 0.31 * d, cy = w.y(nx / 2) - 0.17 * d;  // generic offset from a node
  std::vector<double> area(w.size(), 0.0);
  std::vector<std::uint32_t> nodes;
  const int sub = 16;
  for (int lj = 0; lj < w.ny; ++lj)
    for (int li = 0; li < w.nx; ++li) {
      int hit = 0;
      for (int b = 0; b < sub; ++b)
        for (int a = 0; a < sub; ++a) {
          const double x = w.x(li) + ((a + 0.5) / sub - 0.5) * d, y = w.y(lj) + ((b + 0.5) / sub - 0.5) * d;
          hit += (x - cx) * (x - cx) + (y - cy) * (y - cy) < R * R;
        }
      if (hit > 0) {
        const std::size_t k = w.index(li, lj);
        area[k] = d * d * hit / (sub * sub);
        nodes.push_back(std::uint32_t(k));
      }
    }
  std::vector<double> g(w.size(), 0.0);
  centralityMoments(w, area, nodes.data(), nodes.size(), g);
  double centre = 0.0, best = 1e300, rimSum = 0.0, rimMax = 0.0;
  int rimCount = 0;
  for (std::uint32_t n : nodes) {
    const double r = std::hypot(w.x(w.li(n)) - cx, w.y(w.lj(n)) - cy);
    if (r < best) {
      best = r;
      centre = g[n];
    }
    if (r > R - 0.5 * d && r < R) {
      rimSum += g[n];
      ++rimCount;
    }
    if (r < R) rimMax = std::max(rimMax, g[n]);  // a node centred inside the disc
  }
  ASSERT_GT(rimCount, 10);
  EXPECT_NEAR(centre, 0.5, 0.002);
  EXPECT_NEAR(rimSum / rimCount, 1.5, 0.02);
  EXPECT_NEAR(rimMax, 1.5, 0.02);
}

double relErr(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(Centrality, MomentsEqualPairwiseOnRandomPatches) {
  std::mt19937_64 rng(2024);
  for (std::size_t m : {1u, 2u, 3u, 10u, 100u, 1000u, 1025u, 5000u, 20000u}) {
    for (double d : {0.0025, 0.01}) {
      if (m == 20000u && d != 0.0025) continue;  // the O(m^2) reference: once at the largest size
      const Shape s = randomShape(rng, m, d);
      ASSERT_EQ(s.nodes.size(), m);
      std::vector<double> gm(s.w.size(), -1.0), gp(s.w.size(), -2.0);
      centralityMoments(s.w, s.area, s.nodes.data(), m, gm);
      centralityPairwise(s.w, s.area, s.nodes.data(), m, gp);
      double worst = 0.0;
      for (std::uint32_t n : s.nodes) worst = std::max(worst, relErr(gm[n], gp[n]));
      EXPECT_LE(worst, 1e-9) << "m " << m << " d " << d;
    }
  }
}

TEST(Centrality, SameBitsOnOneAndTwoThreads) {
  std::mt19937_64 rng(99);
  const Shape s = randomShape(rng, 20000, 0.0025);
  std::vector<double> g1(s.w.size(), 0.0), g2(s.w.size(), 0.0);
  Moments m1, m2;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    centralityMoments(s.w, s.area, s.nodes.data(), s.nodes.size(), g1);
    m1 = patchMoments(s.w, s.area, s.nodes.data(), s.nodes.size());
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    centralityMoments(s.w, s.area, s.nodes.data(), s.nodes.size(), g2);
    m2 = patchMoments(s.w, s.area, s.nodes.data(), s.nodes.size());
  }
  EXPECT_EQ(std::memcmp(g1.data(), g2.data(), g1.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&m1, &m2, sizeof(Moments)), 0);
  // And the same as a repeat run.
  std::vector<double> g3(s.w.size(), 0.0);
  centralityMoments(s.w, s.area, s.nodes.data(), s.nodes.size(), g3);
  EXPECT_EQ(std::memcmp(g1.data(), g3.data(), g1.size() * sizeof(double)), 0);
}

TEST(Centrality, TranslationInvariant) {
  std::mt19937_64 rng(5);
  const Shape s = randomShape(rng, 800, 0.01);
  // The same shape shifted by (3, 2) nodes in a bigger window.
  Window w2 = makeWindow(s.w.nx + 5, s.w.ny + 4, s.w.d);
  std::vector<double> area2(w2.size(), 0.0);
  std::vector<std::uint32_t> nodes2;
  for (std::uint32_t n : s.nodes) {
    const std::uint32_t k = std::uint32_t(w2.index(s.w.li(n) + 3, s.w.lj(n) + 2));
    nodes2.push_back(k);
    area2[k] = s.area[n];
  }
  std::sort(nodes2.begin(), nodes2.end());
  std::vector<double> g(s.w.size(), 0.0), g2(w2.size(), 0.0);
  centralityMoments(s.w, s.area, s.nodes.data(), s.nodes.size(), g);
  centralityMoments(w2, area2, nodes2.data(), nodes2.size(), g2);
  for (std::uint32_t n : s.nodes)
    EXPECT_NEAR(g[n], g2[w2.index(s.w.li(n) + 3, s.w.lj(n) + 2)], 1e-12 * g[n]);
}

}  // namespace
}  // namespace scm::kernels
