// liraco calibrate DATASET: estimate T_radar_lidar from an initial guess.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <iomanip>
#include <sstream>
#include <iostream>

#include "analysis_scripts.hpp"
#include "calibrate_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/io/extrinsic_file.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/landscape_checkpoint.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/pipeline/overlay_export.hpp"
#include "liraco/pipeline/calibrate_dataset.hpp"
#include "liraco/pipeline/calibration_record.hpp"
#include "liraco/pipeline/certificate_file.hpp"
#include "liraco/search/calibration.hpp"
#include "liraco/search/profile_uncertainty.hpp"
#include "liraco/search/reported_uncertainty.hpp"
#include "liraco/search/secondary_search.hpp"
#include "liraco/search/uncertainty.hpp"
#include "liraco/io/pending_output.hpp"
#include "landscape_metadata.hpp"
#include "processes.hpp"
#include "progress.hpp"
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

nlohmann::json result_json(const CalibrateCli& cli, const Dataset& dataset, const MountRotation& mount,
                           const DatasetCalibration& calibration, const PipelineSettings& settings,
                           const std::string& init_source) {
  nlohmann::json reading = {{"engine", cli.engine.to_json()},
                            {"pairing", cli.dataset.pairing},
                            {"lidar_stamp", spin_stamp_name(dataset.layout.lidar.stamp_in_spin)},
                            {"lidar_spin_rate_hz", dataset.layout.lidar.spin_rate_hz},
                            {"layout_source", dataset.layout_source}};
  return calibration_record(dataset, mount, calibration, settings, init_source, reading);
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
  bool any_poor = false, any_model_bias = false;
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
    if (poor) {
      const std::string source = per[name]["limited_by"].get<std::string>();
      any_model_bias = any_model_bias || source == "sensor model";
      std::cout << "  POORLY CONSTRAINED (" << source << ")";
    }
    std::cout << '\n';
  }
  if (out.contains("height_refinement")) {
    const auto& h = out["height_refinement"];
    if (h.contains("skipped")) {
      std::cout << "heights: the search's own roll, pitch and t_z (no echo refinement: "
                << h["skipped"].get<std::string>() << ")\n";
    } else {
      std::cout << "heights: roll, pitch and t_z refined on the echo objective from the search's";
      for (const auto& name : h["parameters"]) {
        const int k = xi_param_from_name(name.get<std::string>());
        std::cout << ' ' << name.get<std::string>() << ' ' << h["search_xi"][k].get<double>();
      }
      std::cout << " (" << h["sweeps"].get<std::size_t>() << " sweeps; --no-height-refinement keeps those)\n";
    }
  }
  if (out.contains("prior")) {
    const auto& prior = out["prior"];
    std::cout << "prior (estimate = MAP): per parameter, moved by the data (guess -> data's estimate), by the prior "
                 "(-> MAP), and sigma from the data alone -> with the prior\n";
    for (const char* name : kXiNames) {
      if (!per.contains(name)) continue;
      const auto text = [](const nlohmann::json& v) {
        std::ostringstream s;
        s << std::fixed << std::setprecision(4);
        if (v.is_number()) s << v.get<double>(); else s << v.get<std::string>();
        return s.str();
      };
      std::cout << std::setw(10) << name << std::setw(12) << text(prior["moved_by_data"][name]) << std::setw(12)
                << text(prior["moved_by_prior"][name]) << std::setw(12) << text(prior["data_sigma"][name]) << " ->"
                << std::setw(10) << text(prior["map_sigma"][name])
                << (prior["given"].contains(name) ? "  (prior given)" : "") << '\n';
    }
  }
  if (any_poor)
    std::cout << "warning: the parameters marked POORLY CONSTRAINED are not determined by this data (resampling the "
                 "sweeps, plausible variants of the sensor model or equally good optima disagree by more than 0.3 deg / "
                 "0.05 m); do not use them as estimates: lock them (--lock) or give a --prior at CAD values, or add data.\n";
  if (any_model_bias)
    std::cout << "note: where the sensor model limits sigma, the alternative radar / LiDAR models put the optimum "
                 "apart: a bias of the model, which more data of the same kind does not remove (a --prior or --lock "
                 "does).\n";
  print_extrinsic("estimate T_radar_lidar", out["estimate"]);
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
  write_overlay_file(overlay, read_frame(dataset, k).radar, cost.frames()[prepared], cli.engine.prepare.occupancy,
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

// The six 1-D curves around the estimate at the paper's spans (the convexity figure), beside
// calibration.json, for `liraco report`.
void write_curves(const CalibrateCli& cli, const Dataset& dataset, const CostFunction& cost, const MountRotation& mount,
                  const CalibrationResult& result) {
  if (cli.no_curves) return;
  LandscapeSpec spec;
  spec.centre = result.xi;
  spec.mount = mount;
  spec.centre_time_offset_ms = cli.engine.time_offset_ms;
  add_curves(spec, {0, 1, 2, 3, 4, 5}, kPaperCurveRangeDeg, kPaperCurveStepDeg, kPaperCurveRangeM, kPaperCurveStepM);
  const std::string path = (std::filesystem::path(cli.out_dir) / "landscape.h5").string();
  Progress progress("curves around the estimate", 0);
  const LandscapeRunInfo info =
      run_landscape(cost, spec, landscape_metadata(dataset, cli.engine, cli.dataset.pairing, cost, "estimate"), path,
                    progress.callback());
  progress.finish();
  std::cout << "wrote " << path << " (six 1-D curves around the estimate, " << info.evaluations << " evaluations)\n";
}

void print_certificate(const nlohmann::json& out) {
  if (!out.contains("certificate")) return;
  const auto& c = out["certificate"];
  std::cout << std::defaultfloat << std::setprecision(4) << "certificate: " << (c["certified"].get<bool>() ? "certified" : "NOT certified")
            << ", gap " << 100.0 * c["gap"].get<double>() << "% (target " << 100.0 * c["target_gap"].get<double>()
            << "%, " << c["stop_reason"].get<std::string>() << "), " << c["boxes"] << " boxes, " << c["evaluations"]
            << " evaluations, " << c["regions"].size() << " near-optimal region(s); the search's optimum is within "
            << 100.0 * c["search_shortfall"].get<double>() << "% below the best found and "
            << 100.0 * c["search_gap"].get<double>() << "% below the upper bound"
            << (c["adopted"].get<bool>() ? " (the better point found is the estimate)" : "") << '\n';
}

}  // namespace

void print_secondary(const char* label, const std::optional<SecondaryCurve>& curve, const char* unit) {
  if (curve)
    std::cout << label << curve->estimate << ' ' << unit << " (searched " << curve->values.front() << " .. "
              << curve->values.back() << ")\n";
}

PipelineSettings pipeline_settings(const CalibrateCli& cli, Progress& progress) {
  PipelineSettings settings;
  settings.calibration = cli.calibration;
  settings.global = cli.global;
  settings.global_options = cli.global_options;
  settings.farm = &process_farm();
  settings.profile = !cli.no_profile;
  settings.model_spread = !cli.no_model_spread;
  settings.refine_heights = !cli.no_height_refinement;
  settings.antenna_tilt_sigma_deg = cli.antenna_tilt_sigma_deg;
  settings.echo = cli.echo;
  if (!cli.prior.empty()) settings.prior = parse_prior(cli.prior);
  settings.range_offset_grid = cli.estimate_range_offset;
  settings.time_offset_grid = cli.estimate_time_offset;
  settings.progress = progress.callback();
  // One line a stage on stderr (the root's alone under mpirun), so a long calibration shows it is alive.
  settings.stage = [start = std::chrono::steady_clock::now(), root = is_root_process()](const std::string& stage) {
    if (!root) return;
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "calibrate: %s (%s elapsed)\n", stage.c_str(), Progress::duration(elapsed_s).c_str());
  };
  settings.certify = cli.certify.resolve();
  if (settings.certify) settings.certify_progress = certify_progress();
  return settings;
}

// The output folder can be made and takes files; checked first, so a long search does not end
// in a write that fails. The folders the probe makes are removed again, so a run that fails
// later leaves nothing behind.
void probe_output_folder(const std::string& out_dir, bool curves, bool certify) {
  if (out_dir.empty()) throw InputError("--out", "an output folder must be named");
  std::error_code error;
  std::filesystem::path first_made;
  for (std::filesystem::path p = std::filesystem::absolute(out_dir, error); !p.empty() && !std::filesystem::exists(p, error);
       p = p.parent_path()) {
    first_made = p;
    if (p == p.parent_path()) break;
  }
  std::filesystem::create_directories(out_dir, error);
  if (error) throw InputError(out_dir, "cannot create the output folder: " + error.message());
  try {
    check_output_writable((std::filesystem::path(out_dir) / "calibration.json").string());
    if (certify) check_output_writable((std::filesystem::path(out_dir) / "certify.h5").string());
    if (curves) {
      const std::string landscape = (std::filesystem::path(out_dir) / "landscape.h5").string();
      check_output_writable(landscape);
      check_checkpoint_path(landscape + ".partial");
    }
  } catch (const InputError&) {
    if (!first_made.empty()) std::filesystem::remove_all(first_made, error);
    throw;
  }
  if (!first_made.empty()) std::filesystem::remove_all(first_made, error);
}

void check_global_budget(const CalibrateCli& cli) {
  if (!cli.global) return;
  double grid = 1.0;
  for (int i = 0; i < 6; ++i)
    if (!cli.calibration.locked[i]) grid *= cli.global_options.grid_steps;
  announce_work("global search coarse grid", grid, -1.0, cli.budget);
}

int run_calibrate(CalibrateCli& cli) {
    if (process_count() > 1 && !cli.global)
      throw std::invalid_argument("calibrate spreads across MPI ranks only with --global (the multi-start would run whole on "
                                  "every rank): add --global or run without mpirun");
    cli.calibration.locked = parse_locked_parameters(cli.lock);
    cli.calibration.validate();
    cli.engine.resolve();
    if (cli.overlay_frame < 0) throw std::invalid_argument("--overlay-frame must not be negative");
    Progress progress("global search", 0);
    const PipelineSettings settings = pipeline_settings(cli, progress);
    settings.validate_with(cli.engine);
    check_global_budget(cli);
    // Under mpirun the ranks share the global search; the root alone writes (docs/scale-out.md).
    const bool root = is_root_process();
    if (root) probe_output_folder(cli.out_dir, !cli.no_curves, cli.certify.certify);
    const Dataset dataset = load_dataset(cli.dataset.root, cli.dataset.options(cli.engine.prepare.occupancy));
    if (static_cast<std::size_t>(cli.overlay_frame) >= dataset.frames.size())
      throw std::invalid_argument("--overlay-frame " + std::to_string(cli.overlay_frame) + ": the dataset has " +
                                  std::to_string(dataset.frames.size()) + " frames (0 to " +
                                  std::to_string(dataset.frames.size() - 1) + ")");
    const MountRotation mount = cli.mount.empty() ? dataset.mount : mount_from_name(cli.mount);
    std::string init_source;
    const Xi initial = initial_guess(cli, dataset, mount, init_source);
    const DatasetCalibration calibration = calibrate_dataset(dataset, cli.engine, mount, initial, settings);
    if (!root) return 0;
    if (cli.global) progress.finish();
    static_cast<EngineSettings&>(cli.engine) = calibration.engine;  // the decisions, for the record
    print_secondary("radar range offset: ", calibration.report.range_offset_m, "m");
    print_secondary("LiDAR time offset: ", calibration.report.time_offset_ms, "ms");
    if (const auto& seen = calibration.report.time_offset_observability; seen && !seen->observable())
      std::cout << "LiDAR time offset: not searched (" << seen->reason() << "); kept at "
                << calibration.engine.cost.lidar_time_offset_s * 1e3 << " ms\n";
    const CalibrationResult& result = calibration.report.result;
    const nlohmann::json out = result_json(cli, dataset, mount, calibration, settings, init_source);
    std::filesystem::create_directories(cli.out_dir);
    const std::string path = (std::filesystem::path(cli.out_dir) / "calibration.json").string();
    write_file_atomically(path, out.dump(2) + "\n");
    write_file_atomically((std::filesystem::path(cli.out_dir) / "T_radar_lidar.txt").string(),
                          format_boreas_transform(T_from_xi(result.xi, mount)));
    if (calibration.report.certified) {
      const std::string certify_path = (std::filesystem::path(cli.out_dir) / "certify.h5").string();
      write_certificate_file(certify_path, calibration.report.certified->certificate);
      std::cout << "wrote " << certify_path << '\n';
    }
    print_summary(out);
    print_certificate(out);
    std::cout << "wrote " << path << '\n';
    write_curves(cli, dataset, calibration.cost, mount, result);
    write_figures(cli, dataset, calibration.cost, mount, result);
    return 0;
}

void add_echo_options(CLI::App& command, EchoOptions& echo) {
  command
      .add_option("--echo-cell-bins", echo.bins_per_cell,
                  "the echo objective's range cell in radar bins (the radar's range spread and the LiDAR's "
                  "sampling along range)")
      ->check(CLI::Range(1, EchoOptions::kMaxBinsPerCell))
      ->capture_default_str();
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
  cli->dataset.add_streaming_to(*command);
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
  command->add_flag("--no-curves", cli->no_curves,
                    "do not write landscape.h5 (the six 1-D curves around the estimate, +-5 deg / +-2 m)");
  command->add_option("--overlay-frame", cli->overlay_frame, "frame shown in the overlay")->capture_default_str();
  command->add_option("--estimate-time-offset", cli->estimate_time_offset,
                      "also estimate the LiDAR time offset: RANGE_MS:STEP_MS around --lidar-time-offset-ms (driving data)");
  command->add_option("--estimate-range-offset", cli->estimate_range_offset,
                      "also estimate the radar range offset: RANGE_M:STEP_M around the dataset's");
  command->add_flag("--no-profile", cli->no_profile,
                    "skip the profile intervals (faster; a better point on them is not adopted)");
  command->add_option("--prior", cli->prior,
                      "Gaussian prior NAME=VALUE:SIGMA,... (deg / m, e.g. roll=0:1,pitch=0:1,z=0.21:0.05): the estimate "
                      "becomes the MAP with it, and the output says how far the data and the prior moved each parameter");
  command->add_option("--antenna-tilt-sigma", cli->antenna_tilt_sigma_deg,
                      "the radar antenna's unknown tilt in its housing, a standard deviation [deg] (0.29: uniform over "
                      "+-0.5 deg; 0 when known level): t_z's sigma takes it at the scoring points' range, the height "
                      "refinement's from fits with the beam tilted by it")
      ->capture_default_str();
  command->add_flag("--no-model-spread", cli->no_model_spread,
                    "leave the alternative sensor models' optima out of sigma (faster; sigma then misses the model's bias)");
  add_echo_options(*command, cli->echo);
  command->add_flag(
      "--no-height-refinement", cli->no_height_refinement,
      "keep the objective's own roll, pitch and t_z: no refinement on the echo objective (docs/design.md)");
  command->add_flag("--global", cli->global, "multi-resolution global search over the bounds box instead of multi-start");
  command->add_option("--grid-steps", cli->global_options.grid_steps, "global: coarse grid samples per free parameter")
      ->capture_default_str();
  command->add_option("--candidates", cli->global_options.candidates, "global: distinct coarse maxima refined")
      ->capture_default_str();
  cli->certify.add_to(*command);
  cli->budget.add_to(*command);
  return [cli]() { return run_calibrate(*cli); };
}

}  // namespace liraco::app
