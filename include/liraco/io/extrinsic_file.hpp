#pragma once
// Our own extrinsic file (JSON): the 4x4 T_radar_lidar, xi with its convention named, the
// quaternion, and free metadata. Readable by --init.
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>

#include "liraco/geometry/extrinsic.hpp"

namespace liraco {

extern const char* const kXiConvention;

nlohmann::json extrinsic_to_json(const Eigen::Isometry3d& T_radar_lidar, const MountRotation& mount);
// {"roll_deg": ..., ..., "tz_m": ...}
nlohmann::json xi_to_json(const Xi& xi);
// Reads "T_radar_lidar" (4x4) from an extrinsic object; throws InputError naming `name`.
Eigen::Isometry3d extrinsic_from_json(const nlohmann::json& object, const std::string& name);

void write_extrinsic_file(const std::string& path, const Eigen::Isometry3d& T_radar_lidar,
                          const MountRotation& mount, const nlohmann::json& metadata);
// Accepts our JSON file (its "estimate" or top-level "T_radar_lidar") or a Boreas 4x4 text file.
Eigen::Isometry3d parse_extrinsic_text(const std::string& text, const std::string& name);
Eigen::Isometry3d load_extrinsic_file(const std::string& path);
// The initial guess of a calibration.json (--centre FILE:initial).
Eigen::Isometry3d parse_result_guess(const std::string& text, const std::string& name);

}  // namespace liraco
