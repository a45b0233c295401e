#pragma once
// Prescribed motion: a body's pose and twist as functions of time, so that a wheel rolling
// at a fixed slip, a plate dragged sideways and a probe pressed and lifted run without
// dynamics.
#include <Eigen/Geometry>
#include <vector>

#include "engine/body_state.hpp"

namespace scm {

struct Keyframe {
  double time = 0.0;                                                 // [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();                // [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body to world
};

class Trajectory {
 public:
  // From `start`, constant linear velocity [m/s] and angular velocity [rad/s] (world).
  static Trajectory constant(const Pose& start, const Eigen::Vector3d& velocity, const Eigen::Vector3d& omega);
  // Piecewise linear position and slerped orientation between keyframes (sorted by time,
  // at least one); held constant before the first and after the last.
  static Trajectory keyframes(std::vector<Keyframe> keys);
  // Constant velocity and spin, but the reference point's height follows
  // z(t) = max(height, z0 - descent t): a wheel lowered at `descent` [m/s] to a prescribed
  // axle height [m] while it rolls, then held there.
  static Trajectory lowered(const Pose& start, const Eigen::Vector3d& velocity, const Eigen::Vector3d& omega,
                            double height, double descent);

  // Holds the start pose (zero twist) until `delay` [s], then runs as from t = 0.
  Trajectory delayed(double delay) const;

  Pose pose(double t) const;
  Twist twist(double t) const;  // the derivative of pose(t) (right-continuous at keys)

 private:
  bool constant_ = true;
  bool lowered_ = false;
  double height_ = 0.0, descent_ = 0.0;
  double delay_ = 0.0;
  Pose start_;
  Twist twist_;
  std::vector<Keyframe> keys_;
  std::size_t segment(double t) const;  // index k with keys_[k].time <= t < keys_[k+1].time
};

// A wheel of radius r [m] rolling along +x at speed v [m/s] and slip s = 1 - v/(omega r)
// (spin about +y, so the contact point moves backwards when driven): omega = v / (r (1 - s)).
double drivenWheelOmega(double radius, double speed, double slip);

}  // namespace scm
