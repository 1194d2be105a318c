// libFuzzer: a CSV table and both ego-motion readers must throw InputError or give finite,
// checked motions.
#include <cmath>
#include <cstdint>
#include <string>

#include "liraco/io/csv_table.hpp"
#include "liraco/io/ego_motion_files.hpp"
#include "liraco/util/input_error.hpp"

namespace {

void check(const liraco::EgoMotionByRadarTime& motions) {
  for (const auto& [time_us, motion] : motions)
    if (time_us <= 0 || !std::isfinite(motion.speed_mps) || motion.speed_mps > 100.0 ||
        !std::isfinite(motion.yaw_rate_radps) || !std::isfinite(motion.vx_mps) || !std::isfinite(motion.vy_mps) ||
        !std::isfinite(motion.vz_mps))
      __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const liraco::CsvTable table = liraco::parse_csv_table(text, "fuzz.csv");
    for (const auto& row : table.rows)
      for (double value : row)
        if (!std::isfinite(value)) __builtin_trap();
    try {
      check(liraco::orr_radar_odometry_from_table(table));
    } catch (const liraco::InputError&) {
    }
    check(liraco::boreas_radar_poses_from_table(table));
  } catch (const liraco::InputError&) {
  }
  return 0;
}
