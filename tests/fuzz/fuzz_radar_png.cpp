// libFuzzer: the radar PNG parser must throw InputError or return a consistent sweep.
#include <cstdint>
#include <vector>

#include "liraco/util/input_error.hpp"
#include "liraco/io/radar_png.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  try {
    const liraco::RadarSweep sweep = liraco::decode_oxford_radar_png(bytes, "fuzz.png");
    if (sweep.power.size() != static_cast<std::size_t>(sweep.num_rows) * sweep.num_bins) __builtin_trap();
    if (sweep.num_bins < 1 || sweep.row_time_us.size() != static_cast<std::size_t>(sweep.num_rows)) __builtin_trap();
    (void)liraco::encode_oxford_radar_png(sweep);
  } catch (const liraco::InputError&) {
  }
  return 0;
}
