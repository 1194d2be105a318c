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

}  // namespace liraco
