#pragma once
// A SceneMesh committed once into an Embree scene of triangles, then ray-cast by many threads
// (not copyable).
#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <vector>

#include "liraco/synth/scene_mesh.hpp"
#include "liraco/util/embree_scene_owner.hpp"

namespace liraco {

struct RayHit {
  double range_m = 0.0;
  const SurfaceMaterial* material = nullptr;
  Eigen::Vector3d normal;       // unit, facing the ray
  double cos_incidence = 1.0;   // between the ray and the surface normal
};

class SceneRayCaster {
 public:
  explicit SceneRayCaster(const SceneMesh& mesh);  // throws std::runtime_error when Embree fails
  SceneRayCaster(const SceneRayCaster&) = delete;
  SceneRayCaster& operator=(const SceneRayCaster&) = delete;

  // The first hit along a unit direction within max_range_m; false when none.
  bool cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range_m, RayHit& hit) const;

 private:
  std::vector<SurfaceMaterial> materials_;
  std::vector<std::uint32_t> triangle_material_;
  EmbreeSceneOwner owner_;
};

}  // namespace liraco
