#pragma once
// Centrality weights gamma_i of a patch (docs/equations.md §4, eq (3)), with area weights a_i so that
// sum a_i gamma_i = A. The O(m) moment form is the engine's; the O(m^2) pairwise sum is
// kept as the reference the tests compare against.
#include <cstdint>
#include <vector>

#include "kernels/window.hpp"

namespace scm::kernels {

enum class Centrality { Paper, Uniform };

struct Moments {
  double w0 = 0.0;              // sum a_j [m^2]
  double w1x = 0.0, w1y = 0.0;  // sum a_j r_j [m^3]
  double w2 = 0.0;              // sum a_j |r_j|^2 [m^4]
};

// Weighted moments about the patch's first node, by a deterministic TBB reduction.
Moments patchMoments(const Window& w, const std::vector<double>& area, const std::uint32_t* nodes,
                     std::size_t m);

// gamma_i = W0 rbar_i / R, rbar_i = W0|r_i|^2 - 2 r_i.W1 + W2, R = 2(W0 W2 - |W1|^2).
// Writes gamma[node] for the patch's nodes.
void centralityMoments(const Window& w, const std::vector<double>& area, const std::uint32_t* nodes,
                       std::size_t m, std::vector<double>& gamma);

// Reference: rbar_i = sum_j a_j |r_j - r_i|^2, R = sum_i a_i rbar_i, gamma_i = W0 rbar_i / R.
void centralityPairwise(const Window& w, const std::vector<double>& area, const std::uint32_t* nodes,
                        std::size_t m, std::vector<double>& gamma);

}  // namespace scm::kernels
