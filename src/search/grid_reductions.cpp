#include "liraco/search/grid_reductions.hpp"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace liraco {
namespace {

std::vector<std::size_t> strides_of(const std::vector<std::size_t>& shape) {
  std::vector<std::size_t> strides(shape.size(), 1);
  for (std::size_t a = shape.size(); a-- > 1;) strides[a - 1] = strides[a] * shape[a];
  return strides;
}

std::vector<PairProjection> project_pairs(const std::vector<std::size_t>& shape, const std::vector<std::size_t>& strides,
                                          const std::vector<double>& values) {
  std::vector<PairProjection> projections;
  for (std::size_t a = 0; a < shape.size(); ++a)
    for (std::size_t b = a + 1; b < shape.size(); ++b) {
      PairProjection p{a, b, std::vector<double>(shape[a] * shape[b], -std::numeric_limits<double>::infinity()),
                       std::vector<std::int64_t>(shape[a] * shape[b], -1)};
      for (std::size_t flat = 0; flat < values.size(); ++flat) {
        const std::size_t cell = (flat / strides[a] % shape[a]) * shape[b] + flat / strides[b] % shape[b];
        if (values[flat] > p.max_value[cell]) {  // the first (lowest flat index) of equal maxima
          p.max_value[cell] = values[flat];
          p.argmax[cell] = static_cast<std::int64_t>(flat);
        }
      }
      projections.push_back(std::move(p));
    }
  return projections;
}

// Where steepest ascent goes from `flat`: itself when it is a local maximum.
std::size_t ascent_step(std::size_t flat, const std::vector<std::size_t>& shape, const std::vector<std::size_t>& strides,
                        const std::vector<double>& values) {
  std::size_t best = flat;
  const auto better = [&](std::size_t n) {
    return values[n] > values[best] || (values[n] == values[best] && n < best);
  };
  for (std::size_t a = 0; a < shape.size(); ++a) {
    const std::size_t k = flat / strides[a] % shape[a];
    if (k > 0 && better(flat - strides[a])) best = flat - strides[a];
    if (k + 1 < shape[a] && better(flat + strides[a])) best = flat + strides[a];
  }
  return best;
}

// Every sample's steepest-ascent root, as `Index` (32 bits when the grid allows: 4 bytes a sample).
template <typename Index>
void find_maxima_with(const std::vector<std::size_t>& shape, const std::vector<std::size_t>& strides,
                      const std::vector<double>& values, std::size_t top_k, GridReductions& out) {
  std::vector<Index> root(values.size());
  for (std::size_t flat = 0; flat < values.size(); ++flat) root[flat] = static_cast<Index>(ascent_step(flat, shape, strides, values));
  // Every step goes up in (value, -flat), so the chains end; halving them keeps this linear.
  for (std::size_t flat = 0; flat < values.size(); ++flat) {
    Index r = static_cast<Index>(flat);
    while (root[r] != r) {
      root[r] = root[root[r]];
      r = root[r];
    }
    root[flat] = r;
  }
  std::unordered_map<Index, std::int64_t> basin;
  for (std::size_t flat = 0; flat < values.size(); ++flat) ++basin[root[flat]];
  std::vector<GridMaximum> maxima;
  for (std::size_t flat = 0; flat < values.size(); ++flat)
    if (root[flat] == flat) maxima.push_back({static_cast<std::int64_t>(flat), values[flat], basin[static_cast<Index>(flat)]});
  out.local_maxima = maxima.size();
  std::sort(maxima.begin(), maxima.end(), [](const GridMaximum& x, const GridMaximum& y) {
    return x.value != y.value ? x.value > y.value : x.flat < y.flat;
  });
  if (maxima.size() > top_k) maxima.resize(top_k);
  out.maxima = std::move(maxima);
}

void find_maxima(const std::vector<std::size_t>& shape, const std::vector<std::size_t>& strides,
                 const std::vector<double>& values, std::size_t top_k, GridReductions& out) {
  if (values.size() <= std::numeric_limits<std::uint32_t>::max())
    find_maxima_with<std::uint32_t>(shape, strides, values, top_k, out);
  else
    find_maxima_with<std::size_t>(shape, strides, values, top_k, out);
}

void histogram(const std::vector<double>& values, std::size_t bins, GridReductions& out) {
  const auto [low_it, high_it] = std::minmax_element(values.begin(), values.end());
  const double low = *low_it, high = *high_it > *low_it ? *high_it : *low_it + 1.0;
  out.histogram_edges.resize(bins + 1);
  for (std::size_t k = 0; k <= bins; ++k) out.histogram_edges[k] = low + (high - low) * static_cast<double>(k) / static_cast<double>(bins);
  out.histogram_counts.assign(bins, 0);
  for (double v : values) {
    const auto k = static_cast<std::size_t>((v - low) / (high - low) * static_cast<double>(bins));
    ++out.histogram_counts[std::min(k, bins - 1)];
  }
}

}  // namespace

GridReductions reduce_grid(const std::vector<std::size_t>& shape, const std::vector<double>& values, std::size_t top_k,
                           std::size_t bins) {
  std::size_t samples = shape.empty() ? 0 : 1;
  for (std::size_t n : shape) samples *= n;
  if (samples == 0 || samples != values.size()) throw std::invalid_argument("reduce_grid: the values do not fill the shape");
  if (bins == 0) throw std::invalid_argument("reduce_grid: a histogram needs a bin");
  for (double v : values)
    if (!std::isfinite(v)) throw std::invalid_argument("reduce_grid: a value is not finite");
  const std::vector<std::size_t> strides = strides_of(shape);
  GridReductions out;
  out.projections = project_pairs(shape, strides, values);
  find_maxima(shape, strides, values, top_k, out);
  histogram(values, bins, out);
  return out;
}

}  // namespace liraco
