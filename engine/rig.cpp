#include "engine/rig.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/motion.hpp"
#include "engine/step.hpp"

namespace scm {
namespace {

// Mean soil height [m] over the nodes of the row nearest x with |y - yc| <= halfWidth; the
// undisturbed height there if the row is off the terrain.
double laneHeight(const Model& m, const World& w, double x, double yc, double halfWidth) {
  const GridSpec& g = m.grid;
  const std::int64_t i = std::llround((x - g.x0) / g.spacing);
  const std::int64_t j0 = std::max<std::int64_t>(0, std::int64_t(std::ceil((yc - halfWidth - g.y0) / g.spacing)));
  const std::int64_t j1 = std::min<std::int64_t>(g.ny - 1, std::int64_t(std::floor((yc + halfWidth - g.y0) / g.spacing)));
  if (i < 0 || i >= g.nx || j1 < j0) return m.base.height(x, yc);
  double sum = 0.0;
  for (std::int64_t j = j0; j <= j1; ++j)
    sum += m.base.height(g.x(i), g.y(j)) + HeightField::toMetres(w.soil.offset(i, j));
  return sum / double(j1 - j0 + 1);
}

}  // namespace

RigRun::RigRun(const Model& m, World& w, const RigSpec& rig, double dt) : m_(m), w_(w), rig_(rig), dt_(dt) {
  const std::size_t nw = rig.wheelOffsets.size();
  if (nw == 0 || w.bodies.size() != nw) throw std::invalid_argument("rig: one body per wheel offset");
  if (!(rig.mass > 0 && rig.gravity > 0 && rig.radius > 0 && rig.zeta >= 0 && dt > 0))
    throw std::invalid_argument("rig: mass, gravity, radius and dt must be > 0, zeta >= 0");
  omega_ = drivenWheelOmega(rig.radius, rig.speed, rig.slip);
  // Each axle starts startZ above the undisturbed surface under it (on a DEM the wheels of a
  // rover stand at different heights).
  z_.resize(nw);
  for (std::size_t k = 0; k < nw; ++k)
    z_[k] = m.base.height(rig.startX + rig.wheelOffsets[k].x(), rig.wheelOffsets[k].y()) + rig.startZ;
  vz_.assign(nw, 0.0);
  // Sinkage behind each slide's stiffness estimate: a running mean over the steps in contact,
  // so that k (and the damping) do not jump when a wheel loses contact for a step (a jump
  // correlated with the motion would bias the mean contact force away from the load).
  zRef_.assign(nw, 1e-3);
  if (!rig.wheelPhases.empty() && rig.wheelPhases.size() != nw)
    throw std::invalid_argument("rig: one phase per wheel offset");
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));  // 137.5 deg
  for (std::size_t k = 0; k < nw; ++k) {
    const double phase = rig.wheelPhases.empty() ? golden * double(k) : rig.wheelPhases[k];
    spin_.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(phase, Eigen::Vector3d::UnitY())) * w.bodies[k].pose().orientation);
  }
}

RigSample RigRun::step(std::vector<RigWheelSample>* perWheel) {
  const std::size_t nw = rig_.wheelOffsets.size();
  const double dt = dt_;
  const double share = rig_.mass * rig_.gravity / double(nw);  // load per wheel [N]
  const double massShare = rig_.mass / double(nw);
  const double zRefRate = std::min(1.0, dt / 0.1);             // 0.1 s running mean
  const double t = w_.time + dt;
  {
    const StageClock clock(w_.timing.pose);
    for (std::size_t k = 0; k < nw; ++k) {
      // Pose at the end of the step, then the contact there.
      Pose pose;
      pose.position = Eigen::Vector3d(rig_.startX + rig_.speed * t + rig_.wheelOffsets[k].x(), rig_.wheelOffsets[k].y(), z_[k]);
      spin_[k] = Eigen::Quaterniond(Eigen::AngleAxisd(omega_ * dt, Eigen::Vector3d::UnitY())) * spin_[k];
      pose.orientation = spin_[k];
      w_.bodies[k].setPose(pose);
      w_.bodies[k].setTwist({Eigen::Vector3d(rig_.speed, 0, vz_[k]), Eigen::Vector3d(0, omega_, 0)});
    }
  }
  scm::step(m_, w_, dt);
  const double W = share * std::min(1.0, t / std::max(rig_.rampTime, 1e-12));
  RigSample s;
  s.time = w_.time;
  s.x = rig_.startX + rig_.speed * t;
  s.z = z_[0];
  if (perWheel) perWheel->resize(nw);
  double soilTorque = 0.0;
  for (std::size_t k = 0; k < nw; ++k) {
    const BodyContact& c = w_.contacts[k];
    const double Fz = c.contact.total.force.z();
    // Vertical slide: m z'' = Fz(z) - W(t) - c z', backward Euler on the damping and on the
    // contact force linearised with the tangent stiffness f k (Fz grows by f k per metre of
    // sinkage): (m + dt c + dt^2 f k) v' = m v + dt (Fz - W). Stable at any dt, also on stiff
    // soils whose one-sided contact would otherwise chatter step to step. k = (n + 1/2) W / z
    // sets the damping (zeta); going down, the contact is stiffer than k (a descending wheel
    // re-loads the nodes just behind its lowest point at full pressure), hence f > 1. The
    // steady state (Fz = W) does not depend on f, only the path to it.
    if (c.maxSinkage > 0) zRef_[k] += zRefRate * (std::max(c.maxSinkage, 1e-3) - zRef_[k]);
    const double stiffness = (m_.soil.n + 0.5) * std::max(W, 1e-9) / zRef_[k];
    const double damping = 2.0 * rig_.zeta * std::sqrt(stiffness * massShare);
    const double tangent = rig_.stiffnessFactor * stiffness;
    vz_[k] = (massShare * vz_[k] + dt * (Fz - W)) / (massShare + dt * damping + dt * dt * tangent);
    z_[k] += dt * vz_[k];
    s.drawbarPull += c.contact.total.force.x();
    s.torque -= c.contact.total.moment.y();
    s.verticalForce += Fz;
    s.sinkage = std::max(s.sinkage, c.maxSinkage);
    soilTorque += c.contact.total.moment.y();
    if (perWheel) {
      const Eigen::Vector3d axle = w_.bodies[k].pose().position;
      const double met = laneHeight(m_, w_, axle.x() + rig_.radius, axle.y(), 0.5 * rig_.width);
      (*perWheel)[k] = {c.contact.total.force.x(), -c.contact.total.moment.y(), Fz, c.maxSinkage,
                        -(c.contact.sinkage.force.x() + c.contact.bulldozing.force.x()), met,
                        met - (axle.z() - rig_.radius)};
    }
  }
  if (rig_.spin != RigSpin::Prescribed) {
    // All wheels share one spin (one drive), balanced against the summed soil torque.
    // The drive torque is ramped in with the load: applied at once to a wheel that does not yet
    // carry its load, it would spin the wheel up to a large slip first.
    const double drive = rig_.spin == RigSpin::Torque ? rig_.driveTorque * W / share : 0.0;
    const double D = double(nw) * rig_.radius * rig_.radius * w_.bodies[0].mu() * std::max(W, 1e-9) / w_.bodies[0].vEps();
    omega_ += (drive + soilTorque) / (double(nw) * rig_.inertia / dt + D);
  }
  s.slip = omega_ > 0 ? 1.0 - rig_.speed / (omega_ * rig_.radius) : -1.0;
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
