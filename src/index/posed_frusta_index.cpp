#include "liraco/index/posed_frusta_index.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "liraco/index/ball_ranges.hpp"
#include "liraco/index/containment_index.hpp"
#include "liraco/occupancy/polar_point.hpp"

namespace liraco {
namespace {

// Runs are one row wide, so balls stay small (16 to 64 points within 0.5 to 2 m were all within
// 10% of each other on the ORR sample).
constexpr BallRangeLimits kBallRanges{32, 1.0};

std::vector<RowPose> checked_row_poses(const OccupancyGrid& grid, std::vector<RowPose> row_pose) {
  if (static_cast<int>(row_pose.size()) != grid.num_rows)
    throw std::invalid_argument("posed frusta: one pose per row is needed");
  return row_pose;
}

double largest_shift_m(const std::vector<RowPose>& row_pose) {
  double shift = 0.0;
  for (const RowPose& pose : row_pose) shift = std::max(shift, std::hypot(pose.tx_m, pose.ty_m));
  return shift;
}

bool better(const PosedContainment& candidate, const PosedContainment& best) {
  return candidate.value > best.value ||
         (candidate.value == best.value && candidate.value > 0.0 && candidate.row < best.row);
}

// The exact test of one cell (row, and any bin of [bin_begin, bin_end)) in the row's frame.
PosedContainment test_in_row(const OccupancyGrid& grid, bool exclusive_rows, const RowPose& pose,
                             const RowWedge& wedge, Restrainer restrainer, int row, int bin_begin, int bin_end,
                             double x, double y, double z) {
  const RowPose::Planar q = pose.into_row(x, y);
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

RTCBounds posed_bounds(const RTCBounds& local, const RowPose& pose) {
  const double pad = 1e-4 * (1.0 + std::hypot(pose.tx_m, pose.ty_m));
  double lo_x = 1e30, lo_y = 1e30, hi_x = -1e30, hi_y = -1e30;
  for (double x : {double(local.lower_x), double(local.upper_x)})
    for (double y : {double(local.lower_y), double(local.upper_y)}) {
      const double px = pose.cos_theta * x - pose.sin_theta * y + pose.tx_m;
      const double py = pose.sin_theta * x + pose.cos_theta * y + pose.ty_m;
      lo_x = std::min(lo_x, px), hi_x = std::max(hi_x, px);
      lo_y = std::min(lo_y, py), hi_y = std::max(hi_y, py);
    }
  RTCBounds bounds = local;
  bounds.lower_x = static_cast<float>(lo_x - pad);
  bounds.lower_y = static_cast<float>(lo_y - pad);
  bounds.upper_x = static_cast<float>(hi_x + pad);
  bounds.upper_y = static_cast<float>(hi_y + pad);
  return bounds;
}

std::vector<RTCBounds> posed_run_bounds(const OccupancyGrid& grid, const std::vector<FrustumRun>& runs,
                                        const std::vector<RowPose>& row_pose) {
  std::vector<RTCBounds> bounds;
  bounds.reserve(runs.size());
  for (const FrustumRun& run : runs)
    bounds.push_back(posed_bounds(frustum_run_bounds(grid, run), row_pose[run.row]));
  return bounds;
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
    wedges[row] = {std::cos(lower),       std::sin(lower),       std::cos(lower + width), std::sin(lower + width),
                   true,                  std::cos(inner_lower), std::sin(inner_lower), std::cos(inner_upper),
                   std::sin(inner_upper)};
  }
  return wedges;
}

// The batch's points in place; those of [begin, end) are the current ball's, tested by the
// callback against every primitive the ball meets.
struct PosedFrustaIndex::QueryPoints {
  const PosedFrustaIndex* self;
  Restrainer restrainer;
  const double *x, *y, *z;
  std::size_t begin = 0, end = 0;
  PosedContainment* best;  // the best containing frustum of each point so far
};

namespace {

// may_hold[k]: point k of the ball lies in the run's posed box and its row's wedge, so the exact
// test must decide. Branch-free and vectorised over the whole ball (the tests fail for most
// points, and mispredicted branches cost more than the arithmetic).
__attribute__((target_clones("avx512f", "avx2", "default"))) void mark_run_candidates(
    const double* xs, const double* ys, const double* zs, std::size_t count, const RTCBounds& box,
    const RowPose& pose, const RowWedge& wedge, std::int64_t* may_hold) {
  const double lo_x = box.lower_x, lo_y = box.lower_y, lo_z = box.lower_z;
  const double hi_x = box.upper_x, hi_y = box.upper_y, hi_z = box.upper_z;
  for (std::size_t k = 0; k < count; ++k) {
    const double x = xs[k], y = ys[k], z = zs[k];
    const bool in_box = (x >= lo_x) & (x <= hi_x) & (y >= lo_y) & (y <= hi_y) & (z >= lo_z) & (z <= hi_z);
    const RowPose::Planar q = pose.into_row(x, y);
    may_hold[k] = in_box & wedge.may_hold(q.x, q.y);
  }
}

}  // namespace

PosedFrustaIndex::PosedFrustaIndex(const OccupancyGrid& grid, std::vector<RowPose> row_pose, int max_run_bins,
                                   int max_gap_bins)
    : grid_(grid),
      row_pose_(checked_row_poses(grid, std::move(row_pose))),
      runs_(make_frustum_runs(grid, max_run_bins, max_gap_bins)),
      run_bounds_(posed_run_bounds(grid, runs_, row_pose_)),
      exclusive_rows_(polar_index_applies(grid)),
      row_wedge_(row_wedges(grid)),
      max_shift_m_(largest_shift_m(row_pose_)),
      scene_(static_cast<unsigned>(runs_.size()), this, bounds_callback, query_callback) {}

void PosedFrustaIndex::bounds_callback(const RTCBoundsFunctionArguments* args) {
  const auto* self = static_cast<const PosedFrustaIndex*>(args->geometryUserPtr);
  *args->bounds_o = self->run_bounds_[args->primID];
}

bool PosedFrustaIndex::query_callback(RTCPointQueryFunctionArguments* args) {
  auto* points = static_cast<QueryPoints*>(args->userPtr);
  const PosedFrustaIndex& self = *points->self;
  const FrustumRun& run = self.runs_[args->primID];
  const RowPose& pose = self.row_pose_[run.row];
  const std::size_t first = points->begin, count = points->end - points->begin;
  // As wide as the coordinates, so the pass vectorises.
  std::array<std::int64_t, kBallRanges.max_points> may_hold;
  mark_run_candidates(points->x + first, points->y + first, points->z + first, count,
                      self.run_bounds_[args->primID], pose, self.row_wedge_[run.row], may_hold.data());
  for (std::size_t j = 0; j < count; ++j) {
    if (!may_hold[j]) continue;
    const std::size_t k = first + j;
    const PosedContainment candidate =
        test_in_row(self.grid_, self.exclusive_rows_, pose, self.row_wedge_[run.row], points->restrainer, run.row,
                    run.bin_begin, run.bin_end, points->x[k], points->y[k], points->z[k]);
    if (better(candidate, points->best[k])) points->best[k] = candidate;
  }
  return false;
}

PosedContainment PosedFrustaIndex::locate(double x, double y, double z, Restrainer restrainer) const {
  PosedContainment out;
  locate_all(&x, &y, &z, 1, restrainer, &out);
  return out;
}

void PosedFrustaIndex::locate_all(const double* x, const double* y, const double* z, std::size_t n,
                                  Restrainer restrainer, PosedContainment* out) const {
  std::fill(out, out + n, PosedContainment{});
  EmbreeUserScene::Query query;
  QueryPoints points{this, restrainer, x, y, z, 0, 0, out};
  const auto every_point = [](std::size_t) { return true; };
  for_each_ball_range(x, y, z, n, kBallRanges, every_point, [&](const BallRange& range) {
    points.begin = range.begin, points.end = range.end;
    scene_.query_ball(query, range.centre_x, range.centre_y, range.centre_z, range.radius_m, &points);
  });
}

Containment PosedFrustaIndex::locate(double x, double y, double z, const BandSample&) const {
  const PosedContainment found = locate(x, y, z, kContainmentRestrainer);
  return {found.weight, found.row, found.bin};
}

void PosedFrustaIndex::locate_weights(const double* x, const double* y, const double* z, const std::int32_t* bin,
                                      const std::int32_t*, std::size_t n, float* weight) const {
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
