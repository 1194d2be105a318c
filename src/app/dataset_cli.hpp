#pragma once
// Dataset-reading options shared by every command that reads a dataset.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "liraco/io/dataset.hpp"
#include "liraco/occupancy/occupancy_options.hpp"

namespace liraco::app {

// --stream-frames auto: a selection whose files hold more than this is read while prepared.
inline constexpr std::uintmax_t kAutoStreamBytes = std::uintmax_t{2} << 30;

struct DatasetCli {
  std::string root;
  std::string pairing = "nearest";
  std::string azimuth_reading;
  double resolution_m = 0.0;     // read only when given (resolution_option)
  double range_offset_m = 0.0;   // read only when given (range_offset_option)
  CLI::Option* resolution_option = nullptr;
  CLI::Option* range_offset_option = nullptr;
  int first_frame = 0;
  int max_frames = 0;
  int frame_stride = 1;
  bool stationary_only = false;
  int select_frames = 0;
  bool drop_unpaired = false;
  std::string orr_lidar = "velodyne_left";
  std::string lidar_stamp;  // empty: the layout's
  double lidar_spin_rate_hz = 0.0;  // read only when given (spin_rate_option)
  CLI::Option* spin_rate_option = nullptr;
  std::string layout;  // a built-in layout's name or a YAML file
  std::string calib_file;
  std::string stream_frames = "off";  // on, off, auto (add_streaming_to: auto)

  void add_to(CLI::App& command);
  // --stream-frames, for the commands that only prepare frames (calibrate, trials, landscape):
  // auto streams a selection whose files exceed kAutoStreamBytes.
  void add_streaming_to(CLI::App& command);
  // Throws std::invalid_argument on bad names. --select-frames scores sweeps under `occupancy`
  // (the command's thresholds).
  DatasetOptions options(const OccupancyOptions& occupancy = OccupancyOptions{}) const;
};

}  // namespace liraco::app
