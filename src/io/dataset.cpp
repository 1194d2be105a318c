#include "liraco/io/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>

#include "liraco/io/bare_polar_image.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/io/ego_motion_files.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/gray_image.hpp"
#include "liraco/io/lidar_file.hpp"
#include "liraco/io/radar_png.hpp"
#include "liraco/io/stamp_files.hpp"
#include "liraco/lidar/spin_times.hpp"
#include "liraco/util/input_error.hpp"

namespace fs = std::filesystem;

namespace liraco {
namespace {

constexpr const char* kLayoutFileName = "liraco.yaml";

struct TimedFile {
  std::int64_t time_us = 0;
  std::string path;
};

bool is_dir(const fs::path& path) {
  std::error_code error;
  return fs::is_directory(path, error);
}

bool has_extension(const fs::path& path, const std::string& extension) {
  std::string found = path.extension().string();
  std::transform(found.begin(), found.end(), found.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return found == extension;
}

// The time a file's name (or the stamp file's line for its frame number) gives it.
std::optional<std::int64_t> file_time_us(const fs::path& path, FileTime time,
                                         const std::map<std::int64_t, std::int64_t>& frame_stamps,
                                         std::string& problem) {
  try {
    const std::int64_t number = timestamp_from_file_name(path.string());
    if (time == FileTime::kNameMicroseconds) return number;
    if (time == FileTime::kNameNanoseconds) return (number + 500) / 1000;
    const auto it = frame_stamps.find(number);
    if (it != frame_stamps.end()) return it->second;
    problem = "frame " + std::to_string(number) + " has no line in the stamp file";
  } catch (const InputError&) {
    problem = time == FileTime::kStampFile         ? "file name is not a frame number"
              : time == FileTime::kNameNanoseconds ? "file name is not a timestamp in nanoseconds"
                                                   : "file name is not a timestamp in microseconds";
  }
  return std::nullopt;
}

// Nothing when the stamp file is a fault (already reported): no listing to speak of.
std::optional<std::vector<TimedFile>> list_timed_files(const std::string& root, const std::string& folder,
                                                       const std::string& extension, FileTime time,
                                                       const std::string& stamp_file,
                                                       std::vector<DatasetProblem>& problems) {
  std::map<std::int64_t, std::int64_t> frame_stamps;
  if (time == FileTime::kStampFile) {
    try {
      frame_stamps = load_frame_stamps((fs::path(root) / stamp_file).string());
    } catch (const InputError& error) {
      problems.push_back({error.path(), error.problem(), true});
      return std::nullopt;
    }
  }
  std::vector<TimedFile> files;
  const bool jpeg = extension == ".jpg" || extension == ".jpeg";
  for (const auto& entry : fs::directory_iterator(folder)) {
    const bool wanted =
        has_extension(entry.path(), extension) ||
        (jpeg && (has_extension(entry.path(), ".jpg") || has_extension(entry.path(), ".jpeg")));
    if (!entry.is_regular_file() || !wanted) continue;
    std::string problem;
    if (const std::optional<std::int64_t> t = file_time_us(entry.path(), time, frame_stamps, problem))
      files.push_back({*t, entry.path().string()});
    else
      problems.push_back({entry.path().string(), problem, false});
  }
  std::sort(files.begin(), files.end(), [](const TimedFile& a, const TimedFile& b) {
    return a.time_us < b.time_us || (a.time_us == b.time_us && a.path < b.path);
  });
  for (std::size_t i = 1; i < files.size(); ++i)
    if (files[i].time_us == files[i - 1].time_us)
      problems.push_back({files[i].path,
                          "names the same time as " + fs::path(files[i - 1].path).filename().string() +
                              " (one scan counted twice?)",
                          true});
  return files;
}

// A readable radar/ PNG is in the Oxford layout when its first row carries a time near its file
// name's, else bare; an unreadable one says nothing (its fault is reported when it is read).
enum class PngForm { kOxford, kBare, kUnreadable };
PngForm png_form(const fs::path& path) {
  std::vector<std::uint8_t> bytes;
  try {
    bytes = read_file_bytes(path.string());
    decode_gray_image(bytes, path.string());
  } catch (const InputError&) {
    return PngForm::kUnreadable;
  }
  try {
    const RadarSweep sweep = decode_oxford_radar_png(bytes, path.string());
    const std::int64_t name_us = timestamp_from_file_name(path.string());
    return std::llabs(sweep.row_time_us.front() - name_us) < 10'000'000 ? PngForm::kOxford : PngForm::kBare;
  } catch (const InputError&) {
    return PngForm::kBare;
  }
}

std::vector<fs::path> files_with(const fs::path& folder, std::initializer_list<const char*> extensions) {
  std::vector<fs::path> found;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(folder, error))
    for (const char* extension : extensions)
      if (entry.is_regular_file() && has_extension(entry.path(), extension)) found.push_back(entry.path());
  std::sort(found.begin(), found.end());
  return found;
}

LayoutDescription detect_radar_and_lidar_folders(const fs::path& base) {
  if (!files_with(base / "radar", {".jpg", ".jpeg"}).empty()) return builtin_layout("polar-images");
  for (const fs::path& png : files_with(base / "radar", {".png"})) {
    const PngForm form = png_form(png);
    if (form == PngForm::kUnreadable) continue;
    if (form == PngForm::kOxford) break;
    LayoutDescription layout = builtin_layout("polar-images");
    layout.radar.extension = ".png";
    return layout;
  }
  return builtin_layout("boreas");
}

void apply_overrides(LayoutDescription& layout, const DatasetOptions& options) {
  if (options.radar_resolution_m) {
    layout.radar.resolution_m = *options.radar_resolution_m;
    layout.radar.boreas_date_rule = false;
  }
  if (options.radar_range_offset_m) layout.radar.range_offset_m = *options.radar_range_offset_m;
  if (options.azimuth_reading) layout.radar.azimuth_reading = *options.azimuth_reading;
  if (options.lidar_spin_rate_hz) layout.lidar.spin_rate_hz = *options.lidar_spin_rate_hz;
  if (options.lidar_stamp) layout.lidar.stamp_in_spin = *options.lidar_stamp;
}

LayoutDescription chosen_layout(const std::string& root, const DatasetOptions& options, std::string& source) {
  if (options.layout) {
    source = "given";
    return *options.layout;
  }
  if (!options.layout_file.empty()) {
    source = options.layout_file;
    return layout_by_name_or_file(options.layout_file, options.orr_lidar);
  }
  const fs::path own = fs::path(root) / kLayoutFileName;
  if (fs::exists(own)) {
    source = own.string();
    return load_layout_yaml(own.string());
  }
  source = "detected";
  return detect_layout(root, options.orr_lidar);
}

// The range reading of a sweep: the layout's, Boreas's date rule, or a known Navtech's.
void set_range_reading(RadarSweep& sweep, const RadarLayoutDescription& radar) {
  std::optional<double> resolution = radar.resolution_m;
  if (!resolution && radar.boreas_date_rule)
    resolution = boreas_range_resolution_m(sweep.row_time_us.front());
  if (!resolution) resolution = radar_resolution_by_bins(sweep.num_bins);
  if (!resolution)
    throw InputError(sweep.source_path,
                     std::to_string(sweep.num_bins) +
                         " range bins is no Navtech liraco knows: give --radar-resolution or "
                         "radar.resolution_m in a layout file");
  sweep.range = {*resolution, radar.range_offset_m, radar.bin_centre_fraction};
  sweep.azimuth_reading = radar.azimuth_reading;
}

RadarSweep read_sweep(const TimedFile& file, const RadarLayoutDescription& radar) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(file.path);
  RadarSweep sweep;
  if (radar.form == RadarImageForm::kOxford) {
    sweep = decode_oxford_radar_png(bytes, file.path);
    sweep.file_time_us = file.time_us;
    apply_flag_meaning(sweep, radar.flag_byte_is_validity   ? RadarFlagMeaning::kValidFlag
                              : flag_byte_alternates(sweep) ? RadarFlagMeaning::kChirpDirection
                                                            : RadarFlagMeaning::kUnused);
  } else {
    sweep = sweep_from_bare_image(decode_gray_image(bytes, file.path), radar, file.time_us, file.path);
  }
  set_range_reading(sweep, radar);
  return sweep;
}

Eigen::Isometry3d radiate_truth(const std::string& path, const MountRotation& mount) {
  const RadiateLidarCalib calib = load_radiate_calib_yaml(path);
  return T_from_xi(
      {calib.rpy_deg[0], calib.rpy_deg[1], calib.rpy_deg[2], calib.t_m[0], calib.t_m[1], calib.t_m[2]},
      mount);
}

// A --calib file: RADIATE's YAML, else a 4x4 T_radar_lidar in text.
Eigen::Isometry3d truth_from_file(const std::string& path, const MountRotation& mount) {
  const fs::path file(path);
  if (has_extension(file, ".yaml") || has_extension(file, ".yml")) return radiate_truth(path, mount);
  return load_boreas_transform(path);
}

std::optional<Eigen::Isometry3d> try_load(
    Dataset& dataset, const fs::path& path,
    const std::function<Eigen::Isometry3d(const std::string&)>& loader) {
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
  const LayoutDescription& layout = dataset.layout;
  const MountRotation mount = dataset.mount;
  if (!options.calib_file.empty()) {
    if (!fs::exists(options.calib_file)) {
      dataset.problems.push_back({options.calib_file, "--calib: no such file", true});
      return;
    }
    dataset.T_radar_lidar_truth = try_load(dataset, options.calib_file,
                                           [&](const std::string& p) { return truth_from_file(p, mount); });
    if (dataset.T_radar_lidar_truth) dataset.truth_source = options.calib_file;
    return;
  }
  if (layout.truth == TruthFormat::kOrrExtrinsics) {
    const auto T_vehicle_radar = try_load(dataset, base / layout.truth_files[0], load_orr_extrinsic);
    const auto T_vehicle_lidar = try_load(dataset, base / layout.truth_files[1], load_orr_extrinsic);
    if (T_vehicle_radar && T_vehicle_lidar) {
      dataset.T_radar_lidar_truth = T_vehicle_radar->inverse() * *T_vehicle_lidar;
      dataset.truth_source = "inv(" + layout.truth_files[0] + ") * " + layout.truth_files[1];
    }
  } else if (layout.truth == TruthFormat::kBoreas4x4) {
    dataset.T_radar_lidar_truth = try_load(dataset, base / layout.truth_files[0], load_boreas_transform);
    if (dataset.T_radar_lidar_truth) dataset.truth_source = layout.truth_files[0];
  } else if (layout.truth == TruthFormat::kRadiateYaml) {
    for (const std::string& file : layout.truth_files) {
      if (!fs::exists(base / file)) continue;
      dataset.T_radar_lidar_truth =
          try_load(dataset, base / file, [&](const std::string& p) { return radiate_truth(p, mount); });
      if (dataset.T_radar_lidar_truth) dataset.truth_source = file;
      return;
    }
    dataset.problems.push_back({(base / layout.truth_files.front()).string(),
                                "missing calibration file (no ground truth; give --calib default-calib.yaml)",
                                false});
  }
}

EgoMotionByRadarTime read_ego_motion(Dataset& dataset) {
  const LayoutDescription& layout = dataset.layout;
  if (layout.ego_motion == EgoMotionFormat::kNone) {
    dataset.problems.push_back(
        {dataset.root, "the " + layout.name + " layout has no ego-motion: no speed per sweep", false});
    return {};
  }
  const fs::path path = fs::path(dataset.root) / layout.ego_motion_file;
  if (!fs::exists(path)) {
    dataset.problems.push_back({path.string(), "missing: no ego-motion, so no speed per sweep", false});
    return {};
  }
  try {
    EgoMotionByRadarTime motions = layout.ego_motion == EgoMotionFormat::kOrrRadarOdometry
                                       ? load_orr_radar_odometry(path.string())
                                       : load_boreas_radar_poses(path.string());
    if (motions.empty())
      dataset.problems.push_back({path.string(), "has no rows: no ego-motion, so no speed per sweep", false});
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

// One paired sweep before its pixels and scans are read: what selection needs.
struct PlannedFrame {
  TimedFile radar_file;
  std::vector<std::size_t> scans;  // into the LiDAR listing
  double score = 0.0;              // options.frame_score's, when frames are chosen by it
};

// Of the candidates (log order), `wanted` chosen by score: the best of each of `wanted` equal
// stretches of the log, so the choice spans the log (earliest on a tie).
std::vector<std::size_t> best_per_stretch(const std::vector<std::size_t>& candidates,
                                          const std::vector<PlannedFrame>& planned, std::size_t wanted) {
  if (candidates.size() <= wanted) return candidates;
  std::vector<std::size_t> chosen;
  for (std::size_t s = 0; s < wanted; ++s) {
    const std::size_t begin = s * candidates.size() / wanted, end = (s + 1) * candidates.size() / wanted;
    std::size_t best = candidates[begin];
    for (std::size_t i = begin + 1; i < end; ++i)
      if (planned[candidates[i]].score > planned[best].score) best = candidates[i];
    chosen.push_back(best);
  }
  return chosen;
}

std::vector<std::size_t> selected_frames(const Dataset& dataset, const std::vector<PlannedFrame>& planned,
                                         const DatasetOptions& options) {
  std::vector<std::size_t> candidates;
  const int stride = std::max(1, options.frame_stride);
  int seen = 0;
  for (std::size_t k = 0; k < dataset.frames.size(); ++k) {
    if (static_cast<int>(k) < options.first_frame) continue;
    if (options.stationary_only && !dataset.frames[k].stationary) continue;
    if (seen++ % stride != 0) continue;
    if (options.max_frames > 0 && static_cast<int>(candidates.size()) >= options.max_frames) break;
    candidates.push_back(k);
  }
  if (options.select_frames <= 0) return candidates;
  return best_per_stretch(candidates, planned, static_cast<std::size_t>(options.select_frames));
}

// A sweep that contributes nothing, or is shaped unlike the dataset's first, is a fault.
void check_sweep(const RadarSweep& sweep, const RadarSweep* first) {
  if (std::none_of(sweep.row_valid.begin(), sweep.row_valid.end(), [](bool valid) { return valid; }))
    throw InputError(sweep.source_path, "every row is flagged invalid: the sweep holds no data");
  if (first != nullptr && (sweep.num_rows != first->num_rows || sweep.num_bins != first->num_bins))
    throw InputError(sweep.source_path,
                     "is " + std::to_string(sweep.num_rows) + " x " + std::to_string(sweep.num_bins) +
                         " (rows x bins); the dataset's first sweep, " +
                         fs::path(first->source_path).filename().string() + ", is " +
                         std::to_string(first->num_rows) + " x " + std::to_string(first->num_bins));
}

struct SweepHeader {
  RadarSweep sweep;  // without its pixels
  TimedFile file;
  double score = 0.0;
};

// Every sweep read and checked once, kept without its pixels (a long log's sweeps would not fit;
// the selected ones are read again). Scored on the way when frames are chosen by score.
std::vector<SweepHeader> read_sweep_headers(Dataset& dataset, const std::vector<TimedFile>& files,
                                            const DatasetOptions& options) {
  std::vector<SweepHeader> sweeps;
  for (const TimedFile& file : files) {
    try {
      RadarSweep sweep = read_sweep(file, dataset.layout.radar);
      check_sweep(sweep, sweeps.empty() ? nullptr : &sweeps.front().sweep);
      const double score =
          options.select_frames > 0 ? options.frame_score(sweep, dataset.layout.radar.min_range_m) : 0.0;
      std::vector<std::uint8_t>().swap(sweep.power);
      sweeps.push_back({std::move(sweep), file, score});
    } catch (const InputError& error) {
      dataset.problems.push_back({error.path(), error.problem(), true});
    }
  }
  return sweeps;
}

// One frame per sweep with a scan in time; the scans are listed, not read.
std::vector<PlannedFrame> pair_sweeps(Dataset& dataset, std::vector<SweepHeader>& sweeps,
                                      const std::vector<TimedFile>& scans, const DatasetOptions& options) {
  std::vector<PlannedFrame> planned;
  std::vector<bool> used(scans.size(), false);
  for (auto& [sweep, file, score] : sweeps) {
    const std::vector<std::size_t> paired = pair_scans(sweep, scans, options);
    if (paired.empty()) {
      dataset.problems.push_back({sweep.source_path,
                                  "radar sweep has no LiDAR scan in time (" +
                                      std::string(pairing_name(options.pairing)) + " pairing)",
                                  !options.drop_unpaired});
      continue;
    }
    for (std::size_t index : paired) used[index] = true;
    planned.push_back({file, paired, score});
    Frame frame;
    frame.radar = std::move(sweep);
    dataset.frames.push_back(std::move(frame));
  }
  dataset.lidar_scans_unpaired = static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
  return planned;
}

LidarScan read_scan(const std::string& path, std::int64_t time_us, const LidarLayoutDescription& lidar) {
  LidarScan scan = load_lidar_file(path, lidar.format, time_us);
  if (scan.point_time_s.empty())
    scan.point_time_s = estimate_spin_times_s(scan, lidar.spin_rate_hz, lidar.stamp_in_spin);
  return scan;
}

// Deferred: the sweep as its header was read, and each scan its path and stamp.
void keep_frame_files(Frame& frame, const PlannedFrame& planned, const std::vector<TimedFile>& scans) {
  for (std::size_t index : planned.scans) {
    LidarScan scan;
    scan.source_path = scans[index].path;
    scan.time_us = scans[index].time_us;
    frame.lidar_scans.push_back(std::move(scan));
  }
}

// The selected frames with their pixels and scans; a frame whose every scan fails is dropped
// (its faults are the dataset's problems); deferred, only their files.
void load_selected(Dataset& dataset, const std::vector<PlannedFrame>& planned, const std::vector<std::size_t>& selected,
                   const std::vector<TimedFile>& scans, bool scored) {
  std::vector<Frame> loaded;
  for (std::size_t k : selected) {
    Frame& frame = dataset.frames[k];
    if (dataset.frames_deferred) {
      keep_frame_files(frame, planned[k], scans);
    } else {
      try {
        frame.radar = read_sweep(planned[k].radar_file, dataset.layout.radar);
      } catch (const InputError& error) {
        dataset.problems.push_back({error.path(), error.problem(), true});
        continue;
      }
      for (std::size_t index : planned[k].scans) {
        try {
          frame.lidar_scans.push_back(read_scan(scans[index].path, scans[index].time_us, dataset.layout.lidar));
        } catch (const InputError& error) {
          dataset.problems.push_back({error.path(), error.problem(), true});
        }
      }
    }
    if (frame.lidar_scans.empty()) continue;
    dataset.frame_log_index.push_back(k);
    if (scored) dataset.frame_score.push_back(planned[k].score);
    loaded.push_back(std::move(frame));
  }
  dataset.frames = std::move(loaded);
}

// What the selected frames' files hold on disk (a file that cannot be sized counts nothing).
std::uintmax_t files_bytes(const std::vector<PlannedFrame>& planned, const std::vector<std::size_t>& selected,
                           const std::vector<TimedFile>& scans) {
  std::uintmax_t bytes = 0;
  const auto add = [&](const std::string& path) {
    std::error_code error;
    const std::uintmax_t size = fs::file_size(path, error);
    if (!error) bytes += size;
  };
  for (std::size_t k : selected) {
    add(planned[k].radar_file.path);
    for (std::size_t index : planned[k].scans) add(scans[index].path);
  }
  return bytes;
}

void attach_ego_motion(Dataset& dataset, const EgoMotionByRadarTime& motions) {
  std::vector<std::optional<double>> speeds;
  for (Frame& frame : dataset.frames) {
    const auto it = motions.find(frame.radar.file_time_us);
    if (it != motions.end()) frame.ego_motion = it->second;
    speeds.push_back(frame.ego_motion ? std::optional<double>(frame.ego_motion->speed_mps) : std::nullopt);
  }
  const std::vector<bool> stationary = stationary_frames(speeds);
  for (std::size_t k = 0; k < dataset.frames.size(); ++k) dataset.frames[k].stationary = stationary[k];
}

}  // namespace

const char* dataset_layout_name(DatasetLayout layout) {
  switch (layout) {
    case DatasetLayout::kOrr:
      return "orr";
    case DatasetLayout::kBoreas:
      return "boreas";
    case DatasetLayout::kRadiate:
      return "radiate";
    case DatasetLayout::kMulran:
      return "mulran";
    case DatasetLayout::kPolarImages:
      return "polar-images";
  }
  return "?";
}

DatasetLayout dataset_layout_from_name(const std::string& name) {
  for (DatasetLayout layout : {DatasetLayout::kOrr, DatasetLayout::kBoreas, DatasetLayout::kRadiate,
                               DatasetLayout::kMulran, DatasetLayout::kPolarImages})
    if (name == dataset_layout_name(layout)) return layout;
  throw std::invalid_argument("unknown layout '" + name +
                              "' (expected orr, boreas, radiate, mulran or polar-images)");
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

LayoutDescription detect_layout(const std::string& root, const std::string& orr_lidar) {
  const fs::path base(root);
  if (!is_dir(base)) throw InputError(root, "not a folder");
  if (is_dir(base / "radar") && is_dir(base / "lidar")) return detect_radar_and_lidar_folders(base);
  if (is_dir(base / "radar") && (is_dir(base / "velodyne_left") || is_dir(base / "velodyne_right"))) {
    const std::string lidar = is_dir(base / orr_lidar)         ? orr_lidar
                              : is_dir(base / "velodyne_left") ? "velodyne_left"
                                                               : "velodyne_right";
    return builtin_layout("orr", lidar);
  }
  if (is_dir(base / "Navtech_Polar") && is_dir(base / "velo_lidar")) return builtin_layout("radiate");
  if (is_dir(base / "sensor_data" / "Ouster")) {
    if (is_dir(base / "sensor_data" / "radar" / "polar_oxford_form")) return builtin_layout("mulran-oxford");
    if (is_dir(base / "sensor_data" / "radar" / "polar")) return builtin_layout("mulran");
  }
  throw InputError(
      root,
      "unknown dataset layout (expected ORR: radar/ and velodyne_left/; Boreas or polar images: "
      "radar/ and lidar/; RADIATE: Navtech_Polar/ and velo_lidar/; MulRan: sensor_data/radar/polar/ "
      "and sensor_data/Ouster/; or describe it in liraco.yaml or --layout FILE)");
}

double boreas_range_resolution_m(std::int64_t radar_time_us) {
  constexpr std::int64_t kSwitchUs = 1632182400LL * 1000000LL;
  return radar_time_us < kSwitchUs ? 0.0596 : 0.04381;
}

std::vector<bool> stationary_frames(const std::vector<std::optional<double>>& speed_mps, double threshold_mps,
                                    int window) {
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

LayoutDescription resolve_layout(const std::string& root, const DatasetOptions& options,
                                 std::string& source) {
  if (!is_dir(root)) throw InputError(root, "not a folder");
  LayoutDescription layout = chosen_layout(root, options, source);
  apply_overrides(layout, options);
  return layout;
}

Dataset read_dataset(const std::string& root, const DatasetOptions& options) {
  Dataset dataset;
  dataset.root = root;
  dataset.frames_deferred = options.defer_frames;
  if (!is_dir(root)) throw InputError(root, "not a folder");
  dataset.layout = resolve_layout(root, options, dataset.layout_source);
  const LayoutDescription& layout = dataset.layout;
  try {
    dataset.mount = mount_from_name(layout.mount);
  } catch (const std::invalid_argument& error) {
    throw InputError(dataset.layout_source, error.what());
  }
  dataset.radar_min_range_m = layout.radar.min_range_m;
  const std::string radar_dir = (fs::path(root) / layout.radar.folder).string();
  const std::string lidar_dir = (fs::path(root) / layout.lidar.folder).string();
  if (!is_dir(radar_dir)) throw InputError(radar_dir, "missing radar folder (" + layout.name + " layout)");
  if (!is_dir(lidar_dir)) throw InputError(lidar_dir, "missing LiDAR folder (" + layout.name + " layout)");
  const auto list = [&](const std::string& dir, const std::string& extension, FileTime time,
                        const std::string& stamps, const char* sensor) {
    std::optional<std::vector<TimedFile>> files =
        list_timed_files(root, dir, extension, time, stamps, dataset.problems);
    if (files && files->empty())
      dataset.problems.push_back({dir, std::string("no ") + sensor + " " + extension + " files", true});
    return files.value_or(std::vector<TimedFile>{});
  };
  const std::vector<TimedFile> radar_files =
      list(radar_dir, layout.radar.extension, layout.radar.time, layout.radar.stamp_file, "radar");
  const std::vector<TimedFile> lidar_files =
      list(lidar_dir, layout.lidar.extension, layout.lidar.time, layout.lidar.stamp_file, "LiDAR");
  dataset.radar_files_found = radar_files.size();
  dataset.lidar_files_found = lidar_files.size();
  if (options.select_frames > 0 && !options.frame_score)
    throw std::invalid_argument("choosing frames by score needs a frame score");
  std::vector<SweepHeader> sweeps = read_sweep_headers(dataset, radar_files, options);
  const std::vector<PlannedFrame> planned = pair_sweeps(dataset, sweeps, lidar_files, options);
  attach_ego_motion(dataset, read_ego_motion(dataset));
  read_ground_truth(dataset, options);
  const std::vector<std::size_t> selected = selected_frames(dataset, planned, options);
  if (options.defer_frames_above_bytes > 0 &&
      files_bytes(planned, selected, lidar_files) > options.defer_frames_above_bytes)
    dataset.frames_deferred = true;
  load_selected(dataset, planned, selected, lidar_files, options.select_frames > 0);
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

Frame read_frame(const Dataset& dataset, std::size_t k) {
  Frame frame = dataset.frames.at(k);
  if (!dataset.frames_deferred) return frame;
  RadarSweep& header = frame.radar;
  RadarSweep read = read_sweep({header.file_time_us, header.source_path}, dataset.layout.radar);
  if (read.num_rows != header.num_rows || read.num_bins != header.num_bins)
    throw InputError(header.source_path, "changed on disk since the dataset was read");
  header.power = std::move(read.power);
  for (LidarScan& scan : frame.lidar_scans) scan = read_scan(scan.source_path, scan.time_us, dataset.layout.lidar);
  return frame;
}

}  // namespace liraco
