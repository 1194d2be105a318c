#include "liraco/synth/terrain.hpp"

#include <algorithm>
#include <cmath>

#include "liraco/geometry/rotation.hpp"

namespace liraco {

double Terrain::longitudinal_m(double x_m) const {
  const double k = 2.0 * kPi / options_.grade_period_m;
  return -options_.grade_max / k * std::cos(k * x_m);  // slope grade_max * sin(k x)
}

double Terrain::road_edge_height_m(double x_m) const {
  return longitudinal_m(x_m) - options_.crown_slope * options_.road_half_width_m;
}

double Terrain::height_m(double x_m, double y_m) const {
  const double across = std::abs(y_m);
  if (across < options_.road_half_width_m) return longitudinal_m(x_m) - options_.crown_slope * across;
  return road_edge_height_m(x_m) + options_.curb_height_m +
         options_.pavement_slope * std::min(across - options_.road_half_width_m, options_.pavement_width_m);
}

Eigen::Isometry3d Terrain::vehicle_pose(double x_m, double y_m, double heading_rad) const {
  // The wheels span the ground over ~1.5 m: the body follows its mean slope, not the crown's kink.
  constexpr double kHalfBase = 0.75;
  const Eigen::Vector3d forward_flat(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  const Eigen::Vector3d left_flat(-forward_flat.y(), forward_flat.x(), 0.0);
  const auto ground = [&](const Eigen::Vector3d& offset) {
    return Eigen::Vector3d(x_m + offset.x(), y_m + offset.y(), height_m(x_m + offset.x(), y_m + offset.y()));
  };
  const Eigen::Vector3d forward = (ground(kHalfBase * forward_flat) - ground(-kHalfBase * forward_flat)).normalized();
  const Eigen::Vector3d left_raw = ground(kHalfBase * left_flat) - ground(-kHalfBase * left_flat);
  const Eigen::Vector3d up = forward.cross(left_raw).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = forward;
  T.linear().col(1) = up.cross(forward);
  T.linear().col(2) = up;
  T.translation() = Eigen::Vector3d(x_m, y_m, height_m(x_m, y_m));
  return T;
}

}  // namespace liraco
