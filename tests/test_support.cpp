#include "test_support.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#include "liraco/geometry/rotation.hpp"
#include "liraco/index/polar_index.hpp"

namespace fs = std::filesystem;

namespace liraco::test {

std::string shared_data(const std::string& name) {
  const fs::path path = fs::path(LIRACO_SHARED_DATA) / name;
  std::error_code error;
  return fs::exists(path, error) ? path.string() : std::string();
}

namespace {

// Every scratch directory of this process, removed when it exits (kept with LIRACO_KEEP_TEST_DIRS
// set, to look into a failure): a suite run used to leave ~150 behind in the temp directory.
class ScratchDirs {
 public:
  void add(const fs::path& path) {
    std::lock_guard<std::mutex> lock(mutex_);
    paths_.push_back(path);
  }
  ~ScratchDirs() {
    if (std::getenv("LIRACO_KEEP_TEST_DIRS") != nullptr) return;
    for (const fs::path& path : paths_) {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
  }

 private:
  std::mutex mutex_;
  std::vector<fs::path> paths_;
};

ScratchDirs& scratch_dirs() {
  static ScratchDirs dirs;
  return dirs;
}

}  // namespace

std::string scratch_dir(const std::string& label) {
  static std::atomic<int> counter{0};
  ScratchDirs& dirs = scratch_dirs();  // constructed before, so destroyed after, any cache of paths
  const fs::path path = fs::temp_directory_path() / ("liraco-test-" + std::to_string(getpid()) + "-" + label +
                                                     "-" + std::to_string(counter++));
  fs::remove_all(path);
  fs::create_directories(path);
  dirs.add(path);
  return path.string();
}

std::string small_synthetic_dataset(DatasetLayout layout, int frames, int lidar_beams, std::uint64_t seed,
                                    const Xi& truth_xi) {
  static std::mutex mutex;
  static std::map<std::string, std::string> cache;
  const std::string key = std::string(dataset_layout_name(layout)) + std::to_string(frames) + "-" +
                          std::to_string(lidar_beams) + "-" + std::to_string(seed) + format_xi(truth_xi);
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const std::string dir = scratch_dir("synthetic");
  SyntheticDatasetOptions options;
  options.layout = layout;
  options.frames = frames;
  options.lidar_beams = lidar_beams;
  options.seed = seed;
  options.truth_xi = truth_xi;
  write_synthetic_dataset(dir, options);
  cache[key] = dir;
  return dir;
}

SyntheticDatasetOptions small_drive(int frames, double yaw_rate_degps) {
  SyntheticDatasetOptions sim;
  sim.layout = DatasetLayout::kBoreas;
  sim.frames = frames;
  sim.lidar_beams = 32;
  sim.lidar_azimuth_step_deg = 0.4;
  sim.driving = true;
  sim.speed_mps = 10.0;
  sim.yaw_rate_degps = yaw_rate_degps;
  sim.truth_xi = {0.3, -0.2, 1.5, 0.1, -0.05, 0.25};
  return sim;
}

Containment reference_locate(const OccupancyGrid& grid, double x, double y, double z) {
  constexpr long double kTwoPi = 2.0L * 3.141592653589793238462643383279502884L;
  Containment best;
  const long double r = std::sqrt(static_cast<long double>(x) * x + static_cast<long double>(y) * y);
  const long double azimuth = std::atan2(static_cast<long double>(y), static_cast<long double>(x));
  if (std::abs(static_cast<long double>(z)) > r * grid.tan_half_vertical) return best;
  for (const OccupiedCell& cell : grid.cells) {
    const long double centre = grid.range.range_of_bin_m(cell.bin);
    if (r < centre - grid.range.resolution_m / 2 || r >= centre + grid.range.resolution_m / 2) continue;
    long double past = azimuth - (grid.row_centre_rad[cell.row] - grid.half_horizontal_rad);
    while (past < 0) past += kTwoPi;
    while (past >= kTwoPi) past -= kTwoPi;
    if (past >= 2 * grid.half_horizontal_rad) continue;
    if (cell.weight > best.weight) best = {cell.weight, cell.row, cell.bin};
  }
  return best;
}

PreparedFrame polar_frame_of_walls(const std::function<std::vector<double>(double azimuth_rad)>& ranges_hit) {
  RadarSweep sweep;
  sweep.num_rows = 400;
  sweep.num_bins = 400;
  sweep.range = {0.1, 0.0, 0.5};
  sweep.power.assign(400 * 400, 0);
  for (int r = 0; r < 400; ++r) {
    sweep.encoder_count.push_back(static_cast<std::uint16_t>(r * 14));
    sweep.encoder_angle_rad.push_back(r * 14 * 2 * kPi / 5600);
    sweep.row_time_us.push_back(r);
    sweep.row_flag.push_back(255);
    sweep.row_valid.push_back(true);
    for (double da : {-0.4, -0.2, 0.0, 0.2, 0.4})
      for (double range : ranges_hit(sweep.encoder_angle_rad[r] + deg_to_rad(da))) {
        const int bin = static_cast<int>(std::floor(range / 0.1));
        if (bin < 400) sweep.power[static_cast<std::size_t>(r) * 400 + bin] = 200;
      }
  }
  PreparedFrame frame;
  auto grid = std::make_shared<OccupancyGrid>(build_occupancy_grid(sweep, OccupancyOptions{}, 0.0));
  frame.index = std::make_shared<PolarIndex>(*grid);
  frame.grid = grid;
  return frame;
}

}  // namespace liraco::test
