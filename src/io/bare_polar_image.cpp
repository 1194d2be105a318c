#include "liraco/io/bare_polar_image.hpp"

#include <cmath>

#include "liraco/geometry/rotation.hpp"
#include "liraco/util/input_error.hpp"

namespace liraco {
namespace {

// Counts of an encoder with a whole number of steps per azimuth (Navtech: 14 of 5600 for 400).
int encoder_size_for(int azimuths) { return azimuths * 14 <= 65535 ? azimuths * 14 : azimuths; }

std::int64_t first_row_time_us(std::int64_t stamp_us, StampInSweep stamp, double row_step_us, int rows) {
  const double before_stamp = stamp == StampInSweep::kStart    ? 0.0
                              : stamp == StampInSweep::kMiddle ? 0.5 * (rows - 1) * row_step_us
                                                               : (rows - 1) * row_step_us;
  return stamp_us - static_cast<std::int64_t>(std::llround(before_stamp));
}

}  // namespace

RadarSweep sweep_from_bare_image(const GrayImage& image, const RadarLayoutDescription& reading,
                                 std::int64_t stamp_us, const std::string& name) {
  const int azimuths = reading.azimuths_in_columns ? image.width : image.height;
  const int bins = reading.azimuths_in_columns ? image.height : image.width;
  const char* azimuth_axis = reading.azimuths_in_columns ? "columns" : "rows";
  if (azimuths < 2 || bins < 2)
    throw InputError(name, "image " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                               " (columns x rows) has too few azimuths or range bins for a radar sweep");
  if (azimuths > 16384)
    throw InputError(name, "has " + std::to_string(azimuths) + " azimuth " + azimuth_axis +
                               ": beyond 16384 is no radar sweep (transposed image?)");
  if (reading.azimuth_count > 0 && azimuths != reading.azimuth_count)
    throw InputError(name, "has " + std::to_string(azimuths) + " azimuth " + azimuth_axis +
                               "; the layout says " + std::to_string(reading.azimuth_count) +
                               " (transposed image?)");
  RadarSweep sweep;
  sweep.source_path = name;
  sweep.file_time_us = stamp_us;
  sweep.num_rows = azimuths;
  sweep.num_bins = bins;
  sweep.encoder_size = encoder_size_for(azimuths);
  const int step = sweep.encoder_size / azimuths;
  const double first_turns = reading.first_azimuth_deg / 360.0;
  const int first_count =
      static_cast<int>(std::llround((first_turns - std::floor(first_turns)) * sweep.encoder_size)) %
      sweep.encoder_size;
  const double row_step_us = reading.sweep_period_s * 1e6 / azimuths;
  const std::int64_t t0_us = first_row_time_us(stamp_us, reading.stamp_in_sweep, row_step_us, azimuths);
  sweep.power.resize(static_cast<std::size_t>(azimuths) * static_cast<std::size_t>(bins));
  for (int row = 0; row < azimuths; ++row) {
    const int count = (first_count + row * step) % sweep.encoder_size;
    sweep.encoder_count.push_back(static_cast<std::uint16_t>(count));
    sweep.encoder_angle_rad.push_back(count * 2.0 * kPi / sweep.encoder_size);
    sweep.row_time_us.push_back(t0_us + static_cast<std::int64_t>(std::llround(row * row_step_us)));
    sweep.row_flag.push_back(255);
    std::uint8_t* out = sweep.power.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(bins);
    for (int bin = 0; bin < bins; ++bin)
      out[bin] = reading.azimuths_in_columns ? image.at(bin, row) : image.at(row, bin);
  }
  sweep.row_valid.assign(static_cast<std::size_t>(azimuths), true);
  return sweep;
}

GrayImage bare_image_from_sweep(const RadarSweep& sweep, bool azimuths_in_columns) {
  GrayImage image;
  image.width = azimuths_in_columns ? sweep.num_rows : sweep.num_bins;
  image.height = azimuths_in_columns ? sweep.num_bins : sweep.num_rows;
  image.pixels.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
  for (int row = 0; row < sweep.num_rows; ++row)
    for (int bin = 0; bin < sweep.num_bins; ++bin) {
      const std::size_t at = azimuths_in_columns ? static_cast<std::size_t>(bin) * image.width + row
                                                 : static_cast<std::size_t>(row) * image.width + bin;
      image.pixels[at] = sweep.power_at(row, bin);
    }
  return image;
}

}  // namespace liraco
