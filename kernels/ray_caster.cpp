#include "kernels/ray_caster.hpp"

#include <embree3/rtcore.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace scm::kernels {

RayCaster::RayCaster(const std::vector<float>& vertices, const std::vector<std::uint32_t>& triangles) {
  device_ = rtcNewDevice("threads=0");
  if (!device_) throw std::runtime_error("embree: cannot create device");
  mesh_ = rtcNewScene(device_);
  // Watertight intersection: a ray through a shared edge or vertex (a grid node right under
  // a mesh vertex, common with generated meshes) must hit one of the triangles, not slip
  // through the crack between them.
  rtcSetSceneFlags(mesh_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(mesh_, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  const std::size_t nv = vertices.size() / 3, nt = triangles.size() / 3;
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                         RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  std::memcpy(vb, vertices.data(), nv * 3 * sizeof(float));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                            RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
  std::memcpy(ib, triangles.data(), nt * 3 * sizeof(unsigned));
  rtcCommitGeometry(geom);
  rtcAttachGeometry(mesh_, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(mesh_);

  localNormals_.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = triangles[3 * t + k];
      p[k] = {vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]};
    }
    Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double len = n.norm();
    localNormals_[t] = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d(0, 0, -1);
  }
}

RayCaster::~RayCaster() {
  if (mesh_) rtcReleaseScene(mesh_);
  if (device_) rtcReleaseDevice(device_);
}

RayRotation::RayRotation(const Eigen::Matrix3d& r) : R(r) {
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) toBody[3 * i + c] = float(r(c, i));
}

void RayCaster::castUp(const RayRotation& q, int count, const float* ox, const float* oy, float oz, float tfar,
                       float* t, std::int32_t* prim) const {
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[kPacket];
  const float* Q = q.toBody;
  for (int k = 0; k < kPacket; ++k) {
    const bool on = k < count;
    valid[k] = on ? -1 : 0;
    const float x = on ? ox[k] : 0.f, y = on ? oy[k] : 0.f;
    rh.ray.org_x[k] = Q[0] * x + Q[1] * y + Q[2] * oz;
    rh.ray.org_y[k] = Q[3] * x + Q[4] * y + Q[5] * oz;
    rh.ray.org_z[k] = Q[6] * x + Q[7] * y + Q[8] * oz;
    rh.ray.dir_x[k] = Q[2];
    rh.ray.dir_y[k] = Q[5];
    rh.ray.dir_z[k] = Q[8];
    rh.ray.tnear[k] = 0.f;
    rh.ray.tfar[k] = tfar;
    rh.ray.mask[k] = 0xFFFFFFFFu;
    rh.ray.time[k] = 0.f;
    rh.ray.flags[k] = 0;
    rh.ray.id[k] = unsigned(k);
    rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid, mesh_, &ctx, &rh);
  for (int k = 0; k < count; ++k) {
    const bool hit = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    t[k] = hit ? rh.ray.tfar[k] : kMiss;
    prim[k] = hit ? std::int32_t(rh.hit.primID[k]) : -1;
  }
}

float RayCaster::castUp1(const RayRotation& q, float ox, float oy, float oz, float tfar, std::int32_t* prim) const {
  RTCRayHit rh;
  const float* Q = q.toBody;
  rh.ray.org_x = Q[0] * ox + Q[1] * oy + Q[2] * oz;
  rh.ray.org_y = Q[3] * ox + Q[4] * oy + Q[5] * oz;
  rh.ray.org_z = Q[6] * ox + Q[7] * oy + Q[8] * oz;
  rh.ray.dir_x = Q[2];
  rh.ray.dir_y = Q[5];
  rh.ray.dir_z = Q[8];
  rh.ray.tnear = 0.f;
  rh.ray.tfar = tfar;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.time = 0.f;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(mesh_, &ctx, &rh);
  const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  *prim = hit ? std::int32_t(rh.hit.primID) : -1;
  return hit ? rh.ray.tfar : kMiss;
}

Eigen::Vector3d RayCaster::soilNormal(const RayRotation& q, std::int32_t prim) const {
  Eigen::Vector3d n = q.R * localNormals_[std::size_t(prim)];
  return n.z() > 0 ? Eigen::Vector3d(-n) : n;
}

}  // namespace scm::kernels
