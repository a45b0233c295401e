#include <array>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/step.hpp"

namespace scm {
namespace {

// The planned offsets and heights into the body's own scratch, as the commit will store them,
// and the nodes that change as a short list (deposits first, then lowered nodes, each in
// window order): the commit, which runs on one thread, reads only that list, not the window.
void applyPlan(BodyScratch& s, bool deposit) {
  const std::size_t n = s.field.win.size();
  if (deposit)
    for (std::size_t k = 0; k < n; ++k) {
      if (s.deposit[k] == 0) continue;
      s.units[k] += s.deposit[k];
      s.changes.push_back({std::int32_t(k), std::int32_t(s.units[k]), s.deposit[k]});
      s.field.h[k] = s.field.h0[k] + HeightField::toMetres(std::int32_t(s.units[k]));
    }
  s.depositChanges = s.changes.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!s.lowered[k]) continue;
    s.units[k] -= s.removed[k];
    s.changes.push_back({std::int32_t(k), std::int32_t(s.units[k]), s.removed[k]});
    s.field.h[k] = s.field.h0[k] + HeightField::toMetres(std::int32_t(s.units[k]));
  }
}

}  // namespace

// Spec §6: every node whose centre is under the body and below the soil is lowered to the
// body; with deposition on, the removed soil goes to the border nodes, eqs (8)-(11). A
// node's height stands for its whole dual cell, so volumes are units x d^2 (one
// quadrature) and removal equals deposition exactly. This part only reads the terrain (the
// window gathered by the footprint) and writes the body's own scratch, so bodies with
// disjoint windows plan in parallel; commitDisplacement writes the terrain.
void planDisplacement(const Model& m, World& w, std::size_t b) {
  BodyScratch& s = w.scratch[b];
  BodyContact& out = w.contacts[b];
  s.removedTotal = 0;
  s.depositGiven = false;
  s.changes.clear();
  s.depositChanges = 0;
  if (!m.options.deformation.enabled) return;
  const kernels::Window& win = s.field.win;
  const std::size_t n = win.size();
  if (n == 0) return;
  const double cell = win.d * win.d;
  s.removed.assign(n, 0);
  s.lowered.assign(n, 0);
  std::int64_t removedTotal = 0;
  const bool remembers = m.options.deformation.compactionMemory;
  const bool mapped = !m.soilMap.uniform() && s.nodeSoil.size() == n;
  for (std::size_t k = 0; k < n; ++k) {
    if (!s.field.inside[k]) continue;
    double below = s.field.zb[k] - s.field.h0[k];  // the body's depth under the base [m]
    if (remembers && s.field.label[k] >= 0 && s.pressure[k] > 0.0 && s.memModulus[k] > 0.0) {
      // Compaction memory: the soil keeps the elastic part p / k_u of its compression (it
      // springs back by that when the body leaves), so it is lowered to the body plus that;
      // k_u from the pressure as it will be stored, as the contact will find it next step.
      const Soil& soil = soilOf(m, mapped ? s.nodeSoil[k] : 0);
      const double pc = s.pressure[k];
      const double ku = soil.reloadK0 + soil.reloadAu * std::pow(pc / s.memModulus[k], 1.0 / soil.n);
      if (ku > 0.0) below += pc / ku;
    }
    if (!(std::abs(below) < HeightField::kRange))
      throwRun(m.bodies[b].name(), w.time,
               "would press the soil at (" + formatValue(win.x(int(k % std::size_t(win.nx)))) + ", " +
                   formatValue(win.y(int(k / std::size_t(win.nx)))) + ") m to " + formatValue(below) +
                   " m from its base height, outside the height field's +-21 m range");
    const std::int64_t target = HeightField::toUnits(below);
    if (target >= s.units[k]) continue;
    s.lowered[k] = 1;
    s.removed[k] = s.units[k] - target;
    removedTotal += s.removed[k];
  }
  s.removedTotal = removedTotal;
  if (removedTotal == 0) return;
  out.displacedVolume = double(removedTotal) * HeightField::kUnit * cell;

  const DeformationOptions& opt = m.options.deformation;
  if (opt.deposition) {
    const StageClock clock(s.timing.deposition);
    s.deposit.assign(n, 0);
    // Soil is not deposited where the body is about to press it again: a border node takes
    // deposit only where the body is at least d tan(repose) above it (behind a rolling
    // wheel's lowest point the gap is ~0; ahead of its front and beside it, it is open).
    // With a soil map, each node's own angle of repose.
    const bool mapped = !m.soilMap.uniform() && s.nodeSoil.size() == n;
    std::array<double, 256> gaps;
    gaps[0] = win.d * std::tan(m.soil.repose);
    if (mapped)
      for (std::size_t k = 1; k < m.soilMap.size(); ++k) gaps[k] = win.d * std::tan(soilOf(m, k).repose);
    auto gapAt = [&](std::size_t k) { return mapped ? gaps[s.nodeSoil[k]] : gaps[0]; };
    s.room.resize(n);
    for (std::size_t k = 0; k < n; ++k) s.room[k] = !(s.field.zb[k] - s.field.h[k] < gapAt(k));
    const std::int64_t given = kernels::depositDisplaced(win, s.lowered, s.room, s.removed, s.field.ncell,
                                                         opt.exponent, s.deposition, s.deposit);
    // No border node inside the terrain (a body over its edge): keep the soil where it is.
    s.depositGiven = given == removedTotal;
    if (!s.depositGiven) {
      s.removedTotal = 0;
      out.displacedVolume = 0.0;
      return;
    }
    if (opt.depositionRoomCap) {
      // How far each node may rise: to d tan(repose) below the body's underside (where the
      // body is above it at all; beyond its bounds zb is +inf).
      s.capacity.resize(n);
      for (std::size_t k = 0; k < n; ++k) {
        const double room = s.field.zb[k] - s.field.h[k] - gapAt(k);  // [m]
        s.capacity[k] = !(room < HeightField::kRange) ? kernels::kNoLimit
                        : room > 0.0                  ? std::int64_t(room / HeightField::kUnit)
                                                      : 0;
      }
      kernels::capDeposit(s.deposit, s.capacity, s.depositOriginal);
    }
    out.depositedVolume = double(given) * HeightField::kUnit * cell;
  }
  applyPlan(s, opt.deposition && s.depositGiven);
}

// What planDisplacement decided, from the body's own thread while other bodies' stages run:
// each change whose patch of the terrain already holds stored nodes goes in at once; the rest
// waits in s.unstored for commitDisplacement. Only for independent bodies (disjoint windows,
// which may share a patch), with nothing per node written with the offsets (step.cpp,
// commitsFromBodies).
void commitDisplacementFrom(World& w, std::size_t b) {
  BodyScratch& s = w.scratch[b];
  s.unstored.clear();
  s.storedMax = 0;
  if (s.removedTotal == 0) return;
  const kernels::Window& win = s.field.win;
  HeightField::Writer writer(w.terrain);
  for (const BodyScratch::NodeChange& ch : s.changes) {
    const std::int64_t i = win.i0 + win.li(std::size_t(ch.k)), j = win.j0 + win.lj(std::size_t(ch.k));
    if (!writer.set(i, j, ch.units)) s.unstored.push_back(ch);
  }
  s.storedMax = writer.maxUnits();
}

// Writes what planDisplacement decided into the terrain (and the rut ledger), in body order;
// after commitDisplacementFrom (fromBody), only what that left.
void commitDisplacement(const Model& m, World& w, std::size_t b, bool fromBody) {
  const BodyScratch& s = w.scratch[b];
  const BodyContact& out = w.contacts[b];
  if (s.removedTotal == 0) return;
  const kernels::Window& win = s.field.win;
  if (fromBody) {
    for (const BodyScratch::NodeChange& ch : s.unstored)
      w.terrain.setOffset(win.i0 + win.li(std::size_t(ch.k)), win.j0 + win.lj(std::size_t(ch.k)), ch.units);
    w.terrain.noteStored(s.storedMax);
  } else {
    const bool ruts = m.options.deformation.trackRuts;
    const bool remembers = m.options.deformation.compactionMemory;
    for (std::size_t c = 0; c < s.changes.size(); ++c) {
      const BodyScratch::NodeChange& ch = s.changes[c];
      const std::int64_t i = win.i0 + win.li(std::size_t(ch.k)), j = win.j0 + win.lj(std::size_t(ch.k));
      if (remembers && c >= s.depositChanges && ch.units < w.compaction.level.get(i, j)) {
        // Pressed below its consolidated level: that is its new one, with the pressure it carried.
        const std::size_t k = std::size_t(ch.k);
        const double p = s.field.label[k] >= 0 ? s.pressure[k] : 0.0;
        w.compaction.level.set(i, j, ch.units);
        if (p > w.compaction.pressureAt(i, j)) w.compaction.setPressure(i, j, p);
      }
      if (ruts) {
        if (c < s.depositChanges)
          w.ruts.added(i, j, ch.amount);
        else
          w.ruts.lowered(b, i, j, ch.amount);
      }
      w.terrain.setOffset(i, j, ch.units);
    }
  }
  w.displacedTotal += out.displacedVolume;
  w.depositedTotal += out.depositedVolume;
}

}  // namespace scm
