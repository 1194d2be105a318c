#pragma once
// Reads a dataset folder into frames by its layout description (io/layout_description.hpp):
// layout detection, radar/LiDAR pairing, ego-motion, ground truth and stationary selection.
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "liraco/data/frame.hpp"
#include "liraco/geometry/extrinsic.hpp"
#include "liraco/io/layout_description.hpp"
#include "liraco/lidar/spin_times.hpp"

namespace liraco {

// The built-in layouts (the simulator writes each).
enum class DatasetLayout { kOrr, kBoreas, kRadiate, kMulran, kPolarImages };
const char* dataset_layout_name(DatasetLayout layout);  // its builtin_layout() name
DatasetLayout dataset_layout_from_name(const std::string& name);  // throws std::invalid_argument

enum class Pairing {
  kNearest,  // the one scan closest to the sweep's middle time (the paper's choice)
  kOverlap,  // every scan whose time lies within the sweep
};
Pairing pairing_from_name(const std::string& name);  // throws std::invalid_argument
const char* pairing_name(Pairing pairing);

struct DatasetOptions {
  std::optional<LayoutDescription> layout;  // else layout_file, else liraco.yaml in the folder, else detected
  std::string layout_file;  // a built-in layout's name or a YAML description
  std::string calib_file;  // ground truth from this file instead of the layout's (4x4 text or RADIATE yaml)
  Pairing pairing = Pairing::kNearest;
  double max_pair_gap_s = 0.1;  // nearest: farthest a scan may be from the sweep middle
  std::optional<double> radar_resolution_m;   // override the dataset's value
  std::optional<double> radar_range_offset_m;
  std::optional<AzimuthReading> azimuth_reading;
  std::string orr_lidar = "velodyne_left";
  // Scans without per-point times get them from their azimuths (lidar/spin_times.hpp): override
  // the layout's spin rate, and where in the spin the file's stamp lies.
  std::optional<double> lidar_spin_rate_hz;
  std::optional<SpinStamp> lidar_stamp;
  int first_frame = 0;
  int max_frames = 0;  // 0: all
  int frame_stride = 1;  // of the frames from first_frame (and stationary, when asked), every this many
  bool stationary_only = false;
  // > 0: of the frames the options above leave, this many chosen by frame_score -- the best of
  // each of as many equal stretches of the log, so the choice spans it. Only the chosen frames'
  // pixels and scans are read (every sweep is read once, unkept, to pair and score it).
  int select_frames = 0;
  std::function<double(const RadarSweep& sweep, double radar_min_range_m)> frame_score;
  bool drop_unpaired = false;  // otherwise a sweep with no LiDAR scan is a fatal problem
  // Keep each frame without its pixels and its scans without their points (path and stamp only);
  // read_frame reads them when a frame is prepared, so a long log is never held whole. Also
  // when the selected frames' files add up to more than defer_frames_above_bytes (0: never).
  bool defer_frames = false;
  std::uintmax_t defer_frames_above_bytes = 0;
};

struct DatasetProblem {
  std::string where;  // the file or folder
  std::string what;
  bool fatal = true;
  std::string line() const { return where + ": " + what; }
};

struct Dataset {
  std::string root;
  LayoutDescription layout;  // as read, with the options' overrides
  std::string layout_source;  // "detected", "liraco.yaml", or the --layout file
  MountRotation mount;  // the rig's nominal axis flip
  std::vector<Frame> frames;  // without their pixels and points when frames_deferred
  bool frames_deferred = false;
  // Per frame: its place among the log's paired sweeps, and (only when chosen by it) its frame_score.
  std::vector<std::size_t> frame_log_index;
  std::vector<double> frame_score;
  std::size_t radar_files_found = 0;
  std::size_t lidar_files_found = 0;
  std::size_t lidar_scans_unpaired = 0;
  std::optional<Eigen::Isometry3d> T_radar_lidar_truth;
  std::string truth_source;
  double radar_min_range_m = 0.0;  // bins below it are not data (Boreas: 2.5 m)
  std::vector<DatasetProblem> problems;
  bool has_fatal_problem() const;
};

// The layout of a folder: its liraco.yaml, else the built-in one its folders match. Throws
// InputError naming the folder when none does.
LayoutDescription detect_layout(const std::string& root, const std::string& orr_lidar = "velodyne_left");

// The layout read_dataset would use: options.layout, options.layout_file (a built-in name or a
// YAML file), the folder's liraco.yaml, or detect_layout; with the options' overrides applied.
// `source` says which. Throws InputError.
LayoutDescription resolve_layout(const std::string& root, const DatasetOptions& options, std::string& source);

// Reads everything, collecting per-file faults as problems (never throws for them).
Dataset read_dataset(const std::string& root, const DatasetOptions& options);
// As read_dataset, but throws the first fatal problem as an InputError (for calibration).
Dataset load_dataset(const std::string& root, const DatasetOptions& options);

// Boreas's Navtech: 0.0596 m/bin before 2021-09-21 (UNIX 1632182400), 0.04381 m after.
double boreas_range_resolution_m(std::int64_t radar_time_us);

// The paper's stationary test: frame k is stationary when sweeps k-2..k+2 all exist, have
// ego-motion and move slower than speed_mps.
std::vector<bool> stationary_frames(const std::vector<std::optional<double>>& speed_mps,
                                    double threshold_mps = 0.05, int window = 5);

// Frame k with its pixels and points: a copy of dataset.frames[k], read from its files when the
// frames are deferred (its header as held: a range offset set on it stays). Throws InputError
// naming a file that cannot be read or no longer matches the sweep read before.
Frame read_frame(const Dataset& dataset, std::size_t k);

}  // namespace liraco
