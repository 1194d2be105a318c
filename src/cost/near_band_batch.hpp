#pragma once
// The cost kernel's front end, shared by every objective (cost_function.cpp): a block's points
// near the band gathered as a batch, transformed exactly (and deskewed), and their band, bin,
// restrainer and row computed in vectorised loops. Private to src/cost.
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>

#include "liraco/cost/direction_groups.hpp"
#include "liraco/cost/prepared_frame.hpp"
#include "liraco/occupancy/polar_point.hpp"
#include "liraco/occupancy/restrainer.hpp"

namespace liraco::kernel {

// A block of points is one parallel task and one batch; direction groups never straddle blocks.
constexpr std::size_t kBlockPoints = 1024;

// Band, bin, restrainer and fast row of up to kBlockPoints points near the band, over
// contiguous arrays so the compiler can vectorise it. Every operation is the one the scalar
// functions of polar_point.hpp and restrainer.hpp perform, in the same order (and no FMA
// contraction), so the results are bit-identical to theirs.
struct NearBandBatch {
  double x[kBlockPoints], y[kBlockPoints], z[kBlockPoints];
  double restrainer[kBlockPoints];
  float weight[kBlockPoints];      // the points' own weights (1 when the frame has none)
  std::int32_t bin[kBlockPoints];  // -1: outside the band or the range limits
  std::int32_t row[kBlockPoints];  // regular sweeps: -1 between rows; -2 near a row edge, decide exactly
};
static_assert(BandSample::kRowUnknown == -2, "the batch's near-edge row is the indexes' unknown row");

struct BatchConstants {
  double tan_half, tan2, offset_m, inverse_resolution, centre_fraction, min_bin, max_bin;
  double first_row_lower_rad, inverse_spacing, spacing_rad, beam_width_rad;
  double num_rows;
  Restrainer restrainer;
  bool rows;  // false: `row` is left unset (callers that find each point's row themselves)
};

// The batch's band, bin, restrainer and row (AVX-512 / AVX2 clones picked at run time).
void process_near_band(NearBandBatch& b, std::size_t n, const BatchConstants& c);
BatchConstants batch_constants(const OccupancyGrid& grid, Restrainer restrainer, bool rows = true);

// The points of a block's groups that may reach the band, transformed exactly (double, the
// same expression the scalar path evaluates), as a batch.
struct ExactTransform {
  double r[9];
  double t[3];
};

ExactTransform exact_transform(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

// The block's points that may reach the band (its direction groups' test), transformed exactly
// and, for motion-compensated frames, deskewed: the batch's first n points, n returned.
std::size_t gather_near_band(const PreparedFrame& frame, const DirectionGroups& groups, std::size_t block_start,
                             const BandReach& reach, const ExactTransform& T, NearBandBatch& batch);

// The loop every path shares, block by block: the groups near the band (for motion-compensated
// frames, each point deskewed after the extrinsic, the band widened by the largest row shift),
// their points' band, bin and restrainer (and reference-frame row unless `rows` is false); then
// `visit(batch, points)`.
template <typename Visit>
void for_each_batch(const PreparedFrame& frame, const DirectionGroups& groups, std::size_t begin,
                    std::size_t end, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                    Restrainer restrainer, const Visit& visit, bool rows = true) {
  const OccupancyGrid& grid = *frame.grid;
  const double shift_m = frame.posed ? frame.posed->max_shift_m() + 0.01 : 0.0;
  const BandReach reach = band_reach(R, t, grid.tan_half_vertical, shift_m);
  const BatchConstants constants = batch_constants(grid, restrainer, rows);
  const ExactTransform exact = exact_transform(R, t);
  NearBandBatch batch;
  for (std::size_t block = begin; block < end; block += kBlockPoints) {
    const std::size_t points = gather_near_band(frame, groups, block, reach, exact, batch);
    process_near_band(batch, points, constants);
    visit(batch, points);
  }
}

}  // namespace liraco::kernel
