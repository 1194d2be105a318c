#include "liraco/synth/sensor_variants.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "liraco/util/seeded_random.hpp"

namespace liraco {
namespace {

std::vector<double> lobe_samples_deg(double fwhm_deg) {
  std::vector<double> offsets;
  for (int k = -5; k <= 5; ++k) offsets.push_back(0.25 * fwhm_deg * k);
  return offsets;
}

const char* shape_name(ElevationShape shape) {
  switch (shape) {
    case ElevationShape::kFlat:
      return "flat";
    case ElevationShape::kSinc2:
      return "sinc2";
    case ElevationShape::kGaussian:
      break;
  }
  return "gaussian";
}

}  // namespace

RadarModel radar_variant(const RadarModel& base, std::uint64_t seed, const RadarVariantRanges& ranges) {
  SeededRandom random(seed * 0x2545F4914F6CDD1DULL + 0x5151);
  RadarModel m = base;
  RadarBeam& beam = m.beam;
  const ElevationShape shapes[] = {ElevationShape::kGaussian, ElevationShape::kFlat, ElevationShape::kSinc2};
  beam.elevation_shape = shapes[random.below(3)];
  beam.elevation_fwhm_deg = random.uniform(ranges.fwhm_min_deg, ranges.fwhm_max_deg);
  beam.elevation_offsets_deg = lobe_samples_deg(beam.elevation_fwhm_deg);
  beam.elevation_sidelobe_level_db = random.uniform(ranges.sidelobe_min_db, ranges.sidelobe_max_db);
  const double elevation_lobe_deg = random.uniform(ranges.sidelobe_min_deg, ranges.sidelobe_max_deg);
  beam.elevation_sidelobe_offsets_deg = {elevation_lobe_deg};
  beam.sidelobe_level_db = random.uniform(ranges.sidelobe_min_db, ranges.sidelobe_max_db);
  const double azimuth_lobe_deg = random.uniform(ranges.sidelobe_min_deg, ranges.sidelobe_max_deg);
  beam.sidelobe_offsets_deg = {azimuth_lobe_deg, azimuth_lobe_deg + 0.9};
  beam.tilt_deg = random.uniform(-ranges.tilt_max_deg, ranges.tilt_max_deg);
  m.power.noise_pixel = random.uniform(ranges.noise_pixel_min, ranges.noise_pixel_max);
  const double spread_scale = random.uniform(ranges.spread_scale_min, ranges.spread_scale_max);
  for (std::size_t k = 1; k < m.power.range_spread.size(); ++k)
    m.power.range_spread[k] = std::min(1.0, m.power.range_spread[k] * std::pow(spread_scale, static_cast<double>(k)));
  m.power.speckle = random.below(4) != 0;  // one variant in four without speckle (a smooth-world radar)
  std::ostringstream name;
  name << base.name << " variant " << seed;
  m.name = name.str();
  return m;
}

std::string describe_radar_beam(const RadarModel& model) {
  const RadarBeam& b = model.beam;
  std::ostringstream out;
  out.precision(3);
  out << shape_name(b.elevation_shape) << " elevation lobe " << b.elevation_fwhm_deg << " deg";
  if (!b.elevation_sidelobe_offsets_deg.empty())
    out << ", elevation side lobes " << b.elevation_sidelobe_level_db << " dB at " << b.elevation_sidelobe_offsets_deg.front()
        << " deg";
  if (!b.sidelobe_offsets_deg.empty())
    out << ", azimuth side lobes " << b.sidelobe_level_db << " dB at " << b.sidelobe_offsets_deg.front() << " deg";
  out << ", tilt " << b.tilt_deg << " deg, noise pixel " << model.power.noise_pixel
      << (model.power.speckle ? ", speckle" : ", no speckle");
  return out.str();
}

}  // namespace liraco
