#pragma once
// A dense rectangular window of soil-grid nodes: the only nodes a body can reach this step.
// Kernels read and write per-node arrays laid out row-major over this window.
#include <cstddef>
#include <cstdint>

namespace scm::kernels {

struct Window {
  int nx = 0, ny = 0;    // nodes along x and y
  double d = 0.0;        // grid spacing [m]
  double x0 = 0.0;       // world x of local node (0, *) [m]
  double y0 = 0.0;       // world y of local node (*, 0) [m]
  std::int64_t i0 = 0;   // global grid index of local node (0, 0)
  std::int64_t j0 = 0;

  std::size_t size() const { return std::size_t(nx) * std::size_t(ny); }
  std::size_t index(int li, int lj) const { return std::size_t(lj) * std::size_t(nx) + std::size_t(li); }
  int li(std::size_t k) const { return int(k % std::size_t(nx)); }
  int lj(std::size_t k) const { return int(k / std::size_t(nx)); }
  double x(int li) const { return x0 + li * d; }
  double y(int lj) const { return y0 + lj * d; }
};

}  // namespace scm::kernels
