// SPDX-License-Identifier: GPL-3.0-or-later
#include "embree/scenes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ballmesh::detail::embree {

Scenes::~Scenes() {
  if (mesh) rtcReleaseScene(mesh);
  if (spheres) rtcReleaseScene(spheres);
  if (device) rtcReleaseDevice(device);
}

Status build_scenes(const std::vector<Ball>& balls, const std::vector<Vec3>& positions,
                    const std::vector<std::uint32_t>& triangles, Scenes& out) {
  out.device = rtcNewDevice(nullptr);
  if (!out.device) return {StatusCode::Internal, "Embree: cannot create a device"};
  out.spheres = rtcNewScene(out.device);
  {
    RTCGeometry g = rtcNewGeometry(out.device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* vb = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), balls.size()));
    if (!vb) {
      rtcReleaseGeometry(g);
      return {StatusCode::OutOfMemory, "Embree: cannot allocate the balls"};
    }
    for (std::size_t i = 0; i < balls.size(); ++i) {
      vb[4 * i] = float(balls[i].c.x);
      vb[4 * i + 1] = float(balls[i].c.y);
      vb[4 * i + 2] = float(balls[i].c.z);
      vb[4 * i + 3] = float(balls[i].r);
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(out.spheres, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(out.spheres);
  if (!triangles.empty()) {
    out.mesh = rtcNewScene(out.device);
    rtcSetSceneFlags(out.mesh, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry g = rtcNewGeometry(out.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), positions.size()));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(unsigned), triangles.size() / 3));
    if (!vb || !ib) {
      rtcReleaseGeometry(g);
      return {StatusCode::OutOfMemory, "Embree: cannot allocate the mesh"};
    }
    for (std::size_t v = 0; v < positions.size(); ++v)
      for (int k = 0; k < 3; ++k) vb[3 * v + k] = float(positions[v][k]);
    std::copy(triangles.begin(), triangles.end(), ib);
    rtcCommitGeometry(g);
    rtcAttachGeometry(out.mesh, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(out.mesh);
  }
  if (rtcGetDeviceError(out.device) != RTC_ERROR_NONE)
    return {StatusCode::Internal, "Embree reported an error building the scenes"};
  return Status::success();
}

Hit first_hit(RTCScene scene, const Vec3& o, const Vec3& d, double tnear) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = float(o.x);
  rh.ray.org_y = float(o.y);
  rh.ray.org_z = float(o.z);
  rh.ray.dir_x = float(d.x);
  rh.ray.dir_y = float(d.y);
  rh.ray.dir_z = float(d.z);
  rh.ray.tnear = float(tnear);
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;  // Debian's Embree has ray masks on: 0 would miss everything
  rh.ray.flags = 0;
  rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &ctx, &rh);
  Hit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.hit = true;
  h.t = rh.ray.tfar;
  h.prim = rh.hit.primID;
  h.normal = glm::normalize(Vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
  return h;
}

namespace {

struct ClosestQuery {
  const std::vector<Vec3>* positions;
  const std::vector<std::uint32_t>* triangles;
  Vec3 p;
  double best2;
};

bool closest_callback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<ClosestQuery*>(args->userPtr);
  const std::uint32_t* f = &(*q->triangles)[3 * std::size_t(args->primID)];
  const auto& P = *q->positions;
  const Vec3 c = closest_on_triangle(q->p, P[f[0]], P[f[1]], P[f[2]]);
  const double d2 = glm::dot(c - q->p, c - q->p);
  if (d2 < q->best2) {
    q->best2 = d2;
    args->query->radius = float(std::sqrt(d2));
    return true;
  }
  return false;
}

}  // namespace

double distance_to_mesh(RTCScene scene, const std::vector<Vec3>& positions,
                        const std::vector<std::uint32_t>& triangles, const Vec3& p) {
  RTCPointQuery query;
  query.x = float(p.x);
  query.y = float(p.y);
  query.z = float(p.z);
  query.time = 0;
  query.radius = std::numeric_limits<float>::infinity();
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  ClosestQuery q{&positions, &triangles, p, HUGE_VAL};
  rtcPointQuery(scene, &query, &ctx, closest_callback, &q);
  return std::sqrt(q.best2);
}


std::uint64_t crossings(RTCScene scene, const Vec3& o, const Vec3& d, double eps) {
  std::uint64_t n = 0;
  double t = 0;
  for (int guard = 0; guard < 1 << 16; ++guard) {
    const Hit h = first_hit(scene, o, d, t);
    if (!h.hit) break;
    ++n;
    t = std::max(h.t, t) + eps;
  }
  return n;
}

}  // namespace ballmesh::detail::embree
