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

double max_displacement_m(const EgoMotion& motion, double dt_max_s) {
  return std::hypot(motion.vx_mps, motion.vy_mps) * std::abs(dt_max_s);
}

}  // namespace liraco
