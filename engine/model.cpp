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
  return s;
}

void World::addBody(Body b) {
  bodies.push_back(std::move(b));
  scratch.emplace_back();
  contacts.emplace_back();
}

}  // namespace scm
