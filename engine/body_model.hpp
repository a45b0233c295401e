#pragma once
// The immutable half of a rigid contact body (docs/equations.md §2), kept in the Model: its mesh in
// its own frame, the Embree BVH built once for it, the clusters' boxes, and the body-soil
// friction. Where the body is and how it moves is its BodyState in the World.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "engine/mesh.hpp"
#include "engine/soil.hpp"
#include "kernels/ray_caster.hpp"
#include "kernels/surface_mesh.hpp"

namespace scm {

class BodyModel {
 public:
  // mu: body-soil friction coefficient [-]; vEps: friction regularisation speed [m/s].
  BodyModel(std::string name, TriangleMesh mesh, double mu, double vEps);

  // An axis-aligned box in the body frame [m].
  struct Box {
    Eigen::Vector3d lo, hi;
  };

  const std::string& name() const { return name_; }
  const TriangleMesh& mesh() const { return mesh_; }
  const kernels::RayCaster& caster() const { return *caster_; }
  const kernels::SurfaceMesh& surface() const { return surface_; }
  double mu() const { return mu_; }      // [-]
  // With a soil map: true when the body's friction is each soil's tan(phi) (no mu given), so
  // that it changes with the soil it presses; false: mu() on every soil.
  bool muOfSoil() const { return muOfSoil_; }
  void setMuOfSoil(bool on) { muOfSoil_ = on; }
  double muOn(const Soil& s) const;  // the friction coefficient on soil s [-]
  double vEps() const { return vEps_; }  // [m/s]
  // A box per spatially compact cluster of triangles (Morton order of their centroids): cheap
  // bounds that stay tight as the body turns (the kinematics stage turns them).
  const std::vector<Box>& clusterBoxes() const { return clusterBoxes_; }
  // A sphere in the body frame that holds every vertex (centre [m], radius [m]): bounds that
  // need no turning, for a first look at which bodies may meet.
  const Eigen::Vector3d& boundCentre() const { return boundCentre_; }
  double boundRadius() const { return boundRadius_; }
  const std::vector<Eigen::Vector3d>& vertexNormals() const { return vertexNormals_; }  // body frame
  // Cluster c's triangles: clusterTriangles()[clusterBegin()[c] .. clusterBegin()[c + 1]).
  const std::vector<std::uint32_t>& clusterTriangles() const { return clusterTriangles_; }
  const std::vector<std::uint32_t>& clusterBegin() const { return clusterBegin_; }
  // Per triangle: its unit normal in the body frame, pointing out of the body (the winding's,
  // turned round for the whole mesh when its signed volume is negative).
  const std::vector<Eigen::Vector3d>& faceNormals() const { return faceNormals_; }
  // Per cluster: a cone that holds its triangles' normals (unit axis, half-angle [rad]), so that
  // a pose can rule a cluster out of holding any near-vertical face without looking at each.
  struct NormalCone {
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    double halfAngle = 3.2;  // > pi: every direction
  };
  const std::vector<NormalCone>& clusterCones() const { return clusterCones_; }
  // faceNormals() in the order of clusterTriangles(), in float: a contiguous stream for the
  // per-step test of which faces are near vertical.
  const std::vector<Eigen::Vector3f>& clusterNormals() const { return clusterNormals_; }

 private:
  std::string name_;
  TriangleMesh mesh_;
  kernels::SurfaceMesh surface_;
  std::vector<Box> clusterBoxes_;
  Eigen::Vector3d boundCentre_ = Eigen::Vector3d::Zero();
  double boundRadius_ = 0.0;
  std::vector<Eigen::Vector3d> vertexNormals_;
  std::vector<std::uint32_t> clusterTriangles_, clusterBegin_;
  std::vector<Eigen::Vector3d> faceNormals_;
  std::vector<NormalCone> clusterCones_;
  std::vector<Eigen::Vector3f> clusterNormals_;
  std::shared_ptr<const kernels::RayCaster> caster_;  // never changed after the build: copies share it
  double mu_, vEps_;
  bool muOfSoil_ = false;
};

}  // namespace scm
