#include "liraco/occupancy/sweep_structure.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace liraco {

double sweep_structure_score(const OccupancyGrid& grid) {
  std::array<double, kStructureSectors> weight{};
  const double sectors_per_rad = kStructureSectors / (2.0 * std::numbers::pi);
  for (const OccupiedCell& cell : grid.cells) {
    double azimuth = std::remainder(grid.row_centre_rad[static_cast<std::size_t>(cell.row)], 2.0 * std::numbers::pi);
    if (azimuth < 0.0) azimuth += 2.0 * std::numbers::pi;
    const int sector = std::min(kStructureSectors - 1, static_cast<int>(azimuth * sectors_per_rad));
    weight[static_cast<std::size_t>(sector)] += cell.weight;
  }
  double score = 0.0;
  for (double w : weight) score += std::log1p(w);
  return score;
}

}  // namespace liraco
