#pragma once
// Tiles of occupied frusta, the primitives of the Embree index: a few neighbouring rows by a
// range interval of bins, about as wide as long, so that each box stays tight and a ring of
// LiDAR points crossing many rows meets few primitives.
#include <embree3/rtcore.h>

#include <vector>

#include "liraco/occupancy/occupancy_grid.hpp"

namespace liraco {

struct FrustumTile {
  int row_begin = 0, row_end = 0;  // rows [row_begin, row_end)
  int bin_begin = 0, bin_end = 0;  // bins [bin_begin, bin_end)
};

// Every occupied cell lies in exactly one tile; tiles are shrunk to their occupied cells' rows
// and bins (cells inside a tile may be empty: the query tests each cell's own weight). The range
// is cut into intervals of about `side_m`, each interval's rows into tiles of about `side_m`
// across at its mid range (1 to `max_rows` rows).
std::vector<FrustumTile> make_frustum_tiles(const OccupancyGrid& grid, double side_m = 5.0,
                                            int max_rows = 32);

// Axis-aligned bounds holding every frustum of the tile (the union of its rows' annular
// sectors, |z| <= r_max tan(dB_V/2)), padded for the float rounding of query points.
RTCBounds frustum_tile_bounds(const OccupancyGrid& grid, const FrustumTile& tile);

}  // namespace liraco
