#include "engine/rig.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/motion.hpp"
#include "engine/step.hpp"

namespace scm {

std::vector<RigSample> runRig(const Model& m, World& w, const RigSpec& rig, double dt, int steps,
                              const std::function<void(std::size_t, std::size_t)>& progress) {
  if (w.bodies.empty()) throw std::invalid_argument("rig: no wheel");
  if (!(rig.mass > 0 && rig.gravity > 0 && rig.radius > 0 && rig.zeta >= 0))
    throw std::invalid_argument("rig: mass, gravity and radius must be > 0, zeta >= 0");
  double omega = drivenWheelOmega(rig.radius, rig.speed, rig.slip);
  const double weight = rig.mass * rig.gravity;
  std::vector<RigSample> out;
  out.reserve(std::size_t(steps));
  double z = rig.startZ, vz = 0.0;
  Body& wheel = w.bodies[0];
  Pose pose = wheel.pose();
  Eigen::Quaterniond spin = pose.orientation;
  for (int k = 0; k < steps; ++k) {
    const double t = w.time + dt;
    // Pose at the end of the step, then the contact there.
    pose.position = Eigen::Vector3d(rig.startX + rig.speed * t, pose.position.y(), z);
    spin = Eigen::Quaterniond(Eigen::AngleAxisd(omega * dt, Eigen::Vector3d::UnitY())) * spin;
    pose.orientation = spin;
    wheel.setPose(pose);
    wheel.setTwist({Eigen::Vector3d(rig.speed, 0, vz), Eigen::Vector3d(0, omega, 0)});
    step(m, w, dt);
    const BodyContact& c = w.contacts[0];
    const double Fz = c.contact.total.force.z();
    // Vertical carriage: m z'' = Fz - W(t) - c z', damping implicit (stable at any dt).
    const double W = weight * std::min(1.0, t / std::max(rig.rampTime, 1e-12));
    const double sinkage = std::max(c.maxSinkage, 1e-3);
    const double stiffness = (m.soil.n + 0.5) * std::max(W, 1e-9) / sinkage;
    const double damping = 2.0 * rig.zeta * std::sqrt(stiffness * rig.mass);
    vz = (vz + dt * (Fz - W) / rig.mass) / (1.0 + dt * damping / rig.mass);
    z += dt * vz;
    RigSample s;
    s.time = w.time;
    s.x = pose.position.x();
    s.z = pose.position.z();
    s.drawbarPull = c.contact.total.force.x();
    s.torque = -c.contact.total.moment.y();
    s.verticalForce = Fz;
    s.sinkage = c.maxSinkage;
    if (rig.spin != RigSpin::Prescribed) {
      const double drive = rig.spin == RigSpin::Torque ? rig.driveTorque : 0.0;
      const double D = rig.radius * rig.radius * wheel.mu() * std::max(W, 1e-9) / wheel.vEps();
      omega += (drive + c.contact.total.moment.y()) / (rig.inertia / dt + D);
    }
    s.slip = omega > 0 ? 1.0 - rig.speed / (omega * rig.radius) : -1.0;
    out.push_back(s);
    if (progress) progress(std::size_t(k + 1), std::size_t(steps));
  }
  return out;
}

}  // namespace scm
