#include "engine/height_field.hpp"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

namespace scm {
namespace {

// A 2D node (i, j) maps onto voxel (j >> 3, i, j & 7): one 8x8x8 leaf then holds a dense
// 8 (i) x 64 (j) patch of nodes, ~4.5 bytes per node instead of ~36 for the plane z = 0
// (measured in shared/TOOLCHAIN.md).
openvdb::Coord voxel(std::int64_t i, std::int64_t j) {
  return openvdb::Coord(openvdb::Int32(j >> 3), openvdb::Int32(i), openvdb::Int32(j & 7));
}

void initialiseOnce() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

}  // namespace

struct HeightField::Impl {
  openvdb::Int32Grid::Ptr grid;
};

HeightField::HeightField() : impl_(std::make_unique<Impl>()) {
  initialiseOnce();
  impl_->grid = openvdb::Int32Grid::create(0);
}
HeightField::~HeightField() = default;
HeightField::HeightField(HeightField&&) noexcept = default;
HeightField& HeightField::operator=(HeightField&&) noexcept = default;

std::int32_t HeightField::offset(std::int64_t i, std::int64_t j) const {
  return impl_->grid->tree().getValue(voxel(i, j));
}

void HeightField::setOffset(std::int64_t i, std::int64_t j, std::int32_t units) {
  maxUnits_ = std::max(maxUnits_, units);
  impl_->grid->tree().setValueOn(voxel(i, j), units);
}

void HeightField::readWindow(std::int64_t i0, std::int64_t j0, int nx, int ny, std::int64_t* units) const {
  auto acc = impl_->grid->getConstAccessor();
  // j is the contiguous direction inside a leaf: walk it innermost.
  for (int li = 0; li < nx; ++li)
    for (int lj = 0; lj < ny; ++lj)
      units[std::size_t(lj) * std::size_t(nx) + std::size_t(li)] = acc.getValue(voxel(i0 + li, j0 + lj));
}

std::int32_t HeightField::toUnits(double metres) {
  const double u = std::round(metres / kUnit);
  if (!(std::abs(u) < double(std::numeric_limits<std::int32_t>::max())))
    throw std::range_error("height offset " + std::to_string(metres) + " m is outside the +-21 m fixed-point range");
  return std::int32_t(u);
}

std::uint64_t HeightField::touchedNodes() const { return impl_->grid->activeVoxelCount(); }
std::uint64_t HeightField::memoryBytes() const { return impl_->grid->memUsage(); }

void HeightField::visit(const std::function<void(std::int64_t, std::int64_t, std::int32_t)>& f) const {
  for (auto it = impl_->grid->cbeginValueOn(); it; ++it) {
    if (!it.isVoxelValue()) continue;  // setOffset only ever writes single voxels
    const openvdb::Coord c = it.getCoord();
    f(std::int64_t(c.y()), (std::int64_t(c.x()) << 3) | std::int64_t(c.z() & 7), *it);
  }
}

std::int64_t HeightField::sumUnits() const {
  std::int64_t s = 0;
  for (auto it = impl_->grid->cbeginValueOn(); it; ++it) s += std::int64_t(*it) * std::int64_t(it.getVoxelCount());
  return s;
}

}  // namespace scm
