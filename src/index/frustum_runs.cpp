#include "liraco/index/frustum_runs.hpp"

#include <algorithm>
#include <cmath>

#include "liraco/geometry/rotation.hpp"

namespace liraco {

// Runs of occupied bins along range in each row; a run may bridge up to `max_gap_bins` empty
// bins (the callback tests each bin's own weight) and is split at `max_run_bins` so its box
// stays tight.
std::vector<FrustumRun> make_frustum_runs(const OccupancyGrid& grid, int max_run_bins, int max_gap_bins) {
  std::vector<FrustumRun> runs;
  for (int row = 0; row < grid.num_rows; ++row) {
    int bin = grid.min_bin;
    while (bin <= grid.max_bin) {
      if (grid.weight_at(row, bin) == 0.0f) {
        ++bin;
        continue;
      }
      const int begin = bin;
      int end = bin + 1;  // one past the last occupied bin so far
      for (int next = end; next <= grid.max_bin && next - begin < max_run_bins && next - end <= max_gap_bins;
           ++next)
        if (grid.weight_at(row, next) != 0.0f) end = next + 1;
      runs.push_back({row, begin, end});
      bin = end;
    }
  }
  return runs;
}

// Exact axis-aligned bounds of an annular sector [r0, r1] x [a0, a1] with |z| <= r1 tan.
RTCBounds frustum_run_bounds(const OccupancyGrid& grid, const FrustumRun& run) {
  const double r0 = std::max(0.0, grid.bin_lower_m(run.bin_begin));
  const double r1 = grid.bin_upper_m(run.bin_end - 1);
  const double a0 = grid.row_centre_rad[run.row] - grid.half_horizontal_rad;
  const double a1 = a0 + 2.0 * grid.half_horizontal_rad;
  double lo_x = 1e30, lo_y = 1e30, hi_x = -1e30, hi_y = -1e30;
  auto include = [&](double r, double a) {
    lo_x = std::min(lo_x, r * std::cos(a));
    hi_x = std::max(hi_x, r * std::cos(a));
    lo_y = std::min(lo_y, r * std::sin(a));
    hi_y = std::max(hi_y, r * std::sin(a));
  };
  for (double r : {r0, r1})
    for (double a : {a0, a1}) include(r, a);
  for (int k = -8; k <= 8; ++k) {  // axis directions inside the interval reach r1
    const double axis = k * 0.5 * kPi;
    if (axis > a0 && axis < a1) include(r1, axis);
  }
  const double pad = 1e-4 * (1.0 + r1);  // float rounding of the query point
  const double z = r1 * grid.tan_half_vertical + pad;
  RTCBounds bounds{};
  bounds.lower_x = static_cast<float>(lo_x - pad);
  bounds.lower_y = static_cast<float>(lo_y - pad);
  bounds.lower_z = static_cast<float>(-z);
  bounds.upper_x = static_cast<float>(hi_x + pad);
  bounds.upper_y = static_cast<float>(hi_y + pad);
  bounds.upper_z = static_cast<float>(z);
  return bounds;
}

}  // namespace liraco
