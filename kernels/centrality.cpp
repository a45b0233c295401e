#include "kernels/centrality.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace scm::kernels {
namespace {

constexpr std::size_t kGrain = 1024;

struct Local {
  double x, y;
};

// Position relative to the first node, from integer index differences (no cancellation).
Local rel(const Window& w, std::uint32_t first, std::uint32_t n) {
  return {(w.li(n) - w.li(first)) * w.d, (w.lj(n) - w.lj(first)) * w.d};
}

}  // namespace

Moments patchMoments(const Window& w, const std::vector<double>& area, const std::uint32_t* nodes,
                     std::size_t m) {
  if (m == 0) return {};
  const std::uint32_t first = nodes[0];
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, m, kGrain), Moments{},
      [&](const tbb::blocked_range<std::size_t>& r, Moments acc) {
        for (std::size_t k = r.begin(); k != r.end(); ++k) {
          const Local p = rel(w, first, nodes[k]);
          const double a = area[nodes[k]];
          acc.w0 += a;
          acc.w1x += a * p.x;
          acc.w1y += a * p.y;
          acc.w2 += a * (p.x * p.x + p.y * p.y);
        }
        return acc;
      },
      [](Moments a, const Moments& b) {
        a.w0 += b.w0;
        a.w1x += b.w1x;
        a.w1y += b.w1y;
        a.w2 += b.w2;
        return a;
      });
}

void centralityMoments(const Window& w, const std::vector<double>& area, const std::uint32_t* nodes,
                       std::size_t m, std::vector<double>& gamma) {
  if (m == 0) return;
  const Moments M = patchMoments(w, area, nodes, m);
  const double R = 2.0 * (M.w0 * M.w2 - (M.w1x * M.w1x + M.w1y * M.w1y));  // eq (3), summed
  const std::uint32_t first = nodes[0];
  // A one-node (or degenerate) patch has no spread: every weight is 1.
  const bool flat = !(R > 1e-12 * M.w0 * M.w2);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m, kGrain), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      if (flat) {
        gamma[nodes[k]] = 1.0;
        continue;
      }
      const Local p = rel(w, first, nodes[k]);
      const double rbar = M.w0 * (p.x * p.x + p.y * p.y) - 2.0 * (p.x * M.w1x + p.y * M.w1y) + M.w2;
      gamma[nodes[k]] = M.w0 * rbar / R;  // eq (3)
    }
  });
}

void centralityPairwise(const Window& w, const std::vector<double>& area, const std::uint32_t* nodes,
                        std::size_t m, std::vector<double>& gamma) {
  if (m == 0) return;
  const std::uint32_t first = nodes[0];
  double W0 = 0.0, R = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const Local pi = rel(w, first, nodes[i]);
    double rbar = 0.0;
    for (std::size_t j = 0; j < m; ++j) {
      const Local pj = rel(w, first, nodes[j]);
      const double dx = pj.x - pi.x, dy = pj.y - pi.y;
      rbar += area[nodes[j]] * (dx * dx + dy * dy);
    }
    gamma[nodes[i]] = rbar;  // temporarily rbar_i
    W0 += area[nodes[i]];
    R += area[nodes[i]] * rbar;
  }
  for (std::size_t i = 0; i < m; ++i) gamma[nodes[i]] = R > 0.0 ? W0 * gamma[nodes[i]] / R : 1.0;
}

}  // namespace scm::kernels
