#pragma once
// The simulated sensors' models, read from readable presets (data/sensors/*.json, compiled in;
// a path to a .json file loads another).
#include <cstdint>
#include <string>
#include <vector>

#include "liraco/data/radar_sweep.hpp"

namespace liraco {

struct LidarModel {
  std::string name;
  std::vector<double> elevations_deg;  // relative to the sensor's horizontal plane, up positive
  double azimuth_step_deg = 0.2;
  double rate_hz = 10.0;
  double range_noise_m = 0.02;
  double dropout_probability = 0.03;  // at zero range, doubling at max_range_m
  double grazing_dropout = 0.3;       // added at grazing incidence, times (1 - cos)^2
  // A return is lost below this strength: reflectivity * cos(incidence) * (50 m / range)^2 (dark
  // ground far away at a grazing angle, as the real sensors lose it).
  double min_return = 0.01;
  double max_range_m = 120.0;
  bool z_down = false;  // the sensor frame's z axis points down (ORR)
};

// The elevation main lobe's shape, each with its 3 dB full width `elevation_fwhm_deg`: Gaussian,
// flat (a rectangle as wide as the 3 dB width, the cost model's own band) or sinc^2 (a uniformly
// lit aperture; its own -13.3 dB side lobes when sampled beyond the first null, 1.13 FWHM out).
enum class ElevationShape { kGaussian, kFlat, kSinc2 };

struct RadarBeam {
  double azimuth_fwhm_deg = 1.8;
  double elevation_fwhm_deg = 1.8;
  ElevationShape elevation_shape = ElevationShape::kGaussian;
  // Rays per row, relative to the row's centre: the main lobe sampled at these offsets,
  // plus side lobes at +-each sidelobe offset at a flat level.
  std::vector<double> azimuth_offsets_deg{-0.9, -0.6, -0.3, 0.0, 0.3, 0.6, 0.9};
  std::vector<double> elevation_offsets_deg{-1.35, -0.75, -0.25, 0.25, 0.75, 1.35};
  std::vector<double> sidelobe_offsets_deg{1.8, 2.7};  // azimuth side lobes
  double sidelobe_level_db = -25.0;
  std::vector<double> elevation_sidelobe_offsets_deg{};  // elevation side lobes, +- each, none by default
  double elevation_sidelobe_level_db = -25.0;
  double tilt_deg = 0.0;  // the antenna's elevation in its housing, up positive: every ray moves by it
};

// The main lobe's relative power at an elevation offset.
double elevation_lobe(const RadarBeam& beam, double offset_deg);

struct RadarPower {
  // 8-bit log compression: pixel = noise_pixel + pixels_per_db * 10 log10(P / mean noise),
  // clamped to 0..255 (receiver saturation).
  double pixels_per_db = 3.0;
  double noise_pixel = 11.0;
  double signal_db_at_20m = 35.0;  // a beam-filling target of reflectivity 1 at normal incidence
  double range_exponent = 2.0;     // power falls as (20 m / range)^exponent after the receiver's gain curve
  double smooth_exponent = 4.0;    // smooth surfaces fall off as cos^n of the incidence angle
  std::vector<double> range_spread{1.0, 0.5, 0.1, 0.02};  // power at 0, +-1, +-2, ... bins
  bool speckle = true;
  bool multipath = false;          // ghosts: a second bounce off smooth surfaces, behind them
  double multipath_loss_db = 10.0;
};

struct RadarModel {
  std::string name;
  int rows = 400;
  int bins = 3360;
  RangeReading range{0.0596, -0.31, 0.0};
  int first_encoder_count = 7;
  double rate_hz = 4.0;
  double max_range_m = 100.0;  // farther bins hold noise only
  std::uint8_t flag = 0;
  AzimuthReading azimuth_reading = AzimuthReading::kCentre;  // how the loader will read the rows
  RadarBeam beam;
  RadarPower power;
};

// "velodyne-hdl32e", "velodyne-alpha-prime", ... or a .json path. `beams` > 0 keeps that many
// beams spread evenly (the top one always); `uniform` spaces the model's elevations evenly over
// its span (to measure what a dense horizon does). Throw std::invalid_argument with one line
// naming the file and the problem.
LidarModel load_lidar_model(const std::string& name_or_path, int beams = 0, bool uniform = false);
RadarModel load_radar_model(const std::string& name_or_path);

}  // namespace liraco
