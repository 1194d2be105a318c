#pragma once
// Parameters of the data rather than of the extrinsic -- the LiDAR time offset and the radar's
// range offset -- estimated by an outer grid search: at each value the extrinsic is refined
// locally from the incumbent, the best value wins, and a parabola through it and its two
// neighbours places the estimate between grid values. The range offset changes the frusta (the
// frames are prepared again per value), so it cannot be one more NLopt dimension cheaply; the
// time offset could, but one outer loop for both keeps the two alike and maps each as a curve.
#include <functional>
#include <string>
#include <vector>

#include "liraco/search/calibration.hpp"

namespace liraco {

struct SecondaryCurve {
  std::string name;  // e.g. "time_offset_ms"
  std::vector<double> values;
  std::vector<double> objectives;  // after refining the extrinsic at each value
  std::vector<Xi> xis;
  double estimate = 0.0;
  Xi xi{};  // the refined extrinsic at the best grid value
};

// "40:5" -> centre-40, centre-35, ..., centre+40. Throws std::invalid_argument.
std::vector<double> secondary_grid(const std::string& range_and_step, double centre);

// `cost_at(value)` returns the cost for that value (kept alive by the caller until the next call).
SecondaryCurve search_secondary(const std::string& name, const std::vector<double>& values,
                                const std::function<const ExtrinsicObjective&(double)>& cost_at,
                                const MountRotation& mount, const Xi& start,
                                const CalibrationOptions& options);

}  // namespace liraco
