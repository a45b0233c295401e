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

  top_ = rtcNewScene(device_);
  rtcSetSceneFlags(top_, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry inst = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(inst, mesh_);
  rtcSetGeometryTimeStepCount(inst, 1);
  instance_ = rtcAttachGeometry(top_, inst);
  rtcReleaseGeometry(inst);
  setRotation(Eigen::Matrix3d::Identity());
}

RayCaster::~RayCaster() {
  if (top_) rtcReleaseScene(top_);
  if (mesh_) rtcReleaseScene(mesh_);
  if (device_) rtcReleaseDevice(device_);
}

void RayCaster::setRotation(const Eigen::Matrix3d& R) {
  R_ = R;
  float xfm[12];  // column-major 3x4: rotation columns, then zero translation
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) xfm[3 * c + r] = float(R(r, c));
  xfm[9] = xfm[10] = xfm[11] = 0.f;
  RTCGeometry inst = rtcGetGeometry(top_, instance_);
  rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
  rtcCommitGeometry(inst);
  rtcCommitScene(top_);
}

void RayCaster::castUp(int count, const float* ox, const float* oy, float oz, float tfar,
                       float* t, std::int32_t* prim) const {
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[kPacket];
  for (int k = 0; k < kPacket; ++k) {
    const bool on = k < count;
    valid[k] = on ? -1 : 0;
    rh.ray.org_x[k] = on ? ox[k] : 0.f;
    rh.ray.org_y[k] = on ? oy[k] : 0.f;
    rh.ray.org_z[k] = oz;
    rh.ray.dir_x[k] = 0.f;
    rh.ray.dir_y[k] = 0.f;
    rh.ray.dir_z[k] = 1.f;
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
  rtcIntersect16(valid, top_, &ctx, &rh);
  for (int k = 0; k < count; ++k) {
    const bool hit = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    t[k] = hit ? rh.ray.tfar[k] : kMiss;
    prim[k] = hit ? std::int32_t(rh.hit.primID[k]) : -1;
  }
}

float RayCaster::castUp1(float ox, float oy, float oz, float tfar, std::int32_t* prim) const {
  RTCRayHit rh;
  rh.ray.org_x = ox;
  rh.ray.org_y = oy;
  rh.ray.org_z = oz;
  rh.ray.dir_x = 0.f;
  rh.ray.dir_y = 0.f;
  rh.ray.dir_z = 1.f;
  rh.ray.tnear = 0.f;
  rh.ray.tfar = tfar;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.time = 0.f;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(top_, &ctx, &rh);
  const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  *prim = hit ? std::int32_t(rh.hit.primID) : -1;
  return hit ? rh.ray.tfar : kMiss;
}

Eigen::Vector3d RayCaster::soilNormal(std::int32_t prim) const {
  Eigen::Vector3d n = R_ * localNormals_[std::size_t(prim)];
  return n.z() > 0 ? Eigen::Vector3d(-n) : n;
}

}  // namespace scm::kernels
