#include "report_format.hpp"

#include <iomanip>
#include <iostream>

#include "liraco/geometry/extrinsic.hpp"
#include "liraco/geometry/rotation.hpp"

namespace liraco::app {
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

}  // namespace liraco::app
