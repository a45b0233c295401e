#include <algorithm>
#include <cmath>

#include "engine/model.hpp"
#include "engine/world.hpp"

namespace scm {

kernels::ContactSoil contactSoil(const Soil& soil, double mu, double vEps) {
  kernels::ContactSoil s;
  s.n = soil.n;
  s.kc = soil.kc;
  s.kphi = soil.kphi;
  s.c = soil.c;
  s.tanPhi = std::tan(soil.phi);
  s.mu = mu;
  s.vEps = vEps;
  s.bMin = soil.bMin;
  s.shearK = soil.shearK;
  return s;
}

void World::addBody(Body b) {
  bodies.push_back(std::move(b));
  scratch.emplace_back();
  contacts.emplace_back();
  for (auto* v : {&ruts.refillOnto, &ruts.removedFromRuts, &ruts.refillStep, &ruts.removedStep}) v->push_back(0);
}

void RutLedger::added(std::int64_t i, std::int64_t j, std::int64_t units) {
  pending.add(i, j, units);
  const std::int32_t o = owner.get(i, j);
  if (o == 0) return;
  refillOnto[std::size_t(o - 1)] += units;
  refillStep[std::size_t(o - 1)] += units;
}

void RutLedger::lowered(std::size_t body, std::int64_t i, std::int64_t j, std::int64_t units) {
  const std::int64_t p = pending.get(i, j);
  if (p > 0) {
    const std::int64_t refill = std::min(units, p);  // the rest was never pressed before
    pending.set(i, j, p - refill);
    removedFromRuts[body] += refill;
    removedStep[body] += refill;
  }
  owner.set(i, j, std::int32_t(body + 1));
}

}  // namespace scm
