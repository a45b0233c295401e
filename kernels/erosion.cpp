#include "kernels/erosion.hpp"

#include "kernels/parallel.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace scm::kernels {
namespace {

constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::min() / 4;  // below any difference
constexpr std::int64_t kHeld = std::int64_t(1) << 62;  // the height of a held node: never lower than a neighbour
constexpr std::size_t kParallelTiles = 32;  // a half-pass over fewer tiles runs serially (a task costs more)

std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// Each seed node and its four neighbours, in seed order: use(i, j, key of its tile of side T).
template <class Use>
void forSeedNodes(const ErosionSeeds& seeds, int T, Use&& use) {
  static constexpr int di[5] = {0, 1, -1, 0, 0}, dj[5] = {0, 0, 0, 1, -1};
  for (const ErosionNode& n : seeds.nodes)
    for (int q = 0; q < 5; ++q) {
      const std::int64_t i = n.i + di[q], j = n.j + dj[q];
      use(i, j, ErosionTileKey{floorDiv(i, T), floorDiv(j, T)});
    }
}

std::size_t hashKey(const ErosionTileKey& k) {
  std::uint64_t h = std::uint64_t(k.ti) * 0x9E3779B97F4A7C15ull ^ std::uint64_t(k.tj) * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  return std::size_t(h ^ (h >> 29));
}

ErosionTileKey neighbourKey(const ErosionTileKey& k, int q) {  // q: +x, -x, +y, -y
  static constexpr int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
  return {k.ti + di[q], k.tj + dj[q]};
}

}  // namespace

void ErosionTiles::begin(int tile) {
  if (tile < 2 || tile > 64 || tile % 2 != 0) throw std::invalid_argument("erosion: the tile side must be even, 2..64");
  if (tile != tile_) {
    tile_ = tile;
    side_ = tile + 2;
    area_ = std::size_t(side_) * std::size_t(side_);
    h_.clear(), h0_.clear(), pending_.clear(), marks_.clear();
  }
  count_ = 0;
  outside_.clear();
  unsettled_.clear();
  if (table_.empty()) table_.resize(64);
  if (++stamp_ == 0) {  // the stamps wrapped: empty every bucket once
    for (Bucket& b : table_) b.stamp = 0;
    stamp_ = 1;
  }
}

ErosionTiles::Bucket* ErosionTiles::find(const ErosionTileKey& key) {
  const std::size_t mask = table_.size() - 1;
  for (std::size_t b = hashKey(key) & mask;; b = (b + 1) & mask)
    if (table_[b].stamp != stamp_ || table_[b].key == key) return &table_[b];
}

void ErosionTiles::grow() {
  std::vector<Bucket> old(table_.size() * 2);
  table_.swap(old);
  auto put = [&](const ErosionTileKey& k, int slot) {
    Bucket* b = find(k);
    b->key = k, b->slot = slot, b->stamp = stamp_;
  };
  for (std::size_t t = 0; t < count_; ++t) put(keys_[t], int(t));
  for (const ErosionTileKey& k : outside_) put(k, -1);
}

int ErosionTiles::load(const ErosionTileKey& key, ErosionSource& source) {
  Bucket* b = find(key);
  if (b->stamp == stamp_) return b->slot;
  return claim(b, key, source, true);
}

int ErosionTiles::claim(Bucket* b, const ErosionTileKey& key, ErosionSource& source, bool now) {
  if (2 * (count_ + outside_.size() + 1) > table_.size()) {
    grow();
    b = find(key);
  }
  const std::size_t t = count_;
  if (keys_.size() <= t) {  // a call larger than any before: room for more tiles
    const std::size_t n = std::max<std::size_t>(16, 2 * keys_.size());
    keys_.resize(n), nb_.resize(n), inPass_.resize(n), pass_.resize(n), apronMarks_.resize(n);
  }
  if (h_.size() < (t + 1) * area_) {
    const std::size_t n = std::max<std::size_t>(16, 2 * t + 2);
    h_.resize(n * area_), h0_.resize(n * area_), pending_.resize(n * area_);
    marks_.resize(n * std::size_t(side_)), heldScratch_.resize(area_);
  }
  if (perSoil_ && soil_.size() < h_.size()) soil_.resize(h_.size());
  b->key = key, b->stamp = stamp_;
  const bool inside = now ? source.load(key.ti, key.tj, &h_[t * area_], heldScratch_.data()) : source.inDomain(key.ti, key.tj);
  if (!inside) {
    b->slot = -1;
    outside_.push_back(key);
    return -1;
  }
  b->slot = int(t);
  ++count_;
  keys_[t] = key;
  if (now) fill(t, source, heldScratch_.data());
  else toFill_.push_back(int(t));
  for (int q = 0; q < 4; ++q) {
    const Bucket* n = find(neighbourKey(key, q));
    nb_[t][q] = n->stamp == stamp_ ? n->slot : -1;
    if (nb_[t][q] >= 0) nb_[std::size_t(nb_[t][q])][q ^ 1] = int(t);
  }
  return int(t);
}

void ErosionTiles::fill(std::size_t t, ErosionSource& source, const std::uint8_t* held) {
  const ErosionTileKey& key = keys_[t];
  std::int64_t* h = &h_[t * area_];
  if (perSoil_) source.soils(key.ti, key.tj, &soil_[t * area_]);
  for (std::size_t k = 0; k < area_; ++k)
    if (held[k]) h[k] = kHeld;
  std::copy(h, h + area_, &h0_[t * area_]);
  std::fill(&pending_[t * area_], &pending_[(t + 1) * area_], 0);
  std::fill(&marks_[t * std::size_t(side_)], &marks_[(t + 1) * std::size_t(side_)], 0);
  apronMarks_[t].fill(0);
  inPass_[t] = 0;
  pass_[t] = Pass{0, kNone, 0, 0};
}

void ErosionTiles::fillClaimed(ErosionSource& source) {
  auto one = [&](std::size_t i, std::uint8_t* held) {
    const std::size_t t = std::size_t(toFill_[i]);
    if (!source.load(keys_[t].ti, keys_[t].tj, &h_[t * area_], held))
      throw std::logic_error("erosion: a concurrent source's inDomain() and load() disagree");
    fill(t, source, held);
  };
  if (toFill_.size() < kParallelTiles || serialOnly()) {
    for (std::size_t i = 0; i < toFill_.size(); ++i) one(i, heldScratch_.data());
  } else {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, toFill_.size(), 4), [&](const tbb::blocked_range<std::size_t>& r) {
      std::array<std::uint8_t, 66 * 66> held;  // the largest tile's (64 + 2)^2 flags
      for (std::size_t i = r.begin(); i != r.end(); ++i) one(i, held.data());
    });
  }
  toFill_.clear();
}

// One half-pass of tile t: gather what the neighbour tiles sent to (or marked of) this
// colour's edge nodes, and refresh the apron with their other-colour heights; then every
// marked node of `colour` gathers what was sent to it and, if `send`, is looked at: over the
// tolerance it sends its outflows (eqs (12)-(13)) and marks itself and its neighbours, else
// it is unmarked. TT: the tile side if known at compile time (0: tile_).
template <int TT>
void ErosionTiles::sweepT(std::size_t t, int colour, bool send, const Limits& lim) {
  const int T = TT ? TT : tile_;
  const std::ptrdiff_t S = T + 2;
  std::int64_t* const H = &h_[t * area_];
  std::int64_t* const P = &pending_[t * area_];
  // M[y], bit x - 1: node (x, y) marked; M[0], bit y - 1: row y may hold marks.
  std::uint64_t* const M = &marks_[t * std::size_t(S)];
  auto mark = [M](int y, std::uint64_t bits) {
    M[y] |= bits;
    M[0] |= std::uint64_t(1) << (y - 1);
  };
  std::array<std::uint64_t, 8>& apron = apronMarks_[t];
  const std::uint32_t pass = inPass_[t];
  const std::uint64_t row = T == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << T) - 1;
  // This colour's nodes in rows with y even / odd ((x + y) & 1 == colour; bit x - 1).
  const std::uint64_t odd = 0x5555555555555555ull & row, even = 0xAAAAAAAAAAAAAAAAull & row;
  const std::uint64_t pat[2] = {colour ? odd : even, colour ? even : odd};
  // Side q (+x, -x, +y, -y): its s-th edge node (s = 1..T) is first[q] + s * along[q], the
  // apron node beyond it that + out[q]; the neighbour tile holds node e at e + shift[q]. This
  // colour's edge nodes are every other one from s = s0[q].
  const std::ptrdiff_t out[4] = {1, -1, S, -S};
  const std::ptrdiff_t shift[4] = {-T, T, -T * S, T * S};
  const std::ptrdiff_t first[4] = {T, 1, T * S, S}, along[4] = {S, S, 1, 1};
  const int s0[4] = {colour ? 1 : 2, colour ? 2 : 1, colour ? 1 : 2, colour ? 2 : 1};
  auto markEdge = [&](int q, int s) {  // mark the s-th edge node of side q
    if (q < 2) mark(s, std::uint64_t(1) << (q == 0 ? T - 1 : 0));
    else mark(q == 2 ? T : 1, std::uint64_t(1) << (s - 1));
  };
  bool closed[4];
  for (int q = 0; q < 4; ++q) {
    const int n = nb_[t][q];
    closed[q] = n < 0 || inPass_[std::size_t(n)] != pass;  // not taking part: nothing may be sent there
    if (n < 0) continue;
    std::uint64_t& in = apronMarks_[std::size_t(n)][2 * std::size_t(q ^ 1) + std::size_t(colour)];
    if (!in) continue;
    std::int64_t* Pn = &pending_[std::size_t(n) * area_] + shift[q];
    for (std::uint64_t m = in; m; m &= m - 1) {
      const int s = std::countr_zero(m) + 1;
      const std::ptrdiff_t e = first[q] + s * along[q];
      P[e] += Pn[e];  // what the neighbour sent towards e
      Pn[e] = 0;
      markEdge(q, s);
    }
    in = 0;
  }
  // This colour's marked nodes, by column (bit x - 1 set: some row has one there).
  std::uint64_t any = 0;
  for (std::uint64_t r = M[0]; r; r &= r - 1) {
    const int y = std::countr_zero(r) + 1;
    any |= M[y] & pat[y & 1];
  }
  Pass& res = pass_[t];
  if (colour == 0 && send) res = Pass{0, kNone, 0, 0};
  std::int64_t moved = 0, worst = kNone;
  std::size_t visits = 0;
  std::uint8_t flags = 0;
  if (any) {
    // The other colour's apron heights from the neighbours (they do not change this
    // half-pass), on the sides where a marked edge node will look at them.
    const bool look[4] = {((any >> (T - 1)) & 1) != 0, (any & 1) != 0, (M[T] & pat[T & 1]) != 0, (M[1] & pat[1]) != 0};
    for (int q = 0; q < 4; ++q) {
      const int n = nb_[t][q];
      if (n < 0 || !look[q]) continue;
      const std::int64_t* Hn = &h_[std::size_t(n) * area_] + shift[q];
      for (std::ptrdiff_t a = first[q] + s0[q] * along[q] + out[q], end = first[q] + (T + 1) * along[q] + out[q]; a < end;
           a += 2 * along[q])
        H[a] = Hn[a];
    }
    const std::uint8_t* const soil = perSoil_ ? &soil_[t * area_] : nullptr;
    // Nodes off the tile's edge: their four neighbours are in this tile (a shorter path).
    const std::uint64_t inner = row & ~std::uint64_t(1) & ~(std::uint64_t(1) << (T - 1));
    // Marks made meanwhile are of the other colour, or of nodes already visited (for the next
    // pass): the rows as they are now are all there is to visit.
    for (std::uint64_t r = M[0]; r; r &= r - 1) {
      const int y = std::countr_zero(r) + 1;
      std::uint64_t m = M[y] & pat[y & 1];
      if (!m) continue;
      if (!(M[y] &= ~m)) M[0] &= ~(std::uint64_t(1) << (y - 1));
      std::int64_t* const Hy = H + y * S;
      std::int64_t* const Py = P + y * S;
      const std::uint64_t rowInner = y == 1 || y == T ? 0 : inner;
      do {
        const int b = std::countr_zero(m);
        m &= m - 1;
        const std::uint64_t bit = std::uint64_t(1) << b;
        std::int64_t* const hk = Hy + b + 1;
        std::int64_t h = *hk;
        if (h == kHeld) continue;  // held: sends nothing, and nothing is sent to it
        h += Py[b + 1];
        Py[b + 1] = 0;
        *hk = h;
        ++visits;
        if (!send) {  // only delivering: it stays marked for the next call
          mark(y, bit);
          continue;
        }
        // The node's own soil's limits (a soil map), else the one soil's.
        const Limits& L = soil ? soilLimits_[soil[(hk - H)]] : lim;
        const std::int64_t over = L.over, overTol = L.overTol;
        const std::int64_t dz[4] = {h - hk[1], h - hk[-1], h - hk[S], h - hk[-S]};
        const std::int64_t maxDz = std::max(std::max(dz[0], dz[1]), std::max(dz[2], dz[3]));
        if (maxDz <= overTol) continue;  // within the tolerance: settled
        worst = std::max(worst, maxDz - over + lim.over);  // its excess, as over the first soil's limit
        // The neighbours below the limit and their differences (held ones are far above).
        std::int64_t below[4], sum = 0;
        for (int q = 0; q < 4; ++q) sum += below[q] = dz[q] > over ? dz[q] : 0;
        const bool inside = (rowInner & bit) != 0;
        const int x = b + 1;
        if (!inside) {
          const bool atEdge[4] = {x == T, x == 1, y == T, y == 1};
          std::uint8_t wait = 0;
          for (int q = 0; q < 4; ++q)
            if (below[q] && atEdge[q] && closed[q]) wait |= std::uint8_t(2 << q);
          if (wait) {  // a pass for the neighbour tile to take part
            mark(y, bit);
            flags |= std::uint8_t(wait | 32);
            continue;
          }
        }
        const double excess = 0.5 * (double(maxDz) - L.limit);  // eq (12): half the excess moves
        std::int64_t o[4], sent = 0;
        if (sum == maxDz) {  // one neighbour below the limit (the common case): it takes it all, no division
          sent = std::int64_t(excess);
          for (int q = 0; q < 4; ++q) o[q] = below[q] ? sent : 0;
        } else {
          const double share = excess / double(sum);
          for (int q = 0; q < 4; ++q) sent += o[q] = std::int64_t(share * double(below[q]));  // eq (13), rounded down
        }
        if (sent == 0) {  // an excess too small to move one unit
          flags |= 64;
          continue;
        }
        Py[b + 2] += o[0];
        Py[b] += o[1];
        Py[b + 1 + S] += o[2];
        Py[b + 1 - S] += o[3];
        *hk = h - sent;
        moved += sent;
        // It may still be over (its excess split over several neighbours), and its neighbours'
        // differences to it grew: look at them all again.
        if (inside) {
          M[y] |= bit | (bit << 1) | (bit >> 1);
          M[y - 1] |= bit;
          M[y + 1] |= bit;
          M[0] |= std::uint64_t(7) << (y - 2);
          continue;
        }
        mark(y, bit);
        const bool atEdge[4] = {x == T, x == 1, y == T, y == 1};
        for (int q = 0; q < 4; ++q) {
          if (hk[out[q]] == kHeld) continue;
          if (atEdge[q]) {
            apron[2 * std::size_t(q) + std::size_t(1 - colour)] |= std::uint64_t(1) << ((q < 2 ? y : x) - 1);
            flags |= std::uint8_t(2 << q);
          } else {
            mark(y + (q == 2) - (q == 3), std::uint64_t(1) << (b + (q == 0) - (q == 1)));
          }
        }
      } while (m);
    }
  }
  if (!send) return;
  res.moved += moved;
  res.worst = std::max(res.worst, worst);
  res.visits += visits;
  res.flags |= flags;
  if (colour == 1) {  // marked nodes left: the tile takes part next pass
    for (std::uint64_t r = M[0]; r; r &= r - 1)
      if (M[std::countr_zero(r) + 1]) {
        res.flags |= 1;
        break;
      }
  }
}

void ErosionTiles::sweep(std::size_t t, int colour, bool send, const Limits& lim) {
  switch (tile_) {
    case 4: return sweepT<4>(t, colour, send, lim);
    case 8: return sweepT<8>(t, colour, send, lim);
    case 16: return sweepT<16>(t, colour, send, lim);
    default: return sweepT<0>(t, colour, send, lim);
  }
}

ErosionReport relax(ErosionTiles& tiles, const ErosionSeeds& seeds, ErosionSource& source, double unit,
                    const ErosionOptions& opt) {
  ErosionReport rep;
  tiles.begin(opt.tile);
  if (opt.maxIterations <= 0) return rep;
  ErosionTiles::Limits lim;
  lim.limit = opt.dzLimit / unit;
  // Differences are integers: d > x for a real x is d > floor(x).
  lim.over = std::int64_t(std::floor(lim.limit));
  lim.overTol = std::int64_t(std::floor((opt.dzLimit + opt.tolerance) / unit));
  tiles.perSoil_ = opt.soils > 0;
  if (tiles.perSoil_) {
    tiles.soilLimits_.resize(opt.soils);
    for (std::size_t k = 0; k < opt.soils; ++k) {
      ErosionTiles::Limits& l = tiles.soilLimits_[k];
      l.limit = opt.soilDzLimit[k] / unit;
      l.over = std::int64_t(std::floor(l.limit));
      l.overTol = std::int64_t(std::floor((opt.soilDzLimit[k] + opt.soilTolerance[k]) / unit));
    }
    lim = tiles.soilLimits_[0];
  }
  const int T = opt.tile;
  const std::size_t S = std::size_t(T + 2);
  std::vector<int>& set = tiles.set_;
  std::vector<int>& next = tiles.next_;
  set.clear();
  std::uint32_t pass = 1;
  auto add = [&](std::vector<int>& to, int s) {
    if (s < 0 || tiles.inPass_[std::size_t(s)] == pass) return;
    tiles.inPass_[std::size_t(s)] = pass;
    to.push_back(s);
  };
  const std::uint64_t row = T == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << T) - 1;
  if (source.concurrent()) {
    // The seeds' tiles claimed in the order the loops below would load them (so the same
    // slots), their heights read in parallel; the loops then find them loaded.
    tiles.toFill_.clear();
    auto claim = [&](const ErosionTileKey& key) {
      ErosionTiles::Bucket* b = tiles.find(key);
      if (b->stamp != tiles.stamp_) tiles.claim(b, key, source, false);
    };
    for (const ErosionTileKey& key : seeds.tiles) claim(key);
    ErosionTileKey last{std::numeric_limits<std::int64_t>::min(), 0};
    forSeedNodes(seeds, T, [&](std::int64_t, std::int64_t, const ErosionTileKey& key) {
      if (!(key == last)) last = key, claim(key);
    });
    tiles.fillClaimed(source);
  }
  for (const ErosionTileKey& key : seeds.tiles) {
    const int s = tiles.load(key, source);
    if (s < 0) continue;
    for (int y = 1; y <= T; ++y) tiles.marks_[std::size_t(s) * S + std::size_t(y)] = row;
    tiles.marks_[std::size_t(s) * S] = row;  // every row
    add(set, s);
  }
  ErosionTileKey lastKey{std::numeric_limits<std::int64_t>::min(), 0};
  int lastSlot = -1;  // seeds come in runs within one tile
  forSeedNodes(seeds, T, [&](std::int64_t i, std::int64_t j, const ErosionTileKey& key) {
    if (!(key == lastKey)) lastKey = key, lastSlot = tiles.load(key, source);
    const int s = lastSlot;
    if (s < 0) return;
    const int x = int(i - key.ti * T), y = int(j - key.tj * T) + 1;
    tiles.marks_[std::size_t(s) * S + std::size_t(y)] |= std::uint64_t(1) << x;
    tiles.marks_[std::size_t(s) * S] |= std::uint64_t(1) << (y - 1);
    add(set, s);
  });
  auto halfPass = [&](int colour, bool send) {
    if (set.size() < kParallelTiles || serialOnly()) {
      for (int s : set) tiles.sweep(std::size_t(s), colour, send, lim);
      return;
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, set.size(), 4), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) tiles.sweep(std::size_t(set[i]), colour, send, lim);
    });
  };
  bool small = false;  // an excess too small to move a unit was left
  for (;;) {
    if (set.empty()) {
      rep.converged = !small;
      break;
    }
    if (rep.iterations == opt.maxIterations) {
      // The cap: deliver what the last half-pass sent; the marked nodes carry over.
      halfPass(0, false);
      for (std::size_t t = 0; t < tiles.count_; ++t) {
        const ErosionTileKey& key = tiles.keys_[t];
        for (int y = 1; y <= T; ++y)
          for (std::uint64_t m = tiles.marks_[t * S + std::size_t(y)]; m; m &= m - 1)
            tiles.unsettled_.push_back({key.ti * T + std::countr_zero(m), key.tj * T + y - 1});
        for (int q = 0; q < 4; ++q)  // marks left for a neighbour tile
          for (int c = 0; c < 2; ++c)
            for (std::uint64_t m = tiles.apronMarks_[t][2 * std::size_t(q) + std::size_t(c)]; m; m &= m - 1) {
              const std::int64_t s = std::countr_zero(m);
              const std::int64_t i = q == 0 ? T : q == 1 ? -1 : s, j = q == 2 ? T : q == 3 ? -1 : s;
              tiles.unsettled_.push_back({key.ti * T + i, key.tj * T + j});
            }
      }
      break;
    }
    halfPass(0, true);
    halfPass(1, true);
    rep.tileSweeps += set.size();
    std::int64_t moved = 0, worst = kNone;
    std::uint8_t flags = 0;
    for (int s : set) {
      const ErosionTiles::Pass& p = tiles.pass_[std::size_t(s)];
      moved += p.moved;
      worst = std::max(worst, p.worst);
      rep.nodeVisits += p.visits;
      flags |= p.flags;
    }
    small = small || (flags & 64);
    rep.maxExcess = worst == kNone ? 0.0 : (double(worst) - lim.limit) * unit;
    if (!(flags & 31)) {  // nothing left marked: settled
      rep.converged = !small;
      break;
    }
    ++rep.iterations;
    rep.movedUnits += moved;
    // Next pass: the tiles with marked nodes and the neighbours they reach.
    ++pass;
    next.clear();
    for (int s : set) {
      const std::uint8_t f = tiles.pass_[std::size_t(s)].flags;
      if (f & 1) add(next, s);
      for (int q = 0; q < 4; ++q) {
        if (!(f & (2 << q))) continue;
        int n = tiles.nb_[std::size_t(s)][q];
        if (n < 0) n = tiles.load(neighbourKey(tiles.keys_[std::size_t(s)], q), source);
        add(next, n);
      }
    }
    set.swap(next);
  }
  rep.tiles = tiles.count_;
  return rep;
}

namespace {

// A dense region as a tile source: tiles over the window, nodes beyond it held (closed edges).
class DenseSource final : public ErosionSource {
 public:
  DenseSource(const Window& w, const std::vector<std::int64_t>& units, const std::vector<double>& h0,
              const std::vector<std::uint8_t>& frozen, double unit, int tile)
      : w_(w), units_(units), h0_(h0), frozen_(frozen), unit_(unit), tile_(tile) {}
  bool concurrent() const override { return true; }  // reads only; each call writes its own tile
  bool inDomain(std::int64_t ti, std::int64_t tj) const override {
    const std::int64_t T = tile_;
    return !(ti < 0 || tj < 0 || ti * T >= w_.nx || tj * T >= w_.ny);
  }
  bool load(std::int64_t ti, std::int64_t tj, std::int64_t* h, std::uint8_t* held) override {
    if (!inDomain(ti, tj)) return false;
    const std::int64_t T = tile_;
    const int S = tile_ + 2;
    for (int y = 0; y < S; ++y)
      for (int x = 0; x < S; ++x) {
        const std::int64_t li = ti * T - 1 + x, lj = tj * T - 1 + y;
        const std::size_t a = std::size_t(y) * std::size_t(S) + std::size_t(x);
        if (li < 0 || lj < 0 || li >= w_.nx || lj >= w_.ny) {
          h[a] = 0, held[a] = 1;
          continue;
        }
        const std::size_t k = w_.index(int(li), int(lj));
        h[a] = std::llround(h0_[k] / unit_) + units_[k];
        held[a] = frozen_[k];
      }
    return true;
  }

 private:
  const Window& w_;
  const std::vector<std::int64_t>& units_;
  const std::vector<double>& h0_;
  const std::vector<std::uint8_t>& frozen_;
  double unit_;
  int tile_;
};

}  // namespace

ErosionReport erode(const Window& w, std::vector<std::int64_t>& units, const std::vector<double>& h0,
                    const std::vector<std::uint8_t>& frozen, double unit, const ErosionOptions& opt,
                    ErosionScratch& s) {
  const int T = opt.tile;
  s.seeds.clear();
  for (std::int64_t tj = 0; tj * T < w.ny; ++tj)
    for (std::int64_t ti = 0; ti * T < w.nx; ++ti) s.seeds.tiles.push_back({ti, tj});
  DenseSource source(w, units, h0, frozen, unit, T);
  const ErosionReport rep = relax(s.tiles, s.seeds, source, unit, opt);
  // Tiles hold disjoint nodes: written back in parallel.
  auto back = [&](std::size_t t0, std::size_t t1) {
    for (std::size_t t = t0; t < t1; ++t) {
      const ErosionTileKey& key = s.tiles.key(t);
      for (int y = 0; y < T; ++y)
        for (int x = 0; x < T; ++x) {
          const std::int64_t li = key.ti * T + x, lj = key.tj * T + y;
          if (li < w.nx && lj < w.ny) units[w.index(int(li), int(lj))] += s.tiles.change(t, x, y);
        }
    }
  };
  if (s.tiles.size() < kParallelTiles || serialOnly()) back(0, s.tiles.size());
  else
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, s.tiles.size(), 8),
                      [&](const tbb::blocked_range<std::size_t>& r) { back(r.begin(), r.end()); });
  return rep;
}

namespace {
constexpr int kRows = 8;  // rows per task: tiles of whole rows keep the stencil contiguous
}  // namespace

ErosionReport erodeJacobi(const Window& w, std::vector<std::int64_t>& units, const std::vector<double>& h0,
                          const std::vector<std::uint8_t>& frozen, double unit, const ErosionOptions& opt,
                          ErosionScratch& s) {
  ErosionReport rep;
  const std::size_t n = w.size();
  s.out.resize(4 * n);
  const int nx = w.nx, ny = w.ny;
  const double limit = opt.dzLimit;
  auto height = [&](std::size_t k) { return h0[k] + double(units[k]) * unit; };

  for (int it = 0; it < opt.maxIterations; ++it) {
    // Pass 1: outflows from the current heights; returns the largest excess (order-free max).
    const double maxExcess = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, ny, kRows), 0.0,
        [&](const tbb::blocked_range<int>& rows, double worst) {
          for (int lj = rows.begin(); lj != rows.end(); ++lj)
            for (int li = 0; li < nx; ++li) {
              const std::size_t k = w.index(li, lj);
              std::int32_t* o = &s.out[4 * k];
              o[0] = o[1] = o[2] = o[3] = 0;
              if (frozen[k]) continue;
              const double hk = height(k);
              double dz[4] = {0, 0, 0, 0};
              const bool has[4] = {li + 1 < nx, li > 0, lj + 1 < ny, lj > 0};
              const std::size_t nb[4] = {k + 1, k - 1, k + std::size_t(nx), k - std::size_t(nx)};
              double maxDz = 0.0;
              for (int q = 0; q < 4; ++q) {
                if (!has[q] || frozen[nb[q]]) continue;
                dz[q] = hk - height(nb[q]);
                maxDz = std::max(maxDz, dz[q]);
              }
              if (!(maxDz > limit)) continue;
              worst = std::max(worst, maxDz - limit);
              const double excess = 0.5 * (maxDz - limit);  // eq (12): half the excess moves
              double sum = 0.0;
              for (int q = 0; q < 4; ++q)
                if (dz[q] > limit) sum += dz[q];
              for (int q = 0; q < 4; ++q)
                if (dz[q] > limit) o[q] = std::int32_t(std::floor(excess * (dz[q] / sum) / unit));  // eq (13)
            }
          return worst;
        },
        [](double a, double b) { return std::max(a, b); });
    rep.maxExcess = maxExcess;
    if (maxExcess <= opt.tolerance) {
      rep.converged = true;
      break;
    }
    // Pass 2: each node loses its outflows and gains its neighbours' flows towards it.
    const std::int64_t moved = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, ny, kRows), std::int64_t(0),
        [&](const tbb::blocked_range<int>& rows, std::int64_t m) {
          for (int lj = rows.begin(); lj != rows.end(); ++lj)
            for (int li = 0; li < nx; ++li) {
              const std::size_t k = w.index(li, lj);
              const std::int32_t* o = &s.out[4 * k];
              std::int64_t delta = -(std::int64_t(o[0]) + o[1] + o[2] + o[3]);
              m -= delta;
              if (li > 0) delta += s.out[4 * (k - 1) + 0];                     // left neighbour's +x
              if (li + 1 < nx) delta += s.out[4 * (k + 1) + 1];                // right neighbour's -x
              if (lj > 0) delta += s.out[4 * (k - std::size_t(nx)) + 2];       // lower row's +y
              if (lj + 1 < ny) delta += s.out[4 * (k + std::size_t(nx)) + 3];  // upper row's -y
              units[k] += delta;
            }
          return m;
        },
        [](std::int64_t a, std::int64_t b) { return a + b; });
    rep.movedUnits += moved;
    rep.iterations = it + 1;
    if (moved == 0) break;  // excess below one unit everywhere it remains
  }
  return rep;
}

}  // namespace scm::kernels
