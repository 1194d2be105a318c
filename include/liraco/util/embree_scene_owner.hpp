#pragma once
// One Embree scene on its building thread's device (shared by that thread's scenes): created silenced (errors are checked after the build, so
// Embree never prints on its own), committed with one check, released together. The indexes'
// user geometry and the simulator's triangles both live in one of these. Not copyable.
#include <embree3/rtcore.h>

#include <string>

namespace liraco {

class EmbreeSceneOwner {
 public:
  EmbreeSceneOwner();  // throws std::runtime_error when Embree cannot create a device or scene
  ~EmbreeSceneOwner();
  EmbreeSceneOwner(const EmbreeSceneOwner&) = delete;
  EmbreeSceneOwner& operator=(const EmbreeSceneOwner&) = delete;

  RTCDevice device() const { return device_; }
  RTCScene scene() const { return scene_; }
  // Commits `geometry`, attaches it (the scene keeps its own reference), commits the scene and
  // throws std::runtime_error naming `what` when Embree reported any error.
  void attach_and_commit(RTCGeometry geometry, const std::string& what);

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace liraco
