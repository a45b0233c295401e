#include "scenarios/motion.hpp"

#include <algorithm>
#include <stdexcept>

namespace scm {

Trajectory Trajectory::constant(const Pose& start, const Eigen::Vector3d& velocity, const Eigen::Vector3d& omega) {
  Trajectory tr;
  tr.constant_ = true;
  tr.start_ = start;
  tr.twist_ = {velocity, omega};
  return tr;
}

Trajectory Trajectory::lowered(const Pose& start, const Eigen::Vector3d& velocity, const Eigen::Vector3d& omega,
                               double height, double descent) {
  if (!(descent > 0)) throw std::invalid_argument("descent speed must be > 0");
  Trajectory tr = constant(start, Eigen::Vector3d(velocity.x(), velocity.y(), 0.0), omega);
  tr.lowered_ = true;
  tr.height_ = height;
  tr.descent_ = descent;
  return tr;
}

Trajectory Trajectory::keyframes(std::vector<Keyframe> keys) {
  if (keys.empty()) throw std::invalid_argument("a keyframe trajectory needs at least one keyframe");
  for (std::size_t k = 1; k < keys.size(); ++k)
    if (!(keys[k].time > keys[k - 1].time)) throw std::invalid_argument("keyframe times must increase");
  Trajectory tr;
  tr.constant_ = false;
  tr.keys_ = std::move(keys);
  for (auto& k : tr.keys_) k.orientation.normalize();
  return tr;
}

std::size_t Trajectory::segment(double t) const {
  const auto it = std::upper_bound(keys_.begin(), keys_.end(), t,
                                   [](double v, const Keyframe& k) { return v < k.time; });
  return std::size_t(std::max<std::ptrdiff_t>(0, it - keys_.begin() - 1));
}

Trajectory Trajectory::delayed(double delay) const {
  Trajectory tr = *this;
  tr.delay_ = delay;
  return tr;
}

Pose Trajectory::pose(double t) const {
  t = std::max(0.0, t - delay_);
  if (constant_) {
    Pose p = start_;
    p.position += twist_.linear * t;
    const Eigen::Vector3d turn = twist_.angular * t;
    if (turn.norm() > 0) p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(turn.norm(), turn.normalized())) * p.orientation;
    if (lowered_) p.position.z() = std::max(height_, start_.position.z() - descent_ * t);
    return p;
  }
  if (t <= keys_.front().time) return {keys_.front().position, keys_.front().orientation};
  if (t >= keys_.back().time) return {keys_.back().position, keys_.back().orientation};
  const std::size_t k = segment(t);
  const Keyframe &a = keys_[k], &b = keys_[k + 1];
  const double u = (t - a.time) / (b.time - a.time);
  return {a.position + u * (b.position - a.position), a.orientation.slerp(u, b.orientation)};
}

Twist Trajectory::twist(double t) const {
  if (t < delay_) return {};
  t -= delay_;
  if (constant_) {
    Twist tw = twist_;
    if (lowered_ && start_.position.z() - descent_ * t > height_) tw.linear.z() = -descent_;
    return tw;
  }
  if (keys_.size() < 2 || t < keys_.front().time || t >= keys_.back().time) return {};
  const std::size_t k = segment(t);
  const Keyframe &a = keys_[k], &b = keys_[k + 1];
  const double dt = b.time - a.time;
  // Slerp turns at a constant rate about a fixed axis: omega = angle axis / dt (world).
  const Eigen::AngleAxisd turn(b.orientation * a.orientation.conjugate());
  double angle = turn.angle();
  Eigen::Vector3d axis = turn.axis();
  if (angle > M_PI) {
    angle = 2 * M_PI - angle;
    axis = -axis;
  }
  return {(b.position - a.position) / dt, axis * (angle / dt)};
}

double drivenWheelOmega(double radius, double speed, double slip) {
  if (!(radius > 0) || !(slip < 1)) throw std::invalid_argument("wheel: radius > 0 and slip < 1 required");
  return speed / (radius * (1.0 - slip));
}

}  // namespace scm
