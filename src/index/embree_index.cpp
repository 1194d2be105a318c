#include "liraco/index/embree_index.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "liraco/index/ball_ranges.hpp"

namespace liraco {
namespace {

// locate_weights answers its points in chunks of this many (the kernel's batches are no larger).
constexpr std::size_t kChunkPoints = 1024;
// With tiles ~5 m across, a ball of this reach meets few primitives beyond its points' own.
constexpr BallRangeLimits kBallRanges{64, 2.5};

// What the query callback sees: the chunk's points in place; those of [begin, end) are the ball's.
struct QueryPoints {
  const OccupancyGrid* grid = nullptr;
  const std::vector<FrustumTile>* tiles = nullptr;
  bool exclusive_rows = false;  // regular rows no wider than their spacing: one frustum at most holds a point
  const double *x = nullptr, *y = nullptr;
  const std::int32_t* bin = nullptr;  // the point's range bin (its band sample's), -1 when not queried
  const std::int32_t* row = nullptr;  // exclusive rows: its regular row, -1 between rows
  std::size_t begin = 0, end = 0;
  std::uint8_t* in_tile = nullptr;  // exclusive rows: 1 once a tile holds the point's cell
  Containment* best = nullptr;      // otherwise: the heaviest frustum holding the point so far
};

// Exclusive rows: the tiles partition the occupied cells, so the cell (row, bin) is the only
// candidate; its weight (0 for an empty cell inside the tile) is read after the query, one
// independent load per point, which keeps cache misses out of the BVH traversal.
void mark_cells_in_tile(QueryPoints& points, const FrustumTile& tile) {
  // Locals, so the byte stores cannot alias the loop's bounds and the loop vectorises.
  const std::int32_t* bin = points.bin;
  const std::int32_t* row = points.row;
  std::uint8_t* in_tile = points.in_tile;
  const std::size_t begin = points.begin, end = points.end;
  const std::int32_t bin_begin = tile.bin_begin, bin_end = tile.bin_end;
  const std::int32_t row_begin = tile.row_begin, row_end = tile.row_end;
  for (std::size_t k = begin; k < end; ++k)
    in_tile[k] |= static_cast<std::uint8_t>((bin[k] >= bin_begin) & (bin[k] < bin_end) &
                                            (row[k] >= row_begin) & (row[k] < row_end));
}

// Frusta that may overlap: every frustum of the tile at the point's bin, by its exact azimuth test.
void keep_heaviest_in_tile(QueryPoints& points, const FrustumTile& tile) {
  const OccupancyGrid& grid = *points.grid;
  for (std::size_t k = points.begin; k < points.end; ++k) {
    const int bin = points.bin[k];
    if (bin < tile.bin_begin || bin >= tile.bin_end) continue;
    for (int row = tile.row_begin; row < tile.row_end; ++row) {
      const float weight = grid.weight_at(row, bin);
      if (weight > points.best[k].weight && azimuth_inside_row(grid, row, points.x[k], points.y[k]))
        points.best[k] = {weight, row, bin};
    }
  }
}

// One ball query per range of the chunk's queried points (bin >= 0).
void query_balls(const EmbreeUserScene& scene, QueryPoints& points, const double* z, std::size_t n) {
  EmbreeUserScene::Query query;
  const std::int32_t* bin = points.bin;
  const auto queried = [bin](std::size_t k) { return bin[k] >= 0; };
  for_each_ball_range(points.x, points.y, z, n, kBallRanges, queried, [&](const BallRange& range) {
    points.begin = range.begin, points.end = range.end;
    scene.query_ball(query, range.centre_x, range.centre_y, range.centre_z, range.radius_m, &points);
  });
}

}  // namespace

EmbreeIndex::EmbreeIndex(const OccupancyGrid& grid)
    : grid_(grid),
      tiles_(make_frustum_tiles(grid)),
      exclusive_rows_(polar_index_applies(grid)),
      scene_(static_cast<unsigned>(tiles_.size()), this, bounds_callback, query_callback) {}

void EmbreeIndex::bounds_callback(const RTCBoundsFunctionArguments* args) {
  const auto* self = static_cast<const EmbreeIndex*>(args->geometryUserPtr);
  *args->bounds_o = frustum_tile_bounds(self->grid_, self->tiles_[args->primID]);
}

bool EmbreeIndex::query_callback(RTCPointQueryFunctionArguments* args) {
  auto& points = *static_cast<QueryPoints*>(args->userPtr);
  const FrustumTile& tile = (*points.tiles)[args->primID];
  if (points.exclusive_rows)
    mark_cells_in_tile(points, tile);
  else
    keep_heaviest_in_tile(points, tile);
  return false;
}

Containment EmbreeIndex::locate(double x, double y, double z, const BandSample& sample) const {
  const std::int32_t bin = sample.bin;
  const std::int32_t row = !exclusive_rows_                                ? -1
                           : sample.regular_row == BandSample::kRowUnknown ? regular_row_of(grid_, x, y)
                                                                           : sample.regular_row;
  std::uint8_t in_tile = 0;
  Containment best;
  QueryPoints points{&grid_, &tiles_, exclusive_rows_, &x, &y, &bin, &row, 0, 1, &in_tile, &best};
  EmbreeUserScene::Query query;
  scene_.query(query, x, y, z, &points);
  if (!exclusive_rows_) return best;
  const float weight = in_tile ? grid_.weight_at(row, bin) : 0.0f;
  return weight > 0.0f ? Containment{weight, row, bin} : Containment{};
}

void EmbreeIndex::locate_weights(const double* x, const double* y, const double* z, const std::int32_t* bin,
                                 const std::int32_t* regular_row, std::size_t n, float* weight) const {
  for (std::size_t first = 0; first < n; first += kChunkPoints) {
    const std::size_t m = std::min(kChunkPoints, n - first);
    if (exclusive_rows_)
      weigh_chunk_in_rows(x + first, y + first, z + first, bin + first, regular_row + first, m,
                          weight + first);
    else
      weigh_chunk_overlapping(x + first, y + first, z + first, bin + first, m, weight + first);
  }
}

void EmbreeIndex::weigh_chunk_in_rows(const double* x, const double* y, const double* z,
                                      const std::int32_t* bin, const std::int32_t* regular_row, std::size_t n,
                                      float* weight) const {
  std::int32_t row[kChunkPoints];
  std::memcpy(row, regular_row, n * sizeof(std::int32_t));
  for (std::size_t k = 0; k < n; ++k)
    if (row[k] == BandSample::kRowUnknown && bin[k] >= 0) row[k] = regular_row_of(grid_, x[k], y[k]);
  std::uint8_t in_tile[kChunkPoints];
  std::memset(in_tile, 0, n);
  QueryPoints points{&grid_, &tiles_, true, x, y, bin, row, 0, 0, in_tile, nullptr};
  query_balls(scene_, points, z, n);
  // Branch-free: the cell of a point no tile holds is read at 0 and its weight discarded.
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t cell = in_tile[k] ? grid_.cell_of(row[k], bin[k]) : 0;
    const float found = grid_.weight_of_cell(cell);
    weight[k] = in_tile[k] ? found : 0.0f;
  }
}

void EmbreeIndex::weigh_chunk_overlapping(const double* x, const double* y, const double* z,
                                          const std::int32_t* bin, std::size_t n, float* weight) const {
  Containment best[kChunkPoints];
  QueryPoints points{&grid_, &tiles_, false, x, y, bin, nullptr, 0, 0, nullptr, best};
  query_balls(scene_, points, z, n);
  for (std::size_t k = 0; k < n; ++k) weight[k] = best[k].weight;
}

}  // namespace liraco
