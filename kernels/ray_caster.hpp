#pragma once
// One Embree BVH per mesh, built once in the body frame and never changed after (it belongs to
// the immutable body model); the body's orientation, passed with each cast, turns the rays
// into that frame (nothing is rebuilt or committed per pose). Rays are formed in a
// frame centred on the body's position so float precision does not depend on where the
// body is.
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

struct RTCDeviceTy;
struct RTCSceneTy;

namespace scm::kernels {

// A body's orientation as the casts use it: body-to-world R [-] and, for the rays, world-to-body
// R^T in floats (what an instance transform would do per ray, without a top-level BVH or its
// commit: world +z is the body's R^T e_z).
struct RayRotation {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();    // body to world
  float toBody[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};      // world to body, row-major (R^T)
  RayRotation() = default;
  explicit RayRotation(const Eigen::Matrix3d& r);
};

class RayCaster {
 public:
  static constexpr int kPacket = 16;
  static constexpr float kMiss = std::numeric_limits<float>::infinity();

  // vertices: 3 floats per vertex in the body frame [m]; triangles: 3 indices each.
  RayCaster(const std::vector<float>& vertices, const std::vector<std::uint32_t>& triangles);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // Upward (+z world) rays from origins relative to the body position [m].
  // Writes the hit distance (kMiss if none) and the hit triangle (-1 if none).
  void castUp(const RayRotation& q, int count, const float* ox, const float* oy, float oz, float tfar,
              float* t, std::int32_t* prim) const;  // count <= kPacket, one packet
  float castUp1(const RayRotation& q, float ox, float oy, float oz, float tfar, std::int32_t* prim) const;

  // Unit world normal of triangle `prim`, oriented into the soil (n_z <= 0) since the
  // upward ray meets the body's underside from below.
  Eigen::Vector3d soilNormal(const RayRotation& q, std::int32_t prim) const;

 private:
  RTCDeviceTy* device_ = nullptr;
  RTCSceneTy* mesh_ = nullptr;
  std::vector<Eigen::Vector3d> localNormals_;
};

}  // namespace scm::kernels
