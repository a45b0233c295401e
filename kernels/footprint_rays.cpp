#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>

#include "kernels/footprint.hpp"

namespace scm::kernels {

std::int32_t NodeRayHints::at(std::int64_t i, std::int64_t j) const {
  if (i < win.i0 || j < win.j0 || i >= win.i0 + win.nx || j >= win.j0 + win.ny) return -2;
  return prim[win.index(int(i - win.i0), int(j - win.j0))];
}

namespace {

// The upward ray met with one triangle of a convex mesh in the body frame, walking across
// the edge the ray passes beyond until a triangle holds it. Certified only strictly inside
// a down-facing triangle: on an edge, a silhouette or a vertical face Embree decides, as it
// would have without the hint (its watertight test picks one triangle of an edge).
class ConvexWalk {
 public:
  ConvexWalk(const SurfaceMesh& m, const Eigen::Matrix3d& R, double oz, double tfar)
      : m_(m), Rt_(R.transpose()), d_(R.row(2).transpose()), oz_(oz), tfar_(tfar) {}

  bool hit(double ox, double oy, std::int32_t tri, double& t, std::int32_t& prim) const {
    const Eigen::Vector3d o = Rt_ * Eigen::Vector3d(ox, oy, oz_);
    for (int step = 0; step < kSteps && tri >= 0 && std::size_t(tri) < m_.triangles.size(); ++step) {
      const std::size_t T = std::size_t(tri);
      if (!(m_.outward[T].dot(d_) < -kFacing)) return false;  // not facing the ray
      const auto& v = m_.triangles[T];
      const Eigen::Vector3d& a = m_.vertices[v[0]];
      const Eigen::Vector3d e1 = m_.vertices[v[1]] - a, e2 = m_.vertices[v[2]] - a;
      // Moller-Trumbore: o + t d = a + u e1 + v e2.
      const Eigen::Vector3d p = d_.cross(e2);
      const double det = e1.dot(p);
      if (det == 0.0) return false;
      const double inv = 1.0 / det;
      const Eigen::Vector3d s = o - a, q = s.cross(e1);
      const double u = s.dot(p) * inv, w = d_.dot(q) * inv, u0 = 1.0 - u - w;
      if (u > kMargin && w > kMargin && u0 > kMargin) {
        const double tt = e2.dot(q) * inv;
        if (!(tt > 0.0 && tt < tfar_)) return false;
        t = tt;
        prim = tri;
        return true;
      }
      // Across the edge opposite the most negative weight (edge k runs from vertex k to k + 1).
      const double least = std::min(std::min(u0, u), w);
      if (!(least < 0.0)) return false;  // within the margin of an edge: Embree decides
      const int edge = least == w ? 0 : least == u0 ? 1 : 2;
      tri = m_.neighbour[T][std::size_t(edge)];
    }
    return false;
  }

 private:
  static constexpr int kSteps = 4;           // triangles tried per node
  static constexpr double kMargin = 1e-7;    // barycentric margin to an edge
  static constexpr double kFacing = 1e-6;    // cosine below which a triangle faces the ray
  const SurfaceMesh& m_;
  Eigen::Matrix3d Rt_;  // world to body
  Eigen::Vector3d d_;   // world +z in the body frame
  double oz_, tfar_;
};

}  // namespace

NodeRayReport castNodeRays(const RayCaster& rc, const RayFrame& frame, FootprintField& f, const SurfaceMesh* mesh,
                           const NodeRayHints* hints) {
  const Window& w = f.win;
  const float oz = frame.originZ(), tfar = frame.tfar();
  const double zorigin = frame.position.z() + double(oz);
  const bool walk = mesh && mesh->convex && hints && mesh->outward.size() == mesh->triangles.size();
  std::optional<ConvexWalk> walker;
  if (walk) walker.emplace(*mesh, frame.rotation.R, double(oz), double(tfar));
  auto record = [&](std::size_t node, std::int32_t prim, double zb) {
    f.prim[node] = prim;
    if (prim >= 0) {
      f.zb[node] = zb;
      f.normal[node] = rc.soilNormal(frame.rotation, prim);
    } else {
      f.zb[node] = std::numeric_limits<double>::infinity();
      f.normal[node] = Eigen::Vector3d(0, 0, -1);
    }
    f.inside[node] = f.zb[node] < f.h[node];
  };
  // Blocks of 64 nodes in row-major order; the rays a block leaves to Embree go in full
  // packets of 16 (a packet spans at most a few rows, so its rays stay close). Which rays
  // share a packet depends only on the block, never on how threads split the work.
  constexpr int kBlock = 64;
  constexpr double kSlack = 1e-6;  // [m]
  // A task of fewer than 2048 nodes costs more to hand over than it saves (most nodes take
  // the walk, ~20 ns, and the field is then read on the other core's cold cache): 512 made
  // the 5 mm wheel's footprint 155 us per step on 2 threads against 129 on one
  // (scripts/throughput.py --against, fastest of 5). A wheel's window stays on one thread.
  constexpr int kGrainBlocks = 32;
  const int n = int(w.size()), blocks = (n + kBlock - 1) / kBlock;
  std::atomic<std::size_t> cast{0}, outside{0};  // integer counts: the same whatever the order
  tbb::parallel_for(tbb::blocked_range<int>(0, blocks, kGrainBlocks), [&](const tbb::blocked_range<int>& range) {
    alignas(64) float ox[kBlock], oy[kBlock], t[RayCaster::kPacket];
    std::int32_t prim[RayCaster::kPacket];
    int pending[kBlock];
    std::int32_t got[kBlock];  // the fast path's triangle per node of the block, -1 if left to Embree
    for (int b = range.begin(); b != range.end(); ++b) {
      const int first = b * kBlock, count = std::min(kBlock, n - first);
      int left = 0;
      std::size_t out = 0;
      for (int k = 0; k < count; ++k) {
        const std::size_t node = std::size_t(first + k);
        const int li = int(node % std::size_t(w.nx)), lj = int(node / std::size_t(w.nx));
        // Ray origins relative to the body position, in double, then float (docs/equations.md §3).
        const double x = w.x(li) - frame.position.x(), y = w.y(lj) - frame.position.y();
        // Beyond the body's bounds (and Embree's float copy of the mesh, 1 um): no ray can meet it.
        if (w.x(li) < frame.xlo - kSlack || w.x(li) > frame.xhi + kSlack || w.y(lj) < frame.ylo - kSlack ||
            w.y(lj) > frame.yhi + kSlack) {
          record(node, -1, 0.0);
          got[k] = -1;
          ++out;
          continue;
        }
        if (walk) {
          // Last step's triangle here; a node new to the window starts from its left neighbour's.
          std::int32_t guess = hints->at(w.i0 + li, w.j0 + lj);
          if (guess == -2 && k > 0 && li > 0) guess = got[k - 1];
          double tt;
          std::int32_t p;
          if (guess >= 0 && walker->hit(x, y, guess, tt, p)) {
            record(node, p, zorigin + tt);
            got[k] = p;
            continue;
          }
          got[k] = -1;
        }
        ox[left] = float(x);
        oy[left] = float(y);
        pending[left++] = k;
      }
      cast += std::size_t(left);
      outside += out;
      for (int p0 = 0; p0 < left; p0 += RayCaster::kPacket) {
        const int c = std::min(RayCaster::kPacket, left - p0);
        rc.castUp(frame.rotation, c, ox + p0, oy + p0, oz, tfar, t, prim);
        for (int k = 0; k < c; ++k)
          record(std::size_t(first + pending[p0 + k]), prim[k], prim[k] >= 0 ? zorigin + double(t[k]) : 0.0);
      }
    }
  });
  NodeRayReport rep;
  rep.cast = cast.load();
  rep.outside = outside.load();
  rep.walked = w.size() - rep.cast - rep.outside;
  return rep;
}

}  // namespace scm::kernels
