#include "liraco/lidar/spin_times.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "liraco/geometry/rotation.hpp"

namespace liraco {
namespace {

double wrap_to_pi(double angle_rad) { return std::remainder(angle_rad, 2.0 * kPi); }

// +1 when the azimuth mostly grows from point to point, -1 when it mostly falls.
double spin_direction(const std::vector<double>& azimuth_rad) {
  std::size_t growing = 0, falling = 0;
  for (std::size_t i = 1; i < azimuth_rad.size(); ++i) {
    const double step = wrap_to_pi(azimuth_rad[i] - azimuth_rad[i - 1]);
    growing += step > 0.0;
    falling += step < 0.0;
  }
  return falling > growing ? -1.0 : 1.0;
}

// A point with a direction: finite, and off the LiDAR's axis.
bool has_azimuth(const LidarScan& scan, std::size_t i) {
  const double x = scan.x_m[i], y = scan.y_m[i];
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(double(scan.z_m[i])) && x * x + y * y > 1e-6;
}

// The azimuth where the spin starts. The first few dozen points with a direction cluster just
// after the start; their circular median locates the cluster whatever one or two stray points
// do, and the first point within the cluster's spread of it is the anchor: by default the very
// first point. An anchor k points later is moved back by k times the median step between
// stored points, so the points fired before it keep their place in the turn.
double spin_start_azimuth(const LidarScan& scan, const std::vector<double>& azimuth_rad, double direction) {
  constexpr std::size_t kCandidates = 33;
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < scan.size() && candidates.size() < kCandidates; ++i)
    if (has_azimuth(scan, i)) candidates.push_back(i);
  if (candidates.size() < 3) return azimuth_rad[candidates.empty() ? 0 : candidates.front()];
  double median = azimuth_rad[candidates.front()], best_sum = std::numeric_limits<double>::infinity();
  for (std::size_t c : candidates) {
    double sum = 0.0;
    for (std::size_t other : candidates) sum += std::abs(wrap_to_pi(azimuth_rad[other] - azimuth_rad[c]));
    if (sum < best_sum) best_sum = sum, median = azimuth_rad[c];
  }
  std::vector<double> deviation, steps;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    deviation.push_back(std::abs(wrap_to_pi(azimuth_rad[candidates[k]] - median)));
    if (k > 0)
      steps.push_back(direction * wrap_to_pi(azimuth_rad[candidates[k]] - azimuth_rad[candidates[k - 1]]) /
                      static_cast<double>(candidates[k] - candidates[k - 1]));
  }
  const auto median_of = [](std::vector<double>& values) {
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
    return values[values.size() / 2];
  };
  const double spread = 4.0 * median_of(deviation) + deg_to_rad(1.0);
  const double step = std::max(0.0, median_of(steps));
  for (std::size_t c : candidates)
    if (std::abs(wrap_to_pi(azimuth_rad[c] - median)) <= spread)
      return azimuth_rad[c] - direction * static_cast<double>(c) * step;
  return median;
}

}  // namespace

SpinStamp spin_stamp_from_name(const std::string& name) {
  if (name == "start") return SpinStamp::kStart;
  if (name == "middle") return SpinStamp::kMiddle;
  if (name == "end") return SpinStamp::kEnd;
  throw std::invalid_argument("unknown LiDAR stamp '" + name + "' (expected start, middle or end)");
}

const char* spin_stamp_name(SpinStamp stamp) {
  return stamp == SpinStamp::kStart ? "start" : stamp == SpinStamp::kMiddle ? "middle" : "end";
}

std::vector<float> estimate_spin_times_s(const LidarScan& scan, double spin_rate_hz, SpinStamp stamp) {
  if (scan.empty()) return {};
  std::vector<double> azimuth_rad(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i)
    azimuth_rad[i] = has_azimuth(scan, i) ? std::atan2(double(scan.y_m[i]), double(scan.x_m[i])) : 0.0;
  const double direction = spin_direction(azimuth_rad);
  // Rings start within a column or two of the first point; half a degree before it is the start.
  const double start_rad = spin_start_azimuth(scan, azimuth_rad, direction) - direction * deg_to_rad(0.5);
  const double period_s = 1.0 / spin_rate_hz;
  const double stamp_share = stamp == SpinStamp::kStart ? 0.0 : stamp == SpinStamp::kMiddle ? 0.5 : 1.0;
  std::vector<float> time_s(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    double past = direction * (azimuth_rad[i] - start_rad);
    past -= 2.0 * kPi * std::floor(past / (2.0 * kPi));
    time_s[i] = static_cast<float>((past / (2.0 * kPi) - stamp_share) * period_s);
  }
  return time_s;
}

}  // namespace liraco
