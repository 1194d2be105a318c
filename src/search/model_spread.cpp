#include "liraco/search/model_spread.hpp"

#include <algorithm>
#include <cmath>

namespace liraco {

double scoring_range_m(const CostFunction& cost, const Eigen::Isometry3d& T_radar_lidar) {
  double weighted_range = 0.0, weight = 0.0;
  for (const PreparedFrame& frame : cost.frames()) {
    const std::vector<Containment> found = locate_points(frame, T_radar_lidar);
    for (std::size_t i = 0; i < found.size(); ++i) {
      if (!(found[i].weight > 0.0f)) continue;
      const Eigen::Vector3d p = frame.radar_point(i, T_radar_lidar);
      weighted_range += found[i].weight * std::hypot(p.x(), p.y());
      weight += found[i].weight;
    }
  }
  return weight > 0.0 ? weighted_range / weight : 0.0;
}

ModelSpread fit_model_variants(const CostFunction& cost, const ModelVariants& variants, const MountRotation& mount,
                               const Xi& xi, const CalibrationOptions& calibration, double tilt_sigma_deg,
                               int max_evaluations) {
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
    const CostFunction variant_cost = variants.build(v);
    // The guess alone, polished as calibrate polishes a rugged objective: a bare climb stops on
    // the first bump of coverage's ridges, short of the variant's own optimum.
    const CalibrationResult refined = calibrate(variant_cost, mount, xi, local);
    spread.fits.push_back({variants.names[v], refined.xi, refined.objective, refined.evaluations});
    spread.evaluations += refined.evaluations;
    for (int k = 0; k < 6; ++k) largest[k] = std::max(largest[k], std::abs(refined.xi[k] - xi[k]));
  }
  for (int k = 0; k < 6; ++k) spread.sigma[k] = calibration.locked[k] ? 0.0 : largest[k];
  spread.scoring_range_m = scoring_range_m(cost, T_from_xi(xi, mount));
  spread.tilt_tz_sigma = spread.scoring_range_m * std::tan(tilt_sigma_deg * 3.14159265358979323846 / 180.0);
  if (!calibration.locked[5]) spread.sigma[5] = std::hypot(spread.sigma[5], spread.tilt_tz_sigma);
  return spread;
}

}  // namespace liraco
