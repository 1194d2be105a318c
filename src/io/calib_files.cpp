#include "liraco/io/calib_files.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>
#include <vector>

#include "liraco/geometry/rotation.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/yaml_guard.hpp"
#include "liraco/geometry/extrinsic.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/util/checked_number.hpp"

namespace liraco {
namespace {

std::vector<double> parse_numbers(const std::string& text, const std::string& name) {
  std::vector<double> values;
  std::istringstream in(text);
  std::string token;
  while (in >> token) {
    const std::optional<double> value = parse_finite_number(token);
    if (!value) throw InputError(name, "'" + token + "' is not a finite number");
    values.push_back(*value);
  }
  return values;
}

void check_translation(const Eigen::Vector3d& t_m, const std::string& name) {
  if (t_m.cwiseAbs().maxCoeff() > kMaxExtrinsicTranslationM)
    throw InputError(name, "a translation beyond +-100 m is not a sensor extrinsic");
}

}  // namespace

Eigen::Isometry3d parse_orr_extrinsic(const std::string& text, const std::string& name) {
  const std::vector<double> v = parse_numbers(text, name);
  if (v.size() != 6)
    throw InputError(name, "expected 6 numbers 'x y z roll pitch yaw', found " +
                               std::to_string(v.size()));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int k = 3; k < 6; ++k)
    if (std::abs(v[static_cast<std::size_t>(k)]) > deg_to_rad(kMaxExtrinsicAngleDeg))
      throw InputError(name, "an angle beyond +-360 deg (in radians) is not a sensor extrinsic");
  T.linear() = rotation_from_rpy(v[3], v[4], v[5]);
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  check_translation(T.translation(), name);
  return T;
}

Eigen::Isometry3d load_orr_extrinsic(const std::string& path) {
  return parse_orr_extrinsic(read_file_text(path), path);
}

std::string format_orr_extrinsic(const Eigen::Isometry3d& T_vehicle_sensor) {
  const RollPitchYaw rpy = rpy_from_rotation(T_vehicle_sensor.linear());
  const Eigen::Vector3d t = T_vehicle_sensor.translation();
  std::ostringstream out;
  out << std::setprecision(12) << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << rpy.roll_rad
      << ' ' << rpy.pitch_rad << ' ' << rpy.yaw_rad << '\n';
  return out.str();
}

Eigen::Isometry3d parse_boreas_transform(const std::string& text, const std::string& name) {
  const std::vector<double> v = parse_numbers(text, name);
  if (v.size() != 16)
    throw InputError(name, "expected a 4x4 matrix (16 numbers), found " + std::to_string(v.size()));
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = v[static_cast<std::size_t>(4 * r + c)];
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || R.determinant() < 0.0)
    throw InputError(name, "the 3x3 block is not a rotation");
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw InputError(name, "the last row is not 0 0 0 1");
  // Re-orthonormalise so printed files with few digits give an exact rotation.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  T.translation() = M.topRightCorner<3, 1>();
  check_translation(T.translation(), name);
  return T;
}

Eigen::Isometry3d load_boreas_transform(const std::string& path) {
  return parse_boreas_transform(read_file_text(path), path);
}

std::string format_boreas_transform(const Eigen::Isometry3d& T) {
  std::ostringstream out;
  out << std::setprecision(12);
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out << (c ? " " : "") << M(r, c);
    out << '\n';
  }
  return out.str();
}

void write_boreas_transform(const std::string& path, const Eigen::Isometry3d& T) {
  write_file_atomically(path, format_boreas_transform(T));
}

RadiateLidarCalib parse_radiate_calib_yaml(const std::string& text, const std::string& name) {
  // OpenCV writes a "%YAML:1.0" first line that is not YAML 1.2; drop it.
  const std::string body = text.rfind("%YAML:", 0) == 0 ? text.substr(std::min(text.size(), text.find('\n'))) : text;
  check_yaml_nesting(body, name);
  RadiateLidarCalib calib;
  try {
    const YAML::Node lidar = YAML::Load(body)["lidar_calib"];
    if (!lidar || !lidar.IsMap()) throw InputError(name, "has no lidar_calib: {T: [x, y, z], R: [a, b, c]}");
    const auto read3 = [&](const char* key, std::array<double, 3>& out, double limit) {
      const YAML::Node node = lidar[key];
      if (!node || !node.IsSequence() || node.size() != 3)
        throw InputError(name, std::string("lidar_calib.") + key + " must be a list of three numbers");
      for (std::size_t i = 0; i < 3; ++i) {
        const std::optional<double> value = parse_finite_number(node[i].as<std::string>());
        if (!value || std::abs(*value) > limit)
          throw InputError(name, std::string("lidar_calib.") + key + "[" + std::to_string(i) + "] '" + node[i].as<std::string>() +
                                     "' is not a number within +-" + std::to_string(static_cast<int>(limit)));
        out[i] = *value;
      }
    };
    read3("T", calib.t_m, kMaxExtrinsicTranslationM);
    read3("R", calib.rpy_deg, kMaxExtrinsicAngleDeg);
  } catch (const YAML::Exception& error) {
    throw InputError(name, "line " + std::to_string(error.mark.line + 1) + ": " + error.msg);
  }
  return calib;
}

RadiateLidarCalib load_radiate_calib_yaml(const std::string& path) {
  return parse_radiate_calib_yaml(read_file_text(path), path);
}

std::string format_radiate_calib_yaml(const RadiateLidarCalib& calib) {
  std::ostringstream yaml;
  yaml.precision(10);
  yaml << "lidar_calib:\n  T: [" << calib.t_m[0] << ", " << calib.t_m[1] << ", " << calib.t_m[2] << "]\n  R: ["
       << calib.rpy_deg[0] << ", " << calib.rpy_deg[1] << ", " << calib.rpy_deg[2] << "]\n";
  return yaml.str();
}

}  // namespace liraco
