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
  pending[key(i, j)] += units;
  const auto it = owner.find(key(i, j));
  if (it == owner.end()) return;
  refillOnto[it->second] += units;
  refillStep[it->second] += units;
}

void RutLedger::lowered(std::size_t body, std::int64_t i, std::int64_t j, std::int64_t units) {
  const std::uint64_t k = key(i, j);
  const auto p = pending.find(k);
  if (p != pending.end() && p->second > 0) {
    const std::int64_t refill = std::min(units, p->second);  // the rest was never pressed before
    p->second -= refill;
    removedFromRuts[body] += refill;
    removedStep[body] += refill;
  }
  owner[k] = std::uint32_t(body);
}

}  // namespace scm
