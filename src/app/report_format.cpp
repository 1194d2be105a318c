#include "report_format.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>

#include "liraco/geometry/extrinsic.hpp"
#include "liraco/geometry/rotation.hpp"

namespace liraco::app {
namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

nlohmann::json euler_json(const Eigen::Matrix3d& R) {
  const RollPitchYaw rpy = rpy_from_rotation(R);
  return {{"roll", rad_to_deg(rpy.roll_rad)}, {"pitch", rad_to_deg(rpy.pitch_rad)}, {"yaw", rad_to_deg(rpy.yaw_rad)}};
}

void print_extrinsic(const std::string& label, const nlohmann::json& extrinsic) {
  std::cout << label << ":\n" << std::fixed << std::setprecision(6);
  for (const auto& row : extrinsic["T_radar_lidar"]) {
    std::cout << "   ";
    for (const auto& value : row) std::cout << ' ' << std::setw(10) << value.get<double>();
    std::cout << '\n';
  }
  std::cout << std::setprecision(4) << "  xi (mount " << extrinsic["mount"].get<std::string>() << "):";
  for (const char* name : kXiNames) std::cout << ' ' << name << '=' << extrinsic["xi"][name].get<double>();
  if (extrinsic.contains("euler_zyx_deg")) {
    const auto& e = extrinsic["euler_zyx_deg"];
    std::cout << "\n  full ZYX Euler [deg]: roll=" << e["roll"].get<double>() << " pitch=" << e["pitch"].get<double>()
              << " yaw=" << e["yaw"].get<double>();
  }
  std::cout << '\n';
}

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), start_s_(now_s()), enabled_(isatty(STDERR_FILENO) == 1) {}

void Progress::update(std::size_t done) {
  if (!enabled_ || total_ == 0) return;
  const double t = now_s();
  if (t - last_print_s_ < 0.2 && done < total_) return;
  last_print_s_ = t;
  const double elapsed = t - start_s_;
  const double eta = done > 0 ? elapsed * static_cast<double>(total_ - done) / static_cast<double>(done) : 0.0;
  std::fprintf(stderr, "\r%s %zu/%zu (%.0f%%) elapsed %.1fs ETA %.1fs   ", label_.c_str(), done, total_,
               100.0 * static_cast<double>(done) / static_cast<double>(total_), elapsed, eta);
}

void Progress::finish() {
  if (enabled_) std::fprintf(stderr, "\n");
}

}  // namespace liraco::app
