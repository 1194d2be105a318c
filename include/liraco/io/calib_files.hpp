#pragma once
// Calibration files of the datasets.
#include <Eigen/Geometry>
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

}  // namespace liraco
