#pragma once
// Calibration files of the datasets.
#include <Eigen/Geometry>
#include <array>
#include <string>

namespace liraco {

// ORR extrinsics/<sensor>.txt: "x y z roll pitch yaw" (m, rad), the sensor's pose in the
// vehicle frame: T_vehicle_sensor = [Rz(yaw) Ry(pitch) Rx(roll) | (x, y, z)].
Eigen::Isometry3d parse_orr_extrinsic(const std::string& text, const std::string& name);
Eigen::Isometry3d load_orr_extrinsic(const std::string& path);
std::string format_orr_extrinsic(const Eigen::Isometry3d& T_vehicle_sensor);

// Boreas calib/T_a_b.txt: a 4x4 matrix in text, p_a = T_a_b p_b.
Eigen::Isometry3d parse_boreas_transform(const std::string& text, const std::string& name);
Eigen::Isometry3d load_boreas_transform(const std::string& path);
std::string format_boreas_transform(const Eigen::Isometry3d& T);
void write_boreas_transform(const std::string& path, const Eigen::Isometry3d& T);

// RADIATE's config/default-calib.yaml: `lidar_calib: {T: [x, y, z] (m), R: [a, b, c] (deg)}`, the
// LiDAR's place with the radar at the origin. Which axes T is written in is not documented; we
// read it (and R, as roll, pitch, yaw) in our radar axes, after the layout's mount:
// T_radar_lidar = [R_mount Rz(c) Ry(b) Rx(a) | T] (docs/conventions.md gives the evidence).
struct RadiateLidarCalib {
  std::array<double, 3> t_m{};
  std::array<double, 3> rpy_deg{};
};
RadiateLidarCalib parse_radiate_calib_yaml(const std::string& text, const std::string& name);
RadiateLidarCalib load_radiate_calib_yaml(const std::string& path);
std::string format_radiate_calib_yaml(const RadiateLidarCalib& calib);  // what the parser reads back

}  // namespace liraco
