#include "dataset_cli.hpp"

#include <cmath>

#include "liraco/pipeline/frame_selection.hpp"

namespace liraco::app {

void DatasetCli::add_to(CLI::App& command) {
  command.add_option("dataset", root, "dataset folder (ORR, Boreas, RADIATE, MulRan, polar images, or described)")->required();
  command.add_option("--layout", layout,
                     "how the folder is laid out: orr, boreas, radiate, mulran, mulran-oxford, polar-images, or a YAML "
                     "file (default: the folder's liraco.yaml, else detected; inspect --print-layout shows it)");
  command.add_option("--calib", calib_file,
                     "ground truth from this file: a 4x4 T_radar_lidar in text, or RADIATE's default-calib.yaml");
  command.add_option("--pairing", pairing, "nearest (one scan per sweep) or overlap (all during it)")
      ->capture_default_str();
  command.add_option("--azimuth-reading", azimuth_reading,
                     "centre (encoder angle is the row centre) or start; default: the dataset's");
  resolution_option = command.add_option("--radar-resolution", resolution_m, "override the radar range resolution [m/bin]");
  range_offset_option = command.add_option("--radar-range-offset", range_offset_m, "override the radar range offset [m]");
  command.add_option("--first-frame", first_frame, "skip frames before this index")->capture_default_str();
  command.add_option("--frames", max_frames, "use at most this many frames (0: all)")->capture_default_str();
  command.add_option("--frame-stride", frame_stride,
                     "of the frames from --first-frame (stationary ones with --stationary-only), keep every this many")
      ->capture_default_str();
  command.add_flag("--stationary-only", stationary_only, "keep only stationary frames");
  command.add_option("--select-frames", select_frames,
                     "of the frames the options above leave, this many chosen automatically: the one with the most "
                     "radar structure around it (occupied cells' weight, log-summed over 16 azimuth sectors) in each of "
                     "as many equal stretches of the log; only those are read (0: off)")
      ->capture_default_str();
  command.add_flag("--drop-unpaired", drop_unpaired, "skip radar sweeps with no LiDAR scan in time");
  command.add_option("--orr-lidar", orr_lidar, "ORR LiDAR folder")->capture_default_str();
  command.add_option("--lidar-stamp", lidar_stamp,
                     "where a LiDAR file's stamp lies in its spin, for files without per-point times: start, middle or "
                     "end (default: the layout's; ORR middle)");
  spin_rate_option = command.add_option("--lidar-spin-rate", lidar_spin_rate_hz,
                                        "spin rate for files without per-point times [Hz] (default: the layout's; ORR 20)");
}

void DatasetCli::add_streaming_to(CLI::App& command) {
  stream_frames = "auto";
  command
      .add_option("--stream-frames", stream_frames,
                  "on: read each frame's pixels and points only while preparing it, so a long log is never held "
                  "whole (every preparation -- range offsets, model variants -- reads the files again); auto: "
                  "when the selected frames' files exceed 2 GiB")
      ->check(CLI::IsMember({"on", "off", "auto"}))
      ->capture_default_str();
}

DatasetOptions DatasetCli::options(const OccupancyOptions& occupancy) const {
  DatasetOptions options;
  options.pairing = pairing_from_name(pairing);
  if (!azimuth_reading.empty()) options.azimuth_reading = azimuth_reading_from_name(azimuth_reading);
  if (resolution_option != nullptr && resolution_option->count() > 0) {
    if (!(resolution_m > 0.0 && resolution_m <= 10.0))
      throw std::invalid_argument("--radar-resolution must be in (0, 10] m per bin");
    options.radar_resolution_m = resolution_m;
  }
  if (range_offset_option != nullptr && range_offset_option->count() > 0) {
    if (!(std::abs(range_offset_m) <= 100.0)) throw std::invalid_argument("--radar-range-offset must be within +-100 m");
    options.radar_range_offset_m = range_offset_m;
  }
  if (first_frame < 0 || max_frames < 0)
    throw std::invalid_argument("--first-frame and --frames must not be negative");
  if (frame_stride < 1 || frame_stride > 1000000) throw std::invalid_argument("--frame-stride must be 1 to 1000000");
  options.frame_stride = frame_stride;
  options.first_frame = first_frame;
  options.max_frames = max_frames;
  options.stationary_only = stationary_only;
  if (select_frames < 0 || select_frames > 1000000) throw std::invalid_argument("--select-frames must be 0 to 1000000");
  options.select_frames = select_frames;
  if (select_frames > 0) options.frame_score = structure_frame_score(occupancy);
  options.drop_unpaired = drop_unpaired;
  options.defer_frames = stream_frames == "on";
  if (stream_frames == "auto") options.defer_frames_above_bytes = kAutoStreamBytes;
  options.orr_lidar = orr_lidar;
  if (!lidar_stamp.empty()) options.lidar_stamp = spin_stamp_from_name(lidar_stamp);
  if (spin_rate_option != nullptr && spin_rate_option->count() > 0) {
    if (!(lidar_spin_rate_hz > 0.0 && lidar_spin_rate_hz < 1000.0))
      throw std::invalid_argument("--lidar-spin-rate must be in (0, 1000) Hz");
    options.lidar_spin_rate_hz = lidar_spin_rate_hz;
  }
  options.layout_file = layout;
  options.calib_file = calib_file;
  return options;
}

}  // namespace liraco::app
