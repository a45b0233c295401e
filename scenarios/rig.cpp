#include "scenarios/rig.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "scenarios/motion.hpp"
#include "engine/step.hpp"
#include "kernels/bekker.hpp"

namespace scm {

double laneHeight(const Model& m, const World& w, double x, double yc, double halfWidth) {
  const GridSpec& g = m.grid;
  const std::int64_t i = std::llround((x - g.x0) / g.spacing);
  const std::int64_t j0 = std::max<std::int64_t>(0, std::int64_t(std::ceil((yc - halfWidth - g.y0) / g.spacing)));
  const std::int64_t j1 = std::min<std::int64_t>(g.ny - 1, std::int64_t(std::floor((yc + halfWidth - g.y0) / g.spacing)));
  if (i < 0 || i >= g.nx || j1 < j0) return m.base.height(x, yc);
  double sum = 0.0;
  for (std::int64_t j = j0; j <= j1; ++j)
    sum += m.base.height(g.x(i), g.y(j)) + HeightField::toMetres(w.terrain.offset(i, j));
  return sum / double(j1 - j0 + 1);
}

RigRun::RigRun(const Model& m, World& w, const RigSpec& rig, double dt) : m_(m), w_(w), rig_(rig), dt_(dt) {
  const std::size_t nw = rig.wheelOffsets.size();
  if (nw == 0 || w.bodies.size() != nw) throw std::invalid_argument("rig: one body per wheel offset");
  if (!(rig.mass > 0 && rig.gravity > 0 && rig.radius > 0 && rig.zeta >= 0 && dt > 0))
    throw std::invalid_argument("rig: mass, gravity, radius and dt must be > 0, zeta >= 0");
  if (!(std::abs(rig.slipAngle) < 0.5 * std::numbers::pi)) throw std::invalid_argument("rig: slip angle must be in (-pi/2, pi/2)");
  // The slip is the wheel's own: along its heading it travels at v cos(slip angle).
  omega_ = drivenWheelOmega(rig.radius, rig.speed * std::cos(rig.slipAngle), rig.slip);
  heading_ = Eigen::Quaterniond(Eigen::AngleAxisd(rig.slipAngle, Eigen::Vector3d::UnitZ()));
  axle_ = heading_ * Eigen::Vector3d::UnitY();
  // Each axle starts startZ above the undisturbed surface under it (on a DEM the wheels of a
  // rover stand at different heights).
  z_.resize(nw);
  for (std::size_t k = 0; k < nw; ++k)
    z_[k] = m.base.height(rig.startX + rig.wheelOffsets[k].x(), rig.wheelOffsets[k].y()) + rig.startZ;
  vz_.assign(nw, 0.0);
  response_.resize(nw);
  nodeExponent_.resize(nw);
  nodeModulus_.resize(nw);
  if (!rig.wheelPhases.empty() && rig.wheelPhases.size() != nw)
    throw std::invalid_argument("rig: one phase per wheel offset");
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));  // 137.5 deg
  for (std::size_t k = 0; k < nw; ++k) {
    const double phase = rig.wheelPhases.empty() ? golden * double(k) : rig.wheelPhases[k];
    spin_.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(phase, Eigen::Vector3d::UnitY())) * w.bodies[k].pose().orientation);
  }
}

// Vertical slide k over the next step: m z'' = F_z(z) - W(t) - c z', backward Euler on the
// damping and on the contact force as the footprint predicts it for the next step
// (kernels/vertical_response.hpp): with dz the slide's move, v' = dz / dt,
//   R(dz) = m (v' - v) / dt + c v' + W - max(0, F_z + dF(dz)) = 0,
// solved by Newton's method kept inside a bracket (R grows with dz). The predicted force
// knows the contact is one-sided and plastic (a wheel that rises by a few micrometres leaves
// the nodes behind its lowest point; one that sinks re-loads them at full pressure), so the
// slide neither overshoots into chatter nor hangs on a stiffness guessed from the sinkage.
// c = 2 zeta sqrt(k m) with k the pressure law's stiffness over the covered nodes: no damping
// without contact. A wheel with nothing within reach falls freely, but not through the
// surface in one step: it stops a quarter cell below the highest the soil can be under it,
// where the next step's footprint sees the soil and the predicted force takes over.
void RigRun::slide(std::size_t k, double Fz, double W, const BodyContact& c, double mass) {
  const double dt = dt_;
  const BodyState& body = w_.bodies[k];
  const BodyScratch& sc = w_.scratch[k];
  kernels::VerticalResponse& resp = response_[k];
  const double v = vz_[k];
  // The slide moves down by at most this over the step (no support, the whole load).
  const double reach = 1.01 * (std::max(0.0, -v) * dt + W / mass * dt * dt) + 1e-9;
  kernels::VerticalResponseInput in;  // an empty window builds an empty response
  in.dt = dt;
  in.velocity = Eigen::Vector3d(body.twist().linear.x(), body.twist().linear.y(), 0.0);  // dz is the slide's
  in.omega = body.twist().angular;
  in.reference = body.pose().position;
  // The soil under most of the footprint (a soil map; else the one soil).
  const Soil& soil = soilOf(m_, c.soil);
  in.exponent = soil.n;
  const double b = std::max(c.bstar > 0.0 ? c.bstar : 0.5 * rig_.width, soil.bMin);
  in.modulus = std::max(0.0, kernels::bekkerModulus(soil.kc, soil.kphi, b));  // eq (4), gamma 1
  if (!m_.soilMap.uniform() && sc.nodeSoil.size() == sc.field.win.size()) {
    // Each node's own soil (its top soil: what a node the body reaches next presses first).
    std::vector<double>& ex = nodeExponent_[k];
    std::vector<double>& mo = nodeModulus_[k];
    ex.resize(sc.nodeSoil.size());
    mo.resize(sc.nodeSoil.size());
    for (std::size_t i = 0; i < sc.nodeSoil.size(); ++i) {
      const Soil& si = soilOf(m_, sc.nodeSoil[i]);
      ex[i] = si.n;
      mo[i] = std::max(0.0, kernels::bekkerModulus(si.kc, si.kphi, std::max(b, si.bMin)));
    }
    in.nodeExponent = ex.data();
    in.nodeModulus = mo.data();
  }
  resp.build(sc.field, sc.pressure, in, reach);
  const double damping = 2.0 * rig_.zeta * std::sqrt(resp.pressureStiffness() * mass);
  const double a = mass / (dt * dt) + damping / dt;  // R = a dz - m v / dt + W - F(dz)
  // R and its slope at dz, with F(dz) = max(0, F_z + the predicted change).
  auto residual = [&](double dz, double& dR) {
    double slope = 0.0;
    const double f = Fz + (resp.empty() ? 0.0 : resp.change(dz, &slope));
    dR = a - (f > 0.0 ? slope : 0.0);
    return a * dz - mass * v / dt + W - std::max(0.0, f);
  };
  // At dz = 0 the change is 0 and its slope minus the stiffness: no evaluation needed.
  double dz = 0.0;
  double r = -mass * v / dt + W - std::max(0.0, Fz);
  double dR = a + (Fz > 0.0 ? resp.stiffness() : 0.0);
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  // The prediction is good to about a per cent; a solve to 1e-4 of the load is ample.
  const double tol = 1e-4 * (W + std::abs(Fz)) + 1e-12;
  for (int it = 0; it < 40 && std::abs(r) > tol; ++it) {
    (r < 0.0 ? lo : hi) = dz;
    double next = dz - r / dR;
    if (!(next > lo && next < hi)) next = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : next;
    if (next == dz) break;
    dz = next;
    r = residual(dz, dR);
  }
  if (!std::isfinite(dz)) dz = dt * (mass * v + dt * (std::max(0.0, Fz) - W)) / (mass + dt * damping);  // never a NaN slide
  vz_[k] = dz / dt;
  if (sc.field.win.size() == 0) {
    // Nothing found under the wheel this step: it falls freely, but not through the surface
    // in one step. Above the highest the soil can be under it, it stops a quarter cell below
    // that, where the next step's footprint sees the soil (and then the predicted force).
    const Eigen::Vector3d& p = body.pose().position;
    const double floor = m_.base.maxOver(p.x() - rig_.radius, p.y() - 0.5 * rig_.width, p.x() + rig_.radius,
                                         p.y() + 0.5 * rig_.width) +
                         HeightField::toMetres(w_.terrain.maxOffsetBound());
    const double stop = floor - 0.25 * m_.grid.spacing + rig_.radius;  // axle height there
    if (z_[k] > stop) dz = std::max(dz, stop - z_[k]);
  }
  z_[k] += dz;
}

RigSample RigRun::step(std::vector<RigWheelSample>* perWheel) {
  const std::size_t nw = rig_.wheelOffsets.size();
  const double dt = dt_;
  const double share = rig_.mass * rig_.gravity / double(nw);  // load per wheel [N]
  const double massShare = rig_.mass / double(nw);
  const double t = w_.time + dt;
  {
    const StageClock clock(w_.timing.pose);
    for (std::size_t k = 0; k < nw; ++k) {
      // Pose at the end of the step, then the contact there.
      Pose pose;
      pose.position = Eigen::Vector3d(rig_.startX + rig_.speed * t + rig_.wheelOffsets[k].x(), rig_.wheelOffsets[k].y(), z_[k]);
      spin_[k] = Eigen::Quaterniond(Eigen::AngleAxisd(omega_ * dt, Eigen::Vector3d::UnitY())) * spin_[k];
      pose.orientation = heading_ * spin_[k];
      w_.bodies[k].setPose(pose);
      w_.bodies[k].setTwist({Eigen::Vector3d(rig_.speed, 0, vz_[k]), omega_ * axle_});
    }
  }
  scm::step(m_, w_, dt);
  const double W = share * std::min(1.0, t / std::max(rig_.rampTime, 1e-12));
  RigSample s;
  s.time = w_.time;
  s.x = rig_.startX + rig_.speed * t;
  s.z = z_[0];
  if (perWheel) perWheel->resize(nw);
  {
    // The slides, each on its own wheel's state (in parallel for a rover: nothing shared), timed
    // as the pose stage's (the driver moving the bodies).
    const StageClock clock(w_.timing.pose);
    auto slideWheel = [&](std::size_t k) { slide(k, w_.contacts[k].contact.total.force.z(), W, w_.contacts[k], massShare); };
    if (nw > 1)
      tbb::parallel_for(std::size_t(0), nw, slideWheel);
    else
      slideWheel(0);
  }
  if (!m_.soilMap.uniform()) {
    s.soil = w_.contacts[0].soil;
    const std::vector<SoilShare>& shares = w_.scratch[0].soilShares;
    double total = 0.0;
    for (const SoilShare& sh : shares) total += sh.force.z();
    if (total > 0.0 && std::size_t(s.soil) < shares.size())
      s.otherSoilShare = std::max(0.0, (total - shares[std::size_t(s.soil)].force.z()) / total);
  }
  double soilTorque = 0.0;
  for (std::size_t k = 0; k < nw; ++k) {
    const BodyContact& c = w_.contacts[k];
    const double Fz = c.contact.total.force.z();
    const double axleMoment = c.contact.total.moment.dot(axle_);  // about the wheel's own axle
    s.drawbarPull += c.contact.total.force.x();
    s.torque -= axleMoment;
    s.verticalForce += Fz;
    s.sinkage = std::max(s.sinkage, c.maxSinkage);
    s.lateralForce += c.contact.total.force.dot(axle_);
    s.aligningMoment += c.contact.total.moment.z();
    s.sidewallForce += c.contact.sidewall.force.dot(axle_);
    soilTorque += axleMoment;
    if (perWheel) {
      const Eigen::Vector3d axle = w_.bodies[k].pose().position;
      const double met = laneHeight(m_, w_, axle.x() + rig_.radius, axle.y(), 0.5 * rig_.width);
      (*perWheel)[k] = {c.contact.total.force.x(), -axleMoment, Fz, c.maxSinkage,
                        -(c.contact.sinkage.force.x() + c.contact.bulldozing.force.x()), met,
                        met - (axle.z() - rig_.radius), c.bstar, c.contact.total.force.dot(axle_),
                        c.contact.total.moment.z(), c.contact.sidewall.force.dot(axle_)};
    }
  }
  if (rig_.spin != RigSpin::Prescribed) {
    // All wheels share one spin (one drive), balanced against the summed soil torque.
    // The drive torque is ramped in with the load: applied at once to a wheel that does not yet
    // carry its load, it would spin the wheel up to a large slip first.
    const double drive = rig_.spin == RigSpin::Torque ? rig_.driveTorque * W / share : 0.0;
    double mu = m_.bodies[0].muOn(m_.soil);  // the largest on any soil: an upper bound of the slope
    for (std::size_t k = 1; k < m_.soilMap.size(); ++k) mu = std::max(mu, m_.bodies[0].muOn(m_.soilMap[k].soil));
    const double D = double(nw) * rig_.radius * rig_.radius * mu * std::max(W, 1e-9) / m_.bodies[0].vEps();
    omega_ += (drive + soilTorque) / (double(nw) * rig_.inertia / dt + D);
  }
  s.slip = omega_ > 0 ? 1.0 - rig_.speed * std::cos(rig_.slipAngle) / (omega_ * rig_.radius) : -1.0;
  return s;
}

std::vector<RigSample> runRig(const Model& m, World& w, const RigSpec& rig, double dt, int steps,
                              const std::function<void(std::size_t, std::size_t)>& progress,
                              std::vector<std::vector<RigWheelSample>>* perWheel) {
  RigRun run(m, w, rig, dt);
  std::vector<RigSample> out;
  out.reserve(std::size_t(std::max(steps, 0)));
  if (perWheel) {
    perWheel->assign(rig.wheelOffsets.size(), {});
    for (auto& wheel : *perWheel) wheel.reserve(out.capacity());  // no growth inside the loop
  }
  std::vector<RigWheelSample> wheels;
  for (int i = 0; i < steps; ++i) {
    out.push_back(run.step(perWheel ? &wheels : nullptr));
    if (perWheel)
      for (std::size_t k = 0; k < wheels.size(); ++k) (*perWheel)[k].push_back(wheels[k]);
    if (progress) progress(std::size_t(i + 1), std::size_t(steps));
  }
  return out;
}

}  // namespace scm
