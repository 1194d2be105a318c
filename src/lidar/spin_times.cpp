#include "liraco/lidar/spin_times.hpp"

#include <cmath>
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

}  // namespace

SpinStamp spin_stamp_from_name(const std::string& name) {
  if (name == "start") return SpinStamp::kStart;
  if (name == "middle") return SpinStamp::kMiddle;
  if (name == "end") return SpinStamp::kEnd;
  throw std::invalid_argument("unknown LiDAR stamp '" + name + "' (expected start, middle or end)");
}

std::vector<float> estimate_spin_times_s(const LidarScan& scan, double spin_rate_hz, SpinStamp stamp) {
  if (scan.empty()) return {};
  std::vector<double> azimuth_rad(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i)
    azimuth_rad[i] = std::atan2(double(scan.y_m[i]), double(scan.x_m[i]));
  const double direction = spin_direction(azimuth_rad);
  // Rings start within a column or two of the first point; half a degree before it is the start.
  const double start_rad = azimuth_rad.front() - direction * deg_to_rad(0.5);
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
