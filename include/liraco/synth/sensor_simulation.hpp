#pragma once
// Simulated LiDAR scans and radar sweeps of a ray-cast scene: every radar row and every LiDAR
// column is cast from the sensor's pose at its own time, so driving data is distorted as real
// data is. Deterministic for a seed, whatever the number of threads.
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>

#include "liraco/data/lidar_scan.hpp"
#include "liraco/data/radar_sweep.hpp"
#include "liraco/synth/scene_ray_caster.hpp"
#include "liraco/synth/sensor_models.hpp"

namespace liraco {

// The world pose of a sensor at a UNIX time [us].
using PoseAtTime = std::function<Eigen::Isometry3d(std::int64_t time_us)>;

// One spin starting half a turn before time_us (the scan's stamp is the middle of its spin),
// the points in the sensor's frame with their times relative to the stamp.
LidarScan simulate_lidar_scan(const SceneRayCaster& scene, const PoseAtTime& T_world_lidar_at, const LidarModel& model,
                              std::int64_t time_us, std::uint64_t seed);

// One sweep of model.rows rows from first_row_time_us, the rows' encoder counts, times and
// 8-bit powers as the sensor writes them.
RadarSweep simulate_radar_sweep(const SceneRayCaster& scene, const PoseAtTime& T_world_radar_at, const RadarModel& model,
                                std::int64_t first_row_time_us, std::uint64_t seed);

}  // namespace liraco
