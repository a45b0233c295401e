#include "kernels/deposition.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace scm::kernels {
namespace {

bool isBorder(const Window& w, const std::vector<std::uint8_t>& lowered, int li, int lj) {
  if (lowered[w.index(li, lj)]) return false;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int a = li + di, b = lj + dj;
      if ((di || dj) && a >= 0 && b >= 0 && a < w.nx && b < w.ny && lowered[w.index(a, b)]) return true;
    }
  return false;
}

// Splits `units` over the weights by cumulative rounding: the parts sum to `units` exactly.
void spread(std::int64_t units, const std::vector<double>& weight, double total, std::vector<std::int64_t>& out) {
  if (units == 0 || !(total > 0)) return;
  double cumulative = 0.0;
  std::int64_t given = 0;
  for (std::size_t k = 0; k < weight.size(); ++k) {
    cumulative += weight[k];
    const std::int64_t upTo = k + 1 == weight.size() ? units : std::llround(double(units) * (cumulative / total));
    out[k] += upTo - given;
    given = upTo;
  }
}

}  // namespace

std::int64_t depositDisplaced(const Window& w, const std::vector<std::uint8_t>& lowered,
                              const std::vector<std::uint8_t>& room, const std::vector<std::int64_t>& removed,
                              const std::vector<Eigen::Vector3d>& normal,
                              int exponent, DepositionScratch& s, std::vector<std::int64_t>& deposit) {
  s.border.clear();
  s.donors.clear();
  std::int64_t total = 0;
  for (int lj = 0; lj < w.ny; ++lj)
    for (int li = 0; li < w.nx; ++li) {
      const std::size_t n = w.index(li, lj);
      if (room[n] && isBorder(w, lowered, li, lj)) s.border.push_back(std::uint32_t(n));
      if (lowered[n] && removed[n] > 0) {
        s.donors.push_back(std::uint32_t(n));
        total += removed[n];
      }
    }
  if (s.border.empty())  // the body covers the whole border: deposit under it all the same
    for (int lj = 0; lj < w.ny; ++lj)
      for (int li = 0; li < w.nx; ++li)
        if (isBorder(w, lowered, li, lj)) s.border.push_back(std::uint32_t(w.index(li, lj)));
  const std::size_t nb = s.border.size();
  if (nb == 0 || total == 0) return 0;
  for (auto& p : s.partial) std::fill(p.begin(), p.end(), 0);

  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, s.donors.size(), 16), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<std::int64_t>& acc = s.partial.local();
    std::vector<double>& wt = s.weights.local();
    acc.resize(nb, 0);
    wt.resize(nb);
    for (std::size_t q = r.begin(); q != r.end(); ++q) {
      const std::size_t i = s.donors[q];
      const int ii = w.li(i), ij = w.lj(i);
      const Eigen::Vector3d& nu = normal[i];
      const double horiz = std::hypot(nu.x(), nu.y());
      const double cos2beta = std::min(1.0, nu.z() * nu.z() / nu.squaredNorm());  // eq (8)
      const std::int64_t sink = std::llround(double(removed[i]) * cos2beta);
      const std::int64_t bull = removed[i] - sink;
      // (10): sinkage part, w = 1 / |d|^2 (d in grid steps: the spacing cancels).
      double sum = 0.0;
      for (std::size_t k = 0; k < nb; ++k) {
        const double dx = w.li(s.border[k]) - ii, dy = w.lj(s.border[k]) - ij;
        wt[k] = 1.0 / (dx * dx + dy * dy);
        sum += wt[k];
      }
      spread(sink, wt, sum, acc);
      if (bull == 0) continue;
      // (11): bulldozing part, w = cos^m alpha / |d|^2 where the border node lies ahead of
      // the face (cos alpha > 0); with none ahead, the sinkage weights (still in wt).
      double bsum = 0.0;
      if (horiz > 1e-9) {
        for (std::size_t k = 0; k < nb; ++k) {
          const double dx = w.li(s.border[k]) - ii, dy = w.lj(s.border[k]) - ij;
          const double cosAlpha = (dx * nu.x() + dy * nu.y()) / (std::sqrt(dx * dx + dy * dy) * horiz);
          bsum += cosAlpha > 0 ? std::pow(cosAlpha, exponent) * wt[k] : 0.0;
        }
      }
      if (bsum > 0) {
        for (std::size_t k = 0; k < nb; ++k) {
          const double dx = w.li(s.border[k]) - ii, dy = w.lj(s.border[k]) - ij;
          const double cosAlpha = (dx * nu.x() + dy * nu.y()) / (std::sqrt(dx * dx + dy * dy) * horiz);
          wt[k] = cosAlpha > 0 ? std::pow(cosAlpha, exponent) * wt[k] : 0.0;
        }
        spread(bull, wt, bsum, acc);
      } else {
        spread(bull, wt, sum, acc);
      }
    }
  });
  // Integer sums: the same total whatever the split over threads.
  std::int64_t given = 0;
  for (auto& p : s.partial) {
    for (std::size_t k = 0; k < std::min(p.size(), nb); ++k) {
      deposit[s.border[k]] += p[k];
      given += p[k];
    }
  }
  return given;
}

}  // namespace scm::kernels
