#include "liraco/search/model_spread.hpp"

#include <algorithm>
#include <cmath>

namespace liraco {

ModelSpread fit_model_variants(const ModelVariants& variants, const MountRotation& mount, const Xi& xi,
                               const CalibrationOptions& calibration, int max_evaluations) {
  ModelSpread spread;
  CalibrationOptions local = calibration;
  local.max_evaluations = max_evaluations;
  local.refinement_rounds = 2;
  local.phi_stage = false;
  local.random_starts = 0;
  local.initial_step_deg = 0.25 * calibration.initial_step_deg;
  local.initial_step_m = 0.25 * calibration.initial_step_m;
  std::array<double, 6> largest{};
  for (std::size_t v = 0; v < variants.names.size(); ++v) {
    const CostFunction cost = variants.build(v);
    // The guess alone, polished as calibrate polishes a rugged objective: a bare climb stops on
    // the first bump of coverage's ridges, short of the variant's own optimum.
    const CalibrationResult refined = calibrate(cost, mount, xi, local);
    spread.fits.push_back({variants.names[v], refined.xi, refined.objective, refined.evaluations});
    spread.evaluations += refined.evaluations;
    for (int k = 0; k < 6; ++k) largest[k] = std::max(largest[k], std::abs(refined.xi[k] - xi[k]));
  }
  for (int k = 0; k < 6; ++k) spread.sigma[k] = calibration.locked[k] ? 0.0 : largest[k];
  return spread;
}

}  // namespace liraco
