#pragma once
// Convexity of sampled landscapes: local maxima, the basin of the global maximum (the samples
// whose steepest ascent ends there), and the peak's sharpness.
#include <cstddef>
#include <vector>

namespace liraco {

struct CurveAnalysis {
  std::size_t peak_index = 0;
  int local_maxima = 0;        // with prominence >= 2% of the curve's range
  double basin_width = 0.0;    // axis units
  double sharpness = 0.0;      // -f''/f at the peak from a 5-point quadratic fit (1 / unit^2)
};

struct SliceAnalysis {
  std::size_t peak_row = 0, peak_column = 0;
  int local_maxima = 0;      // 8-neighbourhood maxima rising >= 2% of the range above their 5x5 minimum
  double basin_area = 0.0;   // axis0 unit x axis1 unit
  double basin_fraction = 0.0;
};

CurveAnalysis analyse_curve(const std::vector<double>& axis, const std::vector<double>& values);
// values row-major rows x columns (axis0 along rows).
SliceAnalysis analyse_slice(const std::vector<double>& axis0, const std::vector<double>& axis1,
                            const std::vector<double>& values);

}  // namespace liraco
