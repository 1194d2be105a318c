#include <cmath>

#include "liraco/geometry/rotation.hpp"
#include "liraco/synth/sensor_simulation.hpp"
#include "liraco/util/seeded_random.hpp"

namespace liraco {
namespace {

Eigen::Vector3d beam_direction(double elevation_rad, double azimuth_rad, bool z_down) {
  const double c = std::cos(elevation_rad);
  return {c * std::cos(azimuth_rad), c * std::sin(azimuth_rad), (z_down ? -1.0 : 1.0) * std::sin(elevation_rad)};
}

bool return_received(const LidarModel& model, const RayHit& hit, SeededRandom& random) {
  const double strength = hit.material->lidar_reflectivity * hit.cos_incidence * std::pow(50.0 / hit.range_m, 2);
  if (strength < model.min_return) return false;
  const double grazing = 1.0 - hit.cos_incidence;
  const double dropout = model.dropout_probability * (1.0 + hit.range_m / model.max_range_m) + model.grazing_dropout * grazing * grazing;
  return random.uniform01() >= dropout;
}

void append(LidarScan& to, const LidarScan& from) {
  to.x_m.insert(to.x_m.end(), from.x_m.begin(), from.x_m.end());
  to.y_m.insert(to.y_m.end(), from.y_m.begin(), from.y_m.end());
  to.z_m.insert(to.z_m.end(), from.z_m.begin(), from.z_m.end());
  to.intensity.insert(to.intensity.end(), from.intensity.begin(), from.intensity.end());
  to.ring.insert(to.ring.end(), from.ring.begin(), from.ring.end());
  to.point_time_s.insert(to.point_time_s.end(), from.point_time_s.begin(), from.point_time_s.end());
}

}  // namespace

LidarScan simulate_lidar_scan(const SceneRayCaster& scene, const PoseAtTime& T_world_lidar_at, const LidarModel& model,
                              std::int64_t time_us, std::uint64_t seed) {
  const int columns = static_cast<int>(std::lround(360.0 / model.azimuth_step_deg));
  const int beams = static_cast<int>(model.elevations_deg.size());
  std::vector<LidarScan> per_column(columns);
#pragma omp parallel for schedule(static)
  for (int c = 0; c < columns; ++c) {
    SeededRandom random(seed * 1000003ULL + static_cast<std::uint64_t>(c));
    const double azimuth = deg_to_rad(c * model.azimuth_step_deg) - kPi;
    const float column_time_s = static_cast<float>((azimuth + kPi) / (2.0 * kPi * model.rate_hz) - 0.5 / model.rate_hz);
    const Eigen::Isometry3d T_world_lidar = T_world_lidar_at(time_us + static_cast<std::int64_t>(std::llround(column_time_s * 1e6)));
    LidarScan& out = per_column[c];
    for (int b = 0; b < beams; ++b) {
      const Eigen::Vector3d d_lidar = beam_direction(deg_to_rad(model.elevations_deg[b]), azimuth, model.z_down);
      RayHit hit;
      if (!scene.cast(T_world_lidar.translation(), T_world_lidar.linear() * d_lidar, model.max_range_m, hit)) continue;
      if (!return_received(model, hit, random)) continue;
      const double range = hit.range_m + model.range_noise_m * random.normal();
      out.x_m.push_back(static_cast<float>(range * d_lidar.x()));
      out.y_m.push_back(static_cast<float>(range * d_lidar.y()));
      out.z_m.push_back(static_cast<float>(range * d_lidar.z()));
      out.intensity.push_back(static_cast<float>(100.0 * hit.material->lidar_reflectivity * hit.cos_incidence));
      out.ring.push_back(static_cast<std::uint16_t>(b));
      out.point_time_s.push_back(column_time_s);
    }
  }
  LidarScan scan;
  scan.time_us = time_us;
  for (const LidarScan& column : per_column) append(scan, column);
  return scan;
}

}  // namespace liraco
