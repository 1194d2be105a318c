#pragma once
// Removes ground points: a robust (RANSAC, then least-squares) plane fit per scan, among
// planes whose normal is near the LiDAR's vertical axis, levels the scan; then, in cells of
// `local_cell_m` on that plane, the lowest point is the local ground where it lies within
// `max_local_step_m` of the plane (crowned roads, curbs, pavements and slopes are not one
// plane), and points within `clearance_m` above it are dropped. A cell whose lowest point is
// higher (the ground hidden under a car or a canopy) keeps the plane as its ground. The sensor
// is taken to be at least min_sensor_height_m above the ground.
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "liraco/data/lidar_scan.hpp"

namespace liraco {

struct GroundRemovalOptions {
  bool enabled = true;
  double inlier_distance_m = 0.15;  // RANSAC inlier band
  double clearance_m = 0.3;         // dropped when less than this above the local ground
  double local_cell_m = 2.0;        // the local ground's cells on the plane
  double max_local_step_m = 0.5;    // the local ground lies within this of the plane
  double max_tilt_deg = 20.0;       // plane normal vs the LiDAR z axis
  double min_sensor_height_m = 0.8;  // the ground lies at least this far below the sensor
  double fit_min_range_m = 2.0;
  double fit_max_range_m = 40.0;
  int iterations = 200;
  int max_fit_points = 6000;
  std::uint64_t seed = 1;
  bool operator==(const GroundRemovalOptions&) const = default;
};

struct GroundPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, pointing to the sensor side
  double offset_m = 0.0;                              // signed distance = normal . p + offset
  std::size_t inliers = 0;
};

std::optional<GroundPlane> fit_ground_plane(const LidarScan& scan, const GroundRemovalOptions& options);
// Returns the number of points removed.
std::size_t remove_ground(LidarScan& scan, const GroundRemovalOptions& options);

}  // namespace liraco
