#include "liraco/lidar/beam_density.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "liraco/geometry/rotation.hpp"

namespace liraco {
namespace {

double elevation_rad(const LidarScan& scan, std::size_t i) {
  return std::atan2(static_cast<double>(scan.z_m[i]), std::hypot(static_cast<double>(scan.x_m[i]), static_cast<double>(scan.y_m[i])));
}

std::vector<double> ring_elevations_from_field(const LidarScan& scan) {
  std::map<std::uint16_t, std::vector<double>> by_ring;
  for (std::size_t i = 0; i < scan.size(); ++i) by_ring[scan.ring[i]].push_back(elevation_rad(scan, i));
  std::vector<double> rings;
  for (auto& [ring, values] : by_ring) {
    std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2), values.end());
    rings.push_back(values[values.size() / 2]);
  }
  return rings;
}

std::vector<double> ring_elevations_by_clustering(const LidarScan& scan) {
  std::vector<double> elevations;
  for (std::size_t i = 0; i < scan.size(); ++i)
    if (std::hypot(scan.x_m[i], scan.y_m[i]) > 5.0f) elevations.push_back(elevation_rad(scan, i));
  std::sort(elevations.begin(), elevations.end());
  std::vector<double> rings;
  const double gap = deg_to_rad(0.25);
  std::size_t start = 0;
  for (std::size_t i = 1; i <= elevations.size(); ++i) {
    if (i < elevations.size() && elevations[i] - elevations[i - 1] <= gap) continue;
    if (i - start >= 20) rings.push_back(elevations[(start + i) / 2]);
    start = i;
  }
  return rings;
}

}  // namespace

std::vector<float> beam_density_weights(const LidarScan& scan) {
  std::vector<double> rings = scan.ring.empty() ? ring_elevations_by_clustering(scan) : ring_elevations_from_field(scan);
  std::sort(rings.begin(), rings.end());
  std::vector<float> weights(scan.size(), 1.0f);
  if (rings.size() < 3) return weights;
  std::vector<double> spacing(rings.size());
  for (std::size_t k = 0; k < rings.size(); ++k) {
    const double below = k > 0 ? rings[k] - rings[k - 1] : rings[k + 1] - rings[k];
    const double above = k + 1 < rings.size() ? rings[k + 1] - rings[k] : rings[k] - rings[k - 1];
    spacing[k] = 0.5 * (below + above);
  }
  double mean = 0.0;
  for (double s : spacing) mean += s / static_cast<double>(spacing.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double e = elevation_rad(scan, i);
    const auto nearest = std::min_element(rings.begin(), rings.end(), [e](double a, double b) { return std::abs(a - e) < std::abs(b - e); });
    weights[i] = static_cast<float>(spacing[static_cast<std::size_t>(nearest - rings.begin())] / mean);
  }
  return weights;
}

}  // namespace liraco
