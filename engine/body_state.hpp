#pragma once
// The moving half of a rigid contact body, kept in the World: the pose and twist whoever
// drives the body sets (a prescribed motion, a rig, the C++ API), and what the kinematics
// stage (stage_kinematics.cpp), the first stage of every step, derives from them and the
// body model: the clusters' boxes in the world, the body's bounds and its rays' frame.
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "engine/body_model.hpp"
#include "kernels/footprint.hpp"

namespace scm {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();                // reference point, world [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body to world
};

struct Twist {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();   // of the reference point [m/s]
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();  // [rad/s]
};

class BodyState {
 public:
  const Pose& pose() const { return pose_; }
  const Twist& twist() const { return twist_; }
  // Only stores them (the orientation normalised); the next kinematics stage moves the bounds.
  void setPose(const Pose& p) {
    pose_ = p;
    pose_.orientation.normalize();
  }
  void setTwist(const Twist& t) { twist_ = t; }

  // Derived by the last kinematics stage: world-space axis-aligned bounds of the posed mesh
  // [m] (the union of its clusters').
  Eigen::Vector3d worldLower() const { return lo_; }
  Eigen::Vector3d worldUpper() const { return hi_; }
  // The horizontal bounds of the parts of the body that reach below the soil's highest
  // [m]: the only place where it can press soil. zcut(xlo, ylo, xhi, yhi) gives the height
  // the soil can reach over a box [m]; each cluster's turned box is cut at the height over
  // its own footprint, so a wheel's window is the part of the rim below it. False when no
  // part reaches below. zcut must not decrease as the box grows (the highest over a box).
  template <class ZCut>
  bool boundsBelow(ZCut&& zcut, Eigen::Vector2d& lo, Eigen::Vector2d& hi) const {
    lo = Eigen::Vector2d::Constant(1e300);
    hi = Eigen::Vector2d::Constant(-1e300);
    // The cut over the whole body bounds every cluster's: a cluster whose box starts above it
    // (by more than a rounding of the cut) is above its own cut too and needs no cut of its
    // own. A wheel's upper half, a DEM base's cut at a fraction of the cost.
    const double zAll = zcut(lo_.x(), lo_.y(), hi_.x(), hi_.y());
    const double skipAbove = zAll + 1e-9 * (1.0 + std::abs(zAll));
    bool any = false;
    for (std::size_t c = 0; c < boxes_.size(); ++c) {
      const BodyModel::Box& b = boxes_[c];
      if (b.lo.z() >= skipAbove) continue;
      const double z = zcut(b.lo.x(), b.lo.y(), b.hi.x(), b.hi.y());
      if (!(b.lo.z() < z)) continue;
      any = true;
      clipBelow(c, z, lo, hi);
    }
    return any;
  }
  // Where the rays start and end and how they turn into the body frame.
  kernels::RayFrame rayFrame() const;
  // Per cluster of the body model: its turned box's world bounds [m].
  const std::vector<BodyModel::Box>& clusterBoxes() const { return boxes_; }

 private:
  friend void kinematics(const BodyModel& model, BodyState& state);
  // Grows [lo, hi] by the horizontal bounds of cluster c's turned box below height z.
  void clipBelow(std::size_t c, double z, Eigen::Vector2d& lo, Eigen::Vector2d& hi) const;

  Pose pose_;
  Twist twist_;
  std::vector<BodyModel::Box> boxes_;          // per cluster: its turned box's bounds, world [m]
  std::vector<Eigen::Vector3d> centres_;       // per cluster: its box's centre, world [m]
  std::vector<Eigen::Matrix3d> axes_;          // per cluster: its box's half-axes as columns, world [m]
  kernels::RayRotation rotation_;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero(), hi_ = Eigen::Vector3d::Zero();
};

// The kinematics stage for one body (stage_kinematics.cpp): turns the body model's cluster
// boxes by the state's pose into the world and sets the bounds and the rays' rotation. No BVH
// work: the BVH stays in the body frame.
void kinematics(const BodyModel& model, BodyState& state);

// World vertices and normals of the posed mesh (the columns method), into reused buffers.
void worldVertices(const BodyModel& model, const BodyState& state, std::vector<Eigen::Vector3d>& v,
                   std::vector<Eigen::Vector3d>& n);

}  // namespace scm
