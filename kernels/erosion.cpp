#include "kernels/erosion.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

namespace scm::kernels {
namespace {

constexpr int kRows = 8;  // rows per task: tiles of whole rows keep the stencil contiguous

}  // namespace

ErosionReport erode(const Window& w, std::vector<std::int64_t>& units, const std::vector<double>& h0,
                    const std::vector<std::uint8_t>& frozen, double unit, const ErosionOptions& opt,
                    ErosionScratch& s) {
  ErosionReport rep;
  const std::size_t n = w.size();
  s.out.resize(4 * n);
  const int nx = w.nx, ny = w.ny;
  const double limit = opt.dzLimit;
  auto height = [&](std::size_t k) { return h0[k] + double(units[k]) * unit; };

  for (int it = 0; it < opt.maxIterations; ++it) {
    // Pass 1: outflows from the current heights; returns the largest excess (order-free max).
    const double maxExcess = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, ny, kRows), 0.0,
        [&](const tbb::blocked_range<int>& rows, double worst) {
          for (int lj = rows.begin(); lj != rows.end(); ++lj)
            for (int li = 0; li < nx; ++li) {
              const std::size_t k = w.index(li, lj);
              std::int32_t* o = &s.out[4 * k];
              o[0] = o[1] = o[2] = o[3] = 0;
              if (frozen[k]) continue;
              const double hk = height(k);
              double dz[4] = {0, 0, 0, 0};
              const bool has[4] = {li + 1 < nx, li > 0, lj + 1 < ny, lj > 0};
              const std::size_t nb[4] = {k + 1, k - 1, k + std::size_t(nx), k - std::size_t(nx)};
              double maxDz = 0.0;
              for (int q = 0; q < 4; ++q) {
                if (!has[q] || frozen[nb[q]]) continue;
                dz[q] = hk - height(nb[q]);
                maxDz = std::max(maxDz, dz[q]);
              }
              if (!(maxDz > limit)) continue;
              worst = std::max(worst, maxDz - limit);
              const double excess = 0.5 * (maxDz - limit);  // eq (12): half the excess moves
              double sum = 0.0;
              for (int q = 0; q < 4; ++q)
                if (dz[q] > limit) sum += dz[q];
              for (int q = 0; q < 4; ++q)
                if (dz[q] > limit) o[q] = std::int32_t(std::floor(excess * (dz[q] / sum) / unit));  // eq (13)
            }
          return worst;
        },
        [](double a, double b) { return std::max(a, b); });
    rep.maxExcess = maxExcess;
    if (maxExcess <= opt.tolerance) {
      rep.converged = true;
      break;
    }
    // Pass 2: each node loses its outflows and gains its neighbours' flows towards it.
    const std::int64_t moved = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, ny, kRows), std::int64_t(0),
        [&](const tbb::blocked_range<int>& rows, std::int64_t m) {
          for (int lj = rows.begin(); lj != rows.end(); ++lj)
            for (int li = 0; li < nx; ++li) {
              const std::size_t k = w.index(li, lj);
              const std::int32_t* o = &s.out[4 * k];
              std::int64_t delta = -(std::int64_t(o[0]) + o[1] + o[2] + o[3]);
              m -= delta;
              if (li > 0) delta += s.out[4 * (k - 1) + 0];                          // left neighbour's +x
              if (li + 1 < nx) delta += s.out[4 * (k + 1) + 1];                     // right neighbour's -x
              if (lj > 0) delta += s.out[4 * (k - std::size_t(nx)) + 2];            // lower row's +y
              if (lj + 1 < ny) delta += s.out[4 * (k + std::size_t(nx)) + 3];       // upper row's -y
              units[k] += delta;
            }
          return m;
        },
        [](std::int64_t a, std::int64_t b) { return a + b; });
    rep.movedUnits += moved;
    rep.iterations = it + 1;
    if (moved == 0) break;  // excess below one unit everywhere it remains
  }
  return rep;
}

}  // namespace scm::kernels
