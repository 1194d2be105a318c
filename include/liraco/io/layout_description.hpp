#pragma once
// What a dataset folder holds and how to read it: the radar images and their timing, the LiDAR
// files, the nominal mount, the ground truth and the ego-motion. Built in for ORR, Boreas,
// RADIATE, MulRan and bare polar images; any other rig is described in a YAML file
// (`--layout FILE`, or `liraco.yaml` in the folder). docs/conventions.md tabulates them.
#include <optional>
#include <string>
#include <vector>

#include "liraco/data/radar_sweep.hpp"
#include "liraco/lidar/spin_times.hpp"

namespace liraco {

enum class RadarImageForm {
  kOxford,  // one row per azimuth, 11 metadata bytes first (time, encoder count, flag)
  kBare,    // power only: the file's stamp and the image's shape are all there is
};

enum class FileTime {
  kNameMicroseconds,  // the file name is the UNIX time in us
  kNameNanoseconds,   // ... in ns (MulRan)
  kStampFile,         // a "Frame: 000001 Time: 1574859771.744660272" line per frame (RADIATE)
};

enum class StampInSweep { kStart, kMiddle, kEnd };  // where a bare image's stamp lies in its sweep

enum class LidarFileFormat {
  kOrrPlanar,  // float32 planar x.., y.., z.., intensity..
  kBoreas6,    // float32 interleaved x y z intensity ring t
  kXyzi,       // float32 interleaved x y z intensity
  kText,       // x,y,z,intensity[,ring] per line, comma- or space-separated, optional header
  kPcd,        // PCL's PCD, ASCII or binary, fields x y z [intensity]
};

struct RadarLayoutDescription {
  std::string folder = "radar";
  std::string extension = ".png";  // .png, .jpg or .jpeg
  RadarImageForm form = RadarImageForm::kOxford;
  bool azimuths_in_columns = false;  // bare images only: a column per azimuth (RADIATE)
  FileTime time = FileTime::kNameMicroseconds;
  std::string stamp_file;  // relative to the folder's root, for kStampFile
  // Bare images: the rows' times and angles are made from these.
  StampInSweep stamp_in_sweep = StampInSweep::kMiddle;
  double sweep_period_s = 0.25;
  int azimuth_count = 0;  // 0: the image's; otherwise the image must have this many
  double first_azimuth_deg = 0.0;
  // Range of bin j = (j + bin_centre_fraction) * resolution + offset. No resolution: by the bin
  // count of a known Navtech (radar_resolution_by_bins), or Boreas's date rule for Boreas.
  std::optional<double> resolution_m;
  bool boreas_date_rule = false;
  double range_offset_m = -0.31;
  double bin_centre_fraction = 0.0;
  AzimuthReading azimuth_reading = AzimuthReading::kCentre;
  bool flag_byte_is_validity = false;  // Oxford form: byte 10 = 255 measured, else skipped (ORR)
  double min_range_m = 0.0;
};

struct LidarLayoutDescription {
  std::string folder = "lidar";
  std::string extension = ".bin";
  LidarFileFormat format = LidarFileFormat::kBoreas6;
  FileTime time = FileTime::kNameMicroseconds;
  std::string stamp_file;
  // Files without per-point times get them from their azimuths (lidar/spin_times.hpp).
  double spin_rate_hz = 10.0;
  SpinStamp stamp_in_spin = SpinStamp::kMiddle;
};

enum class TruthFormat {
  kNone,
  kOrrExtrinsics,  // two files: the radar's and the LiDAR's pose in the vehicle frame
  kBoreas4x4,      // one 4x4 T_radar_lidar in text
  kRadiateYaml,    // RADIATE's config/default-calib.yaml: lidar_calib T (m), R (deg)
};

enum class EgoMotionFormat { kNone, kOrrRadarOdometry, kBoreasRadarPoses };

struct LayoutDescription {
  std::string name = "described";
  std::string base = "polar-images";  // the built-in one a described layout starts from
  RadarLayoutDescription radar;
  LidarLayoutDescription lidar;
  std::string mount = "identity";
  TruthFormat truth = TruthFormat::kNone;
  std::vector<std::string> truth_files;  // relative to the root (first existing one, for YAML)
  EgoMotionFormat ego_motion = EgoMotionFormat::kNone;
  std::string ego_motion_file;
};

// The built-in descriptions: orr (velodyne_left or _right), boreas, radiate, mulran (bare polar
// images; mulran-oxford for the 11-column form) and polar-images (radar/*.jpg|png + Boreas lidar).
std::vector<std::string> builtin_layout_names();
LayoutDescription builtin_layout(const std::string& name, const std::string& orr_lidar = "velodyne_left");
std::string builtin_layout_list();  // "orr, boreas, ..." for messages
// A built-in layout by its name, else the YAML description in that file; InputError naming it
// when it is neither.
LayoutDescription layout_by_name_or_file(const std::string& name_or_file, const std::string& orr_lidar = "velodyne_left");

// Reads a YAML description: every key optional (defaults: `base`, else polar-images), unknown keys
// and bad values refused with InputError naming the file, the line and the key.
LayoutDescription parse_layout_yaml(const std::string& text, const std::string& name);
LayoutDescription load_layout_yaml(const std::string& path);
// The description as YAML that parse_layout_yaml reads back to the same description.
std::string layout_yaml(const LayoutDescription& layout);

// The range resolution of the Navtech radars whose bin counts are known (3768: CTS350-X in ORR,
// 0.0432 m; 3360: CIR204-H / CIR304-H, 0.0596 m; 6848: Boreas-RT, 0.04381 m; 576: RADIATE's
// CTS350-X at 100 m, 0.173611 m); nothing for any other count.
std::optional<double> radar_resolution_by_bins(int bins);

const char* lidar_file_format_name(LidarFileFormat format);

}  // namespace liraco
