#include "liraco/occupancy/occupancy_options.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace liraco {

void OccupancyOptions::validate() const {
  if (!(v_threshold >= 0.0 && v_threshold <= 255.0) || !(w_threshold >= 0.0 && w_threshold <= 255.0))
    throw std::invalid_argument("thresholds must lie in 0..255");
  if (v_threshold > w_threshold)
    throw std::invalid_argument("V_th (" + std::to_string(v_threshold) + ") must not exceed W_th (" +
                                std::to_string(w_threshold) + ")");
  if (!(weak_weight > 0.0 && std::isfinite(weak_weight)) || !(strong_weight > 0.0 && std::isfinite(strong_weight)))
    throw std::invalid_argument("intensity weights must be positive");
  if (!(vertical_beamwidth_deg > 0.0 && vertical_beamwidth_deg < 90.0) ||
      !(horizontal_beamwidth_deg > 0.0 && horizontal_beamwidth_deg < 90.0))
    throw std::invalid_argument("beamwidths must lie in (0, 90) deg");
  if (!(max_range_m > 0.0 && std::isfinite(max_range_m))) throw std::invalid_argument("maximum range must be positive and finite");
  if (min_range_m && !(*min_range_m >= 0.0 && *min_range_m < max_range_m))
    throw std::invalid_argument("minimum range must lie in [0, maximum range)");
}

}  // namespace liraco
