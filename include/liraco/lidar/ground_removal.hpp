#pragma once
// Removes ground points: a robust (RANSAC, then least-squares) plane fit per scan, among
// planes whose normal is near the LiDAR's vertical axis; points within `clearance_m` above the
// plane, and all below it, are dropped. The sensor is taken to be above the ground.
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "liraco/data/lidar_scan.hpp"

namespace liraco {

struct GroundRemovalOptions {
  bool enabled = true;
  double inlier_distance_m = 0.15;  // RANSAC inlier band
  double clearance_m = 0.3;         // dropped when less than this above the plane
  double max_tilt_deg = 20.0;       // plane normal vs the LiDAR z axis
  double fit_min_range_m = 2.0;
  double fit_max_range_m = 40.0;
  int iterations = 200;
  int max_fit_points = 6000;
  std::uint64_t seed = 1;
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
