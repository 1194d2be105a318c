#include "liraco/index/embree_index.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>

#include "liraco/index/ball_groups.hpp"

namespace liraco {
namespace {

// The points of one ball query, tested exactly by the callback against each primitive it meets.
struct GroupState {
  GroupState(const OccupancyGrid& grid_in, const std::vector<FrustumRun>& runs_in, bool exclusive_rows_in)
      : grid(&grid_in), runs(&runs_in), exclusive_rows(exclusive_rows_in) {}
  const OccupancyGrid* grid;
  const std::vector<FrustumRun>* runs;
  bool exclusive_rows;  // regular rows no wider than their spacing: one row can hold a point
  int count = 0;
  std::array<double, kMaxBallGroupPoints> x{}, y{};
  std::array<std::int32_t, kMaxBallGroupPoints> bin{};  // the point's range bin (its band sample's)
  std::array<std::int32_t, kMaxBallGroupPoints> row{};  // its regular row (exclusive rows only)
  std::array<Containment, kMaxBallGroupPoints>
      best{};  // frusta that are not exclusive: the heaviest holding each point
  std::uint32_t in_some_run =
      0;  // exclusive rows: bit k, point k's cell lies in a run (read after the query)
};

// After the query. Reading exclusive rows' weights here, one independent load per point, keeps
// the callback free of cache misses that would stall the BVH traversal one at a time.
void finish_group(GroupState& group) {
  if (!group.exclusive_rows) return;
  for (std::uint32_t found = group.in_some_run; found != 0; found &= found - 1) {
    const int k = std::countr_zero(found);
    const float weight = group.grid->weight_at(group.row[k], group.bin[k]);  // 0 inside a bridged gap
    group.best[k] = weight > 0.0f ? Containment{weight, group.row[k], group.bin[k]} : Containment{};
  }
  group.in_some_run = 0;
}

}  // namespace

EmbreeIndex::EmbreeIndex(const OccupancyGrid& grid, int max_run_bins, int max_gap_bins)
    : grid_(grid),
      runs_(make_frustum_runs(grid, max_run_bins, max_gap_bins)),
      exclusive_rows_(polar_index_applies(grid)),
      scene_(static_cast<unsigned>(runs_.size()), this, bounds_callback, query_callback) {}

void EmbreeIndex::bounds_callback(const RTCBoundsFunctionArguments* args) {
  const auto* self = static_cast<const EmbreeIndex*>(args->geometryUserPtr);
  *args->bounds_o = frustum_run_bounds(self->grid_, self->runs_[args->primID]);
}

bool EmbreeIndex::query_callback(RTCPointQueryFunctionArguments* args) {
  auto* group = static_cast<GroupState*>(args->userPtr);
  const FrustumRun& run = (*group->runs)[args->primID];
  std::uint32_t in_run = 0;  // bit k: point k's bin lies in the run (and, for exclusive rows, its row is the run's)
  for (int k = 0; k < group->count; ++k) {
    const bool candidate = group->bin[k] >= run.bin_begin && group->bin[k] < run.bin_end &&
                           (!group->exclusive_rows || group->row[k] == run.row);
    in_run |= static_cast<std::uint32_t>(candidate) << k;
  }
  if (group->exclusive_rows) {
    group->in_some_run |= in_run;  // the cell is (row[k], bin[k]): its weight is read once the query is done
    return false;
  }
  const OccupancyGrid& grid = *group->grid;
  for (; in_run != 0; in_run &= in_run - 1) {
    const int k = std::countr_zero(in_run);
    if (!azimuth_inside_row(grid, run.row, group->x[k], group->y[k])) continue;
    const float weight = grid.weight_at(run.row, group->bin[k]);  // 0 inside a bridged gap
    if (weight > group->best[k].weight) group->best[k] = {weight, run.row, group->bin[k]};
  }
  return false;
}

Containment EmbreeIndex::locate(double x, double y, double z, const BandSample& sample) const {
  GroupState group(grid_, runs_, exclusive_rows_);
  group.count = 1;
  group.x[0] = x, group.y[0] = y, group.bin[0] = sample.bin;
  group.row[0] = exclusive_rows_ && sample.regular_row == BandSample::kRowUnknown ? regular_row_of(grid_, x, y)
                                                                                    : sample.regular_row;
  EmbreeUserScene::Query query;
  scene_.query(query, x, y, z, &group);
  finish_group(group);
  return group.best[0];
}

void EmbreeIndex::locate_weights(const double* x, const double* y, const double* z, const std::int32_t* bin,
                                 const std::int32_t* regular_row, std::size_t n, float* weight) const {
  std::fill(weight, weight + n, 0.0f);
  EmbreeUserScene::Query query;
  GroupState state(grid_, runs_, exclusive_rows_);
  const auto in_band = [&](std::size_t k) { return bin[k] >= 0; };
  for_each_ball_group(x, y, z, n, in_band, [&](const BallGroup& group) {
    state.count = group.count;
    for (int j = 0; j < group.count; ++j) {
      const std::size_t k = group.member[static_cast<std::size_t>(j)];
      state.x[j] = x[k], state.y[j] = y[k], state.bin[j] = bin[k];
      state.row[j] = exclusive_rows_ && regular_row[k] == BandSample::kRowUnknown ? regular_row_of(grid_, x[k], y[k])
                                                                                   : regular_row[k];
      state.best[j] = {};
    }
    scene_.query_ball(query, group.centre_x, group.centre_y, group.centre_z, group.radius_m, &state);
    finish_group(state);
    for (int j = 0; j < group.count; ++j) weight[group.member[static_cast<std::size_t>(j)]] = state.best[j].weight;
  });
}

}  // namespace liraco
