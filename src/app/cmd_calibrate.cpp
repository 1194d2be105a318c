// liraco calibrate DATASET: estimate T_radar_lidar from an initial guess.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <iomanip>
#include <iostream>

#include "analysis_scripts.hpp"
#include "calibrate_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/io/extrinsic_file.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/input_error.hpp"
#include "liraco/io/overlay_export.hpp"
#include "liraco/search/calibration.hpp"
#include "liraco/search/profile_uncertainty.hpp"
#include "liraco/search/reported_uncertainty.hpp"
#include "liraco/search/secondary_search.hpp"
#include "liraco/search/uncertainty.hpp"
#include "liraco/io/pending_output.hpp"
#include "report_format.hpp"
#include "work_budget.hpp"

namespace liraco::app {
namespace {


Xi initial_guess(const CalibrateCli& cli, const Dataset& dataset, const MountRotation& mount, std::string& source) {
  if (!cli.init_xi.empty()) {
    source = "--init-xi";
    return parse_xi(cli.init_xi);
  }
  if (!cli.init_file.empty()) {
    source = cli.init_file;
    return xi_from_T(load_extrinsic_file(cli.init_file), mount);
  }
  throw InputError(dataset.root, "no initial guess: give --init FILE or --init-xi roll,pitch,yaw,x,y,z");
}

nlohmann::json error_json(const Xi& xi, const Xi& truth) {
  nlohmann::json out;
  for (int i = 0; i < 6; ++i) out[kXiNames[i]] = xi[i] - truth[i];
  return out;
}

nlohmann::json finite_or_unbounded(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json("unbounded");
}

nlohmann::json uncertainty_json(const Uncertainty& u, const ReportedUncertainty& reported) {
  nlohmann::json out;
  out["method"] = "sigma = max(curvature_sigma, start_spread, profile_half_width). curvature_sigma: quadratic "
                  "least-squares fit on a central composite design around the estimate, sqrt(2 roughness "
                  "[(-H)^-1]_ii), roughness = the fit's residual RMS. start_spread: half the range of the multi-start "
                  "optima whose objective is within near_optimal_tolerance of the best. profile_half_width: half the "
                  "interval over which the parameter can move, the others re-optimised step by step, with the "
                  "objective within profile_tolerance of the best (the roughness as a share of the best, doubled, "
                  "1% .. 5%; 0: not computed, --no-profile). fitted_peak: the quadratic fit's value at the estimate";
  out["roughness"] = u.roughness;
  out["fitted_peak"] = u.peak;
  out["near_optimal_tolerance"] = reported.tolerance;
  out["near_optimal_starts"] = reported.near_optimal_starts;
  out["profile_tolerance"] = reported.profile_tolerance;
  nlohmann::json per = nlohmann::json::object();
  for (std::size_t k = 0; k < u.parameters.size(); ++k) {
    const int p = u.parameters[k];
    per[kXiNames[p]] = {{"sigma", finite_or_unbounded(reported.sigma[p])},
                        {"curvature_sigma", finite_or_unbounded(reported.curvature_sigma[p])},
                        {"start_spread", reported.start_spread[p]},
                        {"profile_half_width", reported.profile_half_width[p]},
                        {"poorly_constrained", static_cast<bool>(reported.poorly_constrained[p])}};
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

nlohmann::json cost_to_json(const CostValue& value, const CostOptions& options) {
  return {{"phi", value.phi},
          {"normalised", value.normalised()},
          {"objective_value", value.objective(options)},
          {"contained_points", value.contained_points}};
}

nlohmann::json result_json(const CalibrateCli& cli, const Dataset& dataset, const MountRotation& mount,
                           const CalibrationResult& result, const CostFunction& cost, const std::string& init_source,
                           double seconds, const Uncertainty& uncertainty, const ReportedUncertainty& reported) {
  nlohmann::json out;
  out["liraco_version"] = LIRACO_VERSION;
  out["dataset"] = dataset.root;
  out["layout"] = dataset_layout_name(dataset.layout);
  out["frames"] = cost.frames().size();
  out["lidar_points"] = cost.point_count();
  out["index"] = cost.frames().front().index_name();
  out["estimate"] = extrinsic_to_json(T_from_xi(result.xi, mount), mount);
  out["initial_guess"] = extrinsic_to_json(T_from_xi(result.initial_xi, mount), mount);
  out["initial_guess"]["source"] = init_source;
  const CostValue at_start = cost.evaluate(T_from_xi(result.initial_xi, mount));
  const CostValue at_end = cost.evaluate(T_from_xi(result.xi, mount));
  out["cost"] = {{"objective", objective_name(cost.options().objective)},
                 {"initial", cost_to_json(at_start, cost.options())},
                 {"estimate", cost_to_json(at_end, cost.options())}};
  out["evaluations"] = result.evaluations;
  out["seconds"] = seconds;
  out["seed"] = cli.calibration.seed;
  nlohmann::json starts = nlohmann::json::array();
  for (const LocalResult& start : result.starts)
    starts.push_back({{"start_xi", start.start}, {"end_xi", start.xi}, {"objective_start", start.objective_start},
                      {"objective", start.objective}, {"evaluations", start.evaluations}, {"status", start.nlopt_status}});
  out["starts"] = starts;
  out["best_start"] = result.best_start;
  out["uncertainty"] = uncertainty_json(uncertainty, reported);
  const CalibrationOptions& c = cli.calibration;
  nlohmann::json locked = nlohmann::json::array();
  for (int i = 0; i < 6; ++i)
    if (c.locked[i]) locked.push_back(kXiNames[i]);
  out["options"] = {{"engine", cli.engine.to_json()},
                    {"algorithm", c.algorithm}, {"bound_deg", c.bound_deg}, {"bound_m", c.bound_m},
                    {"initial_step_deg", c.initial_step_deg}, {"initial_step_m", c.initial_step_m},
                    {"xtol_deg", c.xtol_deg}, {"xtol_m", c.xtol_m}, {"max_evaluations_per_start", c.max_evaluations},
                    {"random_starts", c.random_starts}, {"phi_stage", c.phi_stage}, {"polish_rounds", c.polish_rounds}, {"start_spread_deg", c.start_spread_deg},
                    {"start_spread_m", c.start_spread_m}, {"locked", locked},
                    {"pairing", cli.dataset.pairing},
                    {"lidar_stamp", cli.dataset.lidar_stamp},
                    {"lidar_spin_rate_hz", cli.dataset.lidar_spin_rate_hz}};
  if (dataset.T_radar_lidar_truth) {
    const Xi truth = xi_from_T(*dataset.T_radar_lidar_truth, mount);
    out["ground_truth"] = extrinsic_to_json(*dataset.T_radar_lidar_truth, mount);
    out["ground_truth"]["source"] = dataset.truth_source;
    out["error_vs_truth"] = {{"initial", error_json(result.initial_xi, truth)}, {"estimate", error_json(result.xi, truth)}};
  }
  return out;
}

void print_summary(const nlohmann::json& out) {
  std::cout << "frames " << out["frames"] << ", LiDAR points " << out["lidar_points"] << ", index "
            << out["index"].get<std::string>() << ", " << out["evaluations"] << " evaluations in " << std::fixed
            << std::setprecision(1) << out["seconds"].get<double>() << " s\n";
  std::cout << std::setprecision(6) << "cost (" << out["cost"]["objective"].get<std::string>() << " objective): phi "
            << out["cost"]["initial"]["phi"].get<double>() << " -> " << out["cost"]["estimate"]["phi"].get<double>()
            << ", normalised " << out["cost"]["initial"]["normalised"].get<double>() << " -> "
            << out["cost"]["estimate"]["normalised"].get<double>();
  if (out["cost"]["objective"] == "coverage")
    std::cout << ", coverage " << out["cost"]["initial"]["objective_value"].get<double>() << " -> "
              << out["cost"]["estimate"]["objective_value"].get<double>();
  std::cout << '\n' << std::setw(10) << "param" << std::setw(12) << "initial" << std::setw(12) << "estimate" << std::setw(12)
            << "~sigma";
  const bool truth = out.contains("ground_truth");
  if (truth) std::cout << std::setw(12) << "truth" << std::setw(12) << "error";
  std::cout << '\n' << std::setprecision(4);
  const auto& per = out["uncertainty"]["parameters"];
  bool any_poor = false;
  for (const char* name : kXiNames) {
    std::cout << std::setw(10) << name << std::setw(12) << out["initial_guess"]["xi"][name].get<double>() << std::setw(12)
              << out["estimate"]["xi"][name].get<double>();
    if (!per.contains(name)) {
      std::cout << std::setw(12) << "locked";
    } else if (per[name]["sigma"].is_number()) {
      std::cout << std::setw(12) << per[name]["sigma"].get<double>();
    } else {
      std::cout << std::setw(12) << "unbounded";
    }
    if (truth)
      std::cout << std::setw(12) << out["ground_truth"]["xi"][name].get<double>() << std::setw(12)
                << out["error_vs_truth"]["estimate"][name].get<double>();
    const bool poor = per.contains(name) && per[name]["poorly_constrained"].get<bool>();
    any_poor = any_poor || poor;
    std::cout << (poor ? "  POORLY CONSTRAINED" : "") << '\n';
  }
  if (any_poor)
    std::cout << "warning: the parameters marked POORLY CONSTRAINED are not determined by this data (the cost is "
                 "flat along them, or equally good optima disagree); do not use them as estimates: lock them (--lock) at CAD values, or add data.\n";
  print_extrinsic("estimate T_radar_lidar", out["estimate"]);
}

// The multi-resolution global search, in the shape of a multi-start result: one start per
// distinct optimum (from its coarse grid candidate), the best kept.
CalibrationResult global_calibration(const CostFunction& cost, const MountRotation& mount, const Xi& initial,
                                     const CalibrateCli& cli, nlohmann::json& report) {
  GlobalSearchOptions options = cli.global_options;
  options.locked = cli.calibration.locked;
  options.refinement = cli.calibration;
  options.bound_deg = cli.calibration.bound_deg;
  options.bound_m = cli.calibration.bound_m;
  Progress progress("global search", 0);
  options.progress = [&progress](std::size_t done, std::size_t total) {
    progress.set_total(total);
    progress.update(done);
  };
  const GlobalSearchResult search = global_search(cost, mount, initial, options);
  progress.finish();
  CalibrationResult result;
  result.initial_xi = initial;
  result.objective_initial = cost.objective(T_from_xi(initial, mount));
  result.xi = search.xi;
  result.objective = search.objective;
  result.evaluations = search.coarse_evaluations + search.middle_evaluations + search.fine_evaluations;
  nlohmann::json optima = nlohmann::json::array();
  for (const LocalOptimum& optimum : search.optima) {
    LocalResult start;
    start.start = optimum.coarse_start;
    start.xi = optimum.xi;
    start.objective = optimum.objective;
    start.nlopt_status = "global search";
    result.starts.push_back(start);
    optima.push_back({{"xi", optimum.xi}, {"objective", optimum.objective},
                      {"candidates_converged", optimum.candidates_converged}, {"coarse_start_xi", optimum.coarse_start}});
  }
  report = {{"optima_best_first", optima},
            {"coarse_evaluations", search.coarse_evaluations},
            {"middle_evaluations", search.middle_evaluations},
            {"fine_evaluations", search.fine_evaluations},
            {"grid_steps", options.grid_steps},
            {"candidates", options.candidates},
            {"coarse_factor", options.coarse_factor},
            {"coarse_point_stride", options.coarse_point_stride},
            {"middle_factor", options.middle_factor},
            {"middle_point_stride", options.middle_point_stride}};
  return result;
}

// overlay.h5 for one frame and, unless --no-figures, overlay.png drawn by analysis/overlay.py.
// A figure that cannot be drawn is a warning: the calibration itself is already written.
void write_figures(const CalibrateCli& cli, const Dataset& dataset, const CostFunction& cost, const MountRotation& mount,
                   const CalibrationResult& result) {
  const auto k = static_cast<std::size_t>(cli.overlay_frame);  // checked against the frames before the search
  std::size_t prepared = k;  // motion-compensated: one prepared frame per scan; show the sweep's first
  if (cli.engine.prepare.motion.compensate) {
    prepared = 0;
    for (std::size_t j = 0; j < k; ++j) prepared += dataset.frames[j].lidar_scans.size();
  }
  const std::string overlay = (std::filesystem::path(cli.out_dir) / "overlay.h5").string();
  write_overlay_file(overlay, dataset.frames[k].radar, cost.frames()[prepared], cli.engine.prepare.occupancy,
                     {T_from_xi(result.initial_xi, mount), T_from_xi(result.xi, mount), dataset.T_radar_lidar_truth});
  if (cli.no_figures) return;
  const std::string png = (std::filesystem::path(cli.out_dir) / "overlay.png").string();
  const int status = run_analysis_script("overlay.py", {overlay, "--out", png}, true);
  if (status == 0)
    std::cout << "wrote " << png << '\n';
  else
    std::cerr << "liraco: warning: " << png << ": analysis/overlay.py failed (exit " << status
              << "; needs python3-numpy, python3-h5py, python3-matplotlib); the calibration is written\n";
}

}  // namespace

Dataset with_range_offset(const Dataset& dataset, double offset_m) {
  Dataset copy = dataset;
  for (Frame& frame : copy.frames) frame.radar.range.offset_m = offset_m;
  return copy;
}

nlohmann::json curve_json(const SecondaryCurve& curve) {
  return {{"estimate", curve.estimate}, {"values", curve.values}, {"objectives", curve.objectives},
          {"method", "grid with the extrinsic refined locally at each value; parabola through the best three"}};
}

// The range and time offsets, when asked for: each searched in turn from the incumbent; then
// the extrinsic is calibrated once more at the chosen values (`cost` and `result` updated).
nlohmann::json estimate_secondary_parameters(const CalibrateCli& cli, const Dataset& dataset, const MountRotation& mount,
                                             const Xi& initial, CostFunction& cost, CalibrationResult& result) {
  nlohmann::json out = nlohmann::json::object();
  Xi xi = result.xi;
  EngineCli engine = cli.engine;
  if (!cli.estimate_range_offset.empty()) {
    const std::vector<double> grid = secondary_grid(cli.estimate_range_offset, dataset.frames.front().radar.range.offset_m);
    std::unique_ptr<CostFunction> current;
    const auto cost_at = [&](double offset_m) -> const CostFunction& {
      current = std::make_unique<CostFunction>(build_cost(with_range_offset(dataset, offset_m), engine));
      return *current;
    };
    const SecondaryCurve curve = search_secondary("range_offset_m", grid, cost_at, mount, xi, cli.calibration);
    cost = build_cost(with_range_offset(dataset, curve.estimate), engine);
    xi = curve.xi;
    out["range_offset_m"] = curve_json(curve);
    std::cout << "radar range offset: " << curve.estimate << " m (searched " << grid.front() << " .. " << grid.back() << ")\n";
  }
  if (!cli.estimate_time_offset.empty()) {
    const std::vector<double> grid = secondary_grid(cli.estimate_time_offset, cli.engine.time_offset_ms);
    const auto cost_at = [&](double offset_ms) -> const CostFunction& {
      cost.set_lidar_time_offset_s(offset_ms * 1e-3);
      return cost;
    };
    const SecondaryCurve curve = search_secondary("time_offset_ms", grid, cost_at, mount, xi, cli.calibration);
    cost.set_lidar_time_offset_s(curve.estimate * 1e-3);
    xi = curve.xi;
    out["time_offset_ms"] = curve_json(curve);
    std::cout << "LiDAR time offset: " << curve.estimate << " ms (searched " << grid.front() << " .. " << grid.back() << ")\n";
  }
  if (out.empty()) return out;
  // The multi-start again, around the incumbent: its starts are then comparable with each other
  // under the final cost (the reported uncertainty uses their spread).
  CalibrationResult final_result = calibrate(cost, mount, xi, cli.calibration);
  final_result.initial_xi = initial;
  final_result.objective_initial = cost.objective(T_from_xi(initial, mount));
  final_result.evaluations += result.evaluations;
  result = std::move(final_result);
  return out;
}

// The output folder exists and takes files; checked first, so a long search does not end in a
// write that fails.
void prepare_output_folder(const std::string& out_dir) {
  if (out_dir.empty()) throw InputError("--out", "an output folder must be named");
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) throw InputError(out_dir, "cannot create the output folder: " + error.message());
  check_output_writable((std::filesystem::path(out_dir) / "calibration.json").string());
}

void check_global_budget(const CalibrateCli& cli) {
  if (!cli.global) return;
  if (cli.global_options.grid_steps < 2 || cli.global_options.grid_steps > 1000 || cli.global_options.candidates < 1 ||
      cli.global_options.candidates > 10000)
    throw std::invalid_argument("--grid-steps must be 2 to 1000 and --candidates 1 to 10000");
  double grid = 1.0;
  for (int i = 0; i < 6; ++i)
    if (!cli.calibration.locked[i]) grid *= cli.global_options.grid_steps;
  announce_work("global search coarse grid", grid, -1.0, cli.budget);
}

int run_calibrate(CalibrateCli& cli) {
    cli.calibration.locked = parse_locked_parameters(cli.lock);
    cli.calibration.validate();
    cli.engine.resolve();
    if (cli.overlay_frame < 0) throw std::invalid_argument("--overlay-frame must not be negative");
    check_global_budget(cli);
    prepare_output_folder(cli.out_dir);
    const Dataset dataset = load_dataset(cli.dataset.root, cli.dataset.options());
    if (static_cast<std::size_t>(cli.overlay_frame) >= dataset.frames.size())
      throw std::invalid_argument("--overlay-frame " + std::to_string(cli.overlay_frame) + ": the dataset has " +
                                  std::to_string(dataset.frames.size()) + " frames (0 to " +
                                  std::to_string(dataset.frames.size() - 1) + ")");
    const MountRotation mount = cli.mount.empty() ? dataset.mount : mount_from_name(cli.mount);
    std::string init_source;
    const Xi initial = initial_guess(cli, dataset, mount, init_source);
    const auto start = std::chrono::steady_clock::now();
    CostFunction cost = build_cost(dataset, cli.engine);
    nlohmann::json global_json;
    CalibrationResult result = cli.global ? global_calibration(cost, mount, initial, cli, global_json)
                                          : calibrate(cost, mount, initial, cli.calibration);
    const nlohmann::json secondary = estimate_secondary_parameters(cli, dataset, mount, initial, cost, result);
    std::vector<int> free_parameters;
    for (int i = 0; i < 6; ++i)
      if (!cli.calibration.locked[i]) free_parameters.push_back(i);
    Uncertainty uncertainty = estimate_uncertainty(cost, mount, result.xi, free_parameters);
    std::optional<ProfileResult> profile;
    if (!cli.no_profile) {
      profile = profile_intervals(cost, mount, result.xi, result.objective, cli.calibration,
                                  profile_options_for(uncertainty, result.objective));
      result.evaluations += profile->evaluations;
      if (profile->found_better) {  // the multi-start missed a better point on the profile: take it
        result.xi = profile->better_xi;
        result.objective = profile->better_objective;
        uncertainty = estimate_uncertainty(cost, mount, result.xi, free_parameters);
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const ReportedUncertainty reported = report_uncertainty(result, uncertainty, profile ? &*profile : nullptr);
    const nlohmann::json out = result_json(cli, dataset, mount, result, cost, init_source, seconds, uncertainty, reported);
    const std::string path = (std::filesystem::path(cli.out_dir) / "calibration.json").string();
    nlohmann::json written = out;
    if (cli.global) written["global_search"] = global_json;
    if (!secondary.empty()) written["secondary_parameters"] = secondary;
    write_file_atomically(path, written.dump(2) + "\n");
    write_file_atomically((std::filesystem::path(cli.out_dir) / "T_radar_lidar.txt").string(),
                          format_boreas_transform(T_from_xi(result.xi, mount)));
    print_summary(out);
    std::cout << "wrote " << path << '\n';
    write_figures(cli, dataset, cost, mount, result);
    return 0;
}

void add_optimiser_options(CLI::App& command, CalibrationOptions& c) {
  command.add_option("--algorithm", c.algorithm, "bobyqa, sbplx, neldermead or cobyla")->capture_default_str();
  command.add_option("--max-evals", c.max_evaluations, "evaluation budget per start")->capture_default_str();
  command.add_option("--initial-step-deg", c.initial_step_deg, "NLopt's first step for angles [deg]")->capture_default_str();
  command.add_option("--initial-step-m", c.initial_step_m, "NLopt's first step for translations [m]")->capture_default_str();
  command.add_option("--starts", c.random_starts, "random starts besides the guess")->capture_default_str();
  command.add_option("--polish-rounds", c.polish_rounds,
                     "objectives other than phi: rounds of climbs from the best moved +-0.5 deg / 0.05 m per parameter")
      ->capture_default_str();
  command.add_flag("!--no-phi-stage", c.phi_stage,
                   "objectives other than phi: climb the configured objective directly, not from phi's optimum");
}

CommandRunner add_calibrate_command(CLI::App& app) {
  auto cli = std::make_shared<CalibrateCli>();
  CLI::App* command = app.add_subcommand("calibrate", "estimate T_radar_lidar from an initial guess");
  cli->dataset.add_to(*command);
  cli->engine.add_to(*command);
  CalibrationOptions& c = cli->calibration;
  auto* init = command->add_option("--init", cli->init_file, "initial guess file (our JSON or a Boreas 4x4 text)");
  command->add_option("--init-xi", cli->init_xi, "initial guess roll,pitch,yaw [deg],x,y,z [m]")->excludes(init);
  command->add_option("--lock", cli->lock, "parameters held at the guess, e.g. roll,pitch,z");
  command->add_option("--mount", cli->mount, "nominal mount rotation (default: the dataset's)");
  add_optimiser_options(*command, c);
  command->add_option("--bound-deg", c.bound_deg, "angle bounds around the guess [deg]")->capture_default_str();
  command->add_option("--bound-m", c.bound_m, "translation bounds around the guess [m]")->capture_default_str();
  command->add_option("--xtol-deg", c.xtol_deg, "angle tolerance [deg]")->capture_default_str();
  command->add_option("--xtol-m", c.xtol_m, "translation tolerance [m]")->capture_default_str();
  command->add_option("--seed", c.seed, "seed of the random starts")->capture_default_str();
  command->add_option("--out", cli->out_dir, "output folder")->capture_default_str();
  command->add_flag("--no-figures", cli->no_figures, "do not draw overlay.png (overlay.h5 is still written)");
  command->add_option("--overlay-frame", cli->overlay_frame, "frame shown in the overlay")->capture_default_str();
  command->add_option("--estimate-time-offset", cli->estimate_time_offset,
                      "also estimate the LiDAR time offset: RANGE_MS:STEP_MS around --lidar-time-offset-ms (driving data)");
  command->add_option("--estimate-range-offset", cli->estimate_range_offset,
                      "also estimate the radar range offset: RANGE_M:STEP_M around the dataset's");
  command->add_flag("--no-profile", cli->no_profile,
                    "skip the profile intervals of the reported uncertainty (faster; sigma then misses ridges)");
  command->add_flag("--global", cli->global, "multi-resolution global search over the bounds box instead of multi-start");
  command->add_option("--grid-steps", cli->global_options.grid_steps, "global: coarse grid samples per free parameter")
      ->capture_default_str();
  command->add_option("--candidates", cli->global_options.candidates, "global: distinct coarse maxima refined")
      ->capture_default_str();
  cli->budget.add_to(*command);
  return [cli]() { return run_calibrate(*cli); };
}

}  // namespace liraco::app
