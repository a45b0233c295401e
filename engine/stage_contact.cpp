#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/step.hpp"
#include "kernels/centrality.hpp"
#include "kernels/contact_forces.hpp"
#include "kernels/patches.hpp"
#include "kernels/sidewall.hpp"

namespace scm {
namespace {

// Sidewall bulldozing (docs/model.md): the faces steeper than the rays' 80 deg cap in the
// clusters that reach below the soil's highest over the window, posed, through the kernel;
// added to the body's resultant as its own part.
void sidewallBulldozing(const Model& m, World& w, std::size_t b, const kernels::BodyMotion& motion) {
  const BodyModel& bm = m.bodies[b];
  const BodyState& body = w.bodies[b];
  BodyScratch& s = w.scratch[b];
  BodyContact& out = w.contacts[b];
  const kernels::ContactSoil contact;
  const double steep = contact.cosThetaMax;  // |n_z| below it: a face the rays' pressure does not bear
  double top = -1e300;
  for (double h : s.field.h) top = std::max(top, h);
  const Eigen::Matrix3d R = body.pose().orientation.toRotationMatrix();
  const TriangleMesh& mesh = bm.mesh();
  const std::vector<BodyModel::Box>& boxes = body.clusterBoxes();
  s.sidewallFaces.clear();
  // A cluster's normals lie within its cone: it can hold a steep face only if the cone reaches
  // the band of directions within 10 deg of horizontal (80 to 100 deg from the vertical).
  const Eigen::Vector3d up = R.transpose() * Eigen::Vector3d::UnitZ();  // the vertical in the body frame
  const double band = std::acos(steep);                                 // 80 deg
  const Eigen::Vector3f upf = up.cast<float>();
  const float steepf = float(steep) + 1e-6f;  // float rounding: the band's edge belongs to it
  const std::vector<Eigen::Vector3f>& normals = bm.clusterNormals();
  for (std::size_t c = 0; c + 1 < bm.clusterBegin().size() && c < boxes.size(); ++c) {
    if (!(boxes[c].lo.z() < top)) continue;
    const BodyModel::NormalCone& cone = bm.clusterCones()[c];
    const double fromUp = std::acos(std::clamp(cone.axis.dot(up), -1.0, 1.0));
    if (fromUp + cone.halfAngle < band || fromUp - cone.halfAngle > std::numbers::pi - band) continue;
    for (std::uint32_t k = bm.clusterBegin()[c]; k < bm.clusterBegin()[c + 1]; ++k) {
      if (!(std::abs(upf.dot(normals[k])) < steepf)) continue;  // n_z, without turning n
      const std::uint32_t t = bm.clusterTriangles()[k];
      if (!(std::abs(up.dot(bm.faceNormals()[t])) < steep)) continue;  // the same in double, at the band's edge
      kernels::SidewallFace f;
      double lowest = 1e300;
      for (int v = 0; v < 3; ++v) {
        f.p[v] = body.pose().position + R * mesh.vertices[mesh.triangles[t][v]];
        lowest = std::min(lowest, f.p[v].z());
      }
      if (!(lowest < top)) continue;
      f.n = R * bm.faceNormals()[t];
      s.sidewallFaces.push_back(f);
    }
  }
  const Soil& soil = soilOf(m, out.soil);  // with a soil map: the soil under most of the footprint
  const kernels::SidewallSoil law = kernels::sidewallSoil(soil.c, soil.phi, soil.unitWeight, soil.shearK);
  const kernels::SidewallResult r =
      kernels::sidewallForces(s.sidewallFaces, s.field.win, s.field.h, law, motion, w.dt, s.sidewall, s.sidewallScratch);
  if (!r.total.force.allFinite() || !r.total.moment.allFinite()) {  // a NaN face: counted, not spread
    if (out.nonFinite++ == 0) out.firstNonFinite = 0;
    return;
  }
  out.contact.sidewall = r.total;
  out.contact.total.force += r.total.force;
  out.contact.total.moment += r.total.moment;
}

}  // namespace

void contactForces(const Model& m, World& w, std::size_t b) {
  const BodyState& body = w.bodies[b];
  BodyScratch& s = w.scratch[b];
  BodyContact& out = w.contacts[b];
  out = BodyContact{};
  s.soilShares.clear();
  const std::size_t n = s.field.win.size();
  if (n == 0) {
    s.sidewall.j.clear();  // off the soil: the side walls' push is forgotten
    return;
  }
  s.gamma.resize(n);
  s.pressure.resize(n);
  s.force.resize(n);

  out.patches = kernels::labelPatches(s.field, s.patches);
  out.footprintNodes = s.patches.nodeCount();
  double largest = 0.0;
  for (const kernels::Patch& p : s.patches.patches) {
    out.area += p.area;
    out.contour += p.contour;
    if (p.area > largest) {
      largest = p.area;
      out.bstar = p.bstar;
    }
    const std::uint32_t* nodes = s.patches.order.data() + p.begin;
    const std::size_t count = p.end - p.begin;
    if (m.options.centrality == kernels::Centrality::Paper)
      kernels::centralityMoments(s.field.win, s.field.area, nodes, count, s.gamma);
    else
      for (std::size_t k = 0; k < count; ++k) s.gamma[nodes[k]] = 1.0;
  }

  kernels::BodyMotion motion;
  motion.reference = body.pose().position;
  motion.velocity = body.twist().linear;
  motion.omega = body.twist().angular;
  const BodyModel& bm = m.bodies[b];
  const kernels::ContactSoil soil = contactSoil(m.soil, bm.mu(), bm.vEps());
  // A soil map: each node's top soil, and this body's contact parameters on every soil
  // (a few entries; no allocation once sized).
  const bool mapped = !m.soilMap.uniform();
  kernels::SoilColumns columns;
  if (mapped) {
    m.soilMap.fill(s.field.win, s.nodeSoil, s.soilCrossings);
    const std::size_t ns = m.soilMap.size();
    s.soils.resize(ns);
    s.soilThickness.resize(ns);
    s.soilBelow.resize(ns);
    for (std::size_t k = 0; k < ns; ++k) {
      const Soil& sk = soilOf(m, k);
      s.soils[k] = contactSoil(sk, bm.muOn(sk), bm.vEps());
      s.soilThickness[k] = m.soilMap[k].thickness;
      s.soilBelow[k] = m.soilMap[k].below;
    }
    columns = {s.soils.data(), s.soilThickness.data(), s.soilBelow.data(), s.nodeSoil.data()};
  }
  kernels::ShearDisplacement shear;
  if (m.options.contact.frictionModel == kernels::FrictionModel::JanosiHanamoto) {
    // Carry each node's shear displacement over from the last step's window (0 for nodes
    // that were not in contact then: leaving contact resets it).
    const kernels::Window& win = s.field.win;
    const kernels::Window& last = s.shearWindow;
    s.shearBefore.assign(n, 0.0);
    s.shearAfter.assign(n, 0.0);
    for (int lj = 0; lj < win.ny; ++lj)
      for (int li = 0; li < win.nx; ++li) {
        const std::int64_t a = win.i0 + li - last.i0, c = win.j0 + lj - last.j0;
        if (a >= 0 && c >= 0 && a < last.nx && c < last.ny && s.shearLast.size() == last.size())
          s.shearBefore[win.index(li, lj)] = s.shearLast[last.index(int(a), int(c))];
      }
    shear = {&s.shearBefore, &s.shearAfter, w.dt};
  }
  kernels::Consolidation memory;
  const bool remembers = m.options.deformation.compactionMemory;
  if (remembers) {
    // Each footprint node's consolidated level and pressure (untouched: the undisturbed surface, 0 Pa).
    s.memLevel.resize(n);
    s.memPressure.resize(n);
    s.memModulus.resize(n);
    const kernels::Window& win = s.field.win;
    for (std::uint32_t k : s.patches.order) {
      const std::int64_t i = win.i0 + win.li(k), j = win.j0 + win.lj(k);
      s.memLevel[k] = s.field.h0[k] + HeightField::toMetres(w.compaction.level.get(i, j));
      s.memPressure[k] = w.compaction.pressureAt(i, j);
    }
    memory = {s.memLevel.data(), s.memPressure.data(), s.memModulus.data()};
  }
  out.contact = kernels::contactForces(s.field, s.patches, s.gamma, soil, m.options.contact, motion, s.pressure,
                                       s.force, shear, mapped ? &columns : nullptr, remembers ? &memory : nullptr);
  if (mapped) {
    // What each soil's nodes carried, and the soil under most of the footprint.
    s.soilShares.assign(m.soilMap.size(), SoilShare{});
    for (std::uint32_t k : s.patches.order) {
      SoilShare& share = s.soilShares[s.nodeSoil[k]];
      ++share.nodes;
      share.area += s.field.area[k];
      share.force += s.force[k];
    }
    for (std::size_t k = 1; k < s.soilShares.size(); ++k)
      if (s.soilShares[k].area > s.soilShares[out.soil].area) out.soil = std::uint8_t(k);
  }
  if (shear.current) {
    s.shearLast.swap(s.shearAfter);
    s.shearWindow = s.field.win;
  }

  // Check after the stage: a non-finite node force becomes a counted warning, not a NaN
  // resultant that spreads into the driver.
  for (std::uint32_t k : s.patches.order) {
    if (!s.force[k].allFinite() || !std::isfinite(s.field.zcell[k])) {  // a NaN force or contact point
      if (out.nonFinite++ == 0) out.firstNonFinite = k;
    }
    out.maxSinkage = std::max(out.maxSinkage, s.field.h0[k] - s.field.zcell[k]);
  }
  if (out.nonFinite > 0) {
    kernels::Wrench clean;
    for (std::uint32_t k : s.patches.order) {
      if (!s.force[k].allFinite() || !std::isfinite(s.field.zcell[k])) s.force[k].setZero();
      const Eigen::Vector3d x(s.field.win.x(s.field.win.li(k)), s.field.win.y(s.field.win.lj(k)), s.field.zcell[k]);
      clean.force += s.force[k];
      if (x.allFinite()) clean.moment += (x - motion.reference).cross(s.force[k]);
    }
    out.contact.total = clean;
  }
  // After the nodes' check: their clean resultant above does not hold the faces' part.
  if (m.options.contact.sidewall) sidewallBulldozing(m, w, b, motion);
}

}  // namespace scm
