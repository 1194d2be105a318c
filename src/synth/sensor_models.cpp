#include "liraco/synth/sensor_models.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "liraco/synth/preset_json.hpp"

namespace liraco {
namespace {

using nlohmann::json;

bool is_lidar(const std::string& text) { return text.find("\"type\": \"lidar\"") != std::string::npos; }
bool is_radar(const std::string& text) { return text.find("\"type\": \"radar\"") != std::string::npos; }

// Evenly from..to (both included); or, with horizon_density d, the cell centres s of (-1, 1)
// warped to s / d + (1 - 1/d) s^3 and scaled by |from| below 0 and to above; or an explicit list.
std::vector<double> parse_elevations(const json& j, bool uniform) {
  if (j.contains("list_deg")) return json_numbers(j, "list_deg", {});
  const double from = j.at("from_deg").get<double>(), to = j.at("to_deg").get<double>();
  const int count = j.at("count").get<int>();
  if (count < 1 || count > 512 || !(from < to)) throw std::invalid_argument("elevations: need 1..512 beams and from_deg < to_deg");
  std::vector<double> out;
  for (int b = 0; b < count; ++b) {
    if (uniform) {
      out.push_back(from + (to - from) * (b + 0.5) / count);
    } else if (j.contains("horizon_density")) {
      const double d = j.at("horizon_density").get<double>();
      if (!(d >= 1.0 && d <= 3.0)) throw std::invalid_argument("elevations: horizon_density must be in [1, 3]");
      const double s = -1.0 + 2.0 * (b + 0.5) / count;
      const double warped = s / d + (1.0 - 1.0 / d) * s * s * s;
      out.push_back(warped >= 0.0 ? to * warped : -from * warped);
    } else {
      out.push_back(count == 1 ? from : from + (to - from) * b / (count - 1));
    }
  }
  return out;
}

// `count` beams spread evenly over the model's, the top one always kept.
std::vector<double> every_nth_beam(const std::vector<double>& elevations_deg, int count) {
  if (count >= static_cast<int>(elevations_deg.size())) return elevations_deg;
  std::vector<double> kept;
  const double stride = static_cast<double>(elevations_deg.size()) / count;
  for (int k = 0; k < count; ++k)
    kept.push_back(elevations_deg[elevations_deg.size() - 1 - static_cast<std::size_t>(k * stride)]);
  std::reverse(kept.begin(), kept.end());
  return kept;
}

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

LidarModel parse_lidar(const json& j, int beams, bool uniform) {
  LidarModel m;
  m.name = j.at("name").get<std::string>();
  if (uniform) m.name += "-uniform";
  m.elevations_deg = parse_elevations(j.at("elevations"), uniform);
  if (beams > 0) m.elevations_deg = every_nth_beam(m.elevations_deg, beams);
  read_json_numbers(j, m, {{"azimuth_step_deg", &LidarModel::azimuth_step_deg},
                           {"rate_hz", &LidarModel::rate_hz},
                           {"range_noise_m", &LidarModel::range_noise_m},
                           {"dropout_probability", &LidarModel::dropout_probability},
                           {"grazing_dropout", &LidarModel::grazing_dropout},
                           {"min_return", &LidarModel::min_return},
                           {"max_range_m", &LidarModel::max_range_m}});
  m.z_down = j.value("z_down", false);
  require(m.azimuth_step_deg >= 0.01 && m.azimuth_step_deg <= 10.0, "azimuth_step_deg must be in [0.01, 10]");
  require(m.rate_hz > 0.0 && m.rate_hz <= 100.0, "rate_hz must be in (0, 100]");
  require(m.max_range_m > 0.0, "max_range_m must be positive");
  require(m.range_noise_m >= 0.0 && m.dropout_probability >= 0.0 && m.dropout_probability < 0.5 && m.grazing_dropout >= 0.0 &&
              m.min_return >= 0.0,
          "noise, dropout and min_return must be non-negative (dropout_probability < 0.5)");
  return m;
}

ElevationShape parse_elevation_shape(const std::string& name) {
  if (name == "gaussian") return ElevationShape::kGaussian;
  if (name == "flat") return ElevationShape::kFlat;
  if (name == "sinc2") return ElevationShape::kSinc2;
  throw std::invalid_argument("beam: elevation_shape must be gaussian, flat or sinc2, not \"" + name + "\"");
}

RadarModel parse_radar(const json& j) {
  RadarModel m;
  m.name = j.at("name").get<std::string>();
  m.rows = j.at("rows").get<int>();
  m.bins = j.at("bins").get<int>();
  m.range.resolution_m = j.at("resolution_m").get<double>();
  m.range.offset_m = json_number(j, "range_offset_m", 0.0);
  m.range.bin_centre_fraction = json_number(j, "bin_centre_fraction", 0.5);
  const std::string reading = j.value("azimuth_reading", std::string("centre"));
  require(reading == "centre" || reading == "start", "azimuth_reading must be centre or start");
  m.azimuth_reading = reading == "start" ? AzimuthReading::kStart : AzimuthReading::kCentre;
  m.first_encoder_count = j.value("first_encoder_count", 0);
  m.rate_hz = json_number(j, "rate_hz", m.rate_hz);
  m.max_range_m = json_number(j, "max_range_m", m.max_range_m);
  m.flag = static_cast<std::uint8_t>(j.value("flag", 0));
  require(m.rows >= 4 && m.rows <= 5600 && 5600 % m.rows == 0, "rows must divide the encoder's 5600 counts");
  require(m.bins >= 16 && m.bins <= 20000, "bins must be in [16, 20000]");
  require(m.range.resolution_m > 0.0 && m.range.resolution_m < 1.0, "resolution_m must be in (0, 1)");
  require(m.rate_hz > 0.0 && m.max_range_m > 0.0, "rate_hz and max_range_m must be positive");
  const json beam = j.value("beam", json::object());
  read_json_numbers(beam, m.beam, {{"azimuth_fwhm_deg", &RadarBeam::azimuth_fwhm_deg},
                                   {"elevation_fwhm_deg", &RadarBeam::elevation_fwhm_deg},
                                   {"sidelobe_level_db", &RadarBeam::sidelobe_level_db}});
  m.beam.azimuth_offsets_deg = json_numbers(beam, "azimuth_offsets_deg", m.beam.azimuth_offsets_deg);
  m.beam.elevation_offsets_deg = json_numbers(beam, "elevation_offsets_deg", m.beam.elevation_offsets_deg);
  m.beam.sidelobe_offsets_deg = json_numbers(beam, "sidelobe_offsets_deg", m.beam.sidelobe_offsets_deg);
  read_json_numbers(beam, m.beam, {{"elevation_sidelobe_level_db", &RadarBeam::elevation_sidelobe_level_db},
                                   {"tilt_deg", &RadarBeam::tilt_deg}});
  m.beam.elevation_sidelobe_offsets_deg =
      json_numbers(beam, "elevation_sidelobe_offsets_deg", m.beam.elevation_sidelobe_offsets_deg);
  m.beam.elevation_shape = parse_elevation_shape(beam.value("elevation_shape", std::string("gaussian")));
  require(std::abs(m.beam.tilt_deg) <= 5.0, "beam: tilt_deg must be within +-5 deg");
  require(m.beam.sidelobe_level_db <= 0.0 && m.beam.elevation_sidelobe_level_db <= 0.0,
          "beam: side lobe levels must be at most 0 dB");
  require(m.beam.azimuth_fwhm_deg > 0.0 && m.beam.elevation_fwhm_deg > 0.0, "beam widths must be positive");
  require(!m.beam.azimuth_offsets_deg.empty() && !m.beam.elevation_offsets_deg.empty(), "the beam needs rays");
  const json power = j.value("power", json::object());
  read_json_numbers(power, m.power, {{"pixels_per_db", &RadarPower::pixels_per_db},
                                     {"noise_pixel", &RadarPower::noise_pixel},
                                     {"signal_db_at_20m", &RadarPower::signal_db_at_20m},
                                     {"range_exponent", &RadarPower::range_exponent},
                                     {"smooth_exponent", &RadarPower::smooth_exponent},
                                     {"multipath_loss_db", &RadarPower::multipath_loss_db}});
  m.power.range_spread = json_numbers(power, "range_spread", m.power.range_spread);
  m.power.speckle = power.value("speckle", m.power.speckle);
  m.power.multipath = power.value("multipath", m.power.multipath);
  require(m.power.pixels_per_db > 0.0 && !m.power.range_spread.empty() && m.power.range_spread[0] > 0.0,
          "power: pixels_per_db and range_spread[0] must be positive");
  return m;
}

template <typename Parse>
auto load(const std::string& name_or_path, const char* kind, Parse parse) {
  const PresetText preset = find_preset("sensors", name_or_path, std::string(kind) + " model",
                                        std::string(kind) == "lidar" ? is_lidar : is_radar);
  try {
    const json j = json::parse(preset.text);
    if (j.value("type", std::string()) != kind) throw std::invalid_argument(std::string("not a ") + kind + " model (\"type\")");
    return parse(j);
  } catch (const json::exception& e) {
    throw std::invalid_argument(preset.source + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(preset.source + ": " + e.what());
  }
}

}  // namespace

LidarModel load_lidar_model(const std::string& name_or_path, int beams, bool uniform) {
  return load(name_or_path, "lidar", [&](const json& j) { return parse_lidar(j, beams, uniform); });
}

RadarModel load_radar_model(const std::string& name_or_path) {
  return load(name_or_path, "radar", [](const json& j) { return parse_radar(j); });
}

double elevation_lobe(const RadarBeam& beam, double offset_deg) {
  const double x = offset_deg / beam.elevation_fwhm_deg;  // in 3 dB full widths
  switch (beam.elevation_shape) {
    case ElevationShape::kFlat:
      return std::abs(x) <= 0.5 ? 1.0 : 0.0;
    case ElevationShape::kSinc2: {
      // sinc^2(u) is 1/2 at u = 1.3916: the 3 dB points at x = +-1/2.
      const double u = 2.0 * 1.39156 * x;
      return std::abs(u) < 1e-9 ? 1.0 : std::pow(std::sin(u) / u, 2);
    }
    case ElevationShape::kGaussian:
      break;
  }
  return std::exp(-4.0 * std::log(2.0) * x * x);
}

}  // namespace liraco
