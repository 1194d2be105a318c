#pragma once
// The coverage objective's per-cell bookkeeping for one frame: the restrainer-weighted LiDAR
// weight S landing in each radar cell, then sum over occupied cells of I * (1 - exp(-S / s0))
// and over empty cells of (1 - exp(-S / s0)). A cell counts once however many points it holds,
// so bringing more of an object into a cell it already covers earns nothing (what biases phi);
// moving points into cells the radar saw empty costs. Cells are numbered by the caller.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace liraco {

struct CoverageSums {
  double occupied = 0.0;  // sum over occupied cells of I * (1 - exp(-S / s0))
  double empty = 0.0;     // sum over empty cells of (1 - exp(-S / s0))
};

class CellCoverage {
 public:
  // Cells 0 .. cells - 1, all at zero.
  void reset(std::size_t cells);
  void add(std::size_t cell, double weight) {
    if (!(weight > 0.0)) return;
    if (sum_[cell] == 0.0) touched_.push_back(static_cast<std::uint32_t>(cell));
    sum_[cell] += weight;
  }
  // Sums over the touched cells (in the order first touched, so the result depends only on the
  // order of add calls) and clears them for the next frame. `intensity(cell)` is I, 0 if empty.
  template <typename Intensity>
  CoverageSums take(double saturation_weight, const Intensity& intensity);

 private:
  std::vector<double> sum_;
  std::vector<std::uint32_t> touched_;
};

double saturated_coverage(double weight_sum, double saturation_weight);

template <typename Intensity>
CoverageSums CellCoverage::take(double saturation_weight, const Intensity& intensity) {
  CoverageSums sums;
  for (std::uint32_t cell : touched_) {
    const double covered = saturated_coverage(sum_[cell], saturation_weight);
    const double I = intensity(cell);
    if (I > 0.0)
      sums.occupied += I * covered;
    else
      sums.empty += covered;
    sum_[cell] = 0.0;
  }
  touched_.clear();
  return sums;
}

}  // namespace liraco
