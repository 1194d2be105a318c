#include "liraco/motion/planar_motion.hpp"

#include <cmath>

namespace liraco {

Eigen::Isometry3d radar_pose_after(const EgoMotion& motion, double dt_s) {
  const double w = motion.yaw_rate_radps, theta = w * dt_s;
  // sin(theta)/w and (1 - cos(theta))/w, by series where w is tiny.
  const double a = std::abs(theta) < 1e-6 ? dt_s * (1.0 - theta * theta / 6.0) : std::sin(theta) / w;
  const double b = std::abs(theta) < 1e-6 ? dt_s * theta * 0.5 : (1.0 - std::cos(theta)) / w;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() =
      Eigen::Vector3d(a * motion.vx_mps - b * motion.vy_mps, b * motion.vx_mps + a * motion.vy_mps, 0.0);
  return T;
}

EgoMotion twist_from_relative_pose(double x_m, double y_m, double yaw_rad, double dt_s) {
  // t = V(theta) v dt with V = [[a, -b], [b, a]], a = sin(theta)/theta, b = (1 - cos(theta))/theta.
  const double theta = yaw_rad;
  const double a = std::abs(theta) < 1e-6 ? 1.0 - theta * theta / 6.0 : std::sin(theta) / theta;
  const double b = std::abs(theta) < 1e-6 ? 0.5 * theta : (1.0 - std::cos(theta)) / theta;
  const double determinant = a * a + b * b;
  EgoMotion motion;
  motion.vx_mps = (a * x_m + b * y_m) / determinant / dt_s;
  motion.vy_mps = (-b * x_m + a * y_m) / determinant / dt_s;
  motion.yaw_rate_radps = theta / dt_s;
  motion.speed_mps = std::hypot(motion.vx_mps, motion.vy_mps);
  return motion;
}

}  // namespace liraco
