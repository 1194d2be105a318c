#pragma once
// The sums of phi and the normalised cost over a block of points, for frusta as recorded and for
// motion-compensated (posed) frusta; `Cells` hears each in-band point's cell (the coverage
// objective's sink, or NoCells, compiled away). Private to src/cost.
#include <type_traits>
#include <vector>

#include "liraco/cost/cost_function.hpp"
#include "liraco/index/polar_index.hpp"
#include "near_band_batch.hpp"

namespace liraco::kernel {

// Where the accumulations report each point's cell: nowhere for phi and the normalised cost
// (compiled away); CoverageSink for the coverage objective.
struct NoCells {
  void contained(const NearBandBatch&, std::size_t, double) {}
  void contained_in(int, int, double) {}
  void empty(const NearBandBatch&, std::size_t, double) {}
};

// One point's terms of phi and the normalised cost, branch-free: h is 0 outside the band, and a
// point no frustum holds (weight 0) adds exactly 0.0 to phi.
__attribute__((always_inline)) inline void add_point(CostValue& sum, bool in_band, double h, float weight) {
  sum.band_weight += h;
  sum.band_points += in_band;
  sum.phi += h * weight;
  sum.contained_points += weight != 0.0f;
}

// Frusta as recorded on a regular sweep (the polar index): the cell's weight read in the loop of
// the sums, so its loads overlap their additions.
inline void sum_regular(const OccupancyGrid& grid, const NearBandBatch& batch, std::size_t points,
                        CostValue& sum) {
  for (std::size_t k = 0; k < points; ++k) {
    const bool in_band = batch.bin[k] >= 0;
    const double h = in_band ? batch.restrainer[k] * batch.weight[k] : 0.0;
    add_point(sum, in_band, h, regular_cell_weight(grid, batch.bin[k], batch.row[k], batch.x[k], batch.y[k]));
  }
}

// Frusta as recorded: the index answers the in-band points of each batch at once.
template <typename Cells>
CostValue accumulate(const PreparedFrame& frame, const DirectionGroups& groups, std::size_t begin,
                     std::size_t end, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                     Restrainer restrainer, Cells& cells) {
  const ContainmentIndex& index = *frame.index;
  CostValue sum;
  float weight[kBlockPoints];
  const bool polar = index.reads_grid_directly();
  const OccupancyGrid& grid = *frame.grid;
  for_each_batch(frame, groups, begin, end, R, t, restrainer,
                 [&](const NearBandBatch& batch, std::size_t points) {
                   if constexpr (std::is_same_v<Cells, NoCells>) {
                     if (polar) {
                       sum_regular(grid, batch, points, sum);
                       return;
                     }
                   }
                   index.locate_weights(batch.x, batch.y, batch.z, batch.bin, batch.row, points, weight);
                   if constexpr (std::is_same_v<Cells, NoCells>) {
                     for (std::size_t k = 0; k < points; ++k) {
                       const bool in_band = batch.bin[k] >= 0;
                       add_point(sum, in_band, in_band ? batch.restrainer[k] * batch.weight[k] : 0.0, weight[k]);
                     }
                     return;
                   }
                   for (std::size_t k = 0; k < points; ++k) {
                     if (batch.bin[k] < 0) continue;
                     const double h = batch.restrainer[k] * batch.weight[k];
                     sum.band_weight += h;
                     ++sum.band_points;
                     if (weight[k] == 0.0f) {
                       cells.empty(batch, k, h);
                       continue;
                     }
                     sum.phi += h * weight[k];
                     ++sum.contained_points;
                     cells.contained(batch, k, h);
                   }
                 });
  return sum;
}

// Motion-compensated: the band weight (the normalised cost's denominator) is counted in the
// reference frame; containment and the restrainer come from the posed frustum's own frame.
template <typename Cells>
CostValue accumulate_posed(const PreparedFrame& frame, const DirectionGroups& groups, std::size_t begin,
                           std::size_t end, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                           Restrainer restrainer, Cells& cells) {
  const PosedFrustaIndex& posed = *frame.posed;
  CostValue sum;
  std::vector<PosedContainment> containing;
  double value[kBlockPoints];
  for_each_batch(frame, groups, begin, end, R, t, restrainer,
                 [&](const NearBandBatch& batch, std::size_t points) {
                   if constexpr (std::is_same_v<Cells, NoCells>) {
                     posed.locate_values(batch.x, batch.y, batch.z, points, restrainer, value);
                     for (std::size_t k = 0; k < points; ++k) {
                       const bool in_band = batch.bin[k] >= 0;
                       const double h = in_band ? batch.restrainer[k] * batch.weight[k] : 0.0;
                       sum.band_weight += h;
                       sum.band_points += in_band;
                       sum.phi += value[k] * batch.weight[k];  // exactly 0.0 when none holds it
                       sum.contained_points += value[k] != 0.0;
                     }
                     return;
                   }
                   containing.resize(points);
                   posed.locate_all(batch.x, batch.y, batch.z, points, restrainer, containing.data());
                   for (std::size_t k = 0; k < points; ++k) {
                     const bool in_band = batch.bin[k] >= 0;
                     const double h = in_band ? batch.restrainer[k] * batch.weight[k] : 0.0;
                     if (in_band) {
                       sum.band_weight += h;
                       ++sum.band_points;
                     }
                     const PosedContainment& found = containing[k];
                     if (found.value == 0.0) {
                       if (in_band) cells.empty(batch, k, h);
                       continue;
                     }
                     sum.phi += found.value * batch.weight[k];
                     ++sum.contained_points;
                     cells.contained_in(found.row, found.bin, found.value / found.weight * batch.weight[k]);
                   }
                 },
                 /*rows=*/!std::is_same_v<Cells, NoCells>);  // only the coverage sink's empty cells need them
  return sum;
}

}  // namespace liraco::kernel
