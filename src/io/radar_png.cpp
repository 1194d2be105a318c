#include "liraco/io/radar_png.hpp"

#include <cmath>
#include <cstring>
#include <memory>

#include "liraco/geometry/rotation.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/gray_image.hpp"
#include "liraco/util/input_error.hpp"

namespace liraco {
namespace {

// The Oxford layout: 11 metadata bytes and at least one bin per row, two rows at least.
GrayImage decode_oxford_pixels(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  if (image_file_type(bytes) != ImageFileType::kPng) throw InputError(name, "not a PNG file");
  GrayImage image = decode_gray_image(bytes, name);
  if (image.width <= kOxfordMetaColumns)
    throw InputError(name, "radar PNG has " + std::to_string(image.width) + " columns; the Oxford layout needs at least 12");
  if (image.height < 2)
    throw InputError(name, "radar PNG size " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                               " is not a radar sweep");
  return image;
}

std::int64_t read_le64(const std::uint8_t* p) {
  std::uint64_t value = 0;
  for (int b = 7; b >= 0; --b) value = (value << 8) | p[b];
  return static_cast<std::int64_t>(value);
}

// A rotating antenna's encoder advances from row to row and wraps once at most; a sweep whose
// counts mostly stand still or step back is not one turn of a radar.
void check_encoder_advances(const RadarSweep& sweep, const std::string& name) {
  int forward = 0;
  for (int row = 1; row < sweep.num_rows; ++row) forward += sweep.encoder_count[row] > sweep.encoder_count[row - 1];
  if (2 * forward < sweep.num_rows - 1)
    throw InputError(name, "the encoder counts do not advance from row to row (" + std::to_string(forward) + " of " +
                               std::to_string(sweep.num_rows - 1) + " steps forward): not a rotating sweep");
}

}  // namespace

RadarSweep decode_oxford_radar_png(const std::vector<std::uint8_t>& png_bytes,
                                   const std::string& name) {
  const GrayImage image = decode_oxford_pixels(png_bytes, name);
  const int width = image.width, height = image.height;
  const std::vector<std::uint8_t>& pixels = image.pixels;
  RadarSweep sweep;
  sweep.source_path = name;
  sweep.num_rows = height;
  sweep.num_bins = width - kOxfordMetaColumns;
  sweep.row_time_us.resize(height);
  sweep.encoder_count.resize(height);
  sweep.encoder_angle_rad.resize(height);
  sweep.row_flag.resize(height);
  sweep.row_valid.assign(height, true);
  sweep.power.resize(static_cast<std::size_t>(height) * sweep.num_bins);
  for (int row = 0; row < height; ++row) {
    const std::uint8_t* p = pixels.data() + static_cast<std::size_t>(row) * width;
    sweep.row_time_us[row] = read_le64(p);
    sweep.encoder_count[row] = static_cast<std::uint16_t>(p[8] | (p[9] << 8));
    sweep.row_flag[row] = p[10];
    if (sweep.encoder_count[row] >= sweep.encoder_size)
      throw InputError(name, "row " + std::to_string(row) + " has encoder count " +
                                 std::to_string(sweep.encoder_count[row]) + " >= " +
                                 std::to_string(sweep.encoder_size));
    sweep.encoder_angle_rad[row] = sweep.encoder_count[row] * 2.0 * kPi / sweep.encoder_size;
    std::memcpy(sweep.power.data() + static_cast<std::size_t>(row) * sweep.num_bins,
                p + kOxfordMetaColumns, static_cast<std::size_t>(sweep.num_bins));
  }
  for (int row = 1; row < height; ++row)
    if (sweep.row_time_us[row] < sweep.row_time_us[row - 1])
      throw InputError(name, "row timestamps go backwards at row " + std::to_string(row));
  check_encoder_advances(sweep, name);
  return sweep;
}

RadarSweep load_oxford_radar_png(const std::string& path) {
  RadarSweep sweep = decode_oxford_radar_png(read_file_bytes(path), path);
  sweep.file_time_us = timestamp_from_file_name(path);
  return sweep;
}

bool flag_byte_alternates(const RadarSweep& sweep) {
  if (sweep.num_rows < 2) return false;
  for (int row = 0; row < sweep.num_rows; ++row) {
    const std::uint8_t flag = sweep.row_flag[row];
    if (flag != 0 && flag != 255) return false;
    if (row > 0 && flag == sweep.row_flag[row - 1]) return false;
  }
  return true;
}

void apply_flag_meaning(RadarSweep& sweep, RadarFlagMeaning meaning) {
  sweep.row_valid.assign(static_cast<std::size_t>(sweep.num_rows), true);
  for (int row = 0; row < sweep.num_rows; ++row)
    sweep.row_valid[row] = meaning != RadarFlagMeaning::kValidFlag || sweep.row_flag[row] == 255;
}

std::vector<std::uint8_t> encode_oxford_radar_png(const RadarSweep& sweep) {
  const int width = sweep.num_bins + kOxfordMetaColumns;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * sweep.num_rows);
  for (int row = 0; row < sweep.num_rows; ++row) {
    std::uint8_t* p = pixels.data() + static_cast<std::size_t>(row) * width;
    const auto time = static_cast<std::uint64_t>(sweep.row_time_us[row]);
    for (int b = 0; b < 8; ++b) p[b] = static_cast<std::uint8_t>(time >> (8 * b));
    p[8] = static_cast<std::uint8_t>(sweep.encoder_count[row] & 0xff);
    p[9] = static_cast<std::uint8_t>(sweep.encoder_count[row] >> 8);
    p[10] = sweep.row_flag[row];
    std::memcpy(p + kOxfordMetaColumns,
                sweep.power.data() + static_cast<std::size_t>(row) * sweep.num_bins,
                static_cast<std::size_t>(sweep.num_bins));
  }
  return encode_gray_png({width, sweep.num_rows, std::move(pixels)}, sweep.source_path);
}

void write_oxford_radar_png(const std::string& path, const RadarSweep& sweep) {
  const std::vector<std::uint8_t> bytes = encode_oxford_radar_png(sweep);
  write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace liraco
