#include "liraco/io/extrinsic_file.hpp"

#include <cmath>
#include <sstream>

#include "liraco/io/calib_files.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/util/input_error.hpp"

namespace liraco {

const char* const kXiConvention =
    "p_radar = R p_lidar + t; R = R_mount * Rz(yaw_deg) Ry(pitch_deg) Rx(roll_deg); "
    "xi = (roll_deg, pitch_deg, yaw_deg, tx_m, ty_m, tz_m), t in radar axes";

nlohmann::json xi_to_json(const Xi& xi) {
  nlohmann::json out;
  for (int i = 0; i < 6; ++i) out[kXiNames[i]] = xi[i];
  return out;
}

nlohmann::json extrinsic_to_json(const Eigen::Isometry3d& T_radar_lidar, const MountRotation& mount) {
  nlohmann::json out;
  nlohmann::json matrix = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(T_radar_lidar.matrix()(r, c));
    matrix.push_back(row);
  }
  out["T_radar_lidar"] = matrix;
  out["xi"] = xi_to_json(xi_from_T(T_radar_lidar, mount));
  out["mount"] = mount.name;
  out["convention"] = kXiConvention;
  const Eigen::Quaterniond q(T_radar_lidar.linear());
  out["quaternion_wxyz"] = {q.w(), q.x(), q.y(), q.z()};
  return out;
}

Eigen::Isometry3d extrinsic_from_json(const nlohmann::json& object, const std::string& name) {
  if (!object.is_object() || !object.contains("T_radar_lidar"))
    throw InputError(name, "has no T_radar_lidar 4x4 matrix");
  const nlohmann::json& matrix = object["T_radar_lidar"];
  std::string text;
  if (!matrix.is_array() || matrix.size() != 4) throw InputError(name, "T_radar_lidar is not 4x4");
  for (const auto& row : matrix) {
    if (!row.is_array() || row.size() != 4) throw InputError(name, "T_radar_lidar is not 4x4");
    for (const auto& value : row) {
      if (!value.is_number()) throw InputError(name, "T_radar_lidar has a non-number");
      std::ostringstream number;
      number.precision(17);
      number << value.get<double>() << ' ';
      text += number.str();
    }
  }
  return parse_boreas_transform(text, name);
}

void write_extrinsic_file(const std::string& path, const Eigen::Isometry3d& T_radar_lidar,
                          const MountRotation& mount, const nlohmann::json& metadata) {
  nlohmann::json out = extrinsic_to_json(T_radar_lidar, mount);
  out["metadata"] = metadata;
  write_file_atomically(path, out.dump(2) + "\n");
}

namespace {

nlohmann::json parse_json_object(const std::string& text, const std::string& name) {
  nlohmann::json object;
  try {
    object = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& error) {
    throw InputError(name, std::string("invalid JSON: ") + error.what());
  }
  if (!object.is_object()) throw InputError(name, "is not a JSON object");
  return object;
}

}  // namespace

Eigen::Isometry3d parse_extrinsic_text(const std::string& text, const std::string& name) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    const nlohmann::json object = parse_json_object(text, name);
    if (object.contains("estimate")) return extrinsic_from_json(object["estimate"], name);
    return extrinsic_from_json(object, name);
  }
  return parse_boreas_transform(text, name);
}

Eigen::Isometry3d parse_result_guess(const std::string& text, const std::string& name) {
  const nlohmann::json result = parse_json_object(text, name);
  if (!result.contains("initial_guess")) throw InputError(name, "has no initial_guess");
  return extrinsic_from_json(result["initial_guess"], name);
}

Eigen::Isometry3d load_extrinsic_file(const std::string& path) { return parse_extrinsic_text(read_file_text(path), path); }

}  // namespace liraco
