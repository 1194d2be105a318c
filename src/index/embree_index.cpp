#include "liraco/index/embree_index.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace liraco {
namespace {

struct QueryState {
  const OccupancyGrid* grid;
  const std::vector<FrustumRun>* runs;
  double x, y, z;
  const BandSample* sample;
  bool exclusive_rows;  // regular rows no wider than their spacing: one row can hold the point
  int regular_row;      // -2: not yet computed
  Containment best;
};

void report_embree_error(void*, RTCError code, const char* message) {
  // Errors are checked after each build; this keeps Embree from printing on its own.
  (void)code;
  (void)message;
}

// Runs of occupied bins along range in each row; a run may bridge up to `max_gap_bins` empty
// bins (the callback tests each bin's own weight) and is split at `max_run_bins` so its box
// stays tight.
std::vector<FrustumRun> make_runs(const OccupancyGrid& grid, int max_run_bins, int max_gap_bins) {
  std::vector<FrustumRun> runs;
  for (int row = 0; row < grid.num_rows; ++row) {
    int bin = grid.min_bin;
    while (bin <= grid.max_bin) {
      if (grid.weight_at(row, bin) == 0.0f) {
        ++bin;
        continue;
      }
      const int begin = bin;
      int end = bin + 1;  // one past the last occupied bin so far
      for (int next = end; next <= grid.max_bin && next - begin < max_run_bins && next - end <= max_gap_bins; ++next)
        if (grid.weight_at(row, next) != 0.0f) end = next + 1;
      runs.push_back({row, begin, end});
      bin = end;
    }
  }
  return runs;
}

// Exact axis-aligned bounds of an annular sector [r0, r1] x [a0, a1] with |z| <= r1 tan.
RTCBounds sector_bounds(const OccupancyGrid& grid, const FrustumRun& run) {
  const double r0 = std::max(0.0, grid.bin_lower_m(run.bin_begin));
  const double r1 = grid.bin_upper_m(run.bin_end - 1);
  const double a0 = grid.row_centre_rad[run.row] - grid.half_horizontal_rad;
  const double a1 = a0 + 2.0 * grid.half_horizontal_rad;
  double lo_x = 1e30, lo_y = 1e30, hi_x = -1e30, hi_y = -1e30;
  auto include = [&](double r, double a) {
    lo_x = std::min(lo_x, r * std::cos(a));
    hi_x = std::max(hi_x, r * std::cos(a));
    lo_y = std::min(lo_y, r * std::sin(a));
    hi_y = std::max(hi_y, r * std::sin(a));
  };
  for (double r : {r0, r1})
    for (double a : {a0, a1}) include(r, a);
  for (int k = -8; k <= 8; ++k) {  // axis directions inside the interval reach r1
    const double axis = k * 0.5 * kPi;
    if (axis > a0 && axis < a1) include(r1, axis);
  }
  const double pad = 1e-4 * (1.0 + r1);  // float rounding of the query point
  const double z = r1 * grid.tan_half_vertical + pad;
  RTCBounds bounds{};
  bounds.lower_x = static_cast<float>(lo_x - pad);
  bounds.lower_y = static_cast<float>(lo_y - pad);
  bounds.lower_z = static_cast<float>(-z);
  bounds.upper_x = static_cast<float>(hi_x + pad);
  bounds.upper_y = static_cast<float>(hi_y + pad);
  bounds.upper_z = static_cast<float>(z);
  return bounds;
}

}  // namespace

EmbreeIndex::EmbreeIndex(const OccupancyGrid& grid, int max_run_bins, int max_gap_bins)
    : grid_(grid), runs_(make_runs(grid, max_run_bins, max_gap_bins)), exclusive_rows_(polar_index_applies(grid)) {
  device_ = rtcNewDevice("threads=1");
  if (!device_) throw std::runtime_error("Embree: cannot create a device");
  rtcSetDeviceErrorFunction(device_, report_embree_error, nullptr);
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);  // built once per sweep, queried many times
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned>(runs_.size()));
  rtcSetGeometryUserData(geometry, this);
  rtcSetGeometryBoundsFunction(geometry, bounds_callback, this);
  rtcSetGeometryPointQueryFunction(geometry, query_callback);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  const RTCError error = rtcGetDeviceError(device_);
  if (error != RTC_ERROR_NONE)
    throw std::runtime_error("Embree: scene build failed with error " + std::to_string(static_cast<int>(error)));
}

EmbreeIndex::~EmbreeIndex() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

void EmbreeIndex::bounds_callback(const RTCBoundsFunctionArguments* args) {
  const auto* self = static_cast<const EmbreeIndex*>(args->geometryUserPtr);
  *args->bounds_o = sector_bounds(self->grid_, self->runs_[args->primID]);
}

bool EmbreeIndex::query_callback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<QueryState*>(args->userPtr);
  const FrustumRun& run = (*state->runs)[args->primID];
  const int bin = state->sample->bin;
  if (bin < run.bin_begin || bin >= run.bin_end) return false;
  const OccupancyGrid& grid = *state->grid;
  bool inside = false;
  if (state->exclusive_rows) {
    if (state->regular_row == -2) state->regular_row = regular_row_of(grid, state->x, state->y);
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
  QueryState state{&grid_, &runs_, x, y, z, &sample, exclusive_rows_, -2, {}};
  RTCPointQuery query{};
  query.x = static_cast<float>(x);
  query.y = static_cast<float>(y);
  query.z = static_cast<float>(z);
  query.radius = 0.0f;
  query.time = 0.0f;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(scene_, &query, &context, nullptr, &state);
  return state.best;
}

}  // namespace liraco
