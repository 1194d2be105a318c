#include "liraco/synth/scene_ray_caster.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace liraco {

SceneRayCaster::SceneRayCaster(const SceneMesh& mesh)
    : materials_(mesh.materials()), triangle_material_(mesh.triangle_material()) {
  RTCGeometry geometry = rtcNewGeometry(owner_.device(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.vertices().size()));
  auto* triangles = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), mesh.triangles().size()));
  if (!vertices || !triangles) {
    rtcReleaseGeometry(geometry);
    throw std::runtime_error("Embree: cannot allocate the simulated scene's buffers");
  }
  for (std::size_t v = 0; v < mesh.vertices().size(); ++v)
    std::memcpy(vertices + 3 * v, mesh.vertices()[v].data(), 3 * sizeof(float));
  for (std::size_t t = 0; t < mesh.triangles().size(); ++t)
    std::memcpy(triangles + 3 * t, mesh.triangles()[t].data(), 3 * sizeof(unsigned));
  owner_.attach_and_commit(geometry, "the simulated scene's build");
}

bool SceneRayCaster::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range_m,
                          RayHit& hit) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit ray{};
  ray.ray.org_x = static_cast<float>(origin.x());
  ray.ray.org_y = static_cast<float>(origin.y());
  ray.ray.org_z = static_cast<float>(origin.z());
  ray.ray.dir_x = static_cast<float>(direction.x());
  ray.ray.dir_y = static_cast<float>(direction.y());
  ray.ray.dir_z = static_cast<float>(direction.z());
  ray.ray.tnear = 0.0f;
  ray.ray.tfar = static_cast<float>(max_range_m);
  ray.ray.mask = ~0u;
  ray.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(owner_.scene(), &context, &ray);
  if (ray.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  Eigen::Vector3d normal(ray.hit.Ng_x, ray.hit.Ng_y, ray.hit.Ng_z);
  const double length = normal.norm();
  if (!(length > 0.0)) return false;  // a degenerate triangle
  normal /= length;
  if (normal.dot(direction) > 0.0) normal = -normal;
  hit.range_m = ray.ray.tfar;
  hit.material = &materials_[triangle_material_[ray.hit.primID]];
  hit.normal = normal;
  hit.cos_incidence = -normal.dot(direction);
  return true;
}

}  // namespace liraco
