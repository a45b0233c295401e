#pragma once
// Connected footprint patches (4-connectivity, docs/equations.md §3) and their size measures (docs/equations.md §4).
#include <cstdint>
#include <vector>

#include "kernels/footprint.hpp"

namespace scm::kernels {

struct Patch {
  std::uint32_t begin = 0, end = 0;  // range of this patch's nodes in PatchSet::order
  double area = 0.0;                 // A = sum a_i [m^2]
  double contour = 0.0;              // U [m]
  double bstar = 0.0;                // b* = 2A/U, eq (2) [m]
};

struct PatchSet {
  std::vector<Patch> patches;
  std::vector<std::uint32_t> order;   // footprint nodes grouped by patch, ascending index inside
  std::vector<std::int32_t> parent;   // union-find scratch
  std::vector<std::int32_t> root;     // each footprint node's root (its patch's first node)
  std::vector<std::uint32_t> count;   // counting-sort scratch
  std::vector<std::uint32_t> stripeRoots;  // patches whose first node lies in each stripe of rows
  std::vector<std::uint32_t> stripeCount;  // per stripe and patch: nodes, then where they go in `order`
  std::size_t nodeCount() const { return patches.empty() ? 0 : patches.back().end; }
};

// Labels nodes with area > 0 into 4-connected patches, numbered in scan order of their
// first node (deterministic). Fills f.label and ps; returns the number of patches. A large
// window is labelled in stripes of rows, in parallel, joined along their borders: each
// patch's root is its smallest node index whatever the order of the unions, so the labels,
// the order and the sums are the same as in one pass, on any thread count.
std::size_t labelPatches(FootprintField& f, PatchSet& ps);

}  // namespace scm::kernels
