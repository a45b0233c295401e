#include <cmath>
#include <limits>

#include "kernels/footprint.hpp"

namespace scm::kernels {

// The paper's method: the mesh vertices stand in for the body; each grid column keeps
// its lowest vertex. Sequential over vertices so the result is order-independent of threads.
void lowestVertexColumns(const std::vector<Eigen::Vector3d>& worldVertices,
                         const std::vector<Eigen::Vector3d>& worldVertexNormals, FootprintField& f) {
  const Window& w = f.win;
  std::fill(f.zb.begin(), f.zb.end(), std::numeric_limits<double>::infinity());
  std::fill(f.normal.begin(), f.normal.end(), Eigen::Vector3d(0, 0, -1));
  std::fill(f.prim.begin(), f.prim.end(), -1);
  for (std::size_t v = 0; v < worldVertices.size(); ++v) {
    const Eigen::Vector3d& p = worldVertices[v];
    const long li = std::lround((p.x() - w.x0) / w.d);
    const long lj = std::lround((p.y() - w.y0) / w.d);
    if (li < 0 || lj < 0 || li >= w.nx || lj >= w.ny) continue;
    const std::size_t n = w.index(int(li), int(lj));
    if (p.z() < f.zb[n]) {
      f.zb[n] = p.z();
      const Eigen::Vector3d& nv = worldVertexNormals[v];
      f.normal[n] = nv.z() > 0 ? Eigen::Vector3d(-nv) : nv;
    }
  }
  for (std::size_t n = 0; n < w.size(); ++n) f.inside[n] = f.zb[n] < f.h[n];
}

}  // namespace scm::kernels
