#include "coverage_sink.hpp"

#include "accumulate.hpp"

namespace liraco::kernel {

CostValue accumulate_coverage(const PreparedFrame& frame, const DirectionGroups& groups,
                              const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const CostOptions& options,
                              CellCoverage& coverage) {
  CoverageSink cells(frame, coverage);
  CostValue sum = frame.posed
                      ? accumulate_posed(frame, groups, 0, frame.size(), R, t, options.restrainer, cells)
                      : accumulate(frame, groups, 0, frame.size(), R, t, options.restrainer, cells);
  sum.coverage_sums = cells.take(options.coverage.saturation_weight);
  return sum;
}

}  // namespace liraco::kernel
