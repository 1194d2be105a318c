#include "liraco/util/embree_scene_owner.hpp"

#include <stdexcept>

namespace liraco {
namespace {

void ignore_embree_error(void*, RTCError, const char*) {}

}  // namespace

EmbreeSceneOwner::EmbreeSceneOwner() {
  device_ = rtcNewDevice("threads=1");
  if (!device_) throw std::runtime_error("Embree: cannot create a device");
  rtcSetDeviceErrorFunction(device_, ignore_embree_error, nullptr);
  scene_ = rtcNewScene(device_);
}

EmbreeSceneOwner::~EmbreeSceneOwner() {
  rtcReleaseScene(scene_);
  rtcReleaseDevice(device_);
}

void EmbreeSceneOwner::attach_and_commit(RTCGeometry geometry, const std::string& what) {
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  const RTCError error = rtcGetDeviceError(device_);
  if (error != RTC_ERROR_NONE)
    throw std::runtime_error("Embree: " + what + " failed with error " + std::to_string(static_cast<int>(error)));
}

}  // namespace liraco
