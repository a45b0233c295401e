#pragma once
// Where the soil lowered under a body goes (spec §6, eqs (8)-(11)): each footprint node's
// removed volume is split into a sinkage part (dz cos^2 beta) and a bulldozing part
// (dz sin^2 beta) and spread over the border nodes (outside the footprint, 8-adjacent to
// it) with inverse-square weights, the bulldozing part further weighted by cos^m alpha
// towards the body's normal. Volumes are integer height units over equal cells, split by
// cumulative rounding, so the deposit equals the removal exactly, on any thread count.
#include <tbb/enumerable_thread_specific.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "kernels/window.hpp"

namespace scm::kernels {

struct DepositionScratch {
  std::vector<std::uint32_t> border;     // window indices of the border nodes
  std::vector<std::uint32_t> donors;     // window indices of the footprint nodes with removal
  tbb::enumerable_thread_specific<std::vector<std::int64_t>> partial;  // per-thread deposits on border
  tbb::enumerable_thread_specific<std::vector<double>> weights;       // per-thread weight rows
};

// lowered[n]: node n is in the footprint (its soil was lowered); removed[n] >= 0 units.
// room[n]: the body leaves room for soil above node n; border nodes are taken among those
// first, and among all non-footprint neighbours only if none has room.
// normal[n]: body normal into the soil at n. exponent m of cos^m alpha (1, 3 or 5).
// Adds the deposits (units) to deposit[] (window-indexed) and returns their sum, which
// equals the sum of removed[] unless there is no border node (then 0, nothing deposited).
std::int64_t depositDisplaced(const Window& w, const std::vector<std::uint8_t>& lowered,
                              const std::vector<std::uint8_t>& room, const std::vector<std::int64_t>& removed,
                              const std::vector<Eigen::Vector3d>& normal,
                              int exponent, DepositionScratch& scratch, std::vector<std::int64_t>& deposit);

}  // namespace scm::kernels
