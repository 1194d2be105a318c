#pragma once
// What a study reads off an N-D grid of the objective without plotting N dimensions: for every
// pair of axes the 2-D max-projection (the best value over all other axes) and where it is, the
// grid's local maxima with their basins (the samples whose steepest ascent ends there), and a
// histogram of the values.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace liraco {

struct PairProjection {
  std::size_t axis_a = 0, axis_b = 0;  // a < b
  std::vector<double> max_value;       // n_a x n_b, row-major
  std::vector<std::int64_t> argmax;    // the grid's flat (row-major) index of each maximum
};

struct GridMaximum {
  std::int64_t flat = 0;
  double value = 0.0;
  std::int64_t basin_samples = 0;
};

struct GridReductions {
  std::vector<PairProjection> projections;  // every pair, (0,1), (0,2), ..., (N-2,N-1)
  std::vector<GridMaximum> maxima;          // the best `top_k` local maxima, best first
  std::size_t local_maxima = 0;             // how many there are in all
  std::vector<double> histogram_edges;      // bins + 1, from the least to the largest value
  std::vector<std::int64_t> histogram_counts;
};

// `values` row-major over `shape` (the last axis fastest). Steepest ascent moves to the highest
// neighbour along one axis (+-1 step) that is higher, or equal with a lower flat index (so that
// a plateau drains to one sample); a sample with no such neighbour is a local maximum.
GridReductions reduce_grid(const std::vector<std::size_t>& shape, const std::vector<double>& values,
                           std::size_t top_k = 20, std::size_t bins = 64);

}  // namespace liraco
