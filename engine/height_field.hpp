#pragma once
// Touched-node state (docs/equations.md §1): the offset h - h0 of every node a body has touched, as
// fixed-point integers in an OpenVDB tree, so memory follows the touched area and every
// transfer of soil is exact. Untouched nodes read as offset 0 (h = h0).
#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>

namespace scm {

class HeightField {
 public:
  static constexpr double kUnit = 1e-8;  // one fixed-point step [m] (10 nm): range +-21 m
  static constexpr double kRange = 21.0;  // offsets within +-kRange [m] fit (2^31 units is 21.47 m)

  HeightField();
  ~HeightField();
  HeightField(HeightField&&) noexcept;
  HeightField& operator=(HeightField&&) noexcept;

  // Offsets in fixed-point units at global node (i, j). offset() is safe from several
  // threads at once; setOffset() from one thread, with no reader running.
  std::int32_t offset(std::int64_t i, std::int64_t j) const;
  void setOffset(std::int64_t i, std::int64_t j, std::int32_t units);
  // Adds to the stored offset [units] (as setOffset(offset() + delta), through the leaf
  // written last, without a descent from the root); returns the new offset.
  std::int32_t addOffset(std::int64_t i, std::int64_t j, std::int64_t delta);

  // Reads a row-major window of offsets [units] starting at (i0, j0): units[lj * nx + li].
  // Safe from several threads at once (each call reads through its own accessor).
  void readWindow(std::int64_t i0, std::int64_t j0, int nx, int ny, std::int64_t* units) const;

  static std::int32_t toUnits(double metres);  // rounds; throws past the +-21 m range
  static double toMetres(std::int32_t units) { return units * kUnit; }

  // An upper bound of every offset stored so far [units]: the largest ever set (never below 0).
  std::int32_t maxOffsetBound() const { return maxUnits_; }

  // Nodes are stored in patches of kPatch x kPatch (from i, j multiples of kPatch).
  static constexpr std::int64_t kPatch = 8;

  static std::int64_t patchOf(std::int64_t i) { return i >= 0 ? i / kPatch : -((-i + kPatch - 1) / kPatch); }

  // Stores or adds to offsets from several threads at once: each node written by one writer
  // only and read by no one meanwhile (writers and readWindow() may share a patch: a patch's
  // flags of stored nodes are set atomically), while no setOffset() or addOffset() runs. Only
  // into patches that already hold a stored node: set() and add() return false, storing
  // nothing, for a node of a patch never written (for setOffset() or addOffset() afterwards,
  // which make the patch). noteStored(maxUnits()) afterwards, on one thread, keeps
  // maxOffsetBound() an upper bound.
  class Writer {
   public:
    explicit Writer(HeightField& field) : field_(field) {}
    bool set(std::int64_t i, std::int64_t j, std::int32_t units);
    bool add(std::int64_t i, std::int64_t j, std::int64_t delta);
    std::int32_t maxUnits() const { return max_; }

   private:
    void* reach(std::int64_t i, std::int64_t j, std::uint32_t& n);  // node (i, j)'s leaf, or null
    HeightField& field_;
    void* leaf_ = nullptr;  // the patch written last, from node (leafI_, leafJ_)
    std::int64_t leafI_ = 0, leafJ_ = 0;
    std::int32_t max_ = 0;
  };
  void noteStored(std::int32_t units) { maxUnits_ = std::max(maxUnits_, units); }

  std::uint64_t touchedNodes() const;  // nodes holding a stored value
  std::uint64_t memoryBytes() const;   // the tree's own memory
  std::int64_t sumUnits() const;       // sum of all offsets (volume bookkeeping)

  // Calls f(i, j, units) for every stored node, in the tree's (deterministic) order.
  template <class F>
  void forEachTouched(F&& f) const {
    visit([&](std::int64_t i, std::int64_t j, std::int32_t u) { f(i, j, u); });
  }

  struct Impl;

 private:
  void visit(const std::function<void(std::int64_t, std::int64_t, std::int32_t)>& f) const;
  std::unique_ptr<Impl> impl_;
  std::int32_t maxUnits_ = 0;
};

// Per-node integers (T = std::int32_t or std::int64_t) in HeightField's sparse 2-D layout,
// for other per-node state (the rut ledger): memory follows the nodes written, untouched
// nodes read 0. The tree is made on the first write, so an unused NodeGrid costs nothing
// but a null pointer. get() is safe from several threads; set() and add() from one.
template <class T>
class NodeGrid {
 public:
  NodeGrid();
  ~NodeGrid();
  NodeGrid(NodeGrid&&) noexcept;
  NodeGrid& operator=(NodeGrid&&) noexcept;

  T get(std::int64_t i, std::int64_t j) const;
  void set(std::int64_t i, std::int64_t j, T value);
  T add(std::int64_t i, std::int64_t j, T delta);  // returns the new value

  std::uint64_t touchedNodes() const;  // nodes written
  std::uint64_t memoryBytes() const;   // 0 until the first write

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

extern template class NodeGrid<std::int32_t>;
extern template class NodeGrid<std::int64_t>;

}  // namespace scm
