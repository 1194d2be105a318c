#include "liraco/index/posed_frusta_index.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "liraco/index/containment_index.hpp"
#include "liraco/occupancy/polar_point.hpp"

namespace liraco {
namespace {

std::vector<RowPose> checked_row_poses(const OccupancyGrid& grid, std::vector<RowPose> row_pose) {
  if (static_cast<int>(row_pose.size()) != grid.num_rows)
    throw std::invalid_argument("posed frusta: one pose per row is needed");
  return row_pose;
}

bool better(const PosedContainment& candidate, const PosedContainment& best) {
  return candidate.value > best.value ||
         (candidate.value == best.value && candidate.value > 0.0 && candidate.row < best.row);
}

// The exact test of one cell (row, and any bin of [bin_begin, bin_end)) in the row's frame.
PosedContainment test_in_row(const OccupancyGrid& grid, bool exclusive_rows, const RowPose& pose,
                             const RowWedge& wedge, Restrainer restrainer, int row, int bin_begin,
                             int bin_end, double x, double y, double z) {
  const RowPose::Planar q = pose.into_row(x, y);
  if (!wedge.may_hold(q.x, q.y)) return {};
  const BandSample sample = band_sample(grid, q.x, q.y, z);
  if (!sample.in_band || sample.bin < bin_begin || sample.bin >= bin_end) return {};
  // Well inside the row's interval no angle is needed; near its edges the exact test decides.
  const bool inside =
      wedge.surely_holds(q.x, q.y) ||
      (exclusive_rows ? regular_row_of(grid, q.x, q.y) == row : azimuth_inside_row(grid, row, q.x, q.y));
  if (!inside) return {};
  const float weight = grid.weight_at(row, sample.bin);
  if (weight == 0.0f) return {};
  return {restrainer_value(restrainer, z, sample.half_height_m) * weight, weight, row, sample.bin};
}

}  // namespace

std::vector<RowWedge> row_wedges(const OccupancyGrid& grid) {
  constexpr double kMarginRad = 1e-6;
  const bool exclusive_rows = polar_index_applies(grid);
  std::vector<RowWedge> wedges(static_cast<std::size_t>(grid.num_rows));
  const double width = 2.0 * grid.half_horizontal_rad + 2.0 * kMarginRad;
  if (width >= kPi) return wedges;
  for (int row = 0; row < grid.num_rows; ++row) {
    // The interval each exact test uses: regular_row_of's on regular grids, azimuth_inside_row's else.
    const double exact_lower = exclusive_rows ? grid.first_row_lower_rad + row * grid.azimuth_spacing_rad
                                              : grid.row_centre_rad[row] - grid.half_horizontal_rad;
    const double lower = exact_lower - kMarginRad;
    const double inner_lower = exact_lower + kMarginRad;
    const double inner_upper = exact_lower + 2.0 * grid.half_horizontal_rad - kMarginRad;
    wedges[row] = {
        std::cos(lower),       std::sin(lower),       std::cos(lower + width), std::sin(lower + width), true,
        std::cos(inner_lower), std::sin(inner_lower), std::cos(inner_upper),   std::sin(inner_upper)};
  }
  return wedges;
}

PosedFrustaIndex::PosedFrustaIndex(const OccupancyGrid& grid, std::vector<RowPose> row_pose)
    : grid_(grid),
      row_pose_(checked_row_poses(grid, std::move(row_pose))),
      exclusive_rows_(polar_index_applies(grid)),
      row_wedge_(row_wedges(grid)),
      table_(grid, row_pose_, row_wedge_) {
  for (const RowPose& pose : row_pose_) {
    pose_cos_.push_back(pose.cos_theta);
    pose_sin_.push_back(pose.sin_theta);
    pose_tx_.push_back(pose.tx_m);
    pose_ty_.push_back(pose.ty_m);
  }
}

PosedContainment PosedFrustaIndex::locate(double x, double y, double z, Restrainer restrainer) const {
  PosedContainment out;
  locate_all(&x, &y, &z, 1, restrainer, &out);
  return out;
}

namespace {

// (point, row) candidates from the table on a regular sweep, tested in bulk: each pair's point
// moved into its row's frame, and its band, bin and row worked out in branch-free loops -- the
// operations of band_sample, regular_row_of and the cost kernel's batch (near_band_batch.cpp) in
// their order, without FMA contraction, so the results are bit-identical to test_in_row's.
// 128 pairs keep the arrays within L1.
constexpr std::size_t kPairs = 128;
struct RowPoses {
  const double *cos_theta, *sin_theta, *tx_m, *ty_m;
};
struct CandidatePairs {
  std::size_t count = 0;
  double x[kPairs], y[kPairs], z[kPairs];  // the point in the row's frame
  float azimuth[kPairs];
  double restrainer[kPairs];  // H in the row's frame
  double row_real[kPairs];    // the row, as the loop's width
  std::int32_t row[kPairs];
  std::int32_t bin[kPairs];        // -1: outside the band or the range limits, or in another row
  std::int32_t near_edge[kPairs];  // the row's azimuth edge is too near for the fast angle
  std::uint32_t point[kPairs];
};

template <Restrainer kRestrainer>
__attribute__((always_inline)) inline void test_pairs_with(const OccupancyGrid& grid, const RowPoses& pose,
                                                           const double* xs, const double* ys,
                                                           const double* zs, CandidatePairs& p) {
  constexpr double kTwoPi = 2.0 * kPi, kSafeRad = kFastAngleFloatSafeRad;
  const std::size_t n = p.count;
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t k = p.point[j];
    const std::int32_t row = p.row[j];
    const double c = pose.cos_theta[row], s = pose.sin_theta[row];
    const double dx = xs[k] - pose.tx_m[row], dy = ys[k] - pose.ty_m[row];
    p.x[j] = c * dx + s * dy;
    p.y[j] = -s * dx + c * dy;
    p.z[j] = zs[k];
    p.row_real[j] = static_cast<double>(row);
  }
  for (std::size_t j = 0; j < n; ++j)
    p.azimuth[j] = fast_atan2f(static_cast<float>(p.y[j]), static_cast<float>(p.x[j]));
  const double tan_half = grid.tan_half_vertical, tan2 = tan_half * tan_half;
  const double offset = grid.range.offset_m, inverse_resolution = grid.inverse_resolution;
  const double centre_fraction = grid.range.bin_centre_fraction;
  const double min_bin = grid.min_bin, max_bin = grid.max_bin, num_rows = grid.num_rows;
  const double first_lower = grid.first_row_lower_rad, inverse_spacing = grid.inverse_azimuth_spacing;
  const double spacing = grid.azimuth_spacing_rad, beam = 2.0 * grid.half_horizontal_rad;
  for (std::size_t j = 0; j < n; ++j) {
    const double x = p.x[j], y = p.y[j], z = p.z[j];
    const double r2 = x * x + y * y;
    const double r = std::sqrt(r2);
    const double bin = std::floor((r - offset) * inverse_resolution - centre_fraction + 0.5);
    const bool in_band = !(z * z > r2 * tan2) & !(bin < min_bin) & !(bin > max_bin);
    const double larger = std::abs(x) > std::abs(y) ? std::abs(x) : std::abs(y);
    const bool outside_float_range = !(larger >= 1e-20) | !(larger <= 1e30);
    double past = p.azimuth[j] - first_lower;
    past = past < 0.0 ? past + kTwoPi : past;
    past = past < 0.0 ? past + kTwoPi : past;
    past = past >= kTwoPi ? past - kTwoPi : past;
    const double u = past * inverse_spacing;
    const double row_real = std::floor(u);
    const double within = past - row_real * spacing;
    const bool near_edge = (within < kSafeRad) | (within > spacing - kSafeRad) |
                           (std::abs(within - beam) < kSafeRad) | (past > kTwoPi - kSafeRad) |
                           outside_float_range;
    const double row_clamped = row_real >= num_rows ? 0.0 : row_real;
    const bool in_row = ((u - row_clamped) * spacing < beam) & (row_clamped == p.row_real[j]);
    p.restrainer[j] = restrainer_value(kRestrainer, z, r * tan_half);
    p.near_edge[j] = near_edge ? 1 : 0;
    const double accepted = in_band & (near_edge | in_row) ? bin : -1.0;
    p.bin[j] = static_cast<std::int32_t>(accepted);
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void test_pairs(
    const OccupancyGrid& grid, Restrainer restrainer, const RowPoses& pose, const double* xs,
    const double* ys, const double* zs, CandidatePairs& p) {
  switch (restrainer) {
    case Restrainer::kParabolic:
      return test_pairs_with<Restrainer::kParabolic>(grid, pose, xs, ys, zs, p);
    case Restrainer::kPaper:
      return test_pairs_with<Restrainer::kPaper>(grid, pose, xs, ys, zs, p);
    case Restrainer::kBox:
      return test_pairs_with<Restrainer::kBox>(grid, pose, xs, ys, zs, p);
    case Restrainer::kAuthors:
      return test_pairs_with<Restrainer::kAuthors>(grid, pose, xs, ys, zs, p);
  }
}

// visit(k, row) for every row the table lists for point k whose azimuths there include the point's.
template <typename Visit>
void for_each_candidate(const PosedRowTable& table, const double* x, const double* y, const double* z,
                        std::size_t n, const Visit& visit) {
  constexpr std::size_t kChunk = 256;
  std::array<std::int32_t, kChunk> cell;
  std::array<float, kChunk> azimuth;
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const std::size_t count = std::min(kChunk, n - begin);
    table.cells_of(x + begin, y + begin, z + begin, count, cell.data(), azimuth.data());
    for (std::size_t j = 0; j < count; ++j) {
      if (cell[j] < 0) continue;
      for (const PosedRowTable::CellRow& row : table.rows_of(cell[j]))
        if (row.may_hold(azimuth[j])) visit(begin + j, static_cast<int>(row.row));
      for (const std::uint32_t row : table.rows_everywhere(cell[j])) visit(begin + j, static_cast<int>(row));
    }
  }
}

// Each point's best value alone (locate_values).
struct KeepValue {
  double* value;
  void operator()(std::size_t k, const PosedContainment& candidate) const {
    value[k] = candidate.value > value[k] ? candidate.value : value[k];
  }
};

// keep(point, containment) for the tested pairs in an occupied cell, gathered without a branch
// first (whether a pair scores is a coin flip).
template <typename Keep>
void score_pairs(const OccupancyGrid& grid, const CandidatePairs& pairs, const Keep& keep) {
  std::uint32_t scoring[kPairs];
  std::size_t count = 0;
  for (std::size_t j = 0; j < pairs.count; ++j) {
    const bool in_band = pairs.bin[j] >= 0;
    const std::size_t cell = grid.cell_of(in_band ? pairs.row[j] : 0, in_band ? pairs.bin[j] : 0);
    scoring[count] = static_cast<std::uint32_t>(j);
    count += in_band & (grid.weight_code[cell] != 0);
  }
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t j = scoring[i];
    const int bin = pairs.bin[j], row = pairs.row[j];
    if (pairs.near_edge[j] && regular_row_of(grid, pairs.x[j], pairs.y[j]) != row) [[unlikely]]
      continue;
    const float weight = grid.weight_at(row, bin);
    keep(pairs.point[j], PosedContainment{pairs.restrainer[j] * weight, weight, row, bin});
  }
}

// The values alone, in one pass over every pair: a pair outside the band or in an empty cell
// offers exactly 0.0, which never raises a point's value.
void score_pairs(const OccupancyGrid& grid, const CandidatePairs& pairs, const KeepValue& keep) {
  for (std::size_t j = 0; j < pairs.count; ++j) {
    const bool in_band = pairs.bin[j] >= 0;
    const int row = in_band ? pairs.row[j] : 0;
    double value = in_band ? pairs.restrainer[j] * grid.weight_at(row, in_band ? pairs.bin[j] : 0) : 0.0;
    if (in_band & (pairs.near_edge[j] != 0)) [[unlikely]]
      value = regular_row_of(grid, pairs.x[j], pairs.y[j]) == row ? value : 0.0;
    keep(pairs.point[j], PosedContainment{value, 0.0f, row, 0});
  }
}

}  // namespace

template <typename Keep>
void PosedFrustaIndex::locate_each(const double* x, const double* y, const double* z, std::size_t n,
                                   Restrainer restrainer, const Keep& keep) const {
  if (!exclusive_rows_) {  // frusta wider than the rows: each row's own interval, one pair at a time
    for_each_candidate(table_, x, y, z, n, [&](std::size_t k, int row) {
      keep(k, test_in_row(grid_, false, row_pose_[row], row_wedge_[row], restrainer, row, 0, grid_.num_bins,
                          x[k], y[k], z[k]));
    });
    return;
  }
  CandidatePairs pairs;
  const auto flush = [&] {
    test_pairs(grid_, restrainer, {pose_cos_.data(), pose_sin_.data(), pose_tx_.data(), pose_ty_.data()}, x,
               y, z, pairs);
    score_pairs(grid_, pairs, keep);
    pairs.count = 0;
  };
  constexpr std::size_t kChunk = 256;
  std::array<std::int32_t, kChunk> cell;
  std::array<float, kChunk> azimuth;
  std::size_t appended = 0;  // pairs.count in a register: through memory it chains every append's latency
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const std::size_t count = std::min(kChunk, n - begin);
    table_.cells_of(x + begin, y + begin, z + begin, count, cell.data(), azimuth.data());
    for (std::size_t j = 0; j < count; ++j) {
      if (cell[j] < 0) continue;
      for (const PosedRowTable::CellRow& row : table_.rows_of(cell[j])) {
        if (appended == kPairs) {
          pairs.count = appended;
          flush();
          appended = 0;
        }
        pairs.row[appended] = static_cast<std::int32_t>(row.row);
        pairs.point[appended] = static_cast<std::uint32_t>(begin + j);
        appended += row.may_hold(azimuth[j]);  // without a branch: a coin flip
      }
      for (const std::uint32_t row : table_.rows_everywhere(cell[j])) {
        if (appended == kPairs) {
          pairs.count = appended;
          flush();
          appended = 0;
        }
        pairs.row[appended] = static_cast<std::int32_t>(row);
        pairs.point[appended++] = static_cast<std::uint32_t>(begin + j);
      }
    }
  }
  pairs.count = appended;
  flush();
}

void PosedFrustaIndex::locate_all(const double* x, const double* y, const double* z, std::size_t n,
                                  Restrainer restrainer, PosedContainment* out) const {
  std::fill(out, out + n, PosedContainment{});
  locate_each(x, y, z, n, restrainer, [out](std::size_t k, const PosedContainment& candidate) {
    if (better(candidate, out[k])) out[k] = candidate;
  });
}

void PosedFrustaIndex::locate_values(const double* x, const double* y, const double* z, std::size_t n,
                                     Restrainer restrainer, double* value) const {
  std::fill(value, value + n, 0.0);
  locate_each(x, y, z, n, restrainer, KeepValue{value});
}

Containment PosedFrustaIndex::locate(double x, double y, double z, const BandSample&) const {
  const PosedContainment found = locate(x, y, z, kContainmentRestrainer);
  return {found.weight, found.row, found.bin};
}

void PosedFrustaIndex::locate_weights(const double* x, const double* y, const double* z,
                                      const std::int32_t* bin, const std::int32_t*, std::size_t n,
                                      float* weight) const {
  std::vector<PosedContainment> found(n);
  locate_all(x, y, z, n, kContainmentRestrainer, found.data());
  for (std::size_t k = 0; k < n; ++k) weight[k] = bin[k] >= 0 ? found[k].weight : 0.0f;
}

PosedContainment locate_posed_brute_force(const OccupancyGrid& grid, const std::vector<RowPose>& row_pose,
                                          Restrainer restrainer, double x, double y, double z) {
  const bool exclusive_rows = polar_index_applies(grid);
  const RowWedge none;  // no shortcut: the brute force always takes the exact test
  PosedContainment best;
  for (const OccupiedCell& cell : grid.cells) {
    const PosedContainment candidate = test_in_row(grid, exclusive_rows, row_pose[cell.row], none, restrainer,
                                                   cell.row, cell.bin, cell.bin + 1, x, y, z);
    if (better(candidate, best)) best = candidate;
  }
  return best;
}

}  // namespace liraco
