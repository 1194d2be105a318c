#include "liraco/synth/scene_ray_caster.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace liraco {
namespace {

void ignore_embree_error(void*, RTCError, const char*) {}

}  // namespace

SceneRayCaster::SceneRayCaster(const SceneMesh& mesh)
    : materials_(mesh.materials()), triangle_material_(mesh.triangle_material()) {
  device_ = rtcNewDevice("threads=1");
  if (!device_) throw std::runtime_error("Embree: cannot create a device");
  rtcSetDeviceErrorFunction(device_, ignore_embree_error, nullptr);
  scene_ = rtcNewScene(device_);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.vertices().size()));
  auto* triangles = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), mesh.triangles().size()));
  if (vertices && triangles) {
    for (std::size_t v = 0; v < mesh.vertices().size(); ++v)
      std::memcpy(vertices + 3 * v, mesh.vertices()[v].data(), 3 * sizeof(float));
    for (std::size_t t = 0; t < mesh.triangles().size(); ++t)
      std::memcpy(triangles + 3 * t, mesh.triangles()[t].data(), 3 * sizeof(unsigned));
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  const RTCError error = rtcGetDeviceError(device_);
  if (error != RTC_ERROR_NONE || !vertices || !triangles) {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
    throw std::runtime_error("Embree: the simulated scene's build failed with error " + std::to_string(static_cast<int>(error)));
  }
}

SceneRayCaster::~SceneRayCaster() {
  rtcReleaseScene(scene_);
  rtcReleaseDevice(device_);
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
  rtcIntersect1(scene_, &context, &ray);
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
