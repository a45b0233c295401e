#include "engine/height_field.hpp"

#include "engine/errors.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tree/ValueAccessor.h>

#include <atomic>
#include <type_traits>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

namespace scm {
namespace {

// The 2-D node grid in a 3-D OpenVDB tree (docs/model.md, "VDB layout"). The tree is
// root -> internal 2^3 -> internal 2^2 -> leaf 2^2 per axis. At every level the node's
// 3 L child-index bits (L its log2 dimension) are kIBits bits of i and the rest bits of j,
// child index = (j bits << kIBits) | i bits, so every table is a dense 2-D array: a leaf
// holds an 8 x 8 patch of nodes (i contiguous in its buffer), the internal nodes
// 8 x 8 leaves and 32 (i) x 16 (j) of those, a 2048 x 1024-node block; above that the
// root's map. Leaf first. Measured against other layouts in bench/bench_terrain.cpp.
constexpr int kLevels = 3;
constexpr int kLog2[kLevels] = {2, 2, 3};
constexpr int kIBits[kLevels] = {3, 3, 5};

template <class T>
using PlaneTree = typename openvdb::tree::Tree4<T, kLog2[2], kLog2[1], kLog2[0]>::Type;
template <class T>
using PlaneGrid = openvdb::Grid<PlaneTree<T>>;

constexpr int kLeafIBits = kIBits[0], kLeafJBits = 3 * kLog2[0] - kIBits[0];
constexpr std::int64_t kLeafI = std::int64_t(1) << kLeafIBits, kLeafJ = std::int64_t(1) << kLeafJBits;
static_assert(PlaneTree<std::int32_t>::LeafNodeType::SIZE == std::size_t(kLeafI * kLeafJ));

openvdb::Coord voxel(std::int64_t i, std::int64_t j) {
  std::uint32_t x = 0, y = 0, z = 0;
  int s = 0, si = 0, sj = 0;
  for (int k = 0; k < kLevels; ++k) {  // constant trip count: unrolled
    const int L = kLog2[k], a = kIBits[k], b = 3 * L - a;
    const std::uint32_t mask = (1u << L) - 1u;
    const std::uint32_t local = (std::uint32_t((j >> sj) & ((std::int64_t(1) << b) - 1)) << a) |
                                std::uint32_t((i >> si) & ((std::int64_t(1) << a) - 1));
    // InternalNode/LeafNode::coordToOffset read the index as (x << 2L) | (y << L) | z.
    z |= (local & mask) << s;
    y |= ((local >> L) & mask) << s;
    x |= (local >> (2 * L)) << s;
    s += L;
    si += a;
    sj += b;
  }
  x |= std::uint32_t(i >> si) << s;  // arithmetic shifts: negative indices work too
  y |= std::uint32_t(j >> sj) << s;
  return openvdb::Coord(openvdb::Int32(x), openvdb::Int32(y), openvdb::Int32(z));
}

// The inverse of voxel().
void node(const openvdb::Coord& c, std::int64_t& i, std::int64_t& j) {
  const std::uint32_t x = std::uint32_t(c.x()), y = std::uint32_t(c.y()), z = std::uint32_t(c.z());
  i = j = 0;
  int s = 0, si = 0, sj = 0;
  for (int k = 0; k < kLevels; ++k) {
    const int L = kLog2[k], a = kIBits[k], b = 3 * L - a;
    const std::uint32_t mask = (1u << L) - 1u;
    const std::uint32_t local = (((x >> s) & mask) << (2 * L)) | (((y >> s) & mask) << L) | ((z >> s) & mask);
    i |= std::int64_t(local & ((1u << a) - 1u)) << si;
    j |= std::int64_t(local >> a) << sj;
    s += L;
    si += a;
    sj += b;
  }
  i |= std::int64_t(c.x() >> s) * (std::int64_t(1) << si);
  j |= std::int64_t(c.y() >> s) * (std::int64_t(1) << sj);
}

void initialiseOnce() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

// A grid and what writing to it keeps between calls: a step writes nodes next to each
// other, so most writes land in the leaf written last (no voxel() and no tree descent for
// those), and the accessor finds the next one from the internal nodes it has cached.
// Leaves are never removed (nothing prunes the tree), so the leaf pointer stays valid.
template <class T>
struct Store {
  using Tree = PlaneTree<T>;
  using Leaf = typename Tree::LeafNodeType;
  typename PlaneGrid<T>::Ptr grid;  // declared first: the accessor detaches before the tree goes
  openvdb::tree::ValueAccessor<Tree> write;
  Leaf* leaf = nullptr;             // the leaf written last, origin node (leafI, leafJ)
  std::int64_t leafI = 0, leafJ = 0;

  Store() : grid((initialiseOnce(), PlaneGrid<T>::create(T(0)))), write(grid->tree()) {}

  // The offset of node (i, j) in its leaf's buffer, that leaf made current (and created).
  openvdb::Index touch(std::int64_t i, std::int64_t j) {
    const std::int64_t oi = i & ~(kLeafI - 1), oj = j & ~(kLeafJ - 1);
    if (!leaf || oi != leafI || oj != leafJ) {
      leaf = write.touchLeaf(voxel(oi, oj));
      leafI = oi;
      leafJ = oj;
    }
    return openvdb::Index(((j - oj) << kLeafIBits) | (i - oi));
  }
  void set(std::int64_t i, std::int64_t j, T v) {
    const openvdb::Index n = touch(i, j);
    leaf->setValueOn(n, v);
  }
  T add(std::int64_t i, std::int64_t j, T delta) {
    const openvdb::Index n = touch(i, j);
    const T v = leaf->getValue(n) + delta;
    leaf->setValueOn(n, v);
    return v;
  }
};

}  // namespace

struct HeightField::Impl : Store<std::int32_t> {};

HeightField::HeightField() : impl_(std::make_unique<Impl>()) {}
HeightField::~HeightField() = default;
HeightField::HeightField(HeightField&&) noexcept = default;
HeightField& HeightField::operator=(HeightField&&) noexcept = default;

std::int32_t HeightField::offset(std::int64_t i, std::int64_t j) const {
  return impl_->grid->tree().getValue(voxel(i, j));
}

void HeightField::setOffset(std::int64_t i, std::int64_t j, std::int32_t units) {
  maxUnits_ = std::max(maxUnits_, units);
  impl_->set(i, j, units);
}

std::int32_t HeightField::addOffset(std::int64_t i, std::int64_t j, std::int64_t delta) {
  // The sum in 64 bits, then stored in 32 as setOffset(offset() + delta) stored it: a run
  // whose soil leaves the +-21 m range is stopped by the step's range check, not by overflow.
  const openvdb::Index n = impl_->touch(i, j);
  const std::int32_t units = std::int32_t(std::int64_t(impl_->leaf->getValue(n)) + delta);
  impl_->leaf->setValueOn(n, units);
  maxUnits_ = std::max(maxUnits_, units);
  return units;
}

static_assert(kLeafI == HeightField::kPatch && kLeafJ == HeightField::kPatch);

void* HeightField::Writer::reach(std::int64_t i, std::int64_t j, std::uint32_t& n) {
  using Leaf = PlaneTree<std::int32_t>::LeafNodeType;
  const std::int64_t oi = i & ~(kLeafI - 1), oj = j & ~(kLeafJ - 1);
  if (!leaf_ || oi != leafI_ || oj != leafJ_) {
    // A descent that only reads the tree's nodes: writers change values, never its shape.
    Leaf* leaf = field_.impl_->grid->tree().probeLeaf(voxel(oi, oj));
    if (!leaf) return nullptr;
    leaf_ = leaf, leafI_ = oi, leafJ_ = oj;
  }
  n = std::uint32_t(((j - oj) << kLeafIBits) | (i - oi));
  return leaf_;
}

namespace {

// LeafNode::setValueOn with the leaf's one mask word set atomically: two writers may store
// different nodes of one leaf at once.
void storeShared(PlaneTree<std::int32_t>::LeafNodeType& leaf, std::uint32_t n, std::int32_t units) {
  using Mask = PlaneTree<std::int32_t>::LeafNodeType::NodeMaskType;
  // The mask's one word, by the mask's address (a standard-layout class whose only member it
  // is): Debian's OpenVDB 10 NodeMask<2>::getWord() casts the word's value, not its address.
  static_assert(PlaneTree<std::int32_t>::LeafNodeType::SIZE == 64 && sizeof(Mask) == sizeof(std::uint64_t) &&
                    std::is_standard_layout_v<Mask>,
                "one 64-bit mask word per leaf");
  leaf.buffer().setValue(openvdb::Index(n), units);
  std::uint64_t& word = *reinterpret_cast<std::uint64_t*>(&leaf.getValueMask());
  std::atomic_ref<std::uint64_t>(word).fetch_or(std::uint64_t(1) << n, std::memory_order_relaxed);
}

}  // namespace

bool HeightField::Writer::set(std::int64_t i, std::int64_t j, std::int32_t units) {
  std::uint32_t n;
  auto* leaf = static_cast<PlaneTree<std::int32_t>::LeafNodeType*>(reach(i, j, n));
  if (!leaf) return false;
  storeShared(*leaf, n, units);
  max_ = std::max(max_, units);
  return true;
}

bool HeightField::Writer::add(std::int64_t i, std::int64_t j, std::int64_t delta) {
  std::uint32_t n;
  auto* leaf = static_cast<PlaneTree<std::int32_t>::LeafNodeType*>(reach(i, j, n));
  if (!leaf) return false;
  const std::int32_t units = std::int32_t(std::int64_t(leaf->getValue(openvdb::Index(n))) + delta);
  storeShared(*leaf, n, units);
  max_ = std::max(max_, units);
  return true;
}

void HeightField::readWindow(std::int64_t i0, std::int64_t j0, int nx, int ny, std::int64_t* units) const {
  using Tree = PlaneTree<std::int32_t>;
  // Not registered with the tree (IsSafe = false): this call's own, and the tree is not
  // written while it reads.
  openvdb::tree::ValueAccessor<const Tree, false> acc(impl_->grid->constTree());
  // One lookup per 8 x 8 leaf the window overlaps, then rows straight from its buffer.
  for (std::int64_t bj = j0 & ~(kLeafJ - 1); bj < j0 + ny; bj += kLeafJ) {
    const std::int64_t ja = std::max(bj, j0), jb = std::min(bj + kLeafJ, j0 + std::int64_t(ny));
    for (std::int64_t bi = i0 & ~(kLeafI - 1); bi < i0 + nx; bi += kLeafI) {
      const std::int64_t ia = std::max(bi, i0), ib = std::min(bi + kLeafI, i0 + std::int64_t(nx));
      const openvdb::Coord c = voxel(bi, bj);
      const Tree::LeafNodeType* leaf = acc.probeConstLeaf(c);
      if (!leaf) {  // no leaf: one tile (or the background) value covers the whole patch
        const std::int64_t v = acc.getValue(c);
        for (std::int64_t j = ja; j < jb; ++j) std::fill(units + (j - j0) * nx + (ia - i0), units + (j - j0) * nx + (ib - i0), v);
        continue;
      }
      const std::int32_t* data = leaf->buffer().data();
      for (std::int64_t j = ja; j < jb; ++j) {
        const std::int32_t* src = data + ((j - bj) << kLeafIBits);
        std::int64_t* dst = units + (j - j0) * nx;
        for (std::int64_t i = ia; i < ib; ++i) dst[i - i0] = src[i - bi];
      }
    }
  }
}

std::int32_t HeightField::toUnits(double metres) {
  const double u = std::round(metres / kUnit);
  if (!(std::abs(u) < double(std::numeric_limits<std::int32_t>::max())))
    throw std::range_error("height offset " + formatValue(metres) + " m is outside the +-21 m fixed-point range");
  return std::int32_t(u);
}

std::uint64_t HeightField::touchedNodes() const { return impl_->grid->activeVoxelCount(); }
std::uint64_t HeightField::memoryBytes() const { return impl_->grid->memUsage(); }

void HeightField::visit(const std::function<void(std::int64_t, std::int64_t, std::int32_t)>& f) const {
  // setOffset only ever writes single voxels, so every stored node is in a leaf.
  for (auto leaf = impl_->grid->constTree().cbeginLeaf(); leaf; ++leaf) {
    std::int64_t bi, bj;
    node(leaf->origin(), bi, bj);
    for (auto v = leaf->cbeginValueOn(); v; ++v) {
      const std::int64_t n = std::int64_t(v.pos());
      f(bi + (n & (kLeafI - 1)), bj + (n >> kLeafIBits), *v);
    }
  }
}

std::int64_t HeightField::sumUnits() const {
  std::int64_t s = 0;
  for (auto it = impl_->grid->cbeginValueOn(); it; ++it) s += std::int64_t(*it) * std::int64_t(it.getVoxelCount());
  return s;
}

// ---------------------------------------------------------------- NodeGrid

template <class T>
struct NodeGrid<T>::Impl : Store<T> {};

template <class T>
NodeGrid<T>::NodeGrid() = default;
template <class T>
NodeGrid<T>::~NodeGrid() = default;
template <class T>
NodeGrid<T>::NodeGrid(NodeGrid&&) noexcept = default;
template <class T>
NodeGrid<T>& NodeGrid<T>::operator=(NodeGrid&&) noexcept = default;

template <class T>
T NodeGrid<T>::get(std::int64_t i, std::int64_t j) const {
  return impl_ ? impl_->grid->tree().getValue(voxel(i, j)) : T(0);
}

template <class T>
void NodeGrid<T>::set(std::int64_t i, std::int64_t j, T value) {
  if (!impl_) impl_ = std::make_unique<Impl>();
  impl_->set(i, j, value);
}

template <class T>
T NodeGrid<T>::add(std::int64_t i, std::int64_t j, T delta) {
  if (!impl_) impl_ = std::make_unique<Impl>();
  return impl_->add(i, j, delta);
}

template <class T>
std::uint64_t NodeGrid<T>::touchedNodes() const {
  return impl_ ? impl_->grid->activeVoxelCount() : 0;
}
template <class T>
std::uint64_t NodeGrid<T>::memoryBytes() const {
  return impl_ ? impl_->grid->memUsage() : 0;
}

template class NodeGrid<std::int32_t>;
template class NodeGrid<std::int64_t>;

}  // namespace scm
