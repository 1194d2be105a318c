#pragma once
// The ICP baseline (the LiRaCo paper's): the radar's occupied cells as points at their centres,
// z = 0 in the radar frame, registered to the LiDAR cloud; all six parameters, point-to-point
// (Umeyama) or point-to-plane (Gauss-Newton on the LiDAR's local normals), nearest neighbours
// from nanoflann's kd-tree.
#include <Eigen/Geometry>
#include <vector>

#include "liraco/data/frame.hpp"

namespace liraco {

struct IcpOptions {
  bool point_to_plane = false;
  int iterations = 40;
  double max_distance_m = 2.0;    // correspondences farther than this are dropped ...
  double final_distance_m = 0.5;  // ... shrinking linearly to this by the last iteration
  int normal_neighbours = 10;     // point-to-plane: the LiDAR normals' neighbourhood
  double v_threshold = 50.0;      // radar cells above it are points
  double min_range_m = 0.0;
  double max_range_m = 100.0;
  int max_radar_points_per_frame = 20000;  // every k-th cell when a sweep has more
};

struct IcpResult {
  Eigen::Isometry3d T_radar_lidar = Eigen::Isometry3d::Identity();
  int iterations = 0;
  int correspondences = 0;  // in the last iteration
  double rms_m = 0.0;       // of the last iteration's kept correspondences
};

// The radar's cells above v_threshold at their centres (z = 0), in the radar frame.
std::vector<Eigen::Vector3d> radar_cell_points(const RadarSweep& sweep, const IcpOptions& options);

IcpResult icp_radar_to_lidar(const std::vector<Frame>& frames, const Eigen::Isometry3d& T_initial,
                             const IcpOptions& options);

}  // namespace liraco
