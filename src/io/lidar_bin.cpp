#include "liraco/io/lidar_bin.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "liraco/io/file_bytes.hpp"
#include "liraco/util/input_error.hpp"

namespace liraco {
namespace {

float float_at(const std::vector<std::uint8_t>& bytes, std::size_t index) {
  float value = 0.0f;
  std::memcpy(&value, bytes.data() + index * sizeof(float), sizeof(float));
  return value;
}

// Offset (in floats) of field `field` of point `i` out of `n` points.
std::size_t field_index(LidarBinLayout layout, std::size_t n, std::size_t i, int field) {
  if (layout == LidarBinLayout::kOrrPlanar) return static_cast<std::size_t>(field) * n + i;
  return i * static_cast<std::size_t>(floats_per_point(layout)) + static_cast<std::size_t>(field);
}

void check_finite(const LidarScan& scan, const std::string& name) {
  for (std::size_t i = 0; i < scan.size(); ++i)
    if (!std::isfinite(scan.x_m[i]) || !std::isfinite(scan.y_m[i]) || !std::isfinite(scan.z_m[i]))
      throw InputError(name, "point " + std::to_string(i) + " has a NaN or infinite coordinate");
}

}  // namespace

LidarBinLayout lidar_layout_from_name(const std::string& name) {
  if (name == "orr-planar") return LidarBinLayout::kOrrPlanar;
  if (name == "boreas6") return LidarBinLayout::kBoreas6;
  if (name == "xyzi") return LidarBinLayout::kXyzi;
  throw std::invalid_argument("unknown LiDAR layout '" + name +
                              "' (expected orr-planar, boreas6 or xyzi)");
}

const char* lidar_layout_name(LidarBinLayout layout) {
  switch (layout) {
    case LidarBinLayout::kOrrPlanar: return "orr-planar";
    case LidarBinLayout::kBoreas6: return "boreas6";
    case LidarBinLayout::kXyzi: return "xyzi";
  }
  return "?";
}

int floats_per_point(LidarBinLayout layout) { return layout == LidarBinLayout::kBoreas6 ? 6 : 4; }

LidarScan decode_lidar_bin(const std::vector<std::uint8_t>& bytes, LidarBinLayout layout,
                           const std::string& name) {
  const std::size_t record_bytes = sizeof(float) * static_cast<std::size_t>(floats_per_point(layout));
  if (bytes.empty()) throw InputError(name, "empty LiDAR scan");
  if (bytes.size() % record_bytes != 0)
    throw InputError(name, "size " + std::to_string(bytes.size()) +
                               " bytes is not a whole number of " + std::to_string(record_bytes) +
                               "-byte " + lidar_layout_name(layout) + " records (truncated?)");
  const std::size_t n = bytes.size() / record_bytes;
  LidarScan scan;
  scan.source_path = name;
  scan.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    scan.x_m.push_back(float_at(bytes, field_index(layout, n, i, 0)));
    scan.y_m.push_back(float_at(bytes, field_index(layout, n, i, 1)));
    scan.z_m.push_back(float_at(bytes, field_index(layout, n, i, 2)));
    scan.intensity.push_back(float_at(bytes, field_index(layout, n, i, 3)));
  }
  if (layout == LidarBinLayout::kBoreas6) {
    scan.ring.reserve(n);
    scan.point_time_s.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const float ring = float_at(bytes, field_index(layout, n, i, 4));
      const float time = float_at(bytes, field_index(layout, n, i, 5));
      if (!(ring >= 0.0f && ring < 65536.0f) || !std::isfinite(time))
        throw InputError(name, "point " + std::to_string(i) + " has an invalid ring or time");
      scan.ring.push_back(static_cast<std::uint16_t>(ring));
      scan.point_time_s.push_back(time);
    }
  }
  check_finite(scan, name);
  return scan;
}

LidarScan load_lidar_bin(const std::string& path, LidarBinLayout layout) {
  LidarScan scan = decode_lidar_bin(read_file_bytes(path), layout, path);
  scan.time_us = timestamp_from_file_name(path);
  return scan;
}

std::vector<std::uint8_t> encode_lidar_bin(const LidarScan& scan, LidarBinLayout layout) {
  const std::size_t n = scan.size();
  const int fields = floats_per_point(layout);
  std::vector<float> values(n * static_cast<std::size_t>(fields));
  for (std::size_t i = 0; i < n; ++i) {
    const float point[6] = {scan.x_m[i], scan.y_m[i], scan.z_m[i], scan.intensity[i],
                            scan.ring.empty() ? 0.0f : static_cast<float>(scan.ring[i]),
                            scan.point_time_s.empty() ? 0.0f : scan.point_time_s[i]};
    for (int f = 0; f < fields; ++f) values[field_index(layout, n, i, f)] = point[f];
  }
  std::vector<std::uint8_t> bytes(values.size() * sizeof(float));
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

void write_lidar_bin(const std::string& path, const LidarScan& scan, LidarBinLayout layout) {
  const std::vector<std::uint8_t> bytes = encode_lidar_bin(scan, layout);
  write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace liraco
