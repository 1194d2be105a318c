#pragma once
// A procedural world of axis-aligned boxes on a flat ground (world frame: z up, ground z = 0),
// ray-cast analytically. Test fixture and demo data with exact ground truth.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace liraco {

struct SceneBox {
  Eigen::Vector3d lower_m, upper_m;
  double lidar_reflectivity = 0.5;  // 0..1
  double radar_reflectivity = 0.8;  // 0..1
};

struct BoxScene {
  std::vector<SceneBox> boxes;
  double ground_lidar_reflectivity = 0.2;
  double ground_radar_reflectivity = 0.05;
};

enum class SceneKind { kUrban, kOpenRoad };
SceneKind scene_kind_from_name(const std::string& name);  // throws std::invalid_argument

// A street along +x from x = -60 to route_length_m + 60: facades with set-backs both sides,
// poles, parked cars and walls (urban), or a few sparse posts (open road).
BoxScene make_box_scene(SceneKind kind, double route_length_m, std::uint64_t seed);

struct RayHit {
  double range_m = 0.0;
  double lidar_reflectivity = 0.0;
  double radar_reflectivity = 0.0;
  double cos_incidence = 1.0;
};

// First hit along a unit direction within max_range_m; false when none.
bool cast_ray(const BoxScene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
              double max_range_m, RayHit& hit);

}  // namespace liraco
