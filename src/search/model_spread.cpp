#include "liraco/search/model_spread.hpp"

#include "liraco/geometry/rotation.hpp"
#include "liraco/search/ring_spacing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace liraco {

void check_antenna_tilt_sigma(double sigma_deg) {
  if (!(sigma_deg >= 0.0 && sigma_deg <= 5.0)) throw std::invalid_argument("--antenna-tilt-sigma must be 0 to 5 deg");
}

double scoring_range_m(const CostFunction& cost, const Eigen::Isometry3d& T_radar_lidar) {
  return scoring_points(cost, T_radar_lidar).mean_range_m();
}

ModelSpread fit_model_variants(const CostFunction& cost, const ModelVariants& variants, const MountRotation& mount,
                               const Xi& xi, const CalibrationOptions& calibration, double tilt_sigma_deg,
                               int max_evaluations, const TaskFarm& farm) {
  ModelSpread spread;
  CalibrationOptions local = calibration;
  local.max_evaluations = max_evaluations;
  local.refinement_rounds = 2;
  local.phi_stage = false;
  local.random_starts = 0;
  local.initial_step_deg = 0.25 * calibration.initial_step_deg;
  local.initial_step_m = 0.25 * calibration.initial_step_m;
  const auto [lower, upper] = bounds_around(xi, calibration);
  std::array<double, 6> largest{};
  const auto count = [&](const Xi& end) {
    for (int k = 0; k < 6; ++k) largest[k] = std::max(largest[k], std::abs(end[k] - xi[k]));
  };
  // One variant's fit as a task: the climb's end, the polished end, its objective, evaluations.
  const auto fits = map_tasks(farm, variants.names.size(), [&](std::size_t v) {
    const CostFunction variant_cost = variants.build(v, cost);
    // The climb from the estimate, then the polish from its end: on a rugged objective
    // (coverage's ridges) the two are distinct near-equal optima of the same model, and either
    // could be the model's answer, so both count (a simulated world had the climb 0.45 deg from
    // the estimate's roll, nearly at the truth, and the polish back beside the estimate).
    const LocalResult climbed = refine_locally(variant_cost, mount, xi, lower, upper, local);
    const CalibrationResult polished = calibrate(variant_cost, mount, climbed.xi, local);
    std::vector<double> out(climbed.xi.begin(), climbed.xi.end());
    out.insert(out.end(), polished.xi.begin(), polished.xi.end());
    out.push_back(polished.objective);
    out.push_back(static_cast<double>(climbed.evaluations + polished.evaluations));
    return out;
  });
  for (std::size_t v = 0; v < variants.names.size(); ++v) {
    const std::vector<double>& f = fits[v];
    if (f.size() != 14) throw std::runtime_error("model variants: a fit came back with the wrong length");
    Xi climbed_xi, polished_xi;
    std::copy(f.begin(), f.begin() + 6, climbed_xi.begin());
    std::copy(f.begin() + 6, f.begin() + 12, polished_xi.begin());
    count(climbed_xi);
    count(polished_xi);
    const int evaluations = static_cast<int>(f[13]);
    spread.fits.push_back({variants.names[v], climbed_xi, polished_xi, f[12], evaluations});
    spread.evaluations += evaluations;
  }
  for (int k = 0; k < 6; ++k) spread.sigma[k] = calibration.locked[k] ? 0.0 : largest[k];
  const ScoringPoints scoring = scoring_points(cost, T_from_xi(xi, mount));  // each point located once
  spread.scoring_range_m = scoring.mean_range_m();
  spread.tilt_tz_sigma = spread.scoring_range_m * std::tan(deg_to_rad(tilt_sigma_deg));
  spread.ring_spacing_deg = lidar_ring_spacing_deg(cost, scoring);
  spread.ring_sigma_deg = ring_sampling_sigma_deg(spread.ring_spacing_deg);
  spread.ring_tz_sigma = spread.scoring_range_m * std::tan(deg_to_rad(spread.ring_sigma_deg));
  for (int k : {0, 1})
    if (!calibration.locked[k]) spread.sigma[k] = std::hypot(spread.sigma[k], spread.ring_sigma_deg);
  if (!calibration.locked[5])
    spread.sigma[5] = std::hypot(spread.sigma[5], spread.tilt_tz_sigma, spread.ring_tz_sigma);
  return spread;
}

}  // namespace liraco
