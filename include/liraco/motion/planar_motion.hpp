#pragma once
// Constant-velocity (twist) ego-motion of the radar over a sweep: planar, in the radar frame.
//
// The radar moves with body velocity (vx, vy) [m/s] and yaw rate w [rad/s] about its own z
// axis, all constant over the sweep. Vertical motion, roll and pitch rates are not modelled
// (a car on a road; the datasets' z rates are noise at this scale).
#include <Eigen/Geometry>

#include "liraco/data/frame.hpp"

namespace liraco {

// T_{t0 <- t0+dt}: the radar frame dt seconds later, expressed in the radar frame at t0
// (p_t0 = T * p_later). The exact SE(2) exponential of the constant twist.
Eigen::Isometry3d radar_pose_after(const EgoMotion& motion, double dt_s);

// The constant twist that carries the radar through the planar relative pose (x, y, yaw) --
// the later frame in the earlier one -- in dt_s: the exact SE(2) logarithm, so that
// radar_pose_after(twist, dt_s) reproduces the pose (dividing the chord by dt would point the
// velocity half the turn off, 0.3 deg for ORR's 0.6 deg per sweep).
EgoMotion twist_from_relative_pose(double x_m, double y_m, double yaw_rad, double dt_s);

// The planar part of radar_pose_after, p_t0 = [c -s; s c] p + (tx, ty), evaluated by series in
// theta = w dt (Horner in theta^2, no branch or libm call) so that the cost kernel's loops
// vectorise and every ISA clone rounds alike. Truncation below 1e-10 for |theta| <= kMaxSeriesTurnRad
// (far below the float coordinates' own rounding); beyond it, use radar_pose_after.
constexpr double kMaxSeriesTurnRad = 1.6;
struct PlanarTwist {
  double vx_mps = 0.0, vy_mps = 0.0, yaw_rate_radps = 0.0;
};
struct PlanarStep {
  double c = 1.0, s = 0.0, tx_m = 0.0, ty_m = 0.0;
};
inline PlanarStep planar_step(const PlanarTwist& twist, double dt_s) {
  const double theta = twist.yaw_rate_radps * dt_s, q = theta * theta;
  const double cos_theta =
      1.0 + q * (-1.0 / 2 + q * (1.0 / 24 + q * (-1.0 / 720 + q * (1.0 / 40320 + q * (-1.0 / 3628800 +
      q * (1.0 / 479001600 + q * (-1.0 / 87178291200.0 + q * (1.0 / 20922789888000.0))))))));
  const double sin_over_theta =  // sin(theta) / theta
      1.0 + q * (-1.0 / 6 + q * (1.0 / 120 + q * (-1.0 / 5040 + q * (1.0 / 362880 + q * (-1.0 / 39916800 +
      q * (1.0 / 6227020800.0 + q * (-1.0 / 1307674368000.0 + q * (1.0 / 355687428096000.0))))))));
  const double versine_over_theta2 =  // (1 - cos(theta)) / theta^2
      1.0 / 2 + q * (-1.0 / 24 + q * (1.0 / 720 + q * (-1.0 / 40320 + q * (1.0 / 3628800 + q * (-1.0 / 479001600 +
      q * (1.0 / 87178291200.0 + q * (-1.0 / 20922789888000.0 + q * (1.0 / 6402373705728000.0))))))));
  const double a = dt_s * sin_over_theta, b = dt_s * theta * versine_over_theta2;
  return {cos_theta, theta * sin_over_theta, a * twist.vx_mps - b * twist.vy_mps, b * twist.vx_mps + a * twist.vy_mps};
}

}  // namespace liraco
