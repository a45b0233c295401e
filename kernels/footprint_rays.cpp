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
  tbb::parallel_for(tbb::blocked_range<int>(0, w.ny), [&](const tbb::blocked_range<int>& rows) {
    alignas(64) float ox[RayCaster::kPacket], oy[RayCaster::kPacket], t[RayCaster::kPacket];
    std::int32_t prim[RayCaster::kPacket];
    for (int lj = rows.begin(); lj != rows.end(); ++lj) {
      // Ray origins relative to the body position, in double, then float (spec §3).
      const float yrel = float(w.y(lj) - frame.position.y());
      for (int li0 = 0; li0 < w.nx; li0 += RayCaster::kPacket) {
        const int count = std::min(RayCaster::kPacket, w.nx - li0);
        for (int k = 0; k < count; ++k) {
          ox[k] = float(w.x(li0 + k) - frame.position.x());
          oy[k] = yrel;
        }
        rc.castUp(count, ox, oy, oz, tfar, t, prim);
        for (int k = 0; k < count; ++k) {
          const std::size_t n = w.index(li0 + k, lj);
          f.prim[n] = prim[k];
          if (prim[k] >= 0) {
            f.zb[n] = zorigin + double(t[k]);
            f.normal[n] = rc.soilNormal(prim[k]);
          } else {
            f.zb[n] = std::numeric_limits<double>::infinity();
            f.normal[n] = Eigen::Vector3d(0, 0, -1);
          }
          f.inside[n] = f.zb[n] < f.h[n];
        }
      }
    }
  });
}

}  // namespace scm::kernels
