#include "near_band_batch.hpp"

#include <cmath>

#include "liraco/motion/planar_motion.hpp"

namespace liraco::kernel {
namespace {

// Point k's band, bin and restrainer.
template <Restrainer kRestrainer>
__attribute__((always_inline)) inline void band_of_point(NearBandBatch& b, std::size_t k,
                                                         const BatchConstants& c) {
  const double x = b.x[k], y = b.y[k], z = b.z[k];
  const double r2 = x * x + y * y;
  const double r = std::sqrt(r2);
  const double bin = std::floor((r - c.offset_m) * c.inverse_resolution - c.centre_fraction + 0.5);
  const bool in_band = !(z * z > r2 * c.tan2) & !(bin < c.min_bin) & !(bin > c.max_bin);
  b.restrainer[k] = restrainer_value(kRestrainer, z, r * c.tan_half);
  b.bin[k] = in_band ? static_cast<std::int32_t>(bin) : -1;
}

template <Restrainer kRestrainer>
__attribute__((always_inline)) inline void near_band_loop(NearBandBatch& b, std::size_t n,
                                                          const BatchConstants& c) {
  if (!c.rows) {  // the motion-compensated path finds the rows in their own frames
    for (std::size_t k = 0; k < n; ++k) band_of_point<kRestrainer>(b, k, c);
    return;
  }
  constexpr double kTwoPi = 2.0 * kPi, kSafeRad = kFastAngleFloatSafeRad;
  // The row guess's angle in single precision, in a loop of its own (inside the double loop the
  // mixed widths cost more than they save); within kSafeRad of an edge the exact lookup decides.
  float azimuth[kBlockPoints];
  for (std::size_t k = 0; k < n; ++k)
    azimuth[k] = fast_atan2f(static_cast<float>(b.y[k]), static_cast<float>(b.x[k]));
  for (std::size_t k = 0; k < n; ++k) {
    band_of_point<kRestrainer>(b, k, c);
    const double x = b.x[k], y = b.y[k];
    const double angle = azimuth[k];
    const double larger = std::abs(x) > std::abs(y) ? std::abs(x) : std::abs(y);
    const bool outside_float_range = !(larger >= 1e-20) | !(larger <= 1e30);
    double past = angle - c.first_row_lower_rad;
    past = past < 0.0 ? past + kTwoPi : past;
    past = past < 0.0 ? past + kTwoPi : past;
    past = past >= kTwoPi ? past - kTwoPi : past;
    const double u = past * c.inverse_spacing;
    const double row_real = std::floor(u);
    const double within = past - row_real * c.spacing_rad;
    const bool near_edge = (within < kSafeRad) | (within > c.spacing_rad - kSafeRad) |
                           (std::abs(within - c.beam_width_rad) < kSafeRad) | (past > kTwoPi - kSafeRad) |
                           outside_float_range;
    const double row_clamped = row_real >= c.num_rows ? 0.0 : row_real;
    const double past_lower = (u - row_clamped) * c.spacing_rad;
    const double row = near_edge ? -2.0 : past_lower < c.beam_width_rad ? row_clamped : -1.0;
    b.row[k] = static_cast<std::int32_t>(row);
  }
}

// The per-point deskew motion of the compensated path (PreparedFrame::deskew_step).
struct DeskewArrays {
  const std::uint16_t* ticks = nullptr;
  double first_s = 0.0, step_s = 0.0;  // FiringTimes::at_s
  PlanarTwist twist;
};

// Runs of consecutive points of a block (offsets from its first point) near the band.
struct PointRuns {
  std::uint32_t begin[kBlockPoints], end[kBlockPoints];
  std::size_t count = 0;
};

// The runs' points into the batch, transformed exactly and, for motion-compensated frames, then
// moved by their own planar deskew (a branch-free series in their firing time): contiguous loads,
// so the loops vectorise without gathers.
template <bool kDeskewed>
__attribute__((always_inline)) inline std::size_t runs_into_batch(
    const float* x, const float* y, const float* z, const float* weight, const DeskewArrays& d,
    const PointRuns& runs, const ExactTransform& T, NearBandBatch& batch) {
  std::size_t slot = 0;
  for (std::size_t r = 0; r < runs.count; ++r) {
    const std::size_t first = runs.begin[r], n = runs.end[r] - first;
    const float *xr = x + first, *yr = y + first, *zr = z + first;
    double *bx = batch.x + slot, *by = batch.y + slot, *bz = batch.z + slot;
    for (std::size_t k = 0; k < n; ++k) {
      const double px = xr[k], py = yr[k], pz = zr[k];
      const double rx = T.r[0] * px + T.r[1] * py + T.r[2] * pz + T.t[0];
      const double ry = T.r[3] * px + T.r[4] * py + T.r[5] * pz + T.t[1];
      bz[k] = T.r[6] * px + T.r[7] * py + T.r[8] * pz + T.t[2];
      if constexpr (kDeskewed) {
        const PlanarStep step = planar_step(d.twist, firing_time_s(d.first_s, d.step_s, d.ticks[first + k]));
        bx[k] = step.c * rx - step.s * ry + step.tx_m;
        by[k] = step.s * rx + step.c * ry + step.ty_m;
      } else {
        bx[k] = rx;
        by[k] = ry;
      }
    }
    for (std::size_t k = 0; k < n; ++k) batch.weight[slot + k] = weight ? weight[first + k] : 1.0f;
    slot += n;
  }
  return slot;
}

__attribute__((target_clones("avx512f", "avx2", "default"))) std::size_t transform_into_batch(
    const float* x, const float* y, const float* z, const float* weight, const PointRuns& runs,
    const ExactTransform& T, NearBandBatch& batch) {
  return runs_into_batch<false>(x, y, z, weight, DeskewArrays{}, runs, T, batch);
}

__attribute__((target_clones("avx512f", "avx2", "default"))) std::size_t transform_deskewed_into_batch(
    const float* x, const float* y, const float* z, const float* weight, DeskewArrays d,
    const PointRuns& runs, const ExactTransform& T, NearBandBatch& batch) {
  return runs_into_batch<true>(x, y, z, weight, d, runs, T, batch);
}

// The block's groups that may reach the band, as runs (neighbouring kept groups merged).
void runs_near_band(const DirectionGroups& groups, std::size_t block_start, const BandReach& reach,
                    PointRuns& runs) {
  runs.count = 0;
  const std::size_t block = block_start / kBlockPoints;
  if (!may_reach_band(groups.block, block, reach)) return;
  std::uint32_t first = 0;
  for (std::size_t g = groups.block_first_group[block]; g < groups.block_first_group[block + 1]; ++g) {
    const PackedGroup& group = groups.group[g];
    const std::uint32_t end = first + group.points;
    if (may_reach_band(group, reach)) {
      if (runs.count > 0 && runs.end[runs.count - 1] == first) {
        runs.end[runs.count - 1] = end;
      } else {
        runs.begin[runs.count] = first, runs.end[runs.count] = end;
        ++runs.count;
      }
    }
    first = end;
  }
}

}  // namespace

__attribute__((target_clones("avx512f", "avx2", "default"))) void process_near_band(NearBandBatch& b,
                                                                                    std::size_t n,
                                                                                    const BatchConstants& c) {
  switch (c.restrainer) {
    case Restrainer::kParabolic:
      return near_band_loop<Restrainer::kParabolic>(b, n, c);
    case Restrainer::kPaper:
      return near_band_loop<Restrainer::kPaper>(b, n, c);
    case Restrainer::kBox:
      return near_band_loop<Restrainer::kBox>(b, n, c);
    case Restrainer::kAuthors:
      return near_band_loop<Restrainer::kAuthors>(b, n, c);
  }
}

BatchConstants batch_constants(const OccupancyGrid& grid, Restrainer restrainer, bool rows) {
  return {grid.tan_half_vertical,
          grid.tan_half_vertical * grid.tan_half_vertical,
          grid.range.offset_m,
          grid.inverse_resolution,
          grid.range.bin_centre_fraction,
          static_cast<double>(grid.min_bin),
          static_cast<double>(grid.max_bin),
          grid.first_row_lower_rad,
          grid.inverse_azimuth_spacing,
          grid.azimuth_spacing_rad,
          2.0 * grid.half_horizontal_rad,
          static_cast<double>(grid.num_rows),
          restrainer,
          rows};
}

ExactTransform exact_transform(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  ExactTransform T{};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) T.r[3 * row + col] = R(row, col);
    T.t[row] = t[row];
  }
  return T;
}

std::size_t gather_near_band(const PreparedFrame& frame, const DirectionGroups& groups,
                             std::size_t block_start, const BandReach& reach, const ExactTransform& T,
                             NearBandBatch& batch) {
  PointRuns runs;
  runs_near_band(groups, block_start, reach, runs);
  const float *x = &frame.x_m[block_start], *y = &frame.y_m[block_start], *z = &frame.z_m[block_start];
  const float* weight = frame.weight.empty() ? nullptr : &frame.weight[block_start];
  if (!frame.posed) return transform_into_batch(x, y, z, weight, runs, T, batch);
  const FiringTimes& times = frame.deskew_times;
  const DeskewArrays d{&times.ticks[block_start], times.first_s, times.step_s, frame.deskew_twist};
  return transform_deskewed_into_batch(x, y, z, weight, d, runs, T, batch);
}

}  // namespace liraco::kernel
