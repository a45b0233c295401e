#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/step.hpp"
#include "kernels/parallel.hpp"

namespace scm {
namespace {

bool contains(const kernels::Window& w, std::int64_t i, std::int64_t j) {
  return i >= w.i0 && j >= w.j0 && i < w.i0 + w.nx && j < w.j0 + w.ny;
}

// The terrain as erosion's tiles see it: offsets from the height field plus the base, in
// units; held nodes (a body presses them or sits less than dz_limit above them). The domain
// is the tiles on the grid within erosion_margin of a body's window: a tile outside is never
// loaded and its nodes are held, so the active set (and its memory) stays near the bodies.
class TerrainSource final : public kernels::ErosionSource {
 public:
  // block, baseRow, baseCache: this source's read buffers and its tiles' base heights (one
  // source per thread).
  TerrainSource(const Model& m, const World& w, const ErosionState& e, int tile, std::vector<std::int64_t>& block,
                std::vector<double>& baseRow, BaseTileCache& baseCache)
      : m_(m), w_(w), e_(e), tile_(tile), block_(block), baseRow_(baseRow), baseCache_(baseCache) {
    flat_ = m.base.isFlat();
    if (flat_) flatUnits_ = std::llround(m.base.height(0.0, 0.0) / HeightField::kUnit);
    block_.resize(std::size_t(tile + 2) * std::size_t(tile + 2));
  }

  // Heights [m] to units, rounded half away from zero (as llround, without the call).
  static std::int64_t toUnits(double z) {
    const double u = z / HeightField::kUnit;
    return std::int64_t(u + (u >= 0.0 ? 0.5 : -0.5));
  }

  bool inDomain(std::int64_t ti, std::int64_t tj) const {
    const std::int64_t i0 = ti * tile_, j0 = tj * tile_, i1 = i0 + tile_ - 1, j1 = j0 + tile_ - 1;
    if (i1 < 0 || j1 < 0 || i0 >= m_.grid.nx || j0 >= m_.grid.ny) return false;
    for (const kernels::Window& r : e_.reach)
      if (r.size() > 0 && i0 < r.i0 + r.nx && r.i0 <= i1 && j0 < r.j0 + r.ny && r.j0 <= j1) return true;
    return false;
  }

  bool load(std::int64_t ti, std::int64_t tj, std::int64_t* h, std::uint8_t* held) override {
    if (!inDomain(ti, tj)) return false;
    const int S = tile_ + 2;
    const std::int64_t i0 = ti * tile_ - 1, j0 = tj * tile_ - 1;
    w_.terrain.readWindow(i0, j0, S, S, block_.data());
    const bool open[4] = {inDomain(ti + 1, tj), inDomain(ti - 1, tj), inDomain(ti, tj + 1), inDomain(ti, tj - 1)};
    // The nodes that take part: on the grid, in this tile or an open neighbour's.
    const GridSpec& g = m_.grid;
    const int xa = std::max<std::int64_t>(open[1] ? 0 : 1, -i0), xb = int(std::min<std::int64_t>(open[0] ? S : S - 1, g.nx - i0));
    const int ya = std::max<std::int64_t>(open[3] ? 0 : 1, -j0), yb = int(std::min<std::int64_t>(open[2] ? S : S - 1, g.ny - j0));
    std::fill(held, held + std::size_t(S) * std::size_t(S), std::uint8_t(1));
    const std::int64_t* base = nullptr;  // the block's base heights [units] (flat: flatUnits_)
    if (!flat_)
      base = baseCache_.get(ti, tj, S, [&](std::int64_t* units) {
        // Every node of the block on the grid: which of them take part varies from call to call.
        const int x0 = int(std::max<std::int64_t>(0, -i0)), x1 = int(std::min<std::int64_t>(S, g.nx - i0));
        const int y0 = int(std::max<std::int64_t>(0, -j0)), y1 = int(std::min<std::int64_t>(S, g.ny - j0));
        baseRow_.resize(std::size_t(S));
        for (int y = y0; y < y1 && x1 > x0; ++y) {
          m_.base.heightRow(g.x0, g.spacing, i0 + x0, x1 - x0, g.y(j0 + y), baseRow_.data());
          for (int x = x0; x < x1; ++x) units[std::size_t(y) * std::size_t(S) + std::size_t(x)] = toUnits(baseRow_[std::size_t(x - x0)]);
        }
      });
    for (int y = ya; y < yb; ++y) {
      const std::size_t r = std::size_t(y) * std::size_t(S);
      for (int x = xa; x < xb; ++x) {
        held[r + std::size_t(x)] = 0;
        h[r + std::size_t(x)] = (base ? base[r + std::size_t(x)] : flatUnits_) + block_[r + std::size_t(x)];
      }
    }
    // Nodes a body holds.
    for (std::size_t b = 0; b < e_.heldWindow.size(); ++b) {
      const kernels::Window& hw = e_.heldWindow[b];
      const std::int64_t ia = std::max<std::int64_t>(i0, hw.i0), ib = std::min<std::int64_t>(i0 + S, hw.i0 + hw.nx);
      const std::int64_t ja = std::max<std::int64_t>(j0, hw.j0), jb = std::min<std::int64_t>(j0 + S, hw.j0 + hw.ny);
      for (std::int64_t j = ja; j < jb; ++j)
        for (std::int64_t i = ia; i < ib; ++i)
          if (e_.held[b][hw.index(int(i - hw.i0), int(j - hw.j0))])
            held[std::size_t(j - j0) * std::size_t(S) + std::size_t(i - i0)] = 1;
    }
    return true;
  }

  // Each node's soil (a soil map): the map's soil at the block's nodes.
  void soils(std::int64_t ti, std::int64_t tj, std::uint8_t* soil) override {
    const int S = tile_ + 2;
    const GridSpec& g = m_.grid;
    kernels::Window block;
    block.nx = block.ny = S;
    block.d = g.spacing;
    block.i0 = ti * tile_ - 1, block.j0 = tj * tile_ - 1;
    block.x0 = g.x(block.i0), block.y0 = g.y(block.j0);
    m_.soilMap.fill(block, *soilBlock, *soilCrossings);
    std::copy(soilBlock->begin(), soilBlock->end(), soil);
  }
  std::vector<std::uint8_t>* soilBlock = nullptr;  // the block's soils (the group's buffer)
  std::vector<double>* soilCrossings = nullptr;    // the map's fill scratch (the group's)

 private:
  const Model& m_;
  const World& w_;
  const ErosionState& e_;
  int tile_;
  std::vector<std::int64_t>& block_;
  std::vector<double>& baseRow_;
  BaseTileCache& baseCache_;
  bool flat_ = true;
  std::int64_t flatUnits_ = 0;
};

std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// A reach window's tiles [ti0, ti1] x [tj0, tj1] (side T).
ErosionState::TileRect tilesOf(const kernels::Window& r, std::int64_t T) {
  return {floorDiv(r.i0, T), floorDiv(r.j0, T), floorDiv(r.i0 + r.nx - 1, T), floorDiv(r.j0 + r.ny - 1, T)};
}

// Groups the bodies with a reach: two share a group when their reach's tiles, one grown by a
// tile on every side, overlap (so tiles of different groups are never neighbours). Groups
// are numbered by their lowest body. Fills e.reachTiles and e.groupOf; returns the number
// of groups.
std::size_t erosionGroups(ErosionState& e, std::int64_t T) {
  const std::size_t nb = e.reach.size();
  e.groupOf.assign(nb, -1);
  e.reachTiles.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) e.reachTiles[b] = tilesOf(e.reach[b], T);
  std::vector<int>& root = e.groupRoot;
  root.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) root[b] = int(b);
  auto find = [&](int b) {
    while (root[std::size_t(b)] != b) b = root[std::size_t(b)] = root[std::size_t(root[std::size_t(b)])];
    return b;
  };
  for (std::size_t a = 0; a < nb; ++a) {
    if (e.reach[a].size() == 0) continue;
    const ErosionState::TileRect& ra = e.reachTiles[a];
    for (std::size_t b = a + 1; b < nb; ++b) {
      if (e.reach[b].size() == 0) continue;
      const ErosionState::TileRect& rb = e.reachTiles[b];
      if (ra.ti0 - 1 <= rb.ti1 && rb.ti0 <= ra.ti1 + 1 && ra.tj0 - 1 <= rb.tj1 && rb.tj0 <= ra.tj1 + 1) {
        const int x = find(int(a)), y = find(int(b));
        root[std::size_t(std::max(x, y))] = std::min(x, y);
      }
    }
  }
  std::size_t groups = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    if (e.reach[b].size() == 0) continue;
    const int r = find(int(b));
    e.groupOf[b] = r == int(b) ? int(groups++) : e.groupOf[std::size_t(r)];
  }
  return groups;
}

// The group whose domain holds tile (ti, tj); -1 if none.
int groupOfTile(const ErosionState& e, std::int64_t ti, std::int64_t tj) {
  for (std::size_t b = 0; b < e.reachTiles.size(); ++b) {
    const ErosionState::TileRect& r = e.reachTiles[b];
    if (e.groupOf[b] >= 0 && ti >= r.ti0 && ti <= r.ti1 && tj >= r.tj0 && tj <= r.tj1) return e.groupOf[b];
  }
  return -1;
}

// The group whose domain holds one of the tiles a seed node loads (its own and its four
// neighbours'; those in the domain are neighbours or the same, so of one group); -1 if none.
int groupOfNode(const ErosionState& e, std::int64_t T, const kernels::ErosionNode& n) {
  static constexpr int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
  int g = groupOfTile(e, floorDiv(n.i, T), floorDiv(n.j, T));
  for (int q = 0; q < 4 && g < 0; ++q) g = groupOfTile(e, floorDiv(n.i + di[q], T), floorDiv(n.j + dj[q], T));
  return g;
}

// Sizes the per-body state erosion keeps (once; a no-op after the first step).
void sizeErosionState(World& w) {
  ErosionState& e = w.erosion;
  const std::size_t nb = w.scratch.size();
  if (e.held.size() == nb && e.bodySeeds.size() == nb) return;
  e.held.resize(nb);
  e.heldLast.resize(nb);
  e.heldWindow.resize(nb);
  e.heldWindowLast.resize(nb);
  e.reach.resize(nb);
  e.bodySeeds.resize(nb);
  e.bodyRow.resize(nb);
  e.prepared.assign(nb, 0);
}

bool erosionOn(const Model& m) { return m.options.deformation.enabled && m.options.deformation.erosion; }

double dzLimitOf(const Model& m) { return m.grid.spacing * std::tan(m.soil.repose); }

}  // namespace

void beginErosionStep(const Model& m, World& w) {
  if (erosionOn(m)) sizeErosionState(w);
}

// What body b holds this step (it presses a node or sits less than dz_limit above it: soil
// cannot flow into room the body occupies; behind a rolling wheel's lowest point the gap is
// ~0, and refill there would be pressed again at once as a sliver of contact), how far
// erosion may reach around it, and the seeds it gives: the free 8-neighbours of the nodes it
// lowered (where deposition puts soil) and the nodes it let go of. Reads the body's own
// scratch after its planned displacement, writes its own entries: bodies run in parallel.
void holdAndSeed(const Model& m, World& w, std::size_t b) {
  if (!erosionOn(m)) return;
  ErosionState& e = w.erosion;
  const double dzLimit = dzLimitOf(m);
  const BodyScratch& s = w.scratch[b];
  const kernels::Window& win = s.field.win;
  e.held[b].swap(e.heldLast[b]);
  std::swap(e.heldWindow[b], e.heldWindowLast[b]);
  std::vector<std::uint8_t>& held = e.held[b];
  const std::size_t n = std::min(win.size(), s.field.inside.size());
  e.heldWindow[b] = win;
  held.assign(win.size(), 0);
  if (!m.soilMap.uniform() && s.nodeSoil.size() >= n) {
    // Each node's own dz_limit (its top soil's angle of repose).
    std::array<double, 256> limits;
    for (std::size_t k = 0; k < m.soilMap.size(); ++k) limits[k] = m.grid.spacing * std::tan(soilOf(m, k).repose);
    for (std::size_t k = 0; k < n; ++k)
      held[k] = s.field.inside[k] || s.field.zb[k] - s.field.h[k] < limits[s.nodeSoil[k]];
  } else {
    for (std::size_t k = 0; k < n; ++k) held[k] = s.field.inside[k] || s.field.zb[k] - s.field.h[k] < dzLimit;
  }
  // A body that lifts clear of the soil has an empty window; its reach stays where it last
  // touched, so what it left unsettled goes on relaxing there.
  const int margin = int(std::ceil(m.options.deformation.erosionMargin / m.grid.spacing));
  kernels::Window& r = e.reach[b];
  if (win.size() > 0) {
    r = win;
    r.i0 -= margin, r.j0 -= margin, r.nx += 2 * margin, r.ny += 2 * margin;
  }
  std::vector<kernels::ErosionNode>& seeds = e.bodySeeds[b];
  seeds.clear();
  if (s.lowered.size() == win.size()) {
    // A free node with a lowered one among its 8 neighbours: OR the three rows around, then
    // the three columns.
    std::vector<std::uint8_t>& column = e.bodyRow[b];
    column.resize(std::size_t(win.nx) + 2);
    for (int lj = 0; lj < win.ny; ++lj) {
      const std::uint8_t* mid = &s.lowered[win.index(0, lj)];
      const std::uint8_t* lo = lj > 0 ? mid - win.nx : mid;
      const std::uint8_t* hi = lj + 1 < win.ny ? mid + win.nx : mid;
      column[0] = column[std::size_t(win.nx) + 1] = 0;
      for (int li = 0; li < win.nx; ++li) column[std::size_t(li) + 1] = std::uint8_t(lo[li] | mid[li] | hi[li]);
      const std::uint8_t* rowHeld = &held[win.index(0, lj)];
      for (int li = 0; li < win.nx; ++li)
        if (!rowHeld[li] && (column[std::size_t(li)] | column[std::size_t(li) + 1] | column[std::size_t(li) + 2]))
          seeds.push_back({win.i0 + li, win.j0 + lj});
    }
  }
  const kernels::Window& last = e.heldWindowLast[b];
  const std::vector<std::uint8_t>& was = e.heldLast[b];
  for (int lj = 0; lj < last.ny; ++lj)
    for (int li = 0; li < last.nx; ++li) {
      if (!was[last.index(li, lj)]) continue;
      const std::int64_t i = last.i0 + li, j = last.j0 + lj;
      if (contains(win, i, j) && held[win.index(int(i - win.i0), int(j - win.j0))]) continue;
      seeds.push_back({i, j});
    }
  e.prepared[b] = 1;
}

// Spec §6, (12)-(13): slopes relax towards the angle of repose, as an active set of tiles
// that persists from step to step. Each step seeds it with the tiles where the bodies changed
// the soil and where a body let go of nodes it held (holdAndSeed, run with each body's stages
// in step(); here for any body it has not run for); what a step leaves over the tolerance
// (its pass cap) seeds the next. Nodes a body holds take no part.
void erodeSoil(const Model& m, World& w) {
  ErosionState& e = w.erosion;
  e.iterations = 0;
  e.converged = true;
  e.maxExcess = 0.0;
  e.movedVolume = 0.0;
  e.netUnits = 0;
  e.tiles = e.tileSweeps = e.nodeVisits = 0;
  if (!erosionOn(m)) return;
  kernels::ErosionOptions opt;
  opt.dzLimit = dzLimitOf(m);
  opt.tolerance = m.options.deformation.erosionTolerance * opt.dzLimit;
  opt.maxIterations = m.options.deformation.erosionMaxIterations;
  opt.tile = m.options.deformation.erosionTile;
  if (!m.soilMap.uniform()) {
    // Each node by its own soil's angle of repose.
    e.soilDzLimit.resize(m.soilMap.size());
    e.soilTolerance.resize(m.soilMap.size());
    for (std::size_t k = 0; k < m.soilMap.size(); ++k) {
      e.soilDzLimit[k] = m.grid.spacing * std::tan(soilOf(m, k).repose);
      e.soilTolerance[k] = m.options.deformation.erosionTolerance * e.soilDzLimit[k];
    }
    opt.soils = m.soilMap.size();
    opt.soilDzLimit = e.soilDzLimit.data();
    opt.soilTolerance = e.soilTolerance.data();
  }
  const std::int64_t T = opt.tile;
  const std::size_t nb = w.scratch.size();
  sizeErosionState(w);
  for (std::size_t b = 0; b < nb; ++b)
    if (!e.prepared[b]) holdAndSeed(m, w, b);
  std::fill(e.prepared.begin(), e.prepared.end(), std::uint8_t(0));

  // Seeds: what the last step left unsettled, then each body's in body order.
  kernels::ErosionSeeds& seeds = e.seeds;
  seeds.clear();
  seeds.nodes.assign(e.carry.begin(), e.carry.end());
  for (std::size_t b = 0; b < nb; ++b) seeds.nodes.insert(seeds.nodes.end(), e.bodySeeds[b].begin(), e.bodySeeds[b].end());

  // Groups of bodies whose domains can meet; each relaxes on its own, the groups in parallel.
  // Tiles of different groups are never neighbours (a group's tiles are more than one tile
  // from another's), so no soil and no mark crosses between them: the same numbers as one
  // relaxation over all of them, on any thread count.
  const std::size_t ng = erosionGroups(e, T);
  e.groups.resize(std::max<std::size_t>(ng, 1));
  // Groups in parallel write back from their own threads (no rut ledger written with the
  // offsets): a group changes only its tiles' nodes, which no other group reads (their tiles
  // are never neighbours, and a read reaches one node past a tile), so the terrain is the same
  // as from one thread. The main thread writing both groups' changes took the rover 10.5 us
  // a step on 2 threads, 2.5 on one.
  const bool ownWriteBack = ng > 1 && !m.options.deformation.trackRuts && !kernels::serialOnly();
  auto relaxGroup = [&](std::size_t g, const kernels::ErosionSeeds& sd) {
    ErosionState::Group& G = e.groups[g];
    TerrainSource source(m, w, e, opt.tile, G.block, G.baseRow, G.baseCache);
    source.soilBlock = &G.soilBlock;
    source.soilCrossings = &G.soilCrossings;
    G.report = kernels::relax(G.scratch.tiles, sd, source, HeightField::kUnit, opt);
    // The nodes that changed, listed by the thread that relaxed them: the write-back, on one
    // thread, reads only this list.
    G.changes.clear();
    const kernels::ErosionTiles& tiles = G.scratch.tiles;
    for (std::size_t t = 0; t < tiles.size(); ++t) {
      const kernels::ErosionTileKey& key = tiles.key(t);
      for (int y = 0; y < opt.tile; ++y)
        for (int x = 0; x < opt.tile; ++x) {
          const std::int64_t d = tiles.change(t, x, y);
          if (d != 0) G.changes.push_back({key.ti * T + x, key.tj * T + y, d});
        }
    }
    G.unstored.clear();
    G.storedMax = 0;
    G.netUnits = 0;
    if (ownWriteBack) {
      HeightField::Writer writer(w.terrain);
      for (const ErosionState::Change& c : G.changes) {
        G.netUnits += c.units;
        if (!writer.add(c.i, c.j, c.units)) G.unstored.push_back(c);
      }
      G.storedMax = writer.maxUnits();
    }
  };
  if (ng <= 1) {
    relaxGroup(0, seeds);
  } else {
    for (ErosionState::Group& G : e.groups) G.scratch.seeds.clear();
    // Seeds come in runs within a tile: its group is looked up once per run (a node in a
    // group's tile belongs to that group; one in a tile outside every domain is looked up
    // with its neighbours').
    std::int64_t lastTi = std::numeric_limits<std::int64_t>::min(), lastTj = 0;
    int own = -1;
    for (const kernels::ErosionNode& n : seeds.nodes) {
      const std::int64_t ti = floorDiv(n.i, T), tj = floorDiv(n.j, T);
      if (ti != lastTi || tj != lastTj) own = groupOfTile(e, ti, tj), lastTi = ti, lastTj = tj;
      const int g = own >= 0 ? own : groupOfNode(e, T, n);
      if (g >= 0) e.groups[std::size_t(g)].scratch.seeds.nodes.push_back(n);
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ng, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t g = r.begin(); g != r.end(); ++g) relaxGroup(g, e.groups[g].scratch.seeds);
    }, w.erosionAffinity.p);
  }

  // Write back the nodes that changed, group by group; what each left unsettled carries over.
  e.carry.clear();
  kernels::ErosionReport rep;
  rep.converged = true;
  for (std::size_t g = 0; g < std::max<std::size_t>(ng, 1); ++g) {
    const kernels::ErosionTiles& tiles = e.groups[g].scratch.tiles;
    const kernels::ErosionReport& r = e.groups[g].report;
    e.carry.insert(e.carry.end(), tiles.unsettled().begin(), tiles.unsettled().end());
    const ErosionState::Group& G = e.groups[g];
    if (ownWriteBack) {
      e.netUnits += G.netUnits;
      for (const ErosionState::Change& c : G.unstored) w.terrain.addOffset(c.i, c.j, c.units);
      w.terrain.noteStored(G.storedMax);
    } else {
      for (const ErosionState::Change& c : G.changes) {
        e.netUnits += c.units;
        if (m.options.deformation.trackRuts) w.ruts.added(c.i, c.j, c.units);
        // The change added to the stored offset: exact whatever the base's rounding.
        w.terrain.addOffset(c.i, c.j, c.units);
      }
    }
    rep.iterations = std::max(rep.iterations, r.iterations);
    rep.converged = rep.converged && r.converged;
    rep.maxExcess = std::max(rep.maxExcess, r.maxExcess);
    rep.movedUnits += r.movedUnits;
    rep.tiles += r.tiles;
    rep.tileSweeps += r.tileSweeps;
    rep.nodeVisits += r.nodeVisits;
  }
  e.iterations = rep.iterations;
  e.converged = rep.converged;
  e.maxExcess = rep.maxExcess;
  e.tiles = rep.tiles;
  e.tileSweeps = rep.tileSweeps;
  e.nodeVisits = rep.nodeVisits;
  ++e.totals.steps;
  e.totals.passes += std::uint64_t(rep.iterations);
  e.totals.tileSweeps += rep.tileSweeps;
  e.totals.nodeVisits += rep.nodeVisits;
  e.totals.capped += rep.iterations >= opt.maxIterations ? 1 : 0;
  e.movedVolume = double(rep.movedUnits) * HeightField::kUnit * m.grid.spacing * m.grid.spacing;
  w.erodedMovedTotal += e.movedVolume;
  w.erodedNetUnits += e.netUnits;
}

}  // namespace scm
