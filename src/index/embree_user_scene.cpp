#include "liraco/index/embree_user_scene.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace liraco {
namespace {

// Errors are checked after the build; this keeps Embree from printing on its own.
void ignore_embree_error(void*, RTCError, const char*) {}

}  // namespace

EmbreeUserScene::EmbreeUserScene(unsigned primitives, void* user, RTCBoundsFunction bounds, RTCPointQueryFunction on_query) {
  device_ = rtcNewDevice("threads=1");
  if (!device_) throw std::runtime_error("Embree: cannot create a device");
  rtcSetDeviceErrorFunction(device_, ignore_embree_error, nullptr);
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  rtcSetGeometryUserPrimitiveCount(geometry, primitives);
  rtcSetGeometryUserData(geometry, user);
  rtcSetGeometryBoundsFunction(geometry, bounds, user);
  rtcSetGeometryPointQueryFunction(geometry, on_query);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  const RTCError error = rtcGetDeviceError(device_);
  if (error != RTC_ERROR_NONE) {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
    throw std::runtime_error("Embree: scene build failed with error " + std::to_string(static_cast<int>(error)));
  }
}

EmbreeUserScene::~EmbreeUserScene() {
  rtcReleaseScene(scene_);
  rtcReleaseDevice(device_);
}

void EmbreeUserScene::query(Query& query, double x, double y, double z, void* state) const {
  RTCPointQuery point{};
  point.x = static_cast<float>(x);
  point.y = static_cast<float>(y);
  point.z = static_cast<float>(z);
  point.radius = 0.0f;
  point.time = 0.0f;
  rtcPointQuery(scene_, &point, &query.context, nullptr, state);
}

void EmbreeUserScene::query_ball(Query& query, double x, double y, double z, double radius, void* state) const {
  RTCPointQuery point{};
  point.x = static_cast<float>(x);
  point.y = static_cast<float>(y);
  point.z = static_cast<float>(z);
  const double rounding = 1e-6 * (1.0 + std::abs(x) + std::abs(y) + std::abs(z));
  point.radius = static_cast<float>((radius + rounding) * (1.0 + 1e-6));
  point.time = 0.0f;
  rtcPointQuery(scene_, &point, &query.context, nullptr, state);
}

}  // namespace liraco
