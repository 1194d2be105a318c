#pragma once
// One LiDAR scan in its own frame, structure-of-arrays.
#include <cstdint>
#include <string>
#include <vector>

namespace liraco {

struct LidarScan {
  std::string source_path;
  std::int64_t time_us = 0;  // the time the file name states
  std::vector<float> x_m, y_m, z_m, intensity;
  std::vector<std::uint16_t> ring;   // empty when the format has none
  std::vector<float> point_time_s;   // relative to time_us; empty when the format has none
  std::vector<float> point_weight;   // a weight per point for the cost; empty: all 1

  std::size_t size() const { return x_m.size(); }
  bool empty() const { return x_m.empty(); }
  double time_s() const { return static_cast<double>(time_us) * 1e-6; }
  void reserve(std::size_t n);
  // Keeps the points whose flag is true, in order, in every field.
  void keep_if(const std::vector<bool>& keep);
};

}  // namespace liraco
