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

// Splits `units` over weight[offset .. offset + n) by cumulative rounding: the parts sum
// to `units` exactly.
void spread(std::int64_t units, const std::vector<double>& weight, std::size_t offset, std::size_t n, double total,
            std::vector<std::int64_t>& out) {
  if (units == 0 || !(total > 0)) return;
  double cumulative = 0.0;
  std::int64_t given = 0;
  for (std::size_t k = 0; k < n; ++k) {
    cumulative += weight[offset + k];
    const std::int64_t upTo = k + 1 == n ? units : std::llround(double(units) * (cumulative / total));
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
    wt.resize(2 * nb);  // sinkage weights, then bulldozing weights
    double* ws = wt.data();
    double* wb = wt.data() + nb;
    for (std::size_t q = r.begin(); q != r.end(); ++q) {
      const std::size_t i = s.donors[q];
      const int ii = w.li(i), ij = w.lj(i);
      const Eigen::Vector3d& nu = normal[i];
      const double horiz = std::hypot(nu.x(), nu.y());
      const double cos2beta = std::min(1.0, nu.z() * nu.z() / nu.squaredNorm());  // eq (8)
      const std::int64_t sink = std::llround(double(removed[i]) * cos2beta);
      const std::int64_t bull = removed[i] - sink;
      const bool directed = bull != 0 && horiz > 1e-9;
      const double ux = directed ? nu.x() / horiz : 0.0, uy = directed ? nu.y() / horiz : 0.0;
      // (10): w = 1 / |d|^2 (d in grid steps: the spacing cancels); (11): w cos^m alpha
      // where the border node lies ahead of the face (cos alpha > 0).
      double sum = 0.0, bsum = 0.0;
      for (std::size_t k = 0; k < nb; ++k) {
        const double dx = w.li(s.border[k]) - ii, dy = w.lj(s.border[k]) - ij;
        const double r2 = dx * dx + dy * dy;
        ws[k] = 1.0 / r2;
        sum += ws[k];
        if (!directed) continue;
        const double c = (dx * ux + dy * uy) / std::sqrt(r2);
        double cm = 0.0;
        if (c > 0) {
          const double c2 = c * c;
          cm = exponent == 1 ? c : exponent == 3 ? c * c2 : c * c2 * c2;
        }
        wb[k] = cm * ws[k];
        bsum += wb[k];
      }
      spread(sink, wt, 0, nb, sum, acc);
      if (bull == 0) continue;
      // With no border node ahead of the face, the bulldozed part spreads like the rest.
      if (bsum > 0) spread(bull, wt, nb, nb, bsum, acc);
      else spread(bull, wt, 0, nb, sum, acc);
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
