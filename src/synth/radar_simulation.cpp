#include <algorithm>
#include <cmath>

#include "liraco/geometry/rotation.hpp"
#include "liraco/synth/sensor_simulation.hpp"
#include "liraco/util/seeded_random.hpp"

namespace liraco {
namespace {

double db_to_linear(double db) { return std::pow(10.0, db / 10.0); }

double gaussian_lobe(double offset_deg, double fwhm_deg) {
  return std::exp(-4.0 * std::log(2.0) * offset_deg * offset_deg / (fwhm_deg * fwhm_deg));
}

struct BeamRay {
  double azimuth_offset_rad, elevation_rad, weight;
};

// The bundle of rays cast per row, weighted by the beam pattern so that a target filling the
// main lobe receives weight 1 in all; every ray tilted by the antenna's tilt.
std::vector<BeamRay> beam_rays(const RadarBeam& beam) {
  double main_sum = 0.0;
  for (double a : beam.azimuth_offsets_deg)
    for (double e : beam.elevation_offsets_deg) main_sum += gaussian_lobe(a, beam.azimuth_fwhm_deg) * elevation_lobe(beam, e);
  std::vector<BeamRay> rays;
  const auto add = [&](double a_deg, double e_deg, double gain) {
    if (gain > 0.0) rays.push_back({deg_to_rad(a_deg), deg_to_rad(e_deg + beam.tilt_deg), gain / main_sum});
  };
  for (double a : beam.azimuth_offsets_deg)
    for (double e : beam.elevation_offsets_deg) add(a, e, gaussian_lobe(a, beam.azimuth_fwhm_deg) * elevation_lobe(beam, e));
  for (double a : beam.sidelobe_offsets_deg)
    for (double sign : {-1.0, 1.0})
      for (double e : beam.elevation_offsets_deg) add(sign * a, e, db_to_linear(beam.sidelobe_level_db) * elevation_lobe(beam, e));
  for (double e : beam.elevation_sidelobe_offsets_deg)
    for (double sign : {-1.0, 1.0})
      for (double a : beam.azimuth_offsets_deg)
        add(a, sign * e, db_to_linear(beam.elevation_sidelobe_level_db) * gaussian_lobe(a, beam.azimuth_fwhm_deg));
  return rays;
}

// Received power relative to the mean noise: reflectivity, beam weight, incidence (a Lambertian
// share for rough surfaces, cos^n for smooth ones) and range after the receiver's gain curve.
double return_power(const RadarPower& power, const SurfaceMaterial& material, double cos_incidence, double range_m,
                    double beam_weight) {
  const double r = material.radar_roughness;
  const double incidence = r * cos_incidence + (1.0 - r) * std::pow(cos_incidence, power.smooth_exponent);
  return db_to_linear(power.signal_db_at_20m) * material.radar_reflectivity * beam_weight * incidence *
         std::pow(20.0 / std::max(range_m, 1.0), power.range_exponent);
}

// Fully developed speckle (exponential power) for diffuse surfaces, none for smooth ones.
double speckle_factor(const RadarPower& power, const SurfaceMaterial& material, SeededRandom& random) {
  if (!power.speckle) return 1.0;
  const double r = material.radar_roughness;
  return r * -std::log(1.0 - random.uniform01()) + (1.0 - r);
}

// Spreads a return over the neighbouring bins by the range point-spread function, split between
// the two bins around its exact position.
void deposit(std::vector<double>& signal, const RadarModel& model, double range_m, double power) {
  const double position = (range_m - model.range.offset_m) / model.range.resolution_m - model.range.bin_centre_fraction;
  const int below = static_cast<int>(std::floor(position));
  const double above_share = position - below;
  const auto& spread = model.power.range_spread;
  const int reach = static_cast<int>(spread.size()) - 1;
  for (int k = -reach; k <= reach + 1; ++k) {
    const int bin = below + k;
    if (bin < 0 || bin >= model.bins) continue;
    const double from_below = std::abs(k) <= reach ? spread[std::abs(k)] : 0.0;
    const double from_above = std::abs(k - 1) <= reach ? spread[std::abs(k - 1)] : 0.0;
    signal[bin] += power * ((1.0 - above_share) * from_below + above_share * from_above);
  }
}

// A ghost: the ray bounces off a smooth surface to a second one and returns the same way, so it
// appears behind the first at the path's length.
void add_multipath(const SceneRayCaster& scene, const RadarModel& model, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& direction, const RayHit& first, double beam_weight, std::vector<double>& signal) {
  const SurfaceMaterial& mirror = *first.material;
  if (mirror.radar_roughness >= 0.5) return;
  const Eigen::Vector3d bounce_point = origin + first.range_m * direction;
  const Eigen::Vector3d bounced = direction - 2.0 * direction.dot(first.normal) * first.normal;
  RayHit second;
  if (!scene.cast(bounce_point + 1e-3 * first.normal, bounced, model.max_range_m - first.range_m, second)) return;
  const double path_m = first.range_m + second.range_m;
  const double loss = db_to_linear(-model.power.multipath_loss_db) * mirror.radar_reflectivity * (1.0 - mirror.radar_roughness);
  deposit(signal, model, path_m, loss * return_power(model.power, *second.material, second.cos_incidence, path_m, beam_weight));
}

std::uint8_t to_pixel(const RadarPower& power, double relative_power) {
  const double pixel = power.noise_pixel + power.pixels_per_db * 10.0 * std::log10(relative_power);
  return static_cast<std::uint8_t>(std::clamp(std::lround(pixel), 0L, 255L));
}

}  // namespace

RadarSweep simulate_radar_sweep(const SceneRayCaster& scene, const PoseAtTime& T_world_radar_at, const RadarModel& model,
                                std::int64_t first_row_time_us, std::uint64_t seed) {
  RadarSweep sweep;
  sweep.num_rows = model.rows;
  sweep.num_bins = model.bins;
  sweep.range = model.range;
  sweep.power.resize(static_cast<std::size_t>(model.rows) * model.bins);
  const int step = sweep.encoder_size / model.rows;
  const double row_period_us = 1e6 / (model.rate_hz * model.rows);
  for (int row = 0; row < model.rows; ++row) {
    const int count = (model.first_encoder_count + row * step) % sweep.encoder_size;
    sweep.encoder_count.push_back(static_cast<std::uint16_t>(count));
    sweep.encoder_angle_rad.push_back(count * 2.0 * kPi / sweep.encoder_size);
    sweep.row_time_us.push_back(first_row_time_us + static_cast<std::int64_t>(std::llround(row * row_period_us)));
    sweep.row_flag.push_back(model.flag);
    sweep.row_valid.push_back(true);
  }
  const std::vector<BeamRay> rays = beam_rays(model.beam);
  const double half_row_rad = model.azimuth_reading == AzimuthReading::kStart ? kPi / model.rows : 0.0;
#pragma omp parallel for schedule(static)
  for (int row = 0; row < model.rows; ++row) {
    SeededRandom random(seed * 1000003ULL + static_cast<std::uint64_t>(row));
    const Eigen::Isometry3d T_world_radar = T_world_radar_at(sweep.row_time_us[row]);
    const double centre_rad = sweep.encoder_angle_rad[row] + half_row_rad;
    std::vector<double> signal(model.bins, 0.0);
    for (const BeamRay& ray : rays) {
      const double c = std::cos(ray.elevation_rad), azimuth = centre_rad + ray.azimuth_offset_rad;
      // The radar frame's z points down (x forward, y right): elevation up is -z.
      const Eigen::Vector3d d_radar(c * std::cos(azimuth), c * std::sin(azimuth), -std::sin(ray.elevation_rad));
      const Eigen::Vector3d direction = T_world_radar.linear() * d_radar;
      RayHit hit;
      if (!scene.cast(T_world_radar.translation(), direction, model.max_range_m, hit)) continue;
      deposit(signal, model, hit.range_m,
              speckle_factor(model.power, *hit.material, random) *
                  return_power(model.power, *hit.material, hit.cos_incidence, hit.range_m, ray.weight));
      if (model.power.multipath) add_multipath(scene, model, T_world_radar.translation(), direction, hit, ray.weight, signal);
    }
    std::uint8_t* out = sweep.power.data() + static_cast<std::size_t>(row) * model.bins;
    for (int bin = 0; bin < model.bins; ++bin) {
      const double noise = -std::log(1.0 - random.uniform01());  // exponential power, mean 1
      out[bin] = to_pixel(model.power, noise + signal[bin]);
    }
  }
  return sweep;
}

}  // namespace liraco
