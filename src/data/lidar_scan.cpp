#include "liraco/data/lidar_scan.hpp"

namespace liraco {

void LidarScan::reserve(std::size_t n) {
  x_m.reserve(n);
  y_m.reserve(n);
  z_m.reserve(n);
  intensity.reserve(n);
}

namespace {
template <typename T>
void keep_field(std::vector<T>& field, const std::vector<bool>& keep) {
  if (field.empty()) return;
  std::size_t out = 0;
  for (std::size_t i = 0; i < field.size(); ++i)
    if (keep[i]) field[out++] = field[i];
  field.resize(out);
}
}  // namespace

void LidarScan::keep_if(const std::vector<bool>& keep) {
  keep_field(x_m, keep);
  keep_field(y_m, keep);
  keep_field(z_m, keep);
  keep_field(intensity, keep);
  keep_field(ring, keep);
  keep_field(point_time_s, keep);
  keep_field(point_weight, keep);
}

}  // namespace liraco
