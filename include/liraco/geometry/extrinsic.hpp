#pragma once
// The extrinsic T_radar_lidar (p_radar = R p_lidar + t) and its parameter vector xi.
//
// xi = (theta_x, theta_y, theta_z [deg], t_x, t_y, t_z [m]) around a fixed nominal mount
// rotation R_nom: R = R_nom * Rz(theta_z) Ry(theta_y) Rx(theta_x), t in radar axes.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace liraco {

using Xi = std::array<double, 6>;
constexpr int kNumExtrinsicParams = 6;
extern const std::array<const char*, 6> kXiNames;  // "roll_deg", ..., "tz_m"
bool xi_param_is_angle(int index);
// The xi index of a parameter named roll, pitch, yaw, x, y, z (or rx ry rz tx ty tz, or the
// kXiNames); -1 for any other name.
int xi_param_from_name(const std::string& name);
// The parameters a search moves, given the ones it holds (locked[k]: parameter k stays): their
// xi indices in order, and their kXiNames.
std::vector<int> free_parameters(const std::array<bool, 6>& locked);
std::vector<std::string> free_parameter_names(const std::array<bool, 6>& locked);

// The nominal mount rotation a rig has before xi applies (an axis flip).
struct MountRotation {
  std::string name = "identity";  // "identity", "rx180" (Boreas), "rz180" (ORR)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
};
MountRotation mount_from_name(const std::string& name);  // throws std::invalid_argument

Eigen::Isometry3d T_from_xi(const Xi& xi, const MountRotation& mount);
Xi xi_from_T(const Eigen::Isometry3d& T_radar_lidar, const MountRotation& mount);

// What an extrinsic between two sensors of one vehicle can be: angles within +-360 deg, every
// translation component within +-100 m. Parsers refuse anything beyond.
constexpr double kMaxExtrinsicAngleDeg = 360.0;
constexpr double kMaxExtrinsicTranslationM = 100.0;

// Parses "a,b,c,d,e,f" (deg, deg, deg, m, m, m) within the limits above; throws
// std::invalid_argument naming the text.
Xi parse_xi(const std::string& text);
std::string format_xi(const Xi& xi, int precision = 4);

}  // namespace liraco
