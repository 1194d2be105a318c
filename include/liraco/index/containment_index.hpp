#pragma once
// Which occupied frustum holds a radar-frame point. Implementations are exact and agree.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "liraco/occupancy/occupancy_grid.hpp"
#include "liraco/occupancy/polar_point.hpp"

namespace liraco {

struct Containment {
  float weight = 0.0f;  // intensity factor I of the containing frustum, 0 when none
  int row = -1;
  int bin = -1;
};

class ContainmentIndex {
 public:
  virtual ~ContainmentIndex() = default;
  // `sample` is band_sample(grid, x, y, z) and must be in band.
  virtual Containment locate(double x, double y, double z, const BandSample& sample) const = 0;
  // The cost kernel's batch: weight[k] = locate(x[k], y[k], z[k], its sample).weight for the
  // points with bin[k] >= 0 (their band sample's bin), 0 for the others. regular_row[k] is as
  // BandSample::regular_row and read only on regular sweeps.
  virtual void locate_weights(const double* x, const double* y, const double* z, const std::int32_t* bin,
                              const std::int32_t* regular_row, std::size_t n, float* weight) const = 0;
  virtual const char* name() const = 0;
  // True when locate_weights is the grid's own regular-row lookup, which a caller may inline.
  virtual bool reads_grid_directly() const { return false; }
};

enum class IndexKind { kAuto, kPolar, kEmbree };
IndexKind index_kind_from_name(const std::string& name);  // throws std::invalid_argument
const char* index_kind_name(IndexKind kind);
// The polar lookup needs a regular sweep with frusta no wider than the row spacing.
bool polar_index_applies(const OccupancyGrid& grid);
// kAuto picks the polar lookup where it applies (it is the faster; docs/performance.md).
std::unique_ptr<ContainmentIndex> make_containment_index(const OccupancyGrid& grid, IndexKind kind);

}  // namespace liraco
