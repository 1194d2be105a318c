#pragma once
// Elementary rotations and angle units. Angles in names carry their unit.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace liraco {

constexpr double kPi = 3.14159265358979323846;
constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

Eigen::Matrix3d rot_x(double angle_rad);
Eigen::Matrix3d rot_y(double angle_rad);
Eigen::Matrix3d rot_z(double angle_rad);

// R = Rz(yaw) Ry(pitch) Rx(roll): the ZYX (yaw-pitch-roll) order used by ORR's SDK and by xi.
Eigen::Matrix3d rotation_from_rpy(double roll_rad, double pitch_rad, double yaw_rad);

struct RollPitchYaw {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};
// Inverse of rotation_from_rpy, pitch in [-pi/2, pi/2].
RollPitchYaw rpy_from_rotation(const Eigen::Matrix3d& R);

// Wraps an angle into [-pi, pi) (inline: the certificate's bound wraps a few a point).
inline double wrap_angle_rad(double angle_rad) {
  constexpr double kTurn = 2.0 * kPi, kPerTurn = 1.0 / kTurn;
  const double wrapped = angle_rad - kTurn * std::floor((angle_rad + kPi) * kPerTurn);
  return wrapped < kPi ? wrapped : wrapped - kTurn;  // rounding can land on +pi
}

}  // namespace liraco
