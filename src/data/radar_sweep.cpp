#include "liraco/data/radar_sweep.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "liraco/geometry/rotation.hpp"

namespace liraco {

AzimuthReading azimuth_reading_from_name(const std::string& name) {
  if (name == "centre" || name == "center") return AzimuthReading::kCentre;
  if (name == "start") return AzimuthReading::kStart;
  throw std::invalid_argument("unknown azimuth reading '" + name + "' (expected centre or start)");
}

const char* azimuth_reading_name(AzimuthReading reading) {
  return reading == AzimuthReading::kCentre ? "centre" : "start";
}

double RadarSweep::first_row_time_s() const {
  return row_time_us.empty() ? static_cast<double>(file_time_us) * 1e-6
                             : static_cast<double>(row_time_us.front()) * 1e-6;
}
double RadarSweep::last_row_time_s() const {
  return row_time_us.empty() ? static_cast<double>(file_time_us) * 1e-6
                             : static_cast<double>(row_time_us.back()) * 1e-6;
}
double RadarSweep::middle_time_s() const { return 0.5 * (first_row_time_s() + last_row_time_s()); }

double RadarSweep::azimuth_spacing_rad() const {
  return num_rows > 0 ? 2.0 * kPi / num_rows : 0.0;
}

bool RadarSweep::has_regular_azimuths() const {
  if (num_rows < 2 || encoder_count.size() != static_cast<std::size_t>(num_rows)) return false;
  if (encoder_size % num_rows != 0) return false;
  const int step = encoder_size / num_rows;
  // One step of the encoder per row, through its wrap (a sweep that starts past azimuth 0): row i
  // is at first + i * spacing, modulo a turn, which is all the lookups assume.
  for (int i = 1; i < num_rows; ++i)
    if ((encoder_count[i] - encoder_count[i - 1] + encoder_size) % encoder_size != step) return false;
  return true;
}

double RadarSweep::row_centre_azimuth_rad(int row) const {
  const double shift = azimuth_reading == AzimuthReading::kStart ? 0.5 * azimuth_spacing_rad() : 0.0;
  return encoder_angle_rad[row] + shift;
}

}  // namespace liraco
