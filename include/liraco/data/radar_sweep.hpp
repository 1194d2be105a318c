#pragma once
// One 360-degree Navtech sweep in polar form, as read from disk (no thresholds applied).
#include <cstdint>
#include <string>
#include <vector>

namespace liraco {

// How a row's encoder angle relates to the azimuth interval the row covers.
enum class AzimuthReading {
  kCentre,  // the encoder angle is the row's centre (the SDKs' reading)
  kStart,   // the encoder angle starts the row's sweep: centre = angle + spacing / 2
};
AzimuthReading azimuth_reading_from_name(const std::string& name);  // throws std::invalid_argument
const char* azimuth_reading_name(AzimuthReading reading);

// Range of bin j [m] = (j + bin_centre_fraction) * resolution_m + offset_m.
struct RangeReading {
  double resolution_m = 0.0432;
  double offset_m = 0.0;
  double bin_centre_fraction = 0.5;  // ORR SDK: bin centres; Boreas: 0 (j * res + offset)
  double range_of_bin_m(int bin) const {
    return (bin + bin_centre_fraction) * resolution_m + offset_m;
  }
};

struct RadarSweep {
  std::string source_path;
  std::int64_t file_time_us = 0;  // the time the file name states
  int num_rows = 0;               // azimuths
  int num_bins = 0;               // range bins per azimuth
  std::vector<std::int64_t> row_time_us;    // per row, UNIX microseconds
  std::vector<std::uint16_t> encoder_count;  // per row
  std::vector<double> encoder_angle_rad;     // per row, count * 2 pi / encoder_size
  std::vector<std::uint8_t> row_flag;        // byte 10 as stored
  std::vector<bool> row_valid;               // ORR: flag == 255; others: true
  std::vector<std::uint8_t> power;           // num_rows x num_bins, row-major
  RangeReading range;
  AzimuthReading azimuth_reading = AzimuthReading::kCentre;
  int encoder_size = 5600;

  std::uint8_t power_at(int row, int bin) const {
    return power[static_cast<std::size_t>(row) * static_cast<std::size_t>(num_bins) +
                 static_cast<std::size_t>(bin)];
  }
  double first_row_time_s() const;
  double last_row_time_s() const;
  double middle_time_s() const;
  // Spacing of consecutive rows [rad] and whether the rows form a regular grid of it.
  double azimuth_spacing_rad() const;
  bool has_regular_azimuths() const;
  // Centre of row i's azimuth interval [rad], per the azimuth reading.
  double row_centre_azimuth_rad(int row) const;
  double max_range_m() const { return range.range_of_bin_m(num_bins - 1); }
};

}  // namespace liraco
