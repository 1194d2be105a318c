#include "liraco/pipeline/calibrate_dataset.hpp"

#include "liraco/cost/phi_bound.hpp"
#include "liraco/pipeline/model_variants.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace liraco {
namespace {

const TaskFarm& farm_of(const PipelineSettings& settings) { return settings.farm ? *settings.farm : serial_task_farm(); }

void announce(const PipelineSettings& settings, const std::string& stage) {
  if (settings.stage) settings.stage(stage);
}

// "-0.31", "12.5": what a user typed, not std::to_string's six decimals.
std::string short_number(double value) {
  std::ostringstream out;
  out << std::setprecision(6) << value;
  return out.str();
}

std::string multi_start_stage(const CalibrationOptions& options, const char* around) {
  return "local search from " + std::string(around) + " and " + std::to_string(options.random_starts) + " random starts";
}

// The global search in the shape of a multi-start result: one start per distinct optimum (from
// its coarse grid candidate), the best kept.
CalibrationResult global_calibration(const CostFunction& cost, const MountRotation& mount, const Xi& initial,
                                     const PipelineSettings& settings, GlobalSearchResult& search) {
  GlobalSearchOptions options = settings.global_options;
  options.refinement = settings.calibration;
  options.progress = settings.progress;
  if (settings.farm) options.farm = settings.farm;
  search = global_search(cost, mount, initial, options);
  CalibrationResult result;
  result.initial_xi = initial;
  result.objective_initial = cost.objective(T_from_xi(initial, mount));
  result.xi = search.xi;
  result.objective = search.objective;
  result.evaluations = search.coarse_evaluations + search.middle_evaluations + search.fine_evaluations;
  for (const LocalOptimum& optimum : search.optima) {
    LocalResult start;
    start.start = optimum.coarse_start;
    start.xi = optimum.xi;
    start.objective = optimum.objective;
    start.nlopt_status = "global search";
    result.starts.push_back(start);
  }
  return result;
}

CalibrationResult search(const CostFunction& cost, const MountRotation& mount, const Xi& initial,
                         const PipelineSettings& settings, CalibrationReport& report) {
  if (!settings.global) {
    announce(settings, multi_start_stage(settings.calibration, "the guess"));
    return calibrate(cost, mount, initial, settings.calibration);
  }
  announce(settings, "global search");
  GlobalSearchResult global;
  CalibrationResult result = global_calibration(cost, mount, initial, settings, global);
  report.global = std::move(global);
  return result;
}

// phi's branch-and-bound over the search box around the guess (locked parameters held), seeded
// with the search's optimum; a better point becomes the estimate.
void certify_estimate(const CostFunction& cost, const MountRotation& mount, const Xi& initial,
                      const PipelineSettings& settings, CalibrationReport& report) {
  if (!settings.certify) return;
  announce(settings, "branch-and-bound certificate");
  XiBox box = bounds_around(initial, settings.calibration);
  for (int k = 0; k < 6; ++k)
    if (settings.calibration.locked[k]) box.lower[k] = box.upper[k] = initial[k];
  CertifiedEstimate certified;
  certified.search_objective = report.result.objective;
  certified.certificate = certify_phi(cost, mount, box, settings.calibration.locked, report.result.xi,
                                      settings.calibration, *settings.certify, settings.certify_progress, farm_of(settings));
  const Certificate& c = certified.certificate;
  certified.search_gap = c.best != 0.0 ? (c.upper_bound - certified.search_objective) / std::abs(c.best) : c.gap;
  certified.search_shortfall = c.best != 0.0 ? (c.best - certified.search_objective) / std::abs(c.best) : 0.0;
  certified.search_within_gap = certified.search_shortfall <= c.target_gap;
  report.result.evaluations += c.evaluations;
  if (c.best > report.result.objective) {
    report.result.xi = c.optimum;
    report.result.objective = c.best;
    certified.adopted = true;
  }
  report.certified = std::move(certified);
}

// The correlation of the parameters in one resampling covariance, into `correlation`'s entries.
void add_correlation(const Uncertainty& u, Eigen::MatrixXd& correlation) {
  const Eigen::MatrixXd& c = u.data_covariance;
  if (c.rows() != static_cast<Eigen::Index>(u.parameters.size())) return;
  for (Eigen::Index a = 0; a < c.rows(); ++a)
    for (Eigen::Index b = 0; b < c.rows(); ++b)
      if (a != b && c(a, a) > 0.0 && c(b, b) > 0.0)
        correlation(u.parameters[a], u.parameters[b]) = c(a, b) / std::sqrt(c(a, a) * c(b, b));
}

// The MAP with the prior replaces the estimate; its posterior sigma the reported one.
void apply_prior(const CostFunction& cost, const MountRotation& mount, const PipelineSettings& settings,
                 CalibrationReport& report) {
  const PriorFusion fused = fuse_prior(report.result.xi, report.reported.sigma, estimate_correlation(report),
                                       settings.calibration.locked, settings.prior);
  report.prior = fused;
  report.result.xi = fused.map_xi;
  report.result.objective = cost.objective(T_from_xi(fused.map_xi, mount));
  report.result.evaluations += 1;
  const ConstraintThresholds thresholds;
  for (int k = 0; k < 6; ++k) {
    report.reported.sigma[k] = fused.map_sigma[k];
    report.reported.poorly_constrained[k] =
        !settings.calibration.locked[k] &&
        fused.map_sigma[k] > (xi_param_is_angle(k) ? thresholds.sigma_deg : thresholds.sigma_m);
  }
}

// The curvature, the profile intervals (adopting a better point on them) and the reported sigma.
void report_uncertainty_of(const CostFunction& cost, const MountRotation& mount, const PipelineSettings& settings,
                           const ModelVariants* variants, CalibrationReport& report) {
  const std::vector<int> free = free_parameters(settings.calibration.locked);
  CalibrationResult& result = report.result;
  announce(settings, "curvature at the estimate");
  report.uncertainty = estimate_uncertainty(cost, mount, result.xi, free);
  if (settings.profile) {
    announce(settings, "profile intervals");
    report.profile = profile_intervals(cost, mount, result.xi, result.objective, settings.calibration,
                                       profile_options_for(report.uncertainty, result.objective), farm_of(settings));
    result.evaluations += report.profile->evaluations;
    if (report.profile->found_better) {
      result.xi = report.profile->better_xi;
      result.objective = report.profile->better_objective;
      report.profile_point_adopted = true;
      report.uncertainty = estimate_uncertainty(cost, mount, result.xi, free);
    }
  }
  if (settings.model_spread && variants && !variants->empty()) {
    announce(settings, "fits under " + std::to_string(variants->names.size()) + " sensor-model variants");
    report.model_spread = fit_model_variants(cost, *variants, mount, result.xi, settings.calibration,
                                             settings.antenna_tilt_sigma_deg, kModelFitEvaluations,
                                             farm_of(settings));
    result.evaluations += report.model_spread->evaluations;
  }
  report.reported = report_uncertainty(result, report.uncertainty, report.profile ? &*report.profile : nullptr,
                                       report.model_spread ? &report.model_spread->sigma : nullptr);
}

// What no echo variant shows, from the main search's model spread: the LiDAR's ring spacing at
// the scoring range (the antenna's tilt the echo's own tilted fits show).
std::array<double, 6> extra_height_sigma(const CalibrationReport& report) {
  std::array<double, 6> extra{};
  if (!report.model_spread) return extra;
  const ModelSpread& m = *report.model_spread;
  extra[0] = extra[1] = m.ring_sigma_deg;
  extra[5] = m.ring_tz_sigma;
  return extra;
}

// The refined roll, pitch and t_z replace the estimate's, and their sigma the reported one.
void adopt_heights(const CostFunction& cost, const MountRotation& mount, const EchoRefinement& heights,
                   CalibrationReport& report) {
  const ConstraintThresholds thresholds;
  report.band_reported = report.reported;
  ReportedUncertainty& r = report.reported;
  for (std::size_t i = 0; i < heights.parameters.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(heights.parameters[i]);
    report.result.xi[k] = heights.xi[k];
    const double resampling = heights.resampling_sigma[k];
    const double model = std::hypot(heights.model_sigma[k], heights.tilt_sigma[k], heights.extra_sigma[k]);
    r.sigma[k] = heights.sigma[k];
    r.resampling_sigma[k] = resampling;
    r.model_sigma[k] = model;
    r.curvature_sigma[k] = heights.uncertainty.sigma[i];
    r.start_spread[k] = 0.0;
    r.profile_half_width[k] = 0.0;
    r.poorly_constrained[k] =
        !(r.sigma[k] <= (xi_param_is_angle(static_cast<int>(k)) ? thresholds.sigma_deg : thresholds.sigma_m));
    r.limited_by[k] = resampling >= model ? SigmaSource::kData : SigmaSource::kSensorModel;
  }
  report.result.objective = cost.objective(T_from_xi(report.result.xi, mount));
  report.result.evaluations += 1;
  report.heights = heights;
}

// Roll, pitch and t_z refined on the echo objective, when asked for and possible.
void refine_heights_of(const CostFunction& cost, const MountRotation& mount, const PipelineSettings& settings,
                       const EchoCorrelation* echo, CalibrationReport& report) {
  if (!settings.refine_heights) return;
  if (echo_parameters(settings.calibration.locked).empty()) {
    report.heights_skipped = "roll, pitch and t_z are locked";
  } else if (!echo) {
    report.heights_skipped = "no echo objective was given";
  } else if (echo->frames() == 0) {
    report.heights_skipped = "no sweep with a regular azimuth grid and LiDAR points";
  }
  if (!report.heights_skipped.empty()) return;
  announce(settings,
           "roll, pitch and t_z on the echo objective (" + std::to_string(echo->frames()) + " sweeps)");
  adopt_heights(cost, mount,
                refine_heights(*echo, mount, report.result.xi, settings.calibration.locked,
                               settings.antenna_tilt_sigma_deg, extra_height_sigma(report),
                               settings.echo_refinement),
                report);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Eigen::MatrixXd estimate_correlation(const CalibrationReport& report) {
  Eigen::MatrixXd correlation = Eigen::MatrixXd::Identity(6, 6);
  add_correlation(report.uncertainty, correlation);
  if (!report.heights) return correlation;
  for (int k : report.heights->parameters)
    for (int j = 0; j < 6; ++j)
      if (j != k) correlation(k, j) = correlation(j, k) = 0.0;
  add_correlation(report.heights->uncertainty, correlation);
  return correlation;
}

void PipelineSettings::validate() const {
  calibration.validate();
  if (global && (global_options.grid_steps < 2 || global_options.grid_steps > 1000 || global_options.candidates < 1 ||
                 global_options.candidates > 10000))
    throw std::invalid_argument("--grid-steps must be 2 to 1000 and --candidates 1 to 10000");
  if (!range_offset_grid.empty()) secondary_grid(range_offset_grid, 0.0);
  check_antenna_tilt_sigma(antenna_tilt_sigma_deg);
  echo.validate();
  echo_refinement.validate();
  if (!time_offset_grid.empty()) secondary_grid(time_offset_grid, 0.0);
  if (certify) certify->validate();
}

void PipelineSettings::validate_with(const EngineSettings& engine) const {
  validate();
  if (certify) PhiUpperBound::check_boundable(engine.cost.objective);
}

std::optional<EchoCorrelation> echo_objective_of(const Dataset& dataset, const EngineSettings& engine,
                                                 const std::array<bool, 6>& locked, const EchoOptions& echo) {
  if (echo_parameters(locked).empty()) return std::nullopt;
  EchoOptions options = echo;
  options.num_threads = engine.cost.num_threads;
  return EchoCorrelation::build(dataset, engine.prepare.lidar, options);
}

Dataset with_range_offset(const Dataset& dataset, double offset_m) {
  Dataset copy = dataset;
  for (Frame& frame : copy.frames) frame.radar.range.offset_m = offset_m;
  return copy;
}

CalibrationReport calibrate_cost(const CostFunction& cost, const MountRotation& mount, const Xi& initial,
                                 const PipelineSettings& settings, const ModelVariants* variants) {
  const auto start = std::chrono::steady_clock::now();
  settings.validate();
  CalibrationReport report;
  report.result = search(cost, mount, initial, settings, report);
  certify_estimate(cost, mount, initial, settings, report);
  report_uncertainty_of(cost, mount, settings, variants, report);
  refine_heights_of(cost, mount, settings, settings.echo_objective, report);
  if (!settings.prior.empty()) apply_prior(cost, mount, settings, report);
  report.seconds = seconds_since(start);
  return report;
}

DatasetCalibration calibrate_dataset(const Dataset& dataset, const EngineSettings& engine, const MountRotation& mount,
                                     const Xi& initial, const PipelineSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  settings.validate_with(engine);
  EngineSettings used = engine;
  announce(settings, "preparing " + std::to_string(dataset.frames.size()) + " frames" +
                         (dataset.frames_deferred ? ", each read from its files while prepared" : ""));
  DatasetCalibration out{CalibrationReport{}, build_cost_function(dataset, used), used};

  CalibrationReport& report = out.report;
  report.result = search(out.cost, mount, initial, settings, report);
  Xi xi = report.result.xi;
  if (!settings.range_offset_grid.empty()) {
    const std::vector<double> grid = secondary_grid(settings.range_offset_grid, dataset.frames.front().radar.range.offset_m);
    std::unique_ptr<CostFunction> current;
    const auto cost_at = [&](double offset_m) -> const CostFunction& {
      announce(settings, "range offset " + short_number(offset_m) + " m");
      EngineSettings at = engine;
      current = std::make_unique<CostFunction>(build_cost_function(with_range_offset(dataset, offset_m), at));
      return *current;
    };
    report.range_offset_m = search_secondary("range_offset_m", grid, cost_at, mount, xi, settings.calibration);
    out.engine = engine;
    out.cost = build_cost_function(with_range_offset(dataset, report.range_offset_m->estimate), out.engine);
    xi = report.range_offset_m->xi;
  }
  if (!settings.time_offset_grid.empty()) {
    const double centre_ms = engine.cost.lidar_time_offset_s * 1e3;
    const std::vector<double> grid = secondary_grid(settings.time_offset_grid, centre_ms);
    const std::vector<PreparedFrame>& frames = out.cost.frames();
    const TimeOffsetObservability& seen = report.time_offset_observability.emplace(time_offset_observability(
        frames, frames.front().grid->range.resolution_m,
        std::max(std::abs(grid.front() - centre_ms), std::abs(grid.back() - centre_ms))));
    if (seen.observable()) {
      std::optional<CostFunction> shifted;
      const auto cost_at = [&](double offset_ms) -> const CostFunction& {
        announce(settings, "time offset " + short_number(offset_ms) + " ms");
        shifted = out.cost.with_lidar_time_offset_s(offset_ms * 1e-3);
        return *shifted;
      };
      report.time_offset_ms = search_secondary("time_offset_ms", grid, cost_at, mount, xi, settings.calibration);
      out.cost = out.cost.with_lidar_time_offset_s(report.time_offset_ms->estimate * 1e-3);
      out.engine.cost.lidar_time_offset_s = report.time_offset_ms->estimate * 1e-3;
      xi = report.time_offset_ms->xi;
    } else {
      announce(settings, "time offset not searched: " + seen.reason());
    }
  }
  if (report.range_offset_m || report.time_offset_ms) {
    // The multi-start again, around the incumbent: its starts are then comparable with each other
    // under the final cost (the reported uncertainty uses their spread).
    announce(settings, multi_start_stage(settings.calibration, "the incumbent"));
    CalibrationResult final_result = calibrate(out.cost, mount, xi, settings.calibration);
    final_result.initial_xi = initial;
    final_result.objective_initial = out.cost.objective(T_from_xi(initial, mount));
    final_result.evaluations += report.result.evaluations;
    report.result = std::move(final_result);
  }
  certify_estimate(out.cost, mount, initial, settings, report);
  // The model variants on the dataset as finally used (the estimated range offset applied).
  std::shared_ptr<const Dataset> shifted;
  if (report.range_offset_m) shifted = std::make_shared<const Dataset>(with_range_offset(dataset, report.range_offset_m->estimate));
  const ModelVariants variants = model_variants_of(shifted ? *shifted : dataset, out.engine);
  report_uncertainty_of(out.cost, mount, settings, &variants, report);
  std::optional<EchoCorrelation> echo;
  if (settings.refine_heights && !echo_parameters(settings.calibration.locked).empty()) {
    announce(settings, "preparing the echo objective");
    echo = echo_objective_of(shifted ? *shifted : dataset, out.engine, settings.calibration.locked,
                             settings.echo);
  }
  refine_heights_of(out.cost, mount, settings, echo ? &*echo : nullptr, report);
  if (!settings.prior.empty()) apply_prior(out.cost, mount, settings, report);
  report.seconds = seconds_since(start);
  return out;
}

}  // namespace liraco
