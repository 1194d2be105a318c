#include "liraco/io/layout_description.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "liraco/geometry/extrinsic.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/yaml_guard.hpp"
#include "liraco/util/input_error.hpp"

namespace liraco {
namespace {

template <typename Enum>
using NameTable = std::vector<std::pair<const char*, Enum>>;

const NameTable<FileTime> kFileTimes = {{"file-name-us", FileTime::kNameMicroseconds},
                                        {"file-name-ns", FileTime::kNameNanoseconds},
                                        {"stamp-file", FileTime::kStampFile}};
const NameTable<StampInSweep> kStampsInSweep = {
    {"start", StampInSweep::kStart}, {"middle", StampInSweep::kMiddle}, {"end", StampInSweep::kEnd}};
const NameTable<SpinStamp> kSpinStamps = {
    {"start", SpinStamp::kStart}, {"middle", SpinStamp::kMiddle}, {"end", SpinStamp::kEnd}};
const NameTable<LidarFileFormat> kLidarFormats = {{"orr-planar", LidarFileFormat::kOrrPlanar},
                                                  {"boreas6", LidarFileFormat::kBoreas6},
                                                  {"xyzi", LidarFileFormat::kXyzi},
                                                  {"text", LidarFileFormat::kText},
                                                  {"pcd", LidarFileFormat::kPcd}};
const NameTable<RadarImageForm> kImageForms = {{"oxford", RadarImageForm::kOxford},
                                               {"bare", RadarImageForm::kBare}};
const NameTable<AzimuthReading> kReadings = {{"centre", AzimuthReading::kCentre},
                                             {"start", AzimuthReading::kStart}};
const NameTable<TruthFormat> kTruthFormats = {{"none", TruthFormat::kNone},
                                              {"orr-extrinsics", TruthFormat::kOrrExtrinsics},
                                              {"boreas-4x4", TruthFormat::kBoreas4x4},
                                              {"radiate-yaml", TruthFormat::kRadiateYaml}};
const NameTable<EgoMotionFormat> kEgoFormats = {{"none", EgoMotionFormat::kNone},
                                                {"orr-radar-odometry", EgoMotionFormat::kOrrRadarOdometry},
                                                {"boreas-radar-poses", EgoMotionFormat::kBoreasRadarPoses}};

template <typename Enum>
const char* name_of(const NameTable<Enum>& table, Enum value) {
  for (const auto& [name, entry] : table)
    if (entry == value) return name;
  return "?";
}

template <typename Enum>
std::string choices(const NameTable<Enum>& table) {
  std::string text;
  for (const auto& entry : table) text += (text.empty() ? "" : ", ") + std::string(entry.first);
  return text;
}

LayoutDescription orr_layout(const std::string& orr_lidar) {
  LayoutDescription d;
  d.name = "orr";
  d.base = d.name;
  // The SDK applies no range offset and centres rows on their encoder angles; the LiDAR agrees
  // best with Navtech's -0.31 m and rows that start at their angles (docs/accuracy.md).
  d.radar.resolution_m = 0.0432;
  d.radar.bin_centre_fraction = 0.5;
  d.radar.azimuth_reading = AzimuthReading::kStart;
  d.radar.flag_byte_is_validity = true;
  d.lidar = {orr_lidar, ".bin", LidarFileFormat::kOrrPlanar, FileTime::kNameMicroseconds,
             "",        20.0,   SpinStamp::kMiddle};
  d.mount = "rz180";
  d.truth = TruthFormat::kOrrExtrinsics;
  d.truth_files = {"extrinsics/radar.txt", "extrinsics/" + orr_lidar + ".txt"};
  d.ego_motion = EgoMotionFormat::kOrrRadarOdometry;
  d.ego_motion_file = "gt/radar_odometry.csv";
  return d;
}

LayoutDescription boreas_layout() {
  LayoutDescription d;
  d.name = "boreas";
  d.base = d.name;
  d.radar.boreas_date_rule = true;
  d.radar.min_range_m = 2.5;  // its loaders zero the bins below
  d.mount = "rx180";
  d.truth = TruthFormat::kBoreas4x4;
  d.truth_files = {"calib/T_radar_lidar.txt"};
  d.ego_motion = EgoMotionFormat::kBoreasRadarPoses;
  d.ego_motion_file = "applanix/radar_poses.csv";
  return d;
}

// RADIATE (radiate_sdk): a column per azimuth, column 0 at azimuth 0, 0.9 deg a column; bin j
// at j * 100 m / 576; stamps are times of arrival (so the end of the sweep). The SDK draws LiDAR
// +x right and +y up over its radar image (azimuth 0 up, clockwise), so a return at (r, az) lies
// near LiDAR (r sin az, r cos az, up): R_mount = Rz(90) Rx(180) in our z-down radar frame.
LayoutDescription radiate_layout() {
  LayoutDescription d;
  d.name = "radiate";
  d.base = d.name;
  d.radar.folder = "Navtech_Polar";
  d.radar.form = RadarImageForm::kBare;
  d.radar.azimuths_in_columns = true;
  d.radar.time = FileTime::kStampFile;
  d.radar.stamp_file = "Navtech_Polar.txt";
  d.radar.stamp_in_sweep = StampInSweep::kEnd;
  d.radar.resolution_m = 100.0 / 576.0;
  d.radar.range_offset_m = 0.0;
  d.lidar = {"velo_lidar",     ".csv", LidarFileFormat::kText, FileTime::kStampFile,
             "velo_lidar.txt", 10.0,   SpinStamp::kEnd};
  d.mount = "rz90*rx180";
  d.truth = TruthFormat::kRadiateYaml;
  d.truth_files = {"config/default-calib.yaml", "default-calib.yaml", "../config/default-calib.yaml"};
  return d;
}

// MulRan: polar images of 400 azimuth rows, file names in ns; Ouster scans float32 xyzi. Both
// sensors' published poses are in base_link (x forward, z up); our radar frame turns clockwise
// (z down) and the Ouster faces backwards, so R_mount = Ry(180) (docs/conventions.md).
LayoutDescription mulran_layout(bool oxford_form) {
  LayoutDescription d;
  d.name = oxford_form ? "mulran-oxford" : "mulran";
  d.base = d.name;
  d.radar.folder = oxford_form ? "sensor_data/radar/polar_oxford_form" : "sensor_data/radar/polar";
  d.radar.form = oxford_form ? RadarImageForm::kOxford : RadarImageForm::kBare;
  d.radar.time = FileTime::kNameNanoseconds;
  d.radar.stamp_in_sweep = StampInSweep::kStart;
  d.lidar = {"sensor_data/Ouster", ".bin", LidarFileFormat::kXyzi, FileTime::kNameNanoseconds, "", 10.0,
             SpinStamp::kStart};
  d.mount = "ry180";
  d.truth = TruthFormat::kBoreas4x4;
  d.truth_files = {"calib/T_radar_lidar.txt"};
  return d;
}

// Bare polar images beside Boreas LiDAR files of the same names (the LiRaCo authors' example).
LayoutDescription polar_images_layout() {
  LayoutDescription d;
  d.name = "polar-images";
  d.base = d.name;
  d.radar.extension = ".jpg";
  d.radar.form = RadarImageForm::kBare;
  d.radar.first_azimuth_deg = 0.45;  // Boreas's first encoder count, 7 of 5600 (FORMATS.md)
  d.mount = "rx180";
  d.truth = TruthFormat::kBoreas4x4;
  d.truth_files = {"calib/T_radar_lidar.txt"};
  return d;
}

// ---- YAML -------------------------------------------------------------------------------------

class YamlReader {
 public:
  explicit YamlReader(std::string name) : name_(std::move(name)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& problem) const {
    const int line = node.Mark().line;
    throw InputError(name_, (line >= 0 ? "line " + std::to_string(line + 1) + ": " : std::string()) + key +
                                ": " + problem);
  }

  // Refuses keys of a mapping that are not in `known`.
  void check_keys(const YAML::Node& map, const std::string& where, const std::set<std::string>& known) const {
    if (!map.IsMap()) fail(map, where, "must be a mapping of keys to values");
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>();
      if (!known.count(key)) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(entry.first, where.empty() ? key : where + "." + key, "unknown key (known: " + list + ")");
      }
    }
  }

  std::string text(const YAML::Node& map, const char* key, const std::string& where,
                   std::string fallback) const {
    const YAML::Node node = map[key];
    if (!node) return fallback;
    if (!node.IsScalar()) fail(node, where + key, "must be a single value");
    return node.as<std::string>();
  }

  double number(const YAML::Node& map, const char* key, const std::string& where, double fallback, double lo,
                double hi) const {
    const YAML::Node node = map[key];
    if (!node) return fallback;
    double value = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value))
      fail(node, where + key, "must be a number, found '" + node.as<std::string>("?") + "'");
    if (value < lo || value > hi)
      fail(node, where + key,
           "must lie in [" + format_number(lo) + ", " + format_number(hi) + "], found " +
               format_number(value));
    return value;
  }

  template <typename Enum>
  Enum choice(const YAML::Node& map, const char* key, const std::string& where, const NameTable<Enum>& table,
              Enum fallback) const {
    const YAML::Node node = map[key];
    if (!node) return fallback;
    const std::string value = node.IsScalar() ? node.as<std::string>() : std::string("(not a value)");
    for (const auto& [name, entry] : table)
      if (value == name) return entry;
    fail(node, where + key, "unknown value '" + value + "' (expected " + choices(table) + ")");
  }

  std::string relative_path(const YAML::Node& map, const char* key, const std::string& where,
                            std::string fallback, bool allow_parent = false) const {
    const std::string path = text(map, key, where, std::move(fallback));
    if (!path.empty() && path.front() == '/')
      fail(map[key], where + key, "must be relative to the dataset folder");
    if (!allow_parent &&
        (path == ".." || path.rfind("../", 0) == 0 || path.find("/../") != std::string::npos))
      fail(map[key], where + key, "must lie inside the dataset folder (no '..')");
    return path;
  }

 private:
  static std::string format_number(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
  }
  std::string name_;
};

void read_radar(const YamlReader& in, const YAML::Node& node, RadarLayoutDescription& radar) {
  in.check_keys(node, "radar",
                {"folder", "extension", "form", "azimuths", "time", "stamp_file", "stamp_in_sweep",
                 "sweep_period_s", "azimuth_count", "first_azimuth_deg", "resolution_m", "range_offset_m",
                 "bin_centre_fraction", "azimuth_reading", "flag_byte", "min_range_m"});
  const std::string w = "radar.";
  radar.folder = in.relative_path(node, "folder", w, radar.folder);
  radar.extension = in.text(node, "extension", w, radar.extension);
  if (radar.extension != ".png" && radar.extension != ".jpg" && radar.extension != ".jpeg")
    in.fail(node["extension"], w + "extension",
            "must be .png, .jpg or .jpeg, found '" + radar.extension + "'");
  radar.form = in.choice(node, "form", w, kImageForms, radar.form);
  const std::string azimuths = in.text(node, "azimuths", w, radar.azimuths_in_columns ? "columns" : "rows");
  if (azimuths != "rows" && azimuths != "columns")
    in.fail(node["azimuths"], w + "azimuths", "must be rows or columns, found '" + azimuths + "'");
  radar.azimuths_in_columns = azimuths == "columns";
  radar.time = in.choice(node, "time", w, kFileTimes, radar.time);
  radar.stamp_file = in.relative_path(node, "stamp_file", w, radar.stamp_file);
  radar.stamp_in_sweep = in.choice(node, "stamp_in_sweep", w, kStampsInSweep, radar.stamp_in_sweep);
  radar.sweep_period_s = in.number(node, "sweep_period_s", w, radar.sweep_period_s, 0.01, 10.0);
  radar.azimuth_count = static_cast<int>(in.number(node, "azimuth_count", w, radar.azimuth_count, 0, 100000));
  radar.first_azimuth_deg = in.number(node, "first_azimuth_deg", w, radar.first_azimuth_deg, -360.0, 360.0);
  if (node["resolution_m"]) {
    if (in.text(node, "resolution_m", w, "") == "auto") {
      radar.resolution_m.reset();
    } else {
      radar.resolution_m = in.number(node, "resolution_m", w, 0.0, 1e-4, 10.0);
      radar.boreas_date_rule = false;
    }
  }
  radar.range_offset_m = in.number(node, "range_offset_m", w, radar.range_offset_m, -100.0, 100.0);
  radar.bin_centre_fraction = in.number(node, "bin_centre_fraction", w, radar.bin_centre_fraction, 0.0, 1.0);
  radar.azimuth_reading = in.choice(node, "azimuth_reading", w, kReadings, radar.azimuth_reading);
  const std::string flag = in.text(node, "flag_byte", w, radar.flag_byte_is_validity ? "validity" : "ignore");
  if (flag != "validity" && flag != "ignore")
    in.fail(node["flag_byte"], w + "flag_byte", "must be validity or ignore, found '" + flag + "'");
  radar.flag_byte_is_validity = flag == "validity";
  radar.min_range_m = in.number(node, "min_range_m", w, radar.min_range_m, 0.0, 1000.0);
  if (radar.time == FileTime::kStampFile && radar.stamp_file.empty())
    in.fail(node, w + "stamp_file", "time: stamp-file needs a stamp_file");
}

void read_lidar(const YamlReader& in, const YAML::Node& node, LidarLayoutDescription& lidar) {
  in.check_keys(node, "lidar",
                {"folder", "extension", "format", "time", "stamp_file", "spin_rate_hz", "stamp_in_spin"});
  const std::string w = "lidar.";
  lidar.folder = in.relative_path(node, "folder", w, lidar.folder);
  lidar.extension = in.text(node, "extension", w, lidar.extension);
  if (lidar.extension.size() < 2 || lidar.extension.front() != '.')
    in.fail(node["extension"], w + "extension",
            "must be a file extension such as .bin, found '" + lidar.extension + "'");
  lidar.format = in.choice(node, "format", w, kLidarFormats, lidar.format);
  lidar.time = in.choice(node, "time", w, kFileTimes, lidar.time);
  lidar.stamp_file = in.relative_path(node, "stamp_file", w, lidar.stamp_file);
  lidar.spin_rate_hz = in.number(node, "spin_rate_hz", w, lidar.spin_rate_hz, 0.1, 1000.0);
  lidar.stamp_in_spin = in.choice(node, "stamp_in_spin", w, kSpinStamps, lidar.stamp_in_spin);
  if (lidar.time == FileTime::kStampFile && lidar.stamp_file.empty())
    in.fail(node, w + "stamp_file", "time: stamp-file needs a stamp_file");
}

LayoutDescription read_description(const YamlReader& in, const YAML::Node& root) {
  in.check_keys(root, "", {"base", "radar", "lidar", "mount", "ground_truth", "ego_motion"});
  const std::string base = in.text(root, "base", "", "polar-images");
  LayoutDescription d;
  try {
    d = builtin_layout(base);
  } catch (const std::invalid_argument& error) {
    in.fail(root["base"], "base", error.what());
  }
  d.name = "described";
  d.base = base;
  if (root["radar"]) read_radar(in, root["radar"], d.radar);
  if (root["lidar"]) read_lidar(in, root["lidar"], d.lidar);
  d.mount = in.text(root, "mount", "", d.mount);
  try {
    mount_from_name(d.mount);
  } catch (const std::invalid_argument& error) {
    in.fail(root["mount"], "mount", error.what());
  }
  if (const YAML::Node truth = root["ground_truth"]) {
    in.check_keys(truth, "ground_truth", {"format", "files"});
    d.truth = in.choice(truth, "format", "ground_truth.", kTruthFormats, d.truth);
    if (const YAML::Node files = truth["files"]) {
      if (!files.IsSequence()) in.fail(files, "ground_truth.files", "must be a list of paths");
      d.truth_files.clear();
      for (std::size_t i = 0; i < files.size(); ++i) {
        YAML::Node holder;
        holder["file"] = files[i];
        d.truth_files.push_back(in.relative_path(holder, "file", "ground_truth.files/", "", true));
      }
    }
    const std::size_t needed = d.truth == TruthFormat::kNone            ? 0
                               : d.truth == TruthFormat::kOrrExtrinsics ? 2
                                                                        : 1;
    if (d.truth_files.size() < needed)
      in.fail(truth, "ground_truth.files",
              "format " + std::string(name_of(kTruthFormats, d.truth)) + " needs " + std::to_string(needed) +
                  " file(s)");
  }
  if (const YAML::Node ego = root["ego_motion"]) {
    in.check_keys(ego, "ego_motion", {"format", "file"});
    d.ego_motion = in.choice(ego, "format", "ego_motion.", kEgoFormats, d.ego_motion);
    d.ego_motion_file = in.relative_path(ego, "file", "ego_motion.", d.ego_motion_file);
    if (d.ego_motion != EgoMotionFormat::kNone && d.ego_motion_file.empty())
      in.fail(ego, "ego_motion.file", "a format other than none needs a file");
  }
  return d;
}

std::string yaml_number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

}  // namespace

std::vector<std::string> builtin_layout_names() {
  return {"orr", "boreas", "radiate", "mulran", "mulran-oxford", "polar-images"};
}

LayoutDescription builtin_layout(const std::string& name, const std::string& orr_lidar) {
  if (name == "orr") return orr_layout(orr_lidar);
  if (name == "boreas") return boreas_layout();
  if (name == "radiate") return radiate_layout();
  if (name == "mulran") return mulran_layout(false);
  if (name == "mulran-oxford") return mulran_layout(true);
  if (name == "polar-images") return polar_images_layout();
  throw std::invalid_argument("unknown layout '" + name + "' (expected " + builtin_layout_list() + ")");
}

std::string builtin_layout_list() {
  std::string list;
  for (const std::string& name : builtin_layout_names()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

LayoutDescription layout_by_name_or_file(const std::string& name_or_file, const std::string& orr_lidar) {
  const std::vector<std::string> names = builtin_layout_names();
  if (std::find(names.begin(), names.end(), name_or_file) != names.end()) return builtin_layout(name_or_file, orr_lidar);
  std::error_code error;
  if (!std::filesystem::is_regular_file(name_or_file, error))
    throw InputError(name_or_file, "--layout: neither a built-in layout (" + builtin_layout_list() + ") nor a YAML file");
  return load_layout_yaml(name_or_file);
}

LayoutDescription parse_layout_yaml(const std::string& text, const std::string& name) {
  const YamlReader in(name);
  check_yaml_nesting(text, name);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw InputError(name, "line " + std::to_string(error.mark.line + 1) + ": not YAML: " + error.msg);
  }
  if (!root || root.IsNull()) throw InputError(name, "is empty: describe at least the radar and the lidar");
  try {
    return read_description(in, root);
  } catch (const YAML::Exception& error) {
    throw InputError(name, "line " + std::to_string(error.mark.line + 1) + ": " + error.msg);
  }
}

LayoutDescription load_layout_yaml(const std::string& path) {
  return parse_layout_yaml(read_file_text(path), path);
}

std::string layout_yaml(const LayoutDescription& d) {
  std::ostringstream out;
  const RadarLayoutDescription& r = d.radar;
  const LidarLayoutDescription& l = d.lidar;
  out << "# liraco layout (" << d.name << "); save as liraco.yaml in the folder, or pass --layout FILE\n";
  out << "base: " << (d.name == "described" ? d.base : d.name) << "\n";
  out << "radar:\n"
      << "  folder: " << r.folder << "\n  extension: " << r.extension
      << "\n  form: " << name_of(kImageForms, r.form)
      << "\n  azimuths: " << (r.azimuths_in_columns ? "columns" : "rows")
      << "\n  time: " << name_of(kFileTimes, r.time) << "\n";
  if (!r.stamp_file.empty()) out << "  stamp_file: " << r.stamp_file << "\n";
  out << "  stamp_in_sweep: " << name_of(kStampsInSweep, r.stamp_in_sweep)
      << "\n  sweep_period_s: " << yaml_number(r.sweep_period_s) << "\n  azimuth_count: " << r.azimuth_count
      << "\n  first_azimuth_deg: " << yaml_number(r.first_azimuth_deg)
      << "\n  resolution_m: " << (r.resolution_m ? yaml_number(*r.resolution_m) : std::string("auto"))
      << "\n  range_offset_m: " << yaml_number(r.range_offset_m)
      << "\n  bin_centre_fraction: " << yaml_number(r.bin_centre_fraction)
      << "\n  azimuth_reading: " << name_of(kReadings, r.azimuth_reading)
      << "\n  flag_byte: " << (r.flag_byte_is_validity ? "validity" : "ignore")
      << "\n  min_range_m: " << yaml_number(r.min_range_m) << "\n";
  out << "lidar:\n  folder: " << l.folder << "\n  extension: " << l.extension
      << "\n  format: " << name_of(kLidarFormats, l.format) << "\n  time: " << name_of(kFileTimes, l.time)
      << "\n";
  if (!l.stamp_file.empty()) out << "  stamp_file: " << l.stamp_file << "\n";
  out << "  spin_rate_hz: " << yaml_number(l.spin_rate_hz)
      << "\n  stamp_in_spin: " << name_of(kSpinStamps, l.stamp_in_spin) << "\n";
  out << "mount: \"" << d.mount << "\"\n";
  out << "ground_truth:\n  format: " << name_of(kTruthFormats, d.truth) << "\n  files: [";
  for (std::size_t i = 0; i < d.truth_files.size(); ++i)
    out << (i ? ", " : "") << '"' << d.truth_files[i] << '"';
  out << "]\n";
  out << "ego_motion:\n  format: " << name_of(kEgoFormats, d.ego_motion) << "\n";
  if (!d.ego_motion_file.empty()) out << "  file: " << d.ego_motion_file << "\n";
  return out.str();
}

std::optional<double> radar_resolution_by_bins(int bins) {
  switch (bins) {
    case 3768:
      return 0.0432;
    case 3360:
      return 0.0596;
    case 6848:
      return 0.04381;
    case 576:
      return 100.0 / 576.0;
    default:
      return std::nullopt;
  }
}

const char* lidar_file_format_name(LidarFileFormat format) { return name_of(kLidarFormats, format); }

}  // namespace liraco
