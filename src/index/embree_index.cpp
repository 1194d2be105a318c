#include "liraco/index/embree_index.hpp"

#include <algorithm>
#include <cmath>

namespace liraco {
namespace {

struct QueryState {
  const OccupancyGrid* grid;
  const std::vector<FrustumRun>* runs;
  double x, y, z;
  int bin;              // the point's range bin (its band sample's)
  bool exclusive_rows;  // regular rows no wider than their spacing: one row can hold the point
  int regular_row;      // BandSample::kRowUnknown: not yet computed
  Containment best;
};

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
  auto* state = static_cast<QueryState*>(args->userPtr);
  const FrustumRun& run = (*state->runs)[args->primID];
  const int bin = state->bin;
  if (bin < run.bin_begin || bin >= run.bin_end) return false;
  const OccupancyGrid& grid = *state->grid;
  bool inside = false;
  if (state->exclusive_rows) {
    if (state->regular_row == BandSample::kRowUnknown) state->regular_row = regular_row_of(grid, state->x, state->y);
    inside = state->regular_row == run.row;
  } else {
    inside = azimuth_inside_row(grid, run.row, state->x, state->y);
  }
  if (!inside) return false;
  const float weight = grid.weight_at(run.row, bin);  // 0 inside a bridged gap
  if (weight > state->best.weight) state->best = {weight, run.row, bin};
  return false;
}

Containment EmbreeIndex::locate(double x, double y, double z, const BandSample& sample) const {
  QueryState state{&grid_, &runs_, x, y, z, sample.bin, exclusive_rows_, sample.regular_row, {}};
  EmbreeUserScene::Query query;
  scene_.query(query, x, y, z, &state);
  return state.best;
}

void EmbreeIndex::locate_weights(const double* x, const double* y, const double* z, const std::int32_t* bin,
                                 const std::int32_t* regular_row, std::size_t n, float* weight) const {
  EmbreeUserScene::Query query;
  for (std::size_t k = 0; k < n; ++k) {
    weight[k] = 0.0f;
    if (bin[k] < 0) continue;
    QueryState state{&grid_, &runs_, x[k], y[k], z[k], bin[k], exclusive_rows_, regular_row[k], {}};
    scene_.query(query, x[k], y[k], z[k], &state);
    weight[k] = state.best.weight;
  }
}

}  // namespace liraco
