#include "liraco/search/landscape_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace liraco {
namespace {

double range_of(const std::vector<double>& values) {
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return *hi - *lo;
}

// Prominence of a 1-D peak: its height above the higher of the two lowest points between it
// and a higher sample (or the ends).
double prominence(const std::vector<double>& v, std::size_t peak) {
  double left_min = v[peak], right_min = v[peak];
  for (std::size_t i = peak; i-- > 0;) {
    if (v[i] > v[peak]) break;
    left_min = std::min(left_min, v[i]);
  }
  for (std::size_t i = peak + 1; i < v.size(); ++i) {
    if (v[i] > v[peak]) break;
    right_min = std::min(right_min, v[i]);
  }
  return v[peak] - std::max(left_min, right_min);
}

}  // namespace

CurveAnalysis analyse_curve(const std::vector<double>& axis, const std::vector<double>& values) {
  if (axis.size() != values.size() || values.size() < 3) throw std::invalid_argument("a curve needs >= 3 samples");
  CurveAnalysis out;
  const std::size_t n = values.size();
  out.peak_index = static_cast<std::size_t>(std::max_element(values.begin(), values.end()) - values.begin());
  const double threshold = 0.02 * range_of(values);
  for (std::size_t i = 0; i < n; ++i) {
    const bool up_left = i == 0 || values[i] > values[i - 1];
    const bool up_right = i + 1 == n || values[i] >= values[i + 1];
    if (up_left && up_right && prominence(values, i) >= threshold && range_of(values) > 0.0) ++out.local_maxima;
  }
  // Basin: walk down from the peak while the values do not rise.
  std::size_t lo = out.peak_index, hi = out.peak_index;
  while (lo > 0 && values[lo - 1] <= values[lo]) --lo;
  while (hi + 1 < n && values[hi + 1] <= values[hi]) ++hi;
  out.basin_width = axis[hi] - axis[lo];
  const std::size_t c = std::clamp<std::size_t>(out.peak_index, 2, n - 3);
  double sxy = 0, s2 = 0, sy = 0, s4 = 0, s3 = 0, s1 = 0, sx2y = 0;
  for (std::size_t i = c - 2; i <= c + 2; ++i) {  // least-squares parabola through 5 samples
    const double x = axis[i] - axis[c], y = values[i];
    s1 += x; s2 += x * x; s3 += x * x * x; s4 += x * x * x * x; sy += y; sxy += x * y; sx2y += x * x * y;
  }
  // Normal equations for y = a + b x + q x^2 with 5 points.
  const double m[3][3] = {{5, s1, s2}, {s1, s2, s3}, {s2, s3, s4}};
  const double r[3] = {sy, sxy, sx2y};
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  const double det_q = m[0][0] * (m[1][1] * r[2] - r[1] * m[2][1]) - m[0][1] * (m[1][0] * r[2] - r[1] * m[2][0]) +
                       r[0] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  const double q = det != 0.0 ? det_q / det : 0.0;
  const double peak = values[out.peak_index];
  out.sharpness = peak != 0.0 ? -2.0 * q / std::abs(peak) : 0.0;
  return out;
}

SliceAnalysis analyse_slice(const std::vector<double>& axis0, const std::vector<double>& axis1,
                            const std::vector<double>& values) {
  const std::size_t rows = axis0.size(), columns = axis1.size();
  if (values.size() != rows * columns || rows < 2 || columns < 2) throw std::invalid_argument("bad slice shape");
  auto at = [&](std::size_t r, std::size_t c) { return values[r * columns + c]; };
  SliceAnalysis out;
  const std::size_t best = static_cast<std::size_t>(std::max_element(values.begin(), values.end()) - values.begin());
  out.peak_row = best / columns;
  out.peak_column = best % columns;
  const double threshold = 0.02 * range_of(values);
  // Steepest ascent from every sample; memoised target maximum.
  std::vector<std::size_t> target(values.size(), values.size());
  auto uphill = [&](std::size_t index) {
    const std::size_t r = index / columns, c = index % columns;
    std::size_t next = index;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const long rr = static_cast<long>(r) + dr, cc = static_cast<long>(c) + dc;
        if (rr < 0 || cc < 0 || rr >= static_cast<long>(rows) || cc >= static_cast<long>(columns)) continue;
        const std::size_t k = static_cast<std::size_t>(rr) * columns + static_cast<std::size_t>(cc);
        if (values[k] > values[next]) next = k;
      }
    return next;
  };
  std::size_t in_basin = 0;
  for (std::size_t start = 0; start < values.size(); ++start) {
    std::vector<std::size_t> path;
    std::size_t index = start;
    while (target[index] == values.size()) {
      path.push_back(index);
      const std::size_t next = uphill(index);
      if (next == index) {
        target[index] = index;
        break;
      }
      index = next;
    }
    for (std::size_t p : path) target[p] = target[index];
    in_basin += target[start] == best ? 1 : 0;
  }
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < columns; ++c) {
      const std::size_t index = r * columns + c;
      if (target[index] != index) continue;  // not a local maximum
      double neighbourhood_min = at(r, c);
      for (long dr = -2; dr <= 2; ++dr)
        for (long dc = -2; dc <= 2; ++dc) {
          const long rr = static_cast<long>(r) + dr, cc = static_cast<long>(c) + dc;
          if (rr >= 0 && cc >= 0 && rr < static_cast<long>(rows) && cc < static_cast<long>(columns))
            neighbourhood_min = std::min(neighbourhood_min, at(static_cast<std::size_t>(rr), static_cast<std::size_t>(cc)));
        }
      if (at(r, c) - neighbourhood_min >= threshold && threshold > 0.0) ++out.local_maxima;
    }
  const double cell = std::abs((axis0.back() - axis0.front()) / static_cast<double>(rows - 1) *
                               (axis1.back() - axis1.front()) / static_cast<double>(columns - 1));
  out.basin_area = static_cast<double>(in_basin) * cell;
  out.basin_fraction = static_cast<double>(in_basin) / static_cast<double>(values.size());
  return out;
}

}  // namespace liraco
