#pragma once
// A rigid contact body (spec §2): mesh in its own frame, pose and twist in the world, and
// the Embree BVH built once for its mesh.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "engine/mesh.hpp"
#include "kernels/footprint.hpp"
#include "kernels/ray_caster.hpp"
#include "kernels/surface_mesh.hpp"

namespace scm {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();                // reference point, world [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body to world
};

struct Twist {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();   // of the reference point [m/s]
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();  // [rad/s]
};

class Body {
 public:
  Body(std::string name, TriangleMesh mesh, double mu, double vEps);

  const std::string& name() const { return name_; }
  const TriangleMesh& mesh() const { return mesh_; }
  const kernels::RayCaster& caster() const { return *caster_; }
  const Pose& pose() const { return pose_; }
  const Twist& twist() const { return twist_; }
  double mu() const { return mu_; }      // body-soil friction coefficient [-]
  double vEps() const { return vEps_; }  // friction regularisation speed [m/s]

  void setPose(const Pose& p);  // turns the cluster boxes and the rays' frame (no BVH work)
  void setTwist(const Twist& t) { twist_ = t; }

  // World-space axis-aligned bounds of the posed mesh [m] (the union of its clusters').
  Eigen::Vector3d worldLower() const { return lo_; }
  Eigen::Vector3d worldUpper() const { return hi_; }
  // The horizontal bounds of the parts of the body that reach below the soil's highest
  // [m]: the only place where it can press soil. zcut(xlo, ylo, xhi, yhi) gives the height
  // the soil can reach over a box [m]; each cluster's turned box is cut at the height over
  // its own footprint, so a wheel's window is the part of the rim below it. False when no
  // part reaches below.
  template <class ZCut>
  bool boundsBelow(ZCut&& zcut, Eigen::Vector2d& lo, Eigen::Vector2d& hi) const {
    lo = Eigen::Vector2d::Constant(1e300);
    hi = Eigen::Vector2d::Constant(-1e300);
    bool any = false;
    for (std::size_t c = 0; c < worldBoxes_.size(); ++c) {
      const Box& b = worldBoxes_[c];
      const double z = zcut(b.lo.x(), b.lo.y(), b.hi.x(), b.hi.y());
      if (!(b.lo.z() < z)) continue;
      any = true;
      clipBelow(c, z, lo, hi);
    }
    return any;
  }
  kernels::RayFrame rayFrame() const;
  const kernels::SurfaceMesh& surface() const { return surface_; }

  // World vertices and normals of the posed mesh (the columns method), into reused buffers.
  void worldVertices(std::vector<Eigen::Vector3d>& v, std::vector<Eigen::Vector3d>& n) const;

 private:
  // A box per spatially compact cluster of triangles, in the body frame (built once) and
  // in the world (moved with the pose): cheap bounds that stay tight as the body turns.
  struct Box {
    Eigen::Vector3d lo, hi;
  };
  std::string name_;
  TriangleMesh mesh_;
  kernels::SurfaceMesh surface_;
  // Grows [lo, hi] by the horizontal bounds of cluster c's turned box below height z.
  void clipBelow(std::size_t c, double z, Eigen::Vector2d& lo, Eigen::Vector2d& hi) const;
  std::vector<Box> localBoxes_, worldBoxes_;
  std::vector<Eigen::Vector3d> worldCentres_;  // per cluster: its box's centre, world [m]
  std::vector<Eigen::Matrix3d> worldAxes_;     // per cluster: its box's half-axes as columns, world [m]
  std::vector<Eigen::Vector3d> localNormals_;
  std::unique_ptr<kernels::RayCaster> caster_;
  Pose pose_;
  Twist twist_;
  double mu_, vEps_;
  Eigen::Vector3d lo_, hi_;
};

}  // namespace scm
