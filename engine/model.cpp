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
  s.reloadK0 = soil.reloadK0;
  s.reloadAu = soil.reloadAu;
  return s;
}

namespace {

void addState(const BodyModel& body, World& w) {
  w.bodies.emplace_back();
  kinematics(body, w.bodies.back());
  w.scratch.emplace_back();
  w.contacts.emplace_back();
  for (auto* v : {&w.ruts.refillOnto, &w.ruts.removedFromRuts, &w.ruts.refillStep, &w.ruts.removedStep}) v->push_back(0);
}

}  // namespace

std::size_t addBody(Model& m, World& w, BodyModel body) {
  m.bodies.push_back(std::move(body));
  addState(m.bodies.back(), w);
  return w.bodies.size() - 1;
}

World makeWorld(const Model& m) {
  World w;
  for (const BodyModel& b : m.bodies) addState(b, w);
  return w;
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
