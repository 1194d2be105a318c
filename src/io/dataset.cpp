#include "liraco/io/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "liraco/io/calib_files.hpp"
#include "liraco/io/ego_motion_files.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/io/radar_png.hpp"
#include "liraco/lidar/spin_times.hpp"

namespace fs = std::filesystem;

namespace liraco {
namespace {

struct TimedFile {
  std::int64_t time_us = 0;
  std::string path;
};

std::vector<TimedFile> list_timed_files(const std::string& folder, const std::string& extension,
                                        std::vector<DatasetProblem>& problems) {
  std::vector<TimedFile> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file() || entry.path().extension() != extension) continue;
    try {
      files.push_back({timestamp_from_file_name(entry.path().string()), entry.path().string()});
    } catch (const InputError& error) {
      problems.push_back({entry.path().string(), "file name is not a timestamp in microseconds", false});
    }
  }
  std::sort(files.begin(), files.end(), [](const TimedFile& a, const TimedFile& b) {
    return a.time_us < b.time_us || (a.time_us == b.time_us && a.path < b.path);
  });
  for (std::size_t i = 1; i < files.size(); ++i)
    if (files[i].time_us == files[i - 1].time_us)
      problems.push_back({files[i].path, "names the same time as " + fs::path(files[i - 1].path).filename().string() +
                                             " (one scan counted twice?)", true});
  return files;
}

bool is_dir(const fs::path& path) {
  std::error_code error;
  return fs::is_directory(path, error);
}

struct LayoutPaths {
  std::string radar_dir, lidar_dir;
  LidarBinLayout lidar_layout = LidarBinLayout::kOrrPlanar;
};

LayoutPaths layout_paths(const std::string& root, DatasetLayout layout, const DatasetOptions& options) {
  const fs::path base(root);
  if (layout == DatasetLayout::kOrr)
    return {(base / "radar").string(), (base / options.orr_lidar).string(), LidarBinLayout::kOrrPlanar};
  return {(base / "radar").string(), (base / "lidar").string(), LidarBinLayout::kBoreas6};
}

void set_radar_reading(RadarSweep& sweep, DatasetLayout layout, const DatasetOptions& options) {
  if (layout == DatasetLayout::kOrr) {
    // The SDK applies no range offset and centres rows on their encoder angles; the LiDAR agrees
    // best with Navtech's -0.31 m and rows that start at their angles (docs/accuracy.md).
    sweep.range = {0.0432, -0.31, 0.5};
    apply_flag_meaning(sweep, RadarFlagMeaning::kValidFlag);
  } else {
    sweep.range = {boreas_range_resolution_m(sweep.row_time_us.front()), -0.31, 0.0};
    apply_flag_meaning(sweep, flag_byte_alternates(sweep) ? RadarFlagMeaning::kChirpDirection
                                                          : RadarFlagMeaning::kUnused);
  }
  if (options.radar_resolution_m) sweep.range.resolution_m = *options.radar_resolution_m;
  if (options.radar_range_offset_m) sweep.range.offset_m = *options.radar_range_offset_m;
  sweep.azimuth_reading = options.azimuth_reading.value_or(layout == DatasetLayout::kOrr ? AzimuthReading::kStart
                                                                                          : AzimuthReading::kCentre);
}

std::optional<Eigen::Isometry3d> try_load(Dataset& dataset, const fs::path& path,
                                          Eigen::Isometry3d (*loader)(const std::string&)) {
  if (!fs::exists(path)) {
    dataset.problems.push_back({path.string(), "missing calibration file (no ground truth)", false});
    return std::nullopt;
  }
  try {
    return loader(path.string());
  } catch (const InputError& error) {
    dataset.problems.push_back({error.path(), error.problem(), true});
    return std::nullopt;
  }
}

void read_ground_truth(Dataset& dataset, const DatasetOptions& options) {
  const fs::path base(dataset.root);
  if (dataset.layout == DatasetLayout::kOrr) {
    const auto T_vehicle_radar = try_load(dataset, base / "extrinsics" / "radar.txt", load_orr_extrinsic);
    const auto T_vehicle_lidar =
        try_load(dataset, base / "extrinsics" / (options.orr_lidar + ".txt"), load_orr_extrinsic);
    if (T_vehicle_radar && T_vehicle_lidar) {
      dataset.T_radar_lidar_truth = T_vehicle_radar->inverse() * *T_vehicle_lidar;
      dataset.truth_source = "inv(extrinsics/radar.txt) * extrinsics/" + options.orr_lidar + ".txt";
    }
  } else {
    const auto T = try_load(dataset, base / "calib" / "T_radar_lidar.txt", load_boreas_transform);
    if (T) {
      dataset.T_radar_lidar_truth = *T;
      dataset.truth_source = "calib/T_radar_lidar.txt";
    }
  }
}

EgoMotionByRadarTime read_ego_motion(Dataset& dataset) {
  const fs::path base(dataset.root);
  const fs::path path = dataset.layout == DatasetLayout::kOrr ? base / "gt" / "radar_odometry.csv"
                                                              : base / "applanix" / "radar_poses.csv";
  if (!fs::exists(path)) {
    dataset.problems.push_back({path.string(), "missing: no ego-motion, so no speed per sweep", false});
    return {};
  }
  try {
    EgoMotionByRadarTime motions = dataset.layout == DatasetLayout::kOrr ? load_orr_radar_odometry(path.string())
                                                                         : load_boreas_radar_poses(path.string());
    if (motions.empty()) dataset.problems.push_back({path.string(), "has no rows: no ego-motion, so no speed per sweep", false});
    return motions;
  } catch (const InputError& error) {
    dataset.problems.push_back({error.path(), error.problem(), true});
    return {};
  }
}

// Indices of the scans paired with a sweep.
std::vector<std::size_t> pair_scans(const RadarSweep& sweep, const std::vector<TimedFile>& scans,
                                    const DatasetOptions& options) {
  std::vector<std::size_t> paired;
  if (options.pairing == Pairing::kOverlap) {
    const double start = sweep.first_row_time_s(), end = sweep.last_row_time_s();
    for (std::size_t i = 0; i < scans.size(); ++i) {
      const double t = static_cast<double>(scans[i].time_us) * 1e-6;
      if (t >= start && t <= end) paired.push_back(i);
    }
    return paired;
  }
  double best_gap = options.max_pair_gap_s;
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const double gap = std::abs(static_cast<double>(scans[i].time_us) * 1e-6 - sweep.middle_time_s());
    if (gap <= best_gap) {
      best_gap = gap;
      best = i;
    }
  }
  if (best) paired.push_back(*best);
  return paired;
}

void select_frames(Dataset& dataset, const DatasetOptions& options) {
  std::vector<Frame> selected;
  const int stride = std::max(1, options.frame_stride);
  int candidates = 0;
  for (std::size_t k = 0; k < dataset.frames.size(); ++k) {
    if (static_cast<int>(k) < options.first_frame) continue;
    if (options.stationary_only && !dataset.frames[k].stationary) continue;
    if (candidates++ % stride != 0) continue;
    if (options.max_frames > 0 && static_cast<int>(selected.size()) >= options.max_frames) break;
    selected.push_back(std::move(dataset.frames[k]));
  }
  dataset.frames = std::move(selected);
}

// A sweep that contributes nothing, or is shaped unlike the dataset's first, is a fault.
void check_sweep(const RadarSweep& sweep, const RadarSweep* first) {
  if (std::none_of(sweep.row_valid.begin(), sweep.row_valid.end(), [](bool valid) { return valid; }))
    throw InputError(sweep.source_path, "every row is flagged invalid: the sweep holds no data");
  if (first != nullptr && (sweep.num_rows != first->num_rows || sweep.num_bins != first->num_bins))
    throw InputError(sweep.source_path, "is " + std::to_string(sweep.num_rows) + " x " + std::to_string(sweep.num_bins) +
                                            " (rows x bins); the dataset's first sweep, " +
                                            fs::path(first->source_path).filename().string() + ", is " +
                                            std::to_string(first->num_rows) + " x " + std::to_string(first->num_bins));
}

std::vector<RadarSweep> read_sweeps(Dataset& dataset, const std::vector<TimedFile>& files,
                                    const DatasetOptions& options) {
  std::vector<RadarSweep> sweeps;
  for (const TimedFile& file : files) {
    try {
      RadarSweep sweep = load_oxford_radar_png(file.path);
      set_radar_reading(sweep, dataset.layout, options);
      check_sweep(sweep, sweeps.empty() ? nullptr : &sweeps.front());
      sweeps.push_back(std::move(sweep));
    } catch (const InputError& error) {
      dataset.problems.push_back({error.path(), error.problem(), true});
    }
  }
  return sweeps;
}

void attach_scans(Dataset& dataset, std::vector<RadarSweep>& sweeps,
                  const std::vector<TimedFile>& scans, const DatasetOptions& options) {
  std::vector<bool> used(scans.size(), false);
  for (RadarSweep& sweep : sweeps) {
    Frame frame;
    const std::vector<std::size_t> paired = pair_scans(sweep, scans, options);
    if (paired.empty()) {
      dataset.problems.push_back({sweep.source_path, "radar sweep has no LiDAR scan in time (" +
                                                         std::string(pairing_name(options.pairing)) +
                                                         " pairing)",
                                  !options.drop_unpaired});
      continue;
    }
    for (std::size_t index : paired) {
      used[index] = true;
      try {
        LidarScan scan = load_lidar_bin(scans[index].path, dataset.lidar_layout);
        if (scan.point_time_s.empty())
          scan.point_time_s = estimate_spin_times_s(scan, options.lidar_spin_rate_hz, options.lidar_stamp);
        frame.lidar_scans.push_back(std::move(scan));
      } catch (const InputError& error) {
        dataset.problems.push_back({error.path(), error.problem(), true});
      }
    }
    if (frame.lidar_scans.empty()) continue;
    frame.radar = std::move(sweep);
    dataset.frames.push_back(std::move(frame));
  }
  dataset.lidar_scans_unpaired =
      static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
}

void attach_ego_motion(Dataset& dataset, const EgoMotionByRadarTime& motions) {
  std::vector<std::optional<double>> speeds;
  for (Frame& frame : dataset.frames) {
    const auto it = motions.find(frame.radar.file_time_us);
    if (it != motions.end()) frame.ego_motion = it->second;
    speeds.push_back(frame.ego_motion ? std::optional<double>(frame.ego_motion->speed_mps)
                                      : std::nullopt);
  }
  const std::vector<bool> stationary = stationary_frames(speeds);
  for (std::size_t k = 0; k < dataset.frames.size(); ++k) dataset.frames[k].stationary = stationary[k];
}

}  // namespace

const char* dataset_layout_name(DatasetLayout layout) {
  return layout == DatasetLayout::kOrr ? "orr" : "boreas";
}

Pairing pairing_from_name(const std::string& name) {
  if (name == "nearest") return Pairing::kNearest;
  if (name == "overlap") return Pairing::kOverlap;
  throw std::invalid_argument("unknown pairing '" + name + "' (expected nearest or overlap)");
}

const char* pairing_name(Pairing pairing) { return pairing == Pairing::kNearest ? "nearest" : "overlap"; }

bool Dataset::has_fatal_problem() const {
  return std::any_of(problems.begin(), problems.end(), [](const DatasetProblem& p) { return p.fatal; });
}

DatasetLayout detect_dataset_layout(const std::string& root) {
  const fs::path base(root);
  if (!is_dir(base)) throw InputError(root, "not a folder");
  if (is_dir(base / "radar") && is_dir(base / "lidar")) return DatasetLayout::kBoreas;
  if (is_dir(base / "radar") && (is_dir(base / "velodyne_left") || is_dir(base / "velodyne_right")))
    return DatasetLayout::kOrr;
  throw InputError(root, "unknown dataset layout (expected ORR: radar/ and velodyne_left/, or "
                         "Boreas: radar/ and lidar/)");
}

double boreas_range_resolution_m(std::int64_t radar_time_us) {
  constexpr std::int64_t kSwitchUs = 1632182400LL * 1000000LL;
  return radar_time_us < kSwitchUs ? 0.0596 : 0.04381;
}

std::vector<bool> stationary_frames(const std::vector<std::optional<double>>& speed_mps,
                                    double threshold_mps, int window) {
  const int n = static_cast<int>(speed_mps.size());
  const int half = window / 2;
  std::vector<bool> stationary(speed_mps.size(), false);
  for (int k = half; k + half < n; ++k) {
    bool still = true;
    for (int j = k - half; j <= k + half; ++j)
      still = still && speed_mps[j].has_value() && *speed_mps[j] < threshold_mps;
    stationary[k] = still;
  }
  return stationary;
}

Dataset read_dataset(const std::string& root, const DatasetOptions& options) {
  Dataset dataset;
  dataset.root = root;
  dataset.layout = detect_dataset_layout(root);
  dataset.mount = mount_from_name(dataset.layout == DatasetLayout::kOrr ? "rz180" : "rx180");
  dataset.radar_min_range_m = dataset.layout == DatasetLayout::kBoreas ? 2.5 : 0.0;
  const LayoutPaths paths = layout_paths(root, dataset.layout, options);
  dataset.lidar_layout = paths.lidar_layout;
  if (!is_dir(paths.lidar_dir)) throw InputError(paths.lidar_dir, "missing LiDAR folder");
  const std::vector<TimedFile> radar_files = list_timed_files(paths.radar_dir, ".png", dataset.problems);
  const std::vector<TimedFile> lidar_files = list_timed_files(paths.lidar_dir, ".bin", dataset.problems);
  dataset.radar_files_found = radar_files.size();
  dataset.lidar_files_found = lidar_files.size();
  if (radar_files.empty()) dataset.problems.push_back({paths.radar_dir, "no radar .png files", true});
  if (lidar_files.empty()) dataset.problems.push_back({paths.lidar_dir, "no LiDAR .bin files", true});
  std::vector<RadarSweep> sweeps = read_sweeps(dataset, radar_files, options);
  attach_scans(dataset, sweeps, lidar_files, options);
  attach_ego_motion(dataset, read_ego_motion(dataset));
  read_ground_truth(dataset, options);
  select_frames(dataset, options);
  if (dataset.frames.empty() && !dataset.has_fatal_problem())
    dataset.problems.push_back({root, "no frames selected", true});
  return dataset;
}

Dataset load_dataset(const std::string& root, const DatasetOptions& options) {
  Dataset dataset = read_dataset(root, options);
  for (const DatasetProblem& problem : dataset.problems)
    if (problem.fatal) throw InputError(problem.where, problem.what);
  return dataset;
}

}  // namespace liraco
