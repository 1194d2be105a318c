#include "liraco/geometry/extrinsic.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "liraco/geometry/rotation.hpp"
#include "liraco/util/checked_number.hpp"

namespace liraco {

const std::array<const char*, 6> kXiNames = {"roll_deg", "pitch_deg", "yaw_deg",
                                             "tx_m",     "ty_m",      "tz_m"};

int xi_param_from_name(const std::string& name) {
  static const std::array<std::array<const char*, 2>, 6> kAliases = {
      {{"roll", "rx"}, {"pitch", "ry"}, {"yaw", "rz"}, {"x", "tx"}, {"y", "ty"}, {"z", "tz"}}};
  for (int i = 0; i < 6; ++i)
    if (name == kAliases[i][0] || name == kAliases[i][1] || name == kXiNames[i]) return i;
  return -1;
}

std::vector<int> free_parameters(const std::array<bool, 6>& locked) {
  std::vector<int> free;
  for (int k = 0; k < 6; ++k)
    if (!locked[static_cast<std::size_t>(k)]) free.push_back(k);
  return free;
}

std::vector<std::string> free_parameter_names(const std::array<bool, 6>& locked) {
  std::vector<std::string> names;
  for (int k : free_parameters(locked)) names.emplace_back(kXiNames[static_cast<std::size_t>(k)]);
  return names;
}

bool xi_param_is_angle(int index) { return index < 3; }

MountRotation mount_from_name(const std::string& name) {
  // A product of quarter turns about the axes, applied right to left: "rz90*rx180" = Rz(90) Rx(180).
  const auto refuse = [&]() {
    return std::invalid_argument("unknown mount rotation '" + name +
                                 "' (expected identity or quarter turns such as rx180, rz180, ry180, rz90*rx180)");
  };
  MountRotation mount;
  mount.name = name;
  if (name == "identity") return mount;
  std::stringstream terms(name);
  std::string term;
  while (std::getline(terms, term, '*')) {
    if (term.size() < 3 || term[0] != 'r' || std::string("xyz").find(term[1]) == std::string::npos) throw refuse();
    const std::string degrees = term.substr(2);
    if (degrees != "90" && degrees != "180" && degrees != "270" && degrees != "-90") throw refuse();
    const double angle = deg_to_rad(std::stod(degrees));
    const Eigen::Matrix3d R = term[1] == 'x' ? rot_x(angle) : term[1] == 'y' ? rot_y(angle) : rot_z(angle);
    mount.R = mount.R * R;
  }
  if (name.empty() || name.back() == '*') throw refuse();
  mount.R = mount.R.array().round().matrix();  // exact axis flips
  return mount;
}

Eigen::Isometry3d T_from_xi(const Xi& xi, const MountRotation& mount) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = mount.R * rotation_from_rpy(deg_to_rad(xi[0]), deg_to_rad(xi[1]), deg_to_rad(xi[2]));
  T.translation() = Eigen::Vector3d(xi[3], xi[4], xi[5]);
  return T;
}

Xi xi_from_T(const Eigen::Isometry3d& T_radar_lidar, const MountRotation& mount) {
  const RollPitchYaw rpy = rpy_from_rotation(mount.R.transpose() * T_radar_lidar.linear());
  const Eigen::Vector3d t = T_radar_lidar.translation();
  return {rad_to_deg(rpy.roll_rad), rad_to_deg(rpy.pitch_rad), rad_to_deg(rpy.yaw_rad),
          t.x(), t.y(), t.z()};
}

Xi parse_xi(const std::string& text) {
  Xi xi{};
  std::stringstream stream(text);
  std::string item;
  int count = 0;
  while (std::getline(stream, item, ',')) {
    if (count >= 6) {
      count = 7;
      break;
    }
    const double limit = xi_param_is_angle(count) ? kMaxExtrinsicAngleDeg : kMaxExtrinsicTranslationM;
    const std::optional<double> value = parse_number_in(item, -limit, limit);
    if (!value)
      throw std::invalid_argument("xi '" + text + "': element " + std::to_string(count + 1) + " is not a finite number within +-" +
                                  std::to_string(static_cast<int>(limit)) + (xi_param_is_angle(count) ? " deg" : " m"));
    xi[count] = *value;
    ++count;
  }
  if (count != 6)
    throw std::invalid_argument("xi '" + text +
                                "' must have 6 comma-separated values: roll,pitch,yaw [deg],x,y,z [m]");
  return xi;
}

std::string format_xi(const Xi& xi, int precision) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(precision);
  for (int i = 0; i < 6; ++i) out << (i ? "," : "") << xi[i];
  return out.str();
}

}  // namespace liraco
