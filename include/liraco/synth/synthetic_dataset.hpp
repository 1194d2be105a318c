#pragma once
// Simulated radar sweeps and LiDAR scans of a BoxScene, written in the real ORR or Boreas
// on-disk layouts so that the very same loaders read them.
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "liraco/data/lidar_scan.hpp"
#include "liraco/data/radar_sweep.hpp"
#include "liraco/geometry/extrinsic.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/synth/box_scene.hpp"

namespace liraco {

struct LidarModel {
  std::string name;
  std::vector<double> elevations_deg;  // relative to the sensor's horizontal plane, up positive
  double azimuth_step_deg = 0.2;
  double rate_hz = 10.0;
  double range_noise_m = 0.02;
  double dropout_probability = 0.03;
  double max_range_m = 120.0;
  bool z_down = false;  // the sensor frame's z axis points down (ORR)
};
LidarModel hdl32e_model();                     // 32 beams, -30.67..+10.67 deg, 20 Hz
// Non-uniform -25..+15 deg, dense near 0 (uniform: evenly spaced, to measure what the dense
// horizon does to the cost), 10 Hz.
LidarModel alpha_prime_model(int beams = 128, bool uniform = false);

struct RadarModel {
  int rows = 400;
  int bins = 3360;
  RangeReading range{0.0596, -0.31, 0.0};
  int first_encoder_count = 7;
  double rate_hz = 4.0;
  double max_range_m = 100.0;  // farther bins hold noise only
  std::uint8_t flag = 0;
  AzimuthReading azimuth_reading = AzimuthReading::kCentre;  // how the loader will read the rows
};
RadarModel cir304h_model();   // Boreas (before 2021-09-21): 0.0596 m, 3360 bins
RadarModel cts350x_model();   // ORR: 0.0432 m, 3768 bins

// The world pose of a sensor at a UNIX time [us]: every radar row and every LiDAR column is cast
// from the pose at its own time, so driving data is distorted as real data is.
using PoseAtTime = std::function<Eigen::Isometry3d(std::int64_t time_us)>;

LidarScan simulate_lidar_scan(const BoxScene& scene, const PoseAtTime& T_world_lidar_at, const LidarModel& model,
                              std::int64_t time_us, std::uint64_t seed);
RadarSweep simulate_radar_sweep(const BoxScene& scene, const PoseAtTime& T_world_radar_at, const RadarModel& model,
                                std::int64_t first_row_time_us, std::uint64_t seed);

struct SyntheticDatasetOptions {
  DatasetLayout layout = DatasetLayout::kBoreas;
  SceneKind scene = SceneKind::kUrban;
  int frames = 8;
  Xi truth_xi{0.0, 0.0, -2.25, 0.0, 0.0, 0.21};  // around the layout's mount
  double frame_spacing_m = 12.0;  // stationary frames along the route
  int lidar_beams = 0;  // 0: the model's own (HDL-32E for ORR, Alpha-Prime for Boreas)
  bool lidar_uniform_beams = false;  // Boreas rig: the Alpha-Prime's beams evenly spaced
  double lidar_azimuth_step_deg = 0.0;  // 0: the model's own
  std::uint64_t seed = 1;
  // Continuous driving (back-to-back sweeps at 4 Hz, LiDAR scans at its rate) when set;
  // otherwise stationary frames at distinct places along the route.
  bool driving = false;
  double speed_mps = 10.0;
  double yaw_rate_degps = 0.0;  // its magnitude: the sign switches every 2 s, weaving along the street
};

// Writes the dataset with ego-motion in the layout's own files. Returns the ground-truth
// T_radar_lidar.
Eigen::Isometry3d write_synthetic_dataset(const std::string& out_dir, const SyntheticDatasetOptions& options);

}  // namespace liraco
