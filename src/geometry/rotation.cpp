#include "liraco/geometry/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace liraco {

Eigen::Matrix3d rot_x(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rot_y(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d rot_z(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Matrix3d rotation_from_rpy(double roll_rad, double pitch_rad, double yaw_rad) {
  return rot_z(yaw_rad) * rot_y(pitch_rad) * rot_x(roll_rad);
}

RollPitchYaw rpy_from_rotation(const Eigen::Matrix3d& R) {
  RollPitchYaw out;
  out.pitch_rad = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  out.yaw_rad = std::atan2(R(1, 0), R(0, 0));
  out.roll_rad = std::atan2(R(2, 1), R(2, 2));
  return out;
}

}  // namespace liraco
