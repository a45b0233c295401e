#pragma once
// Erosion to the angle of repose (docs/equations.md §6, eqs (12)-(13), Olsen's thermal erosion): a node
// whose largest downhill difference to a 4-neighbour exceeds dz_limit = d tan(repose) sends
// half the excess to the neighbours below the limit, in proportion to their differences.
//
// An active set of square tiles, each held with a one-node apron. Inside a tile only the
// nodes marked as changed are looked at: a node is marked when soil was sent to it, when it
// sent soil (it, and its four neighbours, whose differences to it grew), or when the caller
// seeds it; looked at and found within the tolerance, it is unmarked. A tile takes part in a
// pass while it holds marked nodes or a neighbour tile sent it soil or marks. A pass is
// red-black in gather form: the nodes of one colour ((i + j) even) gather what their
// neighbours (all of the other colour) sent them in the half-pass before, then send their own
// integer outflows, computed from the current heights; then the other colour. A half-pass
// reads and writes only what the other colour does not, so tiles run in parallel, race-free
// and in any order: the same numbers on any thread count. Every transfer is one integer taken
// from one node and given to another: exact in volume.
#include <array>
#include <cstdint>
#include <vector>

#include "kernels/window.hpp"

namespace scm::kernels {

struct ErosionOptions {
  double dzLimit = 0.0;       // d tan(repose) [m]
  double tolerance = 0.0;     // a node sends soil while its excess exceeds this; converged when none does [m]
  int maxIterations = 100;    // passes per call (per step); what is left carries over
  int tile = 16;              // nodes per tile side (even, 2..64)
  // Soils that vary by node (a soil map): dz_limit and the tolerance per soil index [m]; a
  // node sends soil by its own soil's limit (the soil at the top of a slope slides at its own
  // angle of repose). Empty: dzLimit and tolerance everywhere. The source gives each node's
  // soil (ErosionSource::soils).
  std::size_t soils = 0;
  const double* soilDzLimit = nullptr;    // [soils] [m]
  const double* soilTolerance = nullptr;  // [soils] [m]
};

struct ErosionReport {
  int iterations = 0;           // passes that moved soil (a red-black pass: both colours once)
  bool converged = false;       // nothing over the tolerance left
  double maxExcess = 0.0;       // largest excess over dz_limit left over the tolerance in the last pass (0: none) [m]
  std::int64_t movedUnits = 0;  // total units transferred (each transfer counted once)
  std::size_t tiles = 0;        // tiles loaded
  std::size_t tileSweeps = 0;   // tiles taking part, summed over the passes
  std::size_t nodeVisits = 0;   // nodes looked at, summed over the passes
};

// Tile (ti, tj) holds the nodes (ti * tile + x, tj * tile + y), x, y in [0, tile).
struct ErosionTileKey {
  std::int64_t ti = 0, tj = 0;
  friend bool operator==(const ErosionTileKey& a, const ErosionTileKey& b) { return a.ti == b.ti && a.tj == b.tj; }
};

struct ErosionNode {
  std::int64_t i = 0, j = 0;  // global node indices
};

// Where a call starts: whole tiles (every node looked at), and nodes whose height or hold
// changed (each looked at with its four neighbours).
struct ErosionSeeds {
  std::vector<ErosionTileKey> tiles;
  std::vector<ErosionNode> nodes;
  void clear() { tiles.clear(), nodes.clear(); }
};

// The terrain as the tile pass sees it. load() returns false for a tile outside the domain;
// otherwise it fills, for the (tile + 2)^2 nodes (ti * tile - 1 + x, tj * tile - 1 + y),
// x, y in [0, tile + 2), row by row: h[] the absolute height in units (base plus offset) and
// held[] != 0 for a node that takes no part (held by a body, or in a tile outside the domain).
class ErosionSource {
 public:
  virtual bool load(std::int64_t ti, std::int64_t tj, std::int64_t* h, std::uint8_t* held) = 0;
  // With ErosionOptions::soils > 0: after load() of the same tile, each of its (tile + 2)^2
  // nodes' soil index, laid out as h[].
  virtual void soils(std::int64_t ti, std::int64_t tj, std::uint8_t* soil) {
    (void)ti, (void)tj, (void)soil;
  }
  // A source whose load() and soils() may run for several tiles at once (each call writes
  // only its own arrays) says so, and answers inDomain() as load() would return: relax then
  // claims the seeds' tiles in order and fills them in parallel, with the same slots and
  // numbers as one after another.
  virtual bool concurrent() const { return false; }
  virtual bool inDomain(std::int64_t ti, std::int64_t tj) const {
    (void)ti, (void)tj;
    return true;
  }

 protected:
  ~ErosionSource() = default;
};

// The tiles of one call, reused from call to call (sized by the largest call so far; nothing
// allocated after that).
class ErosionTiles {
 public:
  std::size_t size() const { return count_; }  // tiles loaded in the last call
  int tile() const { return tile_; }
  const ErosionTileKey& key(std::size_t t) const { return keys_[t]; }
  // Height [units] of node (x, y), x, y in [0, tile), of tile t, and its change in the last call.
  std::int64_t height(std::size_t t, int x, int y) const { return h_[node(t, x, y)]; }
  std::int64_t change(std::size_t t, int x, int y) const { return h_[node(t, x, y)] - h0_[node(t, x, y)]; }
  // The nodes still marked after the last call (it stopped at its pass cap): where the next
  // call has to go on.
  const std::vector<ErosionNode>& unsettled() const { return unsettled_; }

 private:
  friend ErosionReport relax(ErosionTiles&, const ErosionSeeds&, ErosionSource&, double, const ErosionOptions&);
  struct Bucket {
    ErosionTileKey key;
    int slot = -1;            // -1: outside the domain
    std::uint32_t stamp = 0;  // the call that filled it (older: empty)
  };
  struct Limits {
    double limit;                // dz_limit [units]
    std::int64_t over, overTol;  // a difference above this is over dz_limit, over dz_limit + tolerance [units]
  };
  struct Pass {  // what one tile did in one pass
    std::int64_t moved;   // units sent
    std::int64_t worst;   // largest difference looked at [units]
    std::size_t visits;   // nodes looked at
    std::uint8_t flags;   // bit 0: marked nodes left; bits 1-4: the tile across +x, -x, +y, -y takes part next
                          // pass; bit 5: a transfer waits for a tile to take part; bit 6: an excess too
                          // small to move a unit
  };
  std::size_t node(std::size_t t, int x, int y) const {
    return t * area_ + std::size_t(y + 1) * std::size_t(side_) + std::size_t(x + 1);
  }
  void begin(int tile);
  int load(const ErosionTileKey& key, ErosionSource& source);  // slot, or -1 outside the domain
  // load() in parts: claim the key's bucket and a slot (its heights read now, or later by
  // fillClaimed), and fill a slot whose heights the source has written (held: its flags).
  int claim(Bucket* b, const ErosionTileKey& key, ErosionSource& source, bool now);
  void fill(std::size_t t, ErosionSource& source, const std::uint8_t* held);
  void fillClaimed(ErosionSource& source);  // the slots claimed for later, in parallel
  Bucket* find(const ErosionTileKey& key);                      // its bucket, or the empty one to fill
  void grow();
  void sweep(std::size_t t, int colour, bool send, const Limits& lim);
  template <int TT>
  void sweepT(std::size_t t, int colour, bool send, const Limits& lim);

  int tile_ = 0, side_ = 0;
  std::size_t area_ = 0, count_ = 0;
  std::vector<ErosionTileKey> keys_;
  std::vector<std::array<int, 4>> nb_;  // neighbour slots: +x, -x, +y, -y (-1: not loaded)
  // Per node, with the apron: heights now and at load [units] (held: kHeld), and the soil sent
  // to the node and not yet gathered [units]; on the apron, sent to the neighbour tile's node.
  std::vector<std::int64_t> h_, h0_, pending_;
  std::vector<std::uint8_t> heldScratch_;  // a loading tile's held flags
  std::vector<int> toFill_;                // slots claimed and not yet filled
  // Soil maps: each node's soil index (with the apron) and each soil's limits.
  bool perSoil_ = false;
  std::vector<std::uint8_t> soil_;
  std::vector<Limits> soilLimits_;
  // Per tile: marked nodes, one word per row (bit x for node x); and marks on the apron, per
  // side and colour (bit s for the s-th node along the side), for the neighbour to collect.
  std::vector<std::uint64_t> marks_;
  std::vector<std::array<std::uint64_t, 8>> apronMarks_;
  std::vector<std::uint32_t> inPass_;  // the pass a tile takes part in
  std::vector<Pass> pass_;
  std::vector<int> set_, next_;          // tiles taking part this pass and the next
  std::vector<Bucket> table_;            // open addressing: tile key -> slot
  std::vector<ErosionTileKey> outside_;  // keys found outside the domain this call (to rehash)
  std::uint32_t stamp_ = 0;
  std::vector<ErosionNode> unsettled_;
};

// Relaxes from the seeds (any order, repeats allowed) until no node exceeds dz_limit by more
// than the tolerance or maxIterations passes have run; transfers go only between nodes of
// loaded tiles. unit: the height unit [m].
ErosionReport relax(ErosionTiles& tiles, const ErosionSeeds& seeds, ErosionSource& source, double unit,
                    const ErosionOptions& opt);

struct ErosionScratch {
  ErosionTiles tiles;
  ErosionSeeds seeds;
  std::vector<std::int32_t> out;  // erodeJacobi: 4 outflows per node
};

// units[n]: height offset h - h0 in units of `unit` [m]; h0[n]: base height [m];
// frozen[n] != 0: node held by a body (neither gives nor receives). Region edges are closed.
// erode: the tiled red-black passes over the whole region (every tile a seed).
ErosionReport erode(const Window& w, std::vector<std::int64_t>& units, const std::vector<double>& h0,
                    const std::vector<std::uint8_t>& frozen, double unit, const ErosionOptions& opt,
                    ErosionScratch& scratch);
// The reference: Jacobi passes (double-buffered) over the whole dense region, every node
// with any excess sending; for comparing passes to converge.
ErosionReport erodeJacobi(const Window& w, std::vector<std::int64_t>& units, const std::vector<double>& h0,
                          const std::vector<std::uint8_t>& frozen, double unit, const ErosionOptions& opt,
                          ErosionScratch& scratch);

}  // namespace scm::kernels
