// libFuzzer: every LiDAR .bin layout must throw InputError or return finite points.
#include <cmath>
#include <cstdint>
#include <vector>

#include "liraco/util/input_error.hpp"
#include "liraco/io/lidar_bin.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  for (liraco::LidarBinLayout layout :
       {liraco::LidarBinLayout::kOrrPlanar, liraco::LidarBinLayout::kBoreas6, liraco::LidarBinLayout::kXyzi}) {
    try {
      const liraco::LidarScan scan = liraco::decode_lidar_bin(bytes, layout, "fuzz.bin");
      for (std::size_t i = 0; i < scan.size(); ++i)
        if (!std::isfinite(scan.x_m[i]) || !std::isfinite(scan.z_m[i])) __builtin_trap();
    } catch (const liraco::InputError&) {
    }
  }
  return 0;
}
