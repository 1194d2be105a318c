// An N-D grid's reductions against brute force: the max-projections of every pair, the local
// maxima and their basins (on random grids full of ties, and on two analytic peaks), the histogram.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "liraco/search/grid_reductions.hpp"
#include "liraco/util/seeded_random.hpp"

using namespace liraco;

namespace {

std::vector<std::size_t> unflatten(std::size_t flat, const std::vector<std::size_t>& shape) {
  std::vector<std::size_t> index(shape.size());
  for (std::size_t a = shape.size(); a-- > 0;) {
    index[a] = flat % shape[a];
    flat /= shape[a];
  }
  return index;
}

std::size_t flatten(const std::vector<std::size_t>& index, const std::vector<std::size_t>& shape) {
  std::size_t flat = 0;
  for (std::size_t a = 0; a < shape.size(); ++a) flat = flat * shape[a] + index[a];
  return flat;
}

bool has_higher_neighbour(std::size_t flat, const std::vector<std::size_t>& shape, const std::vector<double>& values) {
  const std::vector<std::size_t> index = unflatten(flat, shape);
  for (std::size_t a = 0; a < shape.size(); ++a)
    for (int step : {-1, 1}) {
      std::vector<std::size_t> n = index;
      if ((step < 0 && n[a] == 0) || (step > 0 && n[a] + 1 == shape[a])) continue;
      n[a] = step < 0 ? n[a] - 1 : n[a] + 1;
      if (values[flatten(n, shape)] > values[flat]) return true;
    }
  return false;
}

}  // namespace

TEST(GridReductions, ProjectionsMaximaAndHistogramMatchABruteForceOnRandomGridsWithTies) {
  SeededRandom random(7);
  for (const std::vector<std::size_t>& shape : {std::vector<std::size_t>{5, 4, 6}, std::vector<std::size_t>{3, 4, 3, 5}}) {
    const std::size_t n = std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
    std::vector<double> values(n);
    for (double& v : values) v = static_cast<double>(random.below(4));  // plateaus everywhere
    const GridReductions r = reduce_grid(shape, values, n, 8);
    ASSERT_EQ(r.projections.size(), shape.size() * (shape.size() - 1) / 2);
    for (const PairProjection& p : r.projections)
      for (std::size_t i = 0; i < shape[p.axis_a]; ++i)
        for (std::size_t j = 0; j < shape[p.axis_b]; ++j) {
          double best = -1.0;
          for (std::size_t flat = 0; flat < n; ++flat) {
            const auto index = unflatten(flat, shape);
            if (index[p.axis_a] == i && index[p.axis_b] == j) best = std::max(best, values[flat]);
          }
          const std::size_t cell = i * shape[p.axis_b] + j;
          EXPECT_EQ(p.max_value[cell], best);
          EXPECT_EQ(values[static_cast<std::size_t>(p.argmax[cell])], best);
        }
    ASSERT_EQ(r.maxima.size(), r.local_maxima);
    std::int64_t basins = 0;
    for (const GridMaximum& m : r.maxima) {
      EXPECT_FALSE(has_higher_neighbour(static_cast<std::size_t>(m.flat), shape, values));
      EXPECT_EQ(m.value, values[static_cast<std::size_t>(m.flat)]);
      EXPECT_GE(m.basin_samples, 1);
      basins += m.basin_samples;
    }
    EXPECT_EQ(basins, static_cast<std::int64_t>(n));
    EXPECT_EQ(r.maxima.front().value, *std::max_element(values.begin(), values.end()));
    EXPECT_EQ(std::accumulate(r.histogram_counts.begin(), r.histogram_counts.end(), std::int64_t{0}),
              static_cast<std::int64_t>(n));
  }
}

TEST(GridReductions, TwoPeaksAreTwoMaximaWhoseBasinsSplitTheGrid) {
  const std::vector<std::size_t> shape{9, 9, 9};
  std::vector<double> values(729);
  for (std::size_t flat = 0; flat < values.size(); ++flat) {
    const auto index = unflatten(flat, shape);
    const double x = static_cast<double>(index[0]), y = static_cast<double>(index[1]), z = static_cast<double>(index[2]);
    const auto bump = [&](double a, double b, double c) {
      return std::exp(-((x - a) * (x - a) + (y - b) * (y - b) + (z - c) * (z - c)) / 4.0);
    };
    values[flat] = std::max(bump(2, 2, 2), 0.8 * bump(6, 7, 6));
  }
  const GridReductions r = reduce_grid(shape, values, 5);
  ASSERT_EQ(r.local_maxima, 2u);
  EXPECT_EQ(r.maxima[0].flat, static_cast<std::int64_t>(flatten({2, 2, 2}, shape)));
  EXPECT_EQ(r.maxima[1].flat, static_cast<std::int64_t>(flatten({6, 7, 6}, shape)));
  EXPECT_EQ(r.maxima[0].basin_samples + r.maxima[1].basin_samples, 729);
  EXPECT_GT(r.maxima[1].basin_samples, 100);
  // The (axis 0, axis 1) projection peaks at both peaks' cells.
  const PairProjection& p = r.projections.front();
  EXPECT_DOUBLE_EQ(p.max_value[2 * 9 + 2], 1.0);
  EXPECT_DOUBLE_EQ(p.max_value[6 * 9 + 7], 0.8);
}

TEST(GridReductions, RefusesValuesThatDoNotFillTheShape) {
  EXPECT_THROW(reduce_grid({3, 3}, std::vector<double>(8, 0.0)), std::invalid_argument);
  EXPECT_THROW(reduce_grid({2, 2}, {0.0, 1.0, NAN, 2.0}), std::invalid_argument);
}
