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
// A progress line with ETA on a terminal; silent when stderr is not a terminal.
class Progress {
 public:
  Progress(std::string label, std::size_t total);
  void update(std::size_t done);
  void set_total(std::size_t total) { total_ = total; }
  void finish();

 private:
  std::string label_;
  std::size_t total_;
  double start_s_;
  double last_print_s_ = -1.0;
  bool enabled_;
};

}  // namespace liraco::app
