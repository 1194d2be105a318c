#pragma once
// Seeded random variants of the sensor models, spanning what real Navtech radars and spinning
// LiDARs differ in (the ranges are listed in docs/simulation.md, "Sensor families"): a study
// that draws its radars from here does not measure the estimator on one beam model only.
#include <cstdint>
#include <string>

#include "liraco/synth/sensor_models.hpp"

namespace liraco {

struct RadarVariantRanges {
  double fwhm_min_deg = 1.4, fwhm_max_deg = 2.4;             // elevation 3 dB width
  double sidelobe_min_db = -30.0, sidelobe_max_db = -13.0;    // elevation and azimuth side lobes
  double sidelobe_min_deg = 1.3, sidelobe_max_deg = 3.5;
  double tilt_max_deg = 0.5;                                  // antenna tilt in its housing, +-
  double noise_pixel_min = 8.0, noise_pixel_max = 20.0;       // the noise floor's mean pixel
  double spread_scale_min = 0.5, spread_scale_max = 1.5;      // range point-spread tails, relative
};

// `base` with its beam's shape (Gaussian, flat, sinc^2), elevation width, side lobes, tilt,
// range spread, speckle and noise floor drawn from `ranges` by `seed`; the elevation sampled
// densely enough (every quarter 3 dB width out to 1.25 widths) to resolve the lobe's tails.
RadarModel radar_variant(const RadarModel& base, std::uint64_t seed, const RadarVariantRanges& ranges = {});

// One line describing a radar's beam, for logs and study files.
std::string describe_radar_beam(const RadarModel& model);

}  // namespace liraco
