#include "liraco/synth/box_scene.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "liraco/util/seeded_random.hpp"

namespace liraco {
namespace {

void add_box(BoxScene& scene, Eigen::Vector3d lower, Eigen::Vector3d upper, double lidar, double radar) {
  scene.boxes.push_back({lower, upper, lidar, radar});
}

void add_facades(BoxScene& scene, double x0, double x1, double side, SeededRandom& random) {
  double x = x0;
  while (x < x1) {
    const double length = random.uniform(8.0, 25.0);
    const double setback = random.uniform(7.0, 12.0);
    const double depth = random.uniform(6.0, 12.0);
    const double height = random.uniform(6.0, 20.0);
    const double y_near = side * setback, y_far = side * (setback + depth);
    add_box(scene, {x, std::min(y_near, y_far), 0.0}, {x + length, std::max(y_near, y_far), height},
            random.uniform(0.3, 0.7), random.uniform(0.7, 1.0));
    x += length + random.uniform(1.0, 6.0);
  }
}

void add_street_furniture(BoxScene& scene, double x0, double x1, double side, SeededRandom& random) {
  for (double x = x0; x < x1; x += random.uniform(6.0, 14.0)) {  // poles
    const double y = side * random.uniform(4.5, 6.0);
    add_box(scene, {x, y - 0.12, 0.0}, {x + 0.24, y + 0.12, random.uniform(3.0, 7.0)}, 0.6, 1.0);
  }
  for (double x = x0; x < x1; x += random.uniform(7.0, 20.0)) {  // parked cars, vans and trucks
    const double y = side * random.uniform(3.0, 3.8);
    const double kind = random.uniform01();
    const double height = kind < 0.5 ? random.uniform(1.4, 1.6) : kind < 0.85 ? random.uniform(1.9, 2.6) : random.uniform(2.8, 3.4);
    const double length = kind < 0.5 ? 4.4 : kind < 0.85 ? 5.5 : 8.0;
    add_box(scene, {x, y - 0.95, 0.15}, {x + length, y + 0.95, height}, 0.8, 1.0);
    x += length;
  }
}

// Structure whose top or bottom edge lies near the radar's height (~2 m): hedges, fences and
// tree canopies. Full-height walls look the same under any small tilt; these edges are what
// make roll and pitch observable.
void add_edges_near_radar_height(BoxScene& scene, double x0, double x1, double side, SeededRandom& random) {
  for (double x = x0; x < x1; x += random.uniform(10.0, 30.0)) {  // hedges and fences along the pavement
    const double y = side * random.uniform(6.0, 7.0);
    const double length = random.uniform(4.0, 15.0);
    const bool hedge = random.uniform01() < 0.5;
    add_box(scene, {x, y - (hedge ? 0.5 : 0.05), 0.0}, {x + length, y + (hedge ? 0.5 : 0.05), random.uniform(1.5, 2.6)},
            hedge ? 0.4 : 0.6, hedge ? 0.35 : 0.9);
    x += length;
  }
  for (double x = x0; x < x1; x += random.uniform(8.0, 20.0)) {  // trees: trunk and a raised canopy
    const double y = side * random.uniform(4.8, 5.8);
    add_box(scene, {x - 0.15, y - 0.15, 0.0}, {x + 0.15, y + 0.15, 3.0}, 0.5, 0.5);
    const double radius = random.uniform(1.2, 2.5), bottom = random.uniform(2.0, 3.2);
    add_box(scene, {x - radius, y - radius, bottom}, {x + radius, y + radius, bottom + random.uniform(2.0, 4.0)}, 0.35, 0.3);
  }
}

}  // namespace

SceneKind scene_kind_from_name(const std::string& name) {
  if (name == "urban") return SceneKind::kUrban;
  if (name == "open-road") return SceneKind::kOpenRoad;
  throw std::invalid_argument("unknown scene '" + name + "' (expected urban or open-road)");
}

BoxScene make_box_scene(SceneKind kind, double route_length_m, std::uint64_t seed) {
  BoxScene scene;
  SeededRandom random(seed);
  const double x0 = -60.0, x1 = route_length_m + 60.0;
  if (kind == SceneKind::kUrban) {
    for (double side : {-1.0, 1.0}) {
      add_facades(scene, x0, x1, side, random);
      add_street_furniture(scene, x0, x1, side, random);
      add_edges_near_radar_height(scene, x0, x1, side, random);
    }
    return scene;
  }
  for (double x = x0; x < x1; x += random.uniform(40.0, 80.0)) {  // sparse posts only
    const double y = (random.uniform01() < 0.5 ? -1.0 : 1.0) * random.uniform(5.0, 9.0);
    add_box(scene, {x, y - 0.1, 0.0}, {x + 0.2, y + 0.1, 1.2}, 0.5, 0.9);
  }
  return scene;
}

bool cast_ray(const BoxScene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
              double max_range_m, RayHit& hit) {
  double best = max_range_m;
  bool found = false;
  if (direction.z() < -1e-9) {  // the ground z = 0
    const double t = -origin.z() / direction.z();
    if (t > 0.0 && t < best) {
      best = t;
      found = true;
      hit = {t, scene.ground_lidar_reflectivity, scene.ground_radar_reflectivity, -direction.z()};
    }
  }
  for (const SceneBox& box : scene.boxes) {
    double t_near = 0.0, t_far = best;
    int axis_near = -1;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(direction[a]) < 1e-12) {
        if (origin[a] < box.lower_m[a] || origin[a] > box.upper_m[a]) t_near = t_far + 1.0;
        continue;
      }
      double t0 = (box.lower_m[a] - origin[a]) / direction[a];
      double t1 = (box.upper_m[a] - origin[a]) / direction[a];
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > t_near) {
        t_near = t0;
        axis_near = a;
      }
      t_far = std::min(t_far, t1);
    }
    if (axis_near < 0 || t_near > t_far || t_near >= best) continue;
    best = t_near;
    found = true;
    hit = {t_near, box.lidar_reflectivity, box.radar_reflectivity, std::abs(direction[axis_near])};
  }
  return found;
}

}  // namespace liraco
