#include "kernels/patches.hpp"

#include <cmath>

namespace scm::kernels {
namespace {

std::int32_t findRoot(std::vector<std::int32_t>& parent, std::int32_t a) {
  while (parent[std::size_t(a)] != a) {
    parent[std::size_t(a)] = parent[std::size_t(parent[std::size_t(a)])];
    a = parent[std::size_t(a)];
  }
  return a;
}

void unite(std::vector<std::int32_t>& parent, std::int32_t a, std::int32_t b) {
  a = findRoot(parent, a);
  b = findRoot(parent, b);
  if (a == b) return;
  if (a < b) parent[std::size_t(b)] = a;
  else parent[std::size_t(a)] = b;
}

}  // namespace

std::size_t labelPatches(FootprintField& f, PatchSet& ps) {
  const Window& w = f.win;
  const std::size_t n = w.size();
  ps.parent.resize(n);
  ps.patches.clear();
  for (std::size_t k = 0; k < n; ++k) ps.parent[k] = f.area[k] > 0.0 ? std::int32_t(k) : -1;
  for (int lj = 0; lj < w.ny; ++lj)
    for (int li = 0; li < w.nx; ++li) {
      const std::size_t k = w.index(li, lj);
      if (ps.parent[k] < 0) continue;
      if (li > 0 && ps.parent[k - 1] >= 0) unite(ps.parent, std::int32_t(k), std::int32_t(k - 1));
      if (lj > 0 && ps.parent[k - std::size_t(w.nx)] >= 0)
        unite(ps.parent, std::int32_t(k), std::int32_t(k - std::size_t(w.nx)));
    }
  // Roots are the smallest index of each component, so labels follow scan order.
  std::size_t nodes = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (ps.parent[k] < 0) {
      f.label[k] = -1;
      continue;
    }
    const std::int32_t root = findRoot(ps.parent, std::int32_t(k));
    if (root == std::int32_t(k)) {
      f.label[k] = std::int32_t(ps.patches.size());
      ps.patches.push_back({});
    } else {
      f.label[k] = f.label[std::size_t(root)];
    }
    ++nodes;
  }
  // Counting sort of the footprint nodes by patch.
  const std::size_t np = ps.patches.size();
  ps.count.assign(np + 1, 0);
  for (std::size_t k = 0; k < n; ++k)
    if (f.label[k] >= 0) ++ps.count[std::size_t(f.label[k]) + 1];
  for (std::size_t p = 0; p < np; ++p) {
    ps.count[p + 1] += ps.count[p];
    ps.patches[p].begin = ps.count[p];
    ps.patches[p].end = ps.count[p + 1];
  }
  ps.order.resize(nodes);
  for (std::size_t k = 0; k < n; ++k)
    if (f.label[k] >= 0) {
      Patch& p = ps.patches[std::size_t(f.label[k])];
      ps.order[ps.count[std::size_t(f.label[k])]++] = std::uint32_t(k);
      p.area += f.area[k];
      p.contour += f.contour[k];
    }
  for (Patch& p : ps.patches)
    p.bstar = p.contour > 0.0 ? 2.0 * p.area / p.contour : std::sqrt(p.area);  // eq (2)
  return np;
}

}  // namespace scm::kernels
