#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

#include "kernels/footprint.hpp"

namespace scm::kernels {

void castNodeRays(const RayCaster& rc, const RayFrame& frame, FootprintField& f) {
  const Window& w = f.win;
  const float oz = frame.originZ(), tfar = frame.tfar();
  const double zorigin = frame.position.z() + double(oz);
  // Full packets over the window in row-major order (a packet spans at most two rows, so
  // its rays stay close): a row of 20 nodes is not a packet of 16 and one of 4.
  const int n = int(w.size()), packets = (n + RayCaster::kPacket - 1) / RayCaster::kPacket;
  tbb::parallel_for(tbb::blocked_range<int>(0, packets, 8), [&](const tbb::blocked_range<int>& range) {
    alignas(64) float ox[RayCaster::kPacket], oy[RayCaster::kPacket], t[RayCaster::kPacket];
    std::int32_t prim[RayCaster::kPacket];
    for (int p = range.begin(); p != range.end(); ++p) {
      const int first = p * RayCaster::kPacket, count = std::min(RayCaster::kPacket, n - first);
      for (int k = 0; k < count; ++k) {
        // Ray origins relative to the body position, in double, then float (spec §3).
        const int li = (first + k) % w.nx, lj = (first + k) / w.nx;
        ox[k] = float(w.x(li) - frame.position.x());
        oy[k] = float(w.y(lj) - frame.position.y());
      }
      rc.castUp(count, ox, oy, oz, tfar, t, prim);
      for (int k = 0; k < count; ++k) {
        const std::size_t node = std::size_t(first + k);
        f.prim[node] = prim[k];
        if (prim[k] >= 0) {
          f.zb[node] = zorigin + double(t[k]);
          f.normal[node] = rc.soilNormal(prim[k]);
        } else {
          f.zb[node] = std::numeric_limits<double>::infinity();
          f.normal[node] = Eigen::Vector3d(0, 0, -1);
        }
        f.inside[node] = f.zb[node] < f.h[node];
      }
    }
  });
}

}  // namespace scm::kernels
