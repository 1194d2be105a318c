#include "liraco/pipeline/calibration_record.hpp"

#include "liraco/pipeline/certificate_file.hpp"

#include <filesystem>
#include <cmath>

#include "liraco/io/extrinsic_file.hpp"

namespace liraco {
namespace {

nlohmann::json error_json(const Xi& xi, const Xi& truth) {
  nlohmann::json out;
  for (int i = 0; i < 6; ++i) out[kXiNames[i]] = xi[i] - truth[i];
  return out;
}

nlohmann::json finite_or_unbounded(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json("unbounded");
}

nlohmann::json model_spread_json(const ModelSpread& spread) {
  nlohmann::json fits = nlohmann::json::array();
  for (const ModelVariantFit& fit : spread.fits)
    fits.push_back({{"model", fit.name}, {"climbed_xi", fit.climbed_xi}, {"xi", fit.xi}, {"objective", fit.objective},
                    {"evaluations", fit.evaluations}});
  return fits;
}

nlohmann::json per_parameter(const std::vector<int>& parameters, const std::array<double, 6>& values) {
  nlohmann::json out = nlohmann::json::object();
  for (int p : parameters) out[kXiNames[p]] = finite_or_unbounded(values[static_cast<std::size_t>(p)]);
  return out;
}

nlohmann::json heights_json(const CalibrationReport& report) {
  nlohmann::json out;
  if (!report.heights) {
    out["skipped"] = report.heights_skipped;
    return out;
  }
  const EchoRefinement& h = *report.heights;
  out["objective"] = "echo";
  out["method"] =
      "roll, pitch and t_z refined from the search's estimate on the echo objective (radar power "
      "predicted from the LiDAR points' surfaces under a Gaussian elevation beam, correlated with the "
      "image per azimuth sector and range band), yaw and t_x / t_y held. sigma = sqrt(resampling_sigma^2 "
      "+ model_sigma^2 + tilt_sigma^2 + extra_sigma^2): resampling over the azimuth sectors, the largest "
      "move under the beam-shape variants, the larger move with the beam tilted by +-the antenna tilt "
      "sigma, and the ring term of the search's model spread";
  nlohmann::json names = nlohmann::json::array();
  for (int p : h.parameters) names.push_back(kXiNames[p]);
  out["parameters"] = names;
  out["search_xi"] = h.start_xi;
  out["xi"] = h.xi;
  out["objective_at_search_xi"] = h.start_objective;
  out["objective_value"] = h.objective;
  out["sweeps"] = h.frames;
  out["lidar_points"] = h.points;
  out["evaluations"] = h.evaluations;
  out["sigma"] = per_parameter(h.parameters, h.sigma);
  out["resampling_sigma"] = per_parameter(h.parameters, h.resampling_sigma);
  out["model_sigma"] = per_parameter(h.parameters, h.model_sigma);
  out["tilt_sigma"] = per_parameter(h.parameters, h.tilt_sigma);
  out["extra_sigma"] = per_parameter(h.parameters, h.extra_sigma);
  out["resampled_units"] = h.uncertainty.units;
  out["echo"] = {{"beam", h.echo.beam.name()},
                 {"cell_bins", h.echo.bins_per_cell},
                 {"max_range_m", h.echo.max_range_m},
                 {"band_m", h.echo.band_m},
                 {"sectors", h.echo.sectors}};
  nlohmann::json variants = nlohmann::json::array();
  for (const EchoVariantFit& fit : h.variants)
    variants.push_back({{"beam", fit.beam.name()}, {"xi", fit.xi}, {"objective", fit.objective}});
  out["beam_variants"] = variants;
  if (report.band_reported) out["search_sigma"] = per_parameter(h.parameters, report.band_reported->sigma);
  return out;
}

nlohmann::json uncertainty_json(const Uncertainty& u, const ReportedUncertainty& reported, const ModelSpread* spread) {
  nlohmann::json out;
  out["method"] = "sigma = max(sqrt(resampling_sigma^2 + model_sigma^2), start_spread, and profile_half_width with fewer than 10 sweeps where "
                  "another free parameter's resampling_sigma is unbounded, or with no resampling); poorly_constrained: sigma above "
                  "0.3 deg / 0.05 m. resampling_sigma: the sandwich covariance over resampled sweeps ((-H)^-1 J (-H)^-1, "
                  "J the covariance of each sweep's gradient of its share of the objective, from the same quadratic fit; "
                  "batches of consecutive sweeps too, the largest kept; scaled by t(0.975, batches - 1) / 1.96), the "
                  "curvature_sigma when it cannot be formed; fewer than 10 sweeps are cut into 16 sectors each, the units then. model_sigma: the largest |variant optimum - "
                  "estimate| over model_variants (each climbed from the estimate, climbed_xi, then polished, xi; both count); for tz_m combined in quadrature with "
                  "antenna_tilt_tz_sigma = scoring_range_m * tan(--antenna-tilt-sigma, 0.29 deg by default: a tilt of up "
                  "to +-0.5 deg), the antenna tilt t_z absorbs at the range of the scoring points, and with "
                  "ring_sampling_tz_sigma (parameters refined in height_refinement take its sigma instead); for roll_deg and pitch_deg "
                  "in quadrature with ring_sampling_sigma_deg = lidar_ring_spacing_deg / sqrt(12), the LiDAR's rings "
                  "where it scores being that far apart (0: dense sampling), and ring_sampling_tz_sigma = scoring_range_m "
                  "* tan(ring_sampling_sigma_deg). start_spread: half the range of the multi-start "
                  "optima whose objective is within near_optimal_tolerance of the best. Reported beside it: "
                  "curvature_sigma (quadratic fit on a central composite design, sqrt(2 roughness [(-H)^-1]_ii), "
                  "roughness = the fit's residual RMS) and profile_half_width (half the interval over which the "
                  "parameter can move, the others re-optimised, with the objective within profile_tolerance of the "
                  "best; 0: not computed, --no-profile). fitted_peak: the quadratic fit's value at the estimate";
  out["sweeps"] = u.sweeps;
  out["resampled_units"] = u.units;
  if (spread) {
    out["model_variants"] = model_spread_json(*spread);
    out["scoring_range_m"] = spread->scoring_range_m;
    out["antenna_tilt_tz_sigma"] = spread->tilt_tz_sigma;
    out["lidar_ring_spacing_deg"] = spread->ring_spacing_deg;
    out["ring_sampling_sigma_deg"] = spread->ring_sigma_deg;
    out["ring_sampling_tz_sigma"] = spread->ring_tz_sigma;
  }
  out["roughness"] = u.roughness;
  out["fitted_peak"] = u.peak;
  out["near_optimal_tolerance"] = reported.tolerance;
  out["near_optimal_starts"] = reported.near_optimal_starts;
  out["profile_tolerance"] = reported.profile_tolerance;
  nlohmann::json per = nlohmann::json::object();
  for (std::size_t k = 0; k < u.parameters.size(); ++k) {
    const int p = u.parameters[k];
    per[kXiNames[p]] = {{"sigma", finite_or_unbounded(reported.sigma[p])},
                        {"resampling_sigma", finite_or_unbounded(reported.resampling_sigma[p])},
                        {"model_sigma", reported.model_sigma[p]},
                        {"curvature_sigma", finite_or_unbounded(reported.curvature_sigma[p])},
                        {"start_spread", reported.start_spread[p]},
                        {"profile_half_width", reported.profile_half_width[p]},
                        {"poorly_constrained", static_cast<bool>(reported.poorly_constrained[p])},
                        {"limited_by", sigma_source_name(reported.limited_by[p])}};
  }
  out["parameters"] = per;
  nlohmann::json directions = nlohmann::json::array();
  for (int e = 0; e < u.eigenvalues.size(); ++e) {
    nlohmann::json vector = nlohmann::json::object();
    for (std::size_t k = 0; k < u.parameters.size(); ++k) vector[kXiNames[u.parameters[k]]] = u.eigenvectors(static_cast<int>(k), e);
    directions.push_back({{"curvature", u.eigenvalues(e)},
                          {"sigma", std::isfinite(u.eigen_sigma[static_cast<std::size_t>(e)]) ? nlohmann::json(u.eigen_sigma[static_cast<std::size_t>(e)]) : nlohmann::json("unbounded")},
                          {"direction", vector}});
  }
  out["directions_weakest_first"] = directions;
  return out;
}

nlohmann::json per_parameter(const Xi& values) {
  nlohmann::json out;
  for (int k = 0; k < 6; ++k) out[kXiNames[k]] = finite_or_unbounded(values[k]);
  return out;
}

nlohmann::json prior_json(const PriorFusion& fused, const GaussianPrior& prior, const Xi& guess) {
  nlohmann::json given = nlohmann::json::object();
  for (int k = 0; k < 6; ++k)
    if (prior.given[k]) given[kXiNames[k]] = {{"value", prior.mean[k]}, {"sigma", prior.sigma[k]}};
  Xi moved_by_data{};
  for (int k = 0; k < 6; ++k) moved_by_data[k] = fused.data_xi[k] - guess[k];
  return {{"method", "MAP of a Gaussian prior and the data's Laplace approximation: Gaussian at the data's estimate "
                     "with the reported sigmas, correlated as the resampling covariance; estimate = map_xi, sigma = "
                     "map_sigma"},
          {"given", given},
          {"data_xi", per_parameter(fused.data_xi)},
          {"data_sigma", per_parameter(fused.data_sigma)},
          {"map_xi", per_parameter(fused.map_xi)},
          {"map_sigma", per_parameter(fused.map_sigma)},
          {"moved_by_data", per_parameter(moved_by_data)},
          {"moved_by_prior", per_parameter(fused.moved_by_prior)}};
}

nlohmann::json cost_to_json(const CostValue& value, const CostOptions& options) {
  return {{"phi", value.phi},
          {"normalised", value.normalised()},
          {"objective_value", value.objective(options)},
          {"contained_points", value.contained_points}};
}

nlohmann::json global_json(const GlobalSearchResult& search, const GlobalSearchOptions& options) {
  nlohmann::json optima = nlohmann::json::array();
  for (const LocalOptimum& optimum : search.optima)
    optima.push_back({{"xi", optimum.xi}, {"objective", optimum.objective},
                      {"candidates_converged", optimum.candidates_converged}, {"coarse_start_xi", optimum.coarse_start}});
  return {{"optima_best_first", optima},
          {"coarse_evaluations", search.coarse_evaluations},
          {"middle_evaluations", search.middle_evaluations},
          {"fine_evaluations", search.fine_evaluations},
          {"grid_steps", options.grid_steps},
          {"candidates", options.candidates},
          {"coarse_factor", options.coarse_factor},
          {"coarse_point_stride", options.coarse_point_stride},
          {"middle_factor", options.middle_factor},
          {"middle_point_stride", options.middle_point_stride}};
}

// Which of the log's sweeps the calibration read (after --frames / --frame-stride /
// --select-frames), with the structure score that chose them when one did.
nlohmann::json sweeps_used(const Dataset& dataset) {
  nlohmann::json used = nlohmann::json::array();
  for (std::size_t k = 0; k < dataset.frames.size(); ++k) {
    nlohmann::json sweep = {{"radar_file", std::filesystem::path(dataset.frames[k].radar.source_path).filename().string()},
                            {"log_index", k < dataset.frame_log_index.size() ? dataset.frame_log_index[k] : k}};
    if (k < dataset.frame_score.size()) sweep["structure_score"] = dataset.frame_score[k];
    used.push_back(sweep);
  }
  return used;
}

}  // namespace

nlohmann::json curve_json(const SecondaryCurve& curve) {
  return {{"estimate", curve.estimate}, {"values", curve.values}, {"objectives", curve.objectives},
          {"method", "grid with the extrinsic refined locally at each value; parabola through the best three"}};
}

nlohmann::json secondary_json(const CalibrationReport& report) {
  nlohmann::json out = nlohmann::json::object();
  if (report.range_offset_m) out["range_offset_m"] = curve_json(*report.range_offset_m);
  if (report.time_offset_ms) out["time_offset_ms"] = curve_json(*report.time_offset_ms);
  if (const auto& seen = report.time_offset_observability) {
    nlohmann::json& time = out["time_offset_ms"];
    time["observability"] = {{"unabsorbed_shift_m", seen->unabsorbed_shift_m},
                             {"median_range_m", seen->range_m},
                             {"range_cell_m", seen->cell_m},
                             {"observable", seen->observable()}};
    if (!seen->observable()) time["not_searched"] = seen->reason();
  }
  return out;
}

nlohmann::json calibration_record(const Dataset& dataset, const MountRotation& mount, const DatasetCalibration& calibration,
                                  const PipelineSettings& settings, const std::string& init_source,
                                  const nlohmann::json& reading_options) {
  const CalibrationReport& report = calibration.report;
  const CalibrationResult& result = report.result;
  const CostFunction& cost = calibration.cost;
  nlohmann::json out;
  out["liraco_version"] = LIRACO_VERSION;
  out["dataset"] = dataset.root;
  out["layout"] = dataset.layout.name;
  out["frames"] = cost.frames().size();
  out["lidar_points"] = cost.point_count();
  out["index"] = cost.frames().front().index_name();
  out["sweeps_used"] = sweeps_used(dataset);
  out["estimate"] = extrinsic_to_json(T_from_xi(result.xi, mount), mount);
  out["initial_guess"] = extrinsic_to_json(T_from_xi(result.initial_xi, mount), mount);
  out["initial_guess"]["source"] = init_source;
  const CostValue at_start = cost.evaluate(T_from_xi(result.initial_xi, mount));
  const CostValue at_end = cost.evaluate(T_from_xi(result.xi, mount));
  out["cost"] = {{"objective", objective_name(cost.options().objective)},
                 {"initial", cost_to_json(at_start, cost.options())},
                 {"estimate", cost_to_json(at_end, cost.options())}};
  out["evaluations"] = result.evaluations;
  out["seconds"] = report.seconds;
  out["seed"] = settings.calibration.seed;
  nlohmann::json starts = nlohmann::json::array();
  for (const LocalResult& start : result.starts)
    starts.push_back({{"start_xi", start.start}, {"end_xi", start.xi}, {"objective_start", start.objective_start},
                      {"objective", start.objective}, {"evaluations", start.evaluations}, {"status", start.nlopt_status}});
  out["starts"] = starts;
  out["best_start"] = result.best_start;
  out["uncertainty"] = uncertainty_json(report.uncertainty, report.reported, report.model_spread ? &*report.model_spread : nullptr);
  out["uncertainty"]["profile_point_adopted"] = report.profile_point_adopted;
  if (report.prior) out["prior"] = prior_json(*report.prior, settings.prior, result.initial_xi);
  if (settings.refine_heights) out["height_refinement"] = heights_json(report);
  const CalibrationOptions& c = settings.calibration;
  nlohmann::json locked = nlohmann::json::array();
  for (int i = 0; i < 6; ++i)
    if (c.locked[i]) locked.push_back(kXiNames[i]);
  nlohmann::json options = {{"algorithm", c.algorithm}, {"bound_deg", c.bound_deg}, {"bound_m", c.bound_m},
                            {"initial_step_deg", c.initial_step_deg}, {"initial_step_m", c.initial_step_m},
                            {"xtol_deg", c.xtol_deg}, {"xtol_m", c.xtol_m}, {"max_evaluations_per_start", c.max_evaluations},
                            {"random_starts", c.random_starts}, {"phi_stage", c.phi_stage}, {"polish_rounds", c.polish_rounds},
                            {"start_spread_deg", c.start_spread_deg}, {"start_spread_m", c.start_spread_m}, {"locked", locked}};
  for (const auto& [key, value] : reading_options.items()) options[key] = value;
  out["options"] = options;
  if (dataset.T_radar_lidar_truth) {
    const Xi truth = xi_from_T(*dataset.T_radar_lidar_truth, mount);
    out["ground_truth"] = extrinsic_to_json(*dataset.T_radar_lidar_truth, mount);
    out["ground_truth"]["source"] = dataset.truth_source;
    out["error_vs_truth"] = {{"initial", error_json(result.initial_xi, truth)}, {"estimate", error_json(result.xi, truth)}};
  }
  if (report.global) out["global_search"] = global_json(*report.global, settings.global_options);
  if (report.range_offset_m || report.time_offset_observability) out["secondary_parameters"] = secondary_json(report);
  if (report.certified) {
    out["certificate"] = certificate_json(report.certified->certificate);
    out["certificate"]["search_objective"] = report.certified->search_objective;
    out["certificate"]["search_gap"] = report.certified->search_gap;
    out["certificate"]["search_shortfall"] = report.certified->search_shortfall;
    out["certificate"]["search_within_gap"] = report.certified->search_within_gap;
    out["certificate"]["adopted"] = report.certified->adopted;
  }
  return out;
}

}  // namespace liraco
