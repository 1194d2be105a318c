#pragma once
// Printing of extrinsics for the CLI's text output.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

namespace liraco::app {

// Full ZYX Euler angles of a rotation, in degrees: {"roll", "pitch", "yaw"}.
nlohmann::json euler_json(const Eigen::Matrix3d& R);
// Prints a label, the 4x4 and xi of an extrinsic JSON object (as from extrinsic_to_json).
void print_extrinsic(const std::string& label, const nlohmann::json& extrinsic);
}  // namespace liraco::app
