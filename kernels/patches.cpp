#include "kernels/patches.hpp"

#include "kernels/parallel.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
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

// Rows per stripe: about this many nodes (a task smaller than that costs more than it saves).
constexpr std::size_t kStripeNodes = 8192;
// Up to this many patches the nodes are sorted by patch stripe by stripe (a count per stripe
// and patch); more (a speckled footprint) in one pass.
constexpr std::size_t kStripedPatches = 256;

}  // namespace

std::size_t labelPatches(FootprintField& f, PatchSet& ps) {
  const Window& w = f.win;
  const std::size_t n = w.size();
  const std::size_t nx = std::size_t(std::max(w.nx, 0));
  ps.parent.resize(n);
  ps.root.resize(n);
  ps.patches.clear();
  if (n == 0) return 0;
  const int rows = int(std::max<std::size_t>(1, kStripeNodes / std::max<std::size_t>(nx, 1)));
  const int stripes = (w.ny + rows - 1) / rows;
  auto eachStripe = [&](auto&& body) {
    if (stripes == 1 || serialOnly()) {
      for (int s = 0; s < stripes; ++s) body(s, s * rows, std::min(w.ny, (s + 1) * rows));
      return;
    }
    tbb::parallel_for(tbb::blocked_range<int>(0, stripes, 1), [&](const tbb::blocked_range<int>& r) {
      for (int s = r.begin(); s != r.end(); ++s) body(s, s * rows, std::min(w.ny, (s + 1) * rows));
    });
  };
  // Unions inside each stripe (they touch only its own nodes), then across the stripes' borders.
  eachStripe([&](int, int lj0, int lj1) {
    for (std::size_t k = std::size_t(lj0) * nx; k < std::size_t(lj1) * nx; ++k)
      ps.parent[k] = f.area[k] > 0.0 ? std::int32_t(k) : -1;
    for (int lj = lj0; lj < lj1; ++lj)
      for (int li = 0; li < w.nx; ++li) {
        const std::size_t k = w.index(li, lj);
        if (ps.parent[k] < 0) continue;
        if (li > 0 && ps.parent[k - 1] >= 0) unite(ps.parent, std::int32_t(k), std::int32_t(k - 1));
        if (lj > lj0 && ps.parent[k - nx] >= 0) unite(ps.parent, std::int32_t(k), std::int32_t(k - nx));
      }
  });
  for (int s = 1; s < stripes; ++s)
    for (int li = 0; li < w.nx; ++li) {
      const std::size_t k = w.index(li, s * rows);
      if (ps.parent[k] >= 0 && ps.parent[k - nx] >= 0) unite(ps.parent, std::int32_t(k), std::int32_t(k - nx));
    }
  // Roots are the smallest index of each component, so labels follow scan order: each
  // stripe's roots counted, numbered from the stripes before it, the rest take their root's.
  ps.stripeRoots.assign(std::size_t(stripes) + 1, 0);
  eachStripe([&](int s, int lj0, int lj1) {
    std::uint32_t roots = 0;
    for (std::size_t k = std::size_t(lj0) * nx; k < std::size_t(lj1) * nx; ++k) {
      std::int32_t a = ps.parent[k];
      if (a < 0) continue;
      while (ps.parent[std::size_t(a)] != a) a = ps.parent[std::size_t(a)];  // read only: stripes run at once
      ps.root[k] = a;
      if (a == std::int32_t(k)) ++roots;
    }
    ps.stripeRoots[std::size_t(s) + 1] = roots;
  });
  for (int s = 0; s < stripes; ++s) ps.stripeRoots[std::size_t(s) + 1] += ps.stripeRoots[std::size_t(s)];
  const std::size_t np = ps.stripeRoots[std::size_t(stripes)];
  eachStripe([&](int s, int lj0, int lj1) {
    std::int32_t next = std::int32_t(ps.stripeRoots[std::size_t(s)]);
    for (std::size_t k = std::size_t(lj0) * nx; k < std::size_t(lj1) * nx; ++k)
      if (ps.parent[k] >= 0 && ps.root[k] == std::int32_t(k)) f.label[k] = next++;
  });
  eachStripe([&](int, int lj0, int lj1) {
    for (std::size_t k = std::size_t(lj0) * nx; k < std::size_t(lj1) * nx; ++k)
      if (ps.parent[k] < 0) f.label[k] = -1;
      else if (ps.root[k] != std::int32_t(k)) f.label[k] = f.label[std::size_t(ps.root[k])];  // roots only read here
  });
  // Counting sort of the footprint nodes by patch (ascending index inside each), and each
  // patch's sums in that order.
  ps.patches.resize(np);
  ps.count.assign(np + 1, 0);
  if (stripes > 1 && np <= kStripedPatches && !serialOnly()) {
    // Per stripe and patch: its nodes counted, then placed after the stripes before it.
    const std::size_t S = std::size_t(stripes);
    ps.stripeCount.assign(S * np, 0);
    eachStripe([&](int s, int lj0, int lj1) {
      std::uint32_t* c = ps.stripeCount.data() + std::size_t(s) * np;
      for (std::size_t k = std::size_t(lj0) * nx; k < std::size_t(lj1) * nx; ++k)
        if (f.label[k] >= 0) ++c[std::size_t(f.label[k])];
    });
    std::uint32_t at = 0;
    for (std::size_t p = 0; p < np; ++p) {
      ps.patches[p].begin = at;
      for (std::size_t s = 0; s < S; ++s) {
        const std::uint32_t c = ps.stripeCount[s * np + p];
        ps.stripeCount[s * np + p] = at;  // where the stripe's nodes of patch p go
        at += c;
      }
      ps.patches[p].end = at;
    }
    ps.order.resize(at);
    eachStripe([&](int s, int lj0, int lj1) {
      std::uint32_t* next = ps.stripeCount.data() + std::size_t(s) * np;
      for (std::size_t k = std::size_t(lj0) * nx; k < std::size_t(lj1) * nx; ++k)
        if (f.label[k] >= 0) ps.order[next[std::size_t(f.label[k])]++] = std::uint32_t(k);
    });
  } else {
    std::size_t nodes = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (f.label[k] >= 0) ++ps.count[std::size_t(f.label[k]) + 1], ++nodes;
    for (std::size_t p = 0; p < np; ++p) {
      ps.count[p + 1] += ps.count[p];
      ps.patches[p].begin = ps.count[p];
      ps.patches[p].end = ps.count[p + 1];
    }
    ps.order.resize(nodes);
    for (std::size_t k = 0; k < n; ++k)
      if (f.label[k] >= 0) ps.order[ps.count[std::size_t(f.label[k])]++] = std::uint32_t(k);
  }
  for (Patch& p : ps.patches) {
    for (std::uint32_t q = p.begin; q < p.end; ++q) {
      const std::size_t k = ps.order[q];
      p.area += f.area[k];
      p.contour += f.contour[k];
    }
    p.bstar = p.contour > 0.0 ? 2.0 * p.area / p.contour : std::sqrt(p.area);  // eq (2)
  }
  return np;
}

}  // namespace scm::kernels
