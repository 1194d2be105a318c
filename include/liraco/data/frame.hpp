#pragma once
// A frame: one radar sweep with the LiDAR scans paired to it, and its ego-motion if known.
#include <optional>
#include <vector>

#include "liraco/data/lidar_scan.hpp"
#include "liraco/data/radar_sweep.hpp"

namespace liraco {

// Constant-velocity ego-motion of the radar over a sweep, in the radar frame.
struct EgoMotion {
  double speed_mps = 0.0;
  double vx_mps = 0.0, vy_mps = 0.0, vz_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

struct Frame {
  RadarSweep radar;
  std::vector<LidarScan> lidar_scans;
  std::optional<EgoMotion> ego_motion;
  bool stationary = false;
};

}  // namespace liraco
