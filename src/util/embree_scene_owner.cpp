#include "liraco/util/embree_scene_owner.hpp"

#include <stdexcept>

namespace liraco {
namespace {

void ignore_embree_error(void*, RTCError, const char*) {}

// One device per building thread, shared by the scenes it builds: a device's scenes must not be
// committed from several application threads at once (rtcCommitScene), and Embree gives every
// device a thread-local-storage key, so a device per scene failed past ~1000 scenes alive (a
// 1000-sweep drive's posed frusta beside a model variant's). Each scene holds a reference.
RTCDevice thread_device() {
  struct Holder {
    RTCDevice device = nullptr;
    ~Holder() {
      if (device) rtcReleaseDevice(device);
    }
  };
  thread_local Holder holder;
  if (!holder.device) {
    holder.device = rtcNewDevice("threads=1");
    if (!holder.device) throw std::runtime_error("Embree: cannot create a device");
    rtcSetDeviceErrorFunction(holder.device, ignore_embree_error, nullptr);
  }
  return holder.device;
}

}  // namespace

EmbreeSceneOwner::EmbreeSceneOwner() {
  device_ = thread_device();
  rtcRetainDevice(device_);
  scene_ = rtcNewScene(device_);
  if (!scene_) {
    rtcReleaseDevice(device_);
    throw std::runtime_error("Embree: cannot create a scene");
  }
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
