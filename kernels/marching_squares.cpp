#include "kernels/marching_squares.hpp"

#include <cmath>

namespace scm::kernels {
namespace {

double dist(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

double triangleArea(const Vec2& a, const Vec2& b, const Vec2& c) {
  return 0.5 * std::abs((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
}

}  // namespace

CellCut cutCell(const Vec2 corner[4], const bool in[4], const Vec2 cross[4], bool centreIn) {
  const int count = int(in[0]) + int(in[1]) + int(in[2]) + int(in[3]);
  const double full = std::abs((corner[2].x - corner[0].x) * (corner[2].y - corner[0].y));
  if (count == 0) return {0.0, 0.0};
  if (count == 4) return {full, 0.0};

  const bool saddle = count == 2 && in[0] == in[2];
  if (saddle) {
    // The two corners whose state differs from the centre's are cut off by a segment
    // between the crossings on their two edges.
    CellCut cut;
    double cornerTriangles = 0.0;
    for (int k = 0; k < 4; ++k) {
      if (in[k] == centreIn) continue;
      const Vec2& a = cross[(k + 3) % 4];
      const Vec2& b = cross[k];
      cut.length += dist(a, b);
      cornerTriangles += triangleArea(corner[k], a, b);
    }
    cut.area = centreIn ? full - cornerTriangles : cornerTriangles;
    return cut;
  }

  // One connected inside polygon: corners that are inside and the crossings, in order.
  Vec2 poly[8];
  int m = 0;
  Vec2 cuts[2];
  int nc = 0;
  for (int k = 0; k < 4; ++k) {
    if (in[k]) poly[m++] = corner[k];
    if (in[k] != in[(k + 1) % 4]) {
      poly[m++] = cross[k];
      if (nc < 2) cuts[nc] = cross[k];
      ++nc;
    }
  }
  // Shoelace about the cell's first corner: with world coordinates (10 km out) the products
  // x*y would cancel to ~1e-8 m^2, more than a 2.5 mm sub-cell's area error budget.
  const Vec2 o = corner[0];
  double twice = 0.0;
  for (int k = 0; k < m; ++k) {
    const double px = poly[k].x - o.x, py = poly[k].y - o.y;
    const double qx = poly[(k + 1) % m].x - o.x, qy = poly[(k + 1) % m].y - o.y;
    twice += px * qy - qx * py;
  }
  return {0.5 * std::abs(twice), nc == 2 ? dist(cuts[0], cuts[1]) : 0.0};
}

}  // namespace scm::kernels
