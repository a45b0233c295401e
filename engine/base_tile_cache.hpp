#pragma once
// A tile's base heights in height units, kept while erosion keeps coming back to the tile.
// Erosion reloads the tiles it works on every step; on a DEM or rolling base, evaluating the
// base is most of what loading a tile costs (the first 10 s of the 100 m traverse, 1 thread:
// erosion 106 us per step on its rolling base, 82 us with terrain.base removed from the
// scene), and the base never changes. A
// fixed set-associative table (64 sets of 4, the least recently used of a set replaced):
// its memory is bounded whatever the run's length, and what it holds never changes a result
// (an entry is the pure function of its key that it replaces).
#include <array>
#include <cstdint>
#include <vector>

namespace scm {

class BaseTileCache {
 public:
  // The side x side block of base heights [units] of tile (ti, tj), row by row; on a miss
  // fill(units) computes it into the entry first.
  template <class Fill>
  const std::int64_t* get(std::int64_t ti, std::int64_t tj, int side, Fill&& fill) {
    if (side != side_) {  // another tile size: start over
      side_ = side;
      units_.assign(std::size_t(kSets * kWays) * std::size_t(side) * std::size_t(side), 0);
      entries_.fill(Entry{});
    }
    const std::size_t set = index(ti, tj);
    Entry* ways = &entries_[set * kWays];
    ++clock_;
    Entry* victim = ways;
    for (int k = 0; k < kWays; ++k) {
      Entry& e = ways[k];
      if (e.used != 0 && e.ti == ti && e.tj == tj) {
        e.used = clock_;
        return block(set, k);
      }
      if (e.used < victim->used) victim = &e;
    }
    const int k = int(victim - ways);
    *victim = Entry{ti, tj, clock_};
    std::int64_t* units = block(set, k);
    fill(units);
    return units;
  }

 private:
  static constexpr int kSets = 64, kWays = 4;
  struct Entry {
    std::int64_t ti = 0, tj = 0;
    std::uint64_t used = 0;  // the lookup that last used it (0: empty)
  };
  static std::size_t index(std::int64_t ti, std::int64_t tj) {
    std::uint64_t h = std::uint64_t(ti) * 0x9E3779B97F4A7C15ull ^ std::uint64_t(tj) * 0xC2B2AE3D27D4EB4Full;
    h ^= h >> 29;
    return std::size_t(h & (kSets - 1));
  }
  std::int64_t* block(std::size_t set, int way) {
    return &units_[(set * kWays + std::size_t(way)) * std::size_t(side_) * std::size_t(side_)];
  }
  int side_ = 0;
  std::uint64_t clock_ = 0;
  std::vector<std::int64_t> units_;
  std::array<Entry, std::size_t(kSets * kWays)> entries_{};
};

}  // namespace scm
