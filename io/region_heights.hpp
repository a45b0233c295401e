#pragma once
// A dense copy of the touched offsets over a terrain region widened by one node, filled in
// one pass over the tree, so neighbour and gradient reads cost no tree lookups (the VDB and
// PNG terrain writers).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/height_field.hpp"
#include "engine/model.hpp"
#include "io/terrain_vdb.hpp"

namespace scm::io {

class RegionHeights {
 public:
  RegionHeights(const Model& m, const HeightField& f, const TerrainRegion& r) : m_(m) {
    i0_ = std::max<std::int64_t>(0, r.i0 - 1);
    j0_ = std::max<std::int64_t>(0, r.j0 - 1);
    nx_ = std::min(m.grid.nx - 1, r.i1 + 1) - i0_ + 1;
    ny_ = std::min(m.grid.ny - 1, r.j1 + 1) - j0_ + 1;
    units_.assign(std::size_t(nx_ * ny_), 0);
    f.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) {
      if (has(i, j)) units_[index(i, j)] = u;
    });
  }
  bool has(std::int64_t i, std::int64_t j) const { return i >= i0_ && j >= j0_ && i < i0_ + nx_ && j < j0_ + ny_; }
  double delta(std::int64_t i, std::int64_t j) const { return HeightField::toMetres(units_[index(i, j)]); }  // [m]
  double h(std::int64_t i, std::int64_t j) const {  // h0 + offset, in double [m]
    return m_.base.height(m_.grid.x(i), m_.grid.y(j)) + delta(i, j);
  }

 private:
  std::size_t index(std::int64_t i, std::int64_t j) const { return std::size_t((j - j0_) * nx_ + (i - i0_)); }
  const Model& m_;
  std::int64_t i0_ = 0, j0_ = 0, nx_ = 0, ny_ = 0;
  std::vector<std::int32_t> units_;
};

}  // namespace scm::io
