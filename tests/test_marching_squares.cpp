// kernels::cutCell: the inside part of one square cell (marching squares, docs/equations.md §3).
// Every one of the 16 corner cases, both saddle resolutions, and straight cuts whose area
// and length are known by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "kernels/marching_squares.hpp"

namespace scm::kernels {
namespace {

// A cell that is neither the unit square nor at the origin, so scale and offset errors show.
constexpr double kX0 = 0.37, kY0 = -1.25, kL = 0.8;
// Crossing parameters t_k on edge k (corner k -> corner k+1), all different.
constexpr double kT[4] = {0.3, 0.55, 0.2, 0.65};

struct Cell {
  Vec2 corner[4];
  Vec2 cross[4];
};

Cell makeCell(const double t[4]) {
  Cell c;
  c.corner[0] = {kX0, kY0};
  c.corner[1] = {kX0 + kL, kY0};
  c.corner[2] = {kX0 + kL, kY0 + kL};
  c.corner[3] = {kX0, kY0 + kL};
  for (int k = 0; k < 4; ++k) {
    const Vec2& a = c.corner[k];
    const Vec2& b = c.corner[(k + 1) % 4];
    c.cross[k] = {a.x + t[k] * (b.x - a.x), a.y + t[k] * (b.y - a.y)};
  }
  return c;
}

// Legs of the right triangle cut off at corner k by the segment between the crossings on
// its two edges: along edge k it is t_k L, along edge k-1 (which ends at corner k) (1 - t_{k-1}) L.
double legAlong(int k, const double t[4]) { return t[k] * kL; }
double legBack(int k, const double t[4]) { return (1.0 - t[(k + 3) % 4]) * kL; }
double cornerTriangle(int k, const double t[4]) { return 0.5 * legAlong(k, t) * legBack(k, t); }
double cornerSegment(int k, const double t[4]) { return std::hypot(legAlong(k, t), legBack(k, t)); }

struct Expected {
  double area, length;
};

// Hand geometry of each case, independent of the kernel's polygon walk: a corner triangle,
// its complement, a trapezoid for two adjacent corners, two triangles (or the square minus
// two) for a saddle.
Expected expectedCut(const bool in[4], bool centreIn, const double t[4]) {
  const double full = kL * kL;
  int count = 0;
  for (int k = 0; k < 4; ++k) count += in[k];
  if (count == 0) return {0.0, 0.0};
  if (count == 4) return {full, 0.0};
  if (count == 1 || count == 3) {
    int k = 0;
    while (in[k] != (count == 1)) ++k;  // the odd corner out
    const double tri = cornerTriangle(k, t);
    return {count == 1 ? tri : full - tri, cornerSegment(k, t)};
  }
  if (in[0] == in[2]) {  // saddle
    double tri = 0.0, len = 0.0;
    for (int k = 0; k < 4; ++k)
      if (in[k] != centreIn) {
        tri += cornerTriangle(k, t);
        len += cornerSegment(k, t);
      }
    return {centreIn ? full - tri : tri, len};
  }
  // Two adjacent corners k, k+1 inside: a trapezoid over edge k, with parallel sides on
  // edge k-1 (from corner k) and edge k+1 (from corner k+1).
  int k = 0;
  while (!(in[k] && in[(k + 1) % 4])) ++k;
  const double h1 = (1.0 - t[(k + 3) % 4]) * kL;  // on edge k-1, measured from corner k
  const double h2 = t[(k + 1) % 4] * kL;          // on edge k+1, measured from corner k+1
  return {0.5 * kL * (h1 + h2), std::hypot(kL, h2 - h1)};
}

std::string caseName(int mask, bool centreIn) {
  return "mask " + std::to_string(mask) + (centreIn ? " centre in" : " centre out");
}

TEST(MarchingSquares, AllSixteenCasesMatchHandGeometry) {
  const Cell c = makeCell(kT);
  for (int mask = 0; mask < 16; ++mask) {
    const bool in[4] = {bool(mask & 1), bool(mask & 2), bool(mask & 4), bool(mask & 8)};
    const bool saddle = mask == 5 || mask == 10;
    for (int centre = 0; centre < (saddle ? 2 : 1); ++centre) {
      const bool centreIn = saddle ? centre == 1 : true;
      const CellCut cut = cutCell(c.corner, in, c.cross, centreIn);
      const Expected e = expectedCut(in, centreIn, kT);
      EXPECT_NEAR(cut.area, e.area, 1e-14) << caseName(mask, centreIn);
      EXPECT_NEAR(cut.length, e.length, 1e-14) << caseName(mask, centreIn);
      EXPECT_GE(cut.area, 0.0) << caseName(mask, centreIn);
      EXPECT_LE(cut.area, kL * kL + 1e-15) << caseName(mask, centreIn);
    }
  }
}

TEST(MarchingSquares, NonSaddleCasesIgnoreCentreFlag) {
  const Cell c = makeCell(kT);
  for (int mask = 0; mask < 16; ++mask) {
    if (mask == 5 || mask == 10) continue;
    const bool in[4] = {bool(mask & 1), bool(mask & 2), bool(mask & 4), bool(mask & 8)};
    const CellCut a = cutCell(c.corner, in, c.cross, true);
    const CellCut b = cutCell(c.corner, in, c.cross, false);
    EXPECT_EQ(a.area, b.area) << "mask " << mask;
    EXPECT_EQ(a.length, b.length) << "mask " << mask;
  }
}

TEST(MarchingSquares, SaddleResolutionsDiffer) {
  const Cell c = makeCell(kT);
  for (int mask : {5, 10}) {
    const bool in[4] = {bool(mask & 1), bool(mask & 2), bool(mask & 4), bool(mask & 8)};
    const CellCut joined = cutCell(c.corner, in, c.cross, true);   // inside corners connected through the centre
    const CellCut split = cutCell(c.corner, in, c.cross, false);   // two separate corner triangles
    // Joined: the square minus the two outside corners; split: the two inside corner triangles.
    double outTri = 0.0, inTri = 0.0;
    for (int k = 0; k < 4; ++k) (in[k] ? inTri : outTri) += cornerTriangle(k, kT);
    EXPECT_NEAR(joined.area, kL * kL - outTri, 1e-14) << "mask " << mask;
    EXPECT_NEAR(split.area, inTri, 1e-14) << "mask " << mask;
    EXPECT_GT(joined.area, split.area) << "mask " << mask;
    // Each resolution has two boundary segments, but cut off different corners.
    double outLen = 0.0, inLen = 0.0;
    for (int k = 0; k < 4; ++k) (in[k] ? inLen : outLen) += cornerSegment(k, kT);
    EXPECT_NEAR(joined.length, outLen, 1e-14) << "mask " << mask;
    EXPECT_NEAR(split.length, inLen, 1e-14) << "mask " << mask;
    EXPECT_GT(std::abs(joined.length - split.length), 1e-3) << "mask " << mask;
  }
}

// Complementary classification over the same crossings: areas add up to the cell, the
// boundary is the same line (saddles flip their centre too).
TEST(MarchingSquares, ComplementAddsToFullCell) {
  const double t[4] = {0.15, 0.8, 0.45, 0.3};
  const Cell c = makeCell(t);
  for (int mask = 0; mask < 16; ++mask) {
    const bool in[4] = {bool(mask & 1), bool(mask & 2), bool(mask & 4), bool(mask & 8)};
    const bool out[4] = {!in[0], !in[1], !in[2], !in[3]};
    for (bool centreIn : {true, false}) {
      const bool saddle = mask == 5 || mask == 10;
      const CellCut a = cutCell(c.corner, in, c.cross, centreIn);
      const CellCut b = cutCell(c.corner, out, c.cross, saddle ? !centreIn : centreIn);
      EXPECT_NEAR(a.area + b.area, kL * kL, 1e-14) << caseName(mask, centreIn);
      EXPECT_NEAR(a.length, b.length, 1e-14) << caseName(mask, centreIn);
    }
  }
}

// A straight line through the unit cell, inside = below/left of it; crossings from the
// line's exact intersections with the edges. Hand values of the cut part.
struct Line {
  double a, b, c;  // inside: a x + b y < c (unit-cell coordinates)
};

CellCut cutByLine(const Line& line, double x0, double y0, double L) {
  const Vec2 unit[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  Vec2 corner[4], cross[4];
  bool in[4];
  double f[4];
  for (int k = 0; k < 4; ++k) {
    f[k] = line.a * unit[k].x + line.b * unit[k].y - line.c;
    in[k] = f[k] < 0.0;
    corner[k] = {x0 + L * unit[k].x, y0 + L * unit[k].y};
  }
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4;
    if (in[k] == in[k1]) continue;
    const double s = f[k] / (f[k] - f[k1]);  // exact for a linear function
    cross[k] = {corner[k].x + s * (corner[k1].x - corner[k].x), corner[k].y + s * (corner[k1].y - corner[k].y)};
  }
  return cutCell(corner, in, cross, true);
}

TEST(MarchingSquares, StraightCutsExactAreaAndLength) {
  const double x0 = 2.5, y0 = 7.0, L = 0.01;  // a 1 cm cell far from the origin
  struct Case {
    Line line;
    double area, length;  // in units of L^2 and L, by hand
  } const cases[] = {
      {{1, 1, 0.5}, 0.125, 0.5 * std::sqrt(2.0)},         // corner 0 triangle, legs 0.5 and 0.5
      {{-1, 1, 0.6}, 1.0 - 0.5 * 0.4 * 0.4, 0.4 * std::sqrt(2.0)},  // y < x + 0.6: corner 3 cut off, legs 0.4
      {{-0.5, 1, 0.25}, 0.5, std::sqrt(1.25)},             // y < 0.25 + 0.5x: trapezoid 0.25..0.75
      {{1, 0, 0.3}, 0.3, 1.0},                             // x < 0.3: vertical strip
      {{0, 1, 0.9}, 0.9, 1.0},                             // y < 0.9: horizontal strip
      {{1, 1, 1.5}, 0.875, 0.5 * std::sqrt(2.0)},          // all but corner 2
      {{2, 1, 0.4}, 0.5 * 0.2 * 0.4, std::hypot(0.2, 0.4)},  // corner 0 triangle, legs 0.2 (x) and 0.4 (y)
      {{-1, -1, -1.7}, 0.5 * 0.3 * 0.3, 0.3 * std::sqrt(2.0)},  // x + y > 1.7: corner 2 only
  };
  for (const Case& c : cases) {
    const CellCut cut = cutByLine(c.line, x0, y0, L);
    EXPECT_NEAR(cut.area, c.area * L * L, 1e-12 * L * L)
        << "line " << c.line.a << " x + " << c.line.b << " y < " << c.line.c;
    EXPECT_NEAR(cut.length, c.length * L, 1e-12 * L)
        << "line " << c.line.a << " x + " << c.line.b << " y < " << c.line.c;
  }
}

// Spec §3: precision must not fall with the distance from the terrain origin. A 2.5 mm
// sub-cell 10 km out is cut like the same cell at the origin (to the rounding of its
// corner coordinates there, ~1e-12 m).
TEST(MarchingSquares, FarFromOriginKeepsPrecision) {
  const double L = 0.0025;
  const Line lines[] = {{1, 1, 0.5}, {-0.5, 1, 0.25}, {2, 1, 0.4}, {1, 1, 1.5}};
  for (const Line& line : lines) {
    const CellCut near = cutByLine(line, 0.0, 0.0, L);
    for (double far : {1.0e3, 1.0e4, -2.0e4}) {
      const CellCut cut = cutByLine(line, far, 0.5 * far, L);
      EXPECT_NEAR(cut.area, near.area, 1e-7 * L * L) << "cell at " << far;
      EXPECT_NEAR(cut.length, near.length, 1e-6 * L) << "cell at " << far;
    }
  }
}

// The cut part of a half-plane through the cell: area against the exact integral for many
// line angles and offsets (a clipped-polygon formula, independent of the kernel's case split).
TEST(MarchingSquares, RotatingLineMatchesClippedArea) {
  const double L = 1.0;
  int checked = 0;
  for (int ia = 0; ia < 36; ++ia) {
    const double ang = 0.1 + ia * (2.0 * 3.14159265358979 / 36.0);
    const double a = std::cos(ang), b = std::sin(ang);
    for (int ic = 1; ic < 10; ++ic) {
      // Offsets spanning the cell's range of a x + b y.
      const double lo = std::min({0.0, a, b, a + b}), hi = std::max({0.0, a, b, a + b});
      const double c = lo + (hi - lo) * ic / 10.0;
      // Exact area of {a x + b y < c} in the unit square by Sutherland-Hodgman clipping.
      Vec2 poly[8] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      int m = 4;
      Vec2 outp[8];
      int mo = 0;
      for (int k = 0; k < m; ++k) {
        const Vec2 p = poly[k], q = poly[(k + 1) % m];
        const double fp = a * p.x + b * p.y - c, fq = a * q.x + b * q.y - c;
        if (fp < 0) outp[mo++] = p;
        if ((fp < 0) != (fq < 0)) {
          const double s = fp / (fp - fq);
          outp[mo++] = {p.x + s * (q.x - p.x), p.y + s * (q.y - p.y)};
        }
      }
      double twice = 0.0;
      for (int k = 0; k < mo; ++k) twice += outp[k].x * outp[(k + 1) % mo].y - outp[(k + 1) % mo].x * outp[k].y;
      const double exact = 0.5 * std::abs(twice);
      // Boundary length: the chord of the line inside the square.
      double chord = 0.0;
      {
        Vec2 pts[4];
        int np = 0;
        for (int k = 0; k < mo; ++k) {
          const Vec2 p = outp[k];
          if (std::abs(a * p.x + b * p.y - c) < 1e-12 && np < 4) pts[np++] = p;
        }
        if (np >= 2) chord = std::hypot(pts[0].x - pts[1].x, pts[0].y - pts[1].y);
      }
      const CellCut cut = cutByLine({a, b, c}, 0.0, 0.0, L);
      EXPECT_NEAR(cut.area, exact, 1e-12) << "angle " << ang << " offset " << c;
      EXPECT_NEAR(cut.length, chord, 1e-12) << "angle " << ang << " offset " << c;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 36 * 9);
}

}  // namespace
}  // namespace scm::kernels
