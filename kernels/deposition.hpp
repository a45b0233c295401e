#pragma once
// Where the soil lowered under a body goes (docs/equations.md §6, eqs (8)-(11)): each footprint node's
// removed volume is split into a sinkage part (dz cos^2 beta) and a bulldozing part
// (dz sin^2 beta) and spread over the border nodes (outside the footprint, 8-adjacent to
// it) with inverse-square weights, the bulldozing part further weighted by cos^m alpha
// towards the body's normal. The parts are accumulated as real numbers per border node and
// rounded once: floors, then the remainder to the largest fractional parts (ties to the
// lower border index), so the deposit equals the removal exactly, on any thread count.
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "kernels/window.hpp"

namespace scm::kernels {

// How the sinkage part's sums over (donor, border) pairs are formed. Both give the same
// real deposits up to floating-point rounding; Automatic picks the cheaper by size.
enum class DepositionPath { Automatic, Direct, Fft };

class DepositionFft;  // FFTW plans and buffers (deposition.cpp)

// Owns a DepositionFft. A copy starts empty: plans and buffers are never shared.
class DepositionFftHolder {
 public:
  DepositionFftHolder() = default;
  DepositionFftHolder(const DepositionFftHolder&) {}
  DepositionFftHolder(DepositionFftHolder&& o) noexcept : p_(o.p_) { o.p_ = nullptr; }
  DepositionFftHolder& operator=(const DepositionFftHolder&) { return *this; }
  DepositionFftHolder& operator=(DepositionFftHolder&& o) noexcept;
  ~DepositionFftHolder();
  DepositionFft& get();

 private:
  DepositionFft* p_ = nullptr;
};

// Donors in scan order grouped into runs along x: a run's donors are consecutive in x, so a
// weight table indexed by offset is read contiguously along it. Per-donor arrays the inner
// loops read are indexed by slot: a run's slots start at a multiple of 4 and are padded to
// one, the padding holding zeros.
struct DepositionRun {
  int x = 0, y = 0;     // window node of the run's first donor
  int len = 0;          // donors in the run
  int first = 0;        // slot of its first donor
};

// Weights of (10)-(11) as functions of the integer offset e = donor - border (grid steps),
// d = -e: k = 1/|d|^2 and g = (d/|d|) |d|^(-2/m) / 2, so that cos^m alpha / |d|^2 for a unit
// horizontal normal u is (2 g.u)^m where g.u > 0. 0 at e = 0.
struct DepositionTable {
  int tx = -1, ty = -1;              // |e_x| <= tx, |e_y| <= ty
  int exponent = 0;                  // m the g were made for
  std::vector<double> k, gx, gy;     // row-major, row width 2 tx + 1
  std::size_t index(int ex, int ey) const {
    return std::size_t(ey + ty) * std::size_t(2 * tx + 1) + std::size_t(ex + tx);
  }
};

struct DepositionScratch {
  std::vector<std::uint32_t> border;     // window indices of the border nodes
  std::vector<std::uint32_t> donors;     // window indices of the footprint nodes with removal
  std::vector<int> bx, by;               // border nodes' window coordinates
  std::vector<double> sinkUnits;         // per donor: sinkage part, and the bulldozed part if it has no face [units]
  std::vector<DepositionRun> runs;       // all donors
  std::vector<std::uint32_t> slot;       // per donor
  std::vector<double> sum;               // per slot: S_i = sum over border of 1/|d|^2
  std::vector<double> sinkCoef;          // per slot: sinkUnits / S_i
  // Donors with a bulldozing part: their own runs and slots.
  std::vector<std::uint32_t> bullDonor;  // per bulldozing donor: its donor index
  std::vector<double> bux, buy;          // per bulldozing donor: unit horizontal normal
  std::vector<double> bullPart;          // per bulldozing donor: bulldozed part [units]
  std::vector<DepositionRun> bullRuns;
  std::vector<std::uint32_t> bullSlot;   // per bulldozing donor
  std::vector<double> ux, uy;            // per slot: unit horizontal normal
  std::vector<double> bullSum;           // per slot: B_i = sum over border of cos^m alpha / |d|^2
  std::vector<double> bullCoef;          // per slot: bulldozed part / B_i (0 where B_i = 0)
  std::vector<double> bullWeights;       // per (border node, slot): cos^m alpha / |d|^2, when kept
  std::vector<double> real;              // real deposit per border node before rounding [units]
  std::vector<std::int64_t> floors;      // its integer part
  std::vector<std::uint32_t> order;      // border nodes by fractional part
  std::vector<std::uint8_t> near;        // window nodes 8-adjacent to a lowered node
  DepositionTable table;
  DepositionFftHolder fft;
  bool usedFft = false;                  // the last call's sinkage part went by FFT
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
                              int exponent, DepositionScratch& scratch, std::vector<std::int64_t>& deposit,
                              DepositionPath path = DepositionPath::Automatic);

// Deposit no higher than the room the body leaves: capacity[n] [units] is how far node n
// may rise (the body's underside above it less d tan(repose); kNoLimit where the body is
// not above it). What a node got beyond its capacity goes to the nodes that got deposit and
// have capacity left, in proportion to what they got, until it is placed; what no capacity
// is left for is spread over the receivers in proportion all the same. Integer and exact:
// the sum of deposit[] is unchanged. `original`: scratch. Returns the units moved.
inline constexpr std::int64_t kNoLimit = std::numeric_limits<std::int64_t>::max();
std::int64_t capDeposit(std::vector<std::int64_t>& deposit, const std::vector<std::int64_t>& capacity,
                        std::vector<std::int64_t>& original);

}  // namespace scm::kernels
