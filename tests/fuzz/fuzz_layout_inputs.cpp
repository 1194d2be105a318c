// libFuzzer: the readers the described layouts add (bare polar PNG / JPEG images, LiDAR text
// and PCD, frame stamp files, layout YAML, RADIATE's calibration YAML) must throw InputError or
// return what they promise. The first byte picks the reader.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_checks.hpp"
#include "liraco/io/bare_polar_image.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/io/layout_description.hpp"
#include "liraco/io/lidar_pcd.hpp"
#include "liraco/io/lidar_text.hpp"
#include "liraco/io/stamp_files.hpp"
#include "liraco/util/input_error.hpp"

namespace {

void check_scan(const liraco::LidarScan& scan) {
  if (scan.empty()) __builtin_trap();
  for (std::size_t i = 0; i < scan.size(); ++i)
    if (!std::isfinite(scan.x_m[i]) || !std::isfinite(scan.y_m[i]) || !std::isfinite(scan.z_m[i]))
      __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::vector<std::uint8_t> bytes(data + 1, data + size);
  const std::string text(bytes.begin(), bytes.end());
  try {
    switch (data[0] % 6) {
      case 0: {
        const liraco::GrayImage image = liraco::decode_gray_image(bytes, "fuzz.img");
        if (image.pixels.size() !=
            static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
          __builtin_trap();
        liraco::RadarLayoutDescription reading;
        reading.azimuths_in_columns = (size % 2) == 0;
        const liraco::RadarSweep sweep = liraco::sweep_from_bare_image(image, reading, 1000000, "fuzz.img");
        if (sweep.power.size() !=
            static_cast<std::size_t>(sweep.num_rows) * static_cast<std::size_t>(sweep.num_bins))
          __builtin_trap();
        break;
      }
      case 1:
        check_scan(liraco::parse_lidar_text(text, "fuzz.csv"));
        break;
      case 2:
        check_scan(liraco::decode_lidar_pcd(bytes, "fuzz.pcd"));
        break;
      case 3: {
        for (const auto& [frame, time_us] : liraco::parse_frame_stamps(text, "fuzz.txt"))
          if (frame < 0 || time_us < 0) __builtin_trap();
        break;
      }
      case 4: {
        const liraco::LayoutDescription layout = liraco::parse_layout_yaml(text, "fuzz.yaml");
        if (layout.radar.folder.rfind("/", 0) == 0 || !(layout.radar.sweep_period_s > 0.0)) __builtin_trap();
        break;
      }
      default: {
        const liraco::RadiateLidarCalib calib = liraco::parse_radiate_calib_yaml(text, "fuzz.yaml");
        for (double v : calib.t_m)
          if (!std::isfinite(v) || std::abs(v) > liraco::kMaxExtrinsicTranslationM) __builtin_trap();
        break;
      }
    }
  } catch (const liraco::InputError&) {
  }
  return 0;
}
