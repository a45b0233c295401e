#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "kernels/footprint.hpp"
#include "kernels/marching_squares.hpp"

namespace scm::kernels {
namespace {

constexpr int kMaxSamples = 16;

// A node is a boundary candidate when its inside state differs from one of its 8
// neighbours: only those cells can be partly covered (bodies thinner than ~2d excepted, §3).
bool isBoundary(const FootprintField& f, int li, int lj) {
  const Window& w = f.win;
  const std::uint8_t me = f.inside[w.index(li, lj)];
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int a = li + di, b = lj + dj;
      if (a < 0 || b < 0 || a >= w.nx || b >= w.ny) continue;
      if (f.inside[w.index(a, b)] != me) return true;
    }
  return false;
}

// The soil surface between nodes: bilinear in the node heights, so the penetration
// h - zb is continuous across dual-cell edges and two neighbouring cells find the same
// boundary (a per-cell constant height would put a step at every cell edge, and a rolling
// wheel's front and rear would each be counted twice).
double soilHeight(const FootprintField& f, double x, double y) {
  const Window& w = f.win;
  const double u = std::clamp((x - w.x0) / w.d, 0.0, double(w.nx - 1));
  const double v = std::clamp((y - w.y0) / w.d, 0.0, double(w.ny - 1));
  const int i = std::min(int(u), w.nx - 2), j = std::min(int(v), w.ny - 2);
  const double fu = u - i, fv = v - j;
  const double h00 = f.h[w.index(i, j)], h10 = f.h[w.index(i + 1, j)];
  const double h01 = f.h[w.index(i, j + 1)], h11 = f.h[w.index(i + 1, j + 1)];
  return (1 - fv) * ((1 - fu) * h00 + fu * h10) + fv * ((1 - fu) * h01 + fu * h11);
}

struct CellRefiner {
  const RayCaster& rc;
  const RayFrame& frame;
  const FootprintField& f;
  float oz, tfar;
  double zorigin;

  bool insideAt(double x, double y) const {
    std::int32_t prim;
    const float t = rc.castUp1(frame.rotation, float(x - frame.position.x()), float(y - frame.position.y()), oz, tfar, &prim);
    return prim >= 0 && zorigin + double(t) < soilHeight(f, x, y);
  }

  // Boundary crossing on the segment a (inside) -> b (outside) by bisection.
  Vec2 crossing(Vec2 a, Vec2 b, int steps) const {
    for (int s = 0; s < steps; ++s) {
      const Vec2 m{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
      (insideAt(m.x, m.y) ? a : b) = m;
    }
    return {0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
  }
};

}  // namespace

void subcellAreas(const RayCaster& rc, const RayFrame& frame, const SubcellOptions& opt,
                  FootprintField& f) {
  if (opt.samples < 1 || opt.samples > kMaxSamples)
    throw std::invalid_argument("subcell samples must be in [1, 16]");
  const Window& w = f.win;
  const double cell = w.d * w.d;
  std::size_t nCand = 0;
  for (int lj = 0; lj < w.ny; ++lj)
    for (int li = 0; li < w.nx; ++li) {
      const std::size_t n = w.index(li, lj);
      f.area[n] = f.inside[n] ? cell : 0.0;
      f.zcell[n] = f.zb[n];
      f.ncell[n] = f.normal[n];
      f.contour[n] = 0.0;
      if (isBoundary(f, li, lj)) f.scratch[nCand++] = std::uint32_t(n);
    }

  const float oz = frame.originZ(), tfar = frame.tfar();
  const double zorigin = frame.position.z() + double(oz);
  const int s = opt.samples, side = s + 1;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nCand), [&](const tbb::blocked_range<std::size_t>& r) {
    alignas(64) float ox[RayCaster::kPacket], oy[RayCaster::kPacket], t[RayCaster::kPacket];
    std::int32_t prim[RayCaster::kPacket];
    std::array<bool, (kMaxSamples + 1) * (kMaxSamples + 1)> in{};
    std::array<Vec2, (kMaxSamples + 1) * (kMaxSamples + 1)> pos{};
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      const std::size_t n = f.scratch[c];
      const double xc = w.x(w.li(n)), yc = w.y(w.lj(n));
      const CellRefiner ref{rc, frame, f, oz, tfar, zorigin};
      const double step = w.d / s;
      const int total = side * side;
      double zsum = 0.0;
      Eigen::Vector3d nsum = Eigen::Vector3d::Zero();
      int hits = 0;
      // Corner samples of the s x s sub-cells, cast as 16-ray packets.
      for (int k0 = 0; k0 < total; k0 += RayCaster::kPacket) {
        const int count = std::min(RayCaster::kPacket, total - k0);
        for (int k = 0; k < count; ++k) {
          const int a = (k0 + k) % side, b = (k0 + k) / side;
          pos[k0 + k] = {xc - 0.5 * w.d + a * step, yc - 0.5 * w.d + b * step};
          ox[k] = float(pos[k0 + k].x - frame.position.x());
          oy[k] = float(pos[k0 + k].y - frame.position.y());
        }
        rc.castUp(frame.rotation, count, ox, oy, oz, tfar, t, prim);
        for (int k = 0; k < count; ++k) {
          const double z = zorigin + double(t[k]);
          const bool hit = prim[k] >= 0 && z < soilHeight(f, pos[k0 + k].x, pos[k0 + k].y);
          in[k0 + k] = hit;
          if (hit) {
            zsum += z;
            nsum += rc.soilNormal(frame.rotation, prim[k]);
            ++hits;
          }
        }
      }
      double area = 0.0, length = 0.0;
      for (int b = 0; b < s; ++b)
        for (int a = 0; a < s; ++a) {
          const int id[4] = {b * side + a, b * side + a + 1, (b + 1) * side + a + 1, (b + 1) * side + a};
          bool cin[4];
          int count = 0;
          for (int k = 0; k < 4; ++k) count += cin[k] = in[id[k]];
          if (count == 0) continue;
          if (count == 4) {
            area += step * step;
            continue;
          }
          const Vec2 corner[4] = {pos[id[0]], pos[id[1]], pos[id[2]], pos[id[3]]};
          Vec2 cross[4];
          for (int k = 0; k < 4; ++k) {
            const int k1 = (k + 1) % 4;
            if (cin[k] == cin[k1]) continue;
            cross[k] = cin[k] ? ref.crossing(corner[k], corner[k1], opt.bisections)
                              : ref.crossing(corner[k1], corner[k], opt.bisections);
          }
          const bool saddle = count == 2 && cin[0] == cin[2];
          const bool centreIn = saddle ? ref.insideAt(corner[0].x + 0.5 * step, corner[0].y + 0.5 * step) : true;
          const CellCut cut = cutCell(corner, cin, cross, centreIn);
          area += cut.area;
          length += cut.length;
        }
      f.area[n] = area;
      f.contour[n] = length;
      if (hits > 0) {
        f.zcell[n] = zsum / hits;
        f.ncell[n] = nsum.normalized();
      }
    }
  });
}

}  // namespace scm::kernels
