// liraco trials DATASET: N seeded random initial guesses, each calibrated; HDF5 and the
// paper's table (mean (std) error per parameter) with the success rate.
#include <filesystem>
#include <limits>
#include <sstream>
#include <iomanip>
#include <iostream>
#include <optional>

#include "calibrate_cli.hpp"
#include "dataset_cli.hpp"
#include "engine_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/io/hdf5_file.hpp"
#include "liraco/pipeline/calibrate_dataset.hpp"
#include "liraco/pipeline/model_variants.hpp"
#include "liraco/pipeline/trials.hpp"
#include "liraco/io/pending_output.hpp"
#include "processes.hpp"
#include "progress.hpp"
#include "report_format.hpp"
#include "liraco/cost/cost_fingerprint.hpp"
#include "run_digest.hpp"
#include "trials_output.hpp"
#include "work_budget.hpp"
#include "xi_source.hpp"

namespace liraco::app {
namespace {

constexpr int kUnforcedTrials = 100000;

struct TrialsCli {
  DatasetCli dataset;
  EngineCli engine;
  TrialsOptions trials;
  std::string reference = "truth";
  std::string lock;
  std::string tolerance = "0.3,0.3,0.1,0.03,0.03,0.05";
  std::string mount;
  std::string out = "trials.h5";
  std::string experiment = "guesses";
  std::string thresholds = "30:60,50:80,70:100";
  bool no_model_spread = false;
  bool no_height_refinement = false;
  EchoOptions echo;
  std::string prior;
  CertifyCli certify;
  WorkBudget budget;
};

// Six comma-separated tolerances; "inf" for a parameter that does not decide success.
std::array<double, 6> parse_tolerance(const std::string& text) {
  std::array<double, 6> out{};
  std::stringstream stream(text);
  std::string item;
  int k = 0;
  while (std::getline(stream, item, ',')) {
    if (k >= 6) break;
    double value = 0.0;
    try {
      value = item == "inf" ? std::numeric_limits<double>::infinity() : std::stod(item);
    } catch (const std::exception&) {
      throw std::invalid_argument("--tolerance: '" + item + "' is not a number");
    }
    if (!(value > 0.0)) throw std::invalid_argument("--tolerance: each value must be positive");
    out[k++] = value;
  }
  if (k != 6 || stream.rdbuf()->in_avail() > 0) throw std::invalid_argument("--tolerance needs six values");
  return out;
}

// "30:60,50:80" -> {(30, 60), (50, 80)}.
std::vector<std::pair<double, double>> parse_threshold_pairs(const std::string& text) {
  std::vector<std::pair<double, double>> pairs;
  std::stringstream stream(text);
  std::string pair;
  while (std::getline(stream, pair, ',')) {
    const auto colon = pair.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument(pair);
      pairs.push_back({std::stod(pair.substr(0, colon)), std::stod(pair.substr(colon + 1))});
    } catch (const std::exception&) {
      throw std::invalid_argument("--thresholds: '" + pair + "' must be V_th:W_th");
    }
  }
  if (pairs.empty()) throw std::invalid_argument("--thresholds: give at least one V_th:W_th pair");
  return pairs;
}

void write_settings(Hdf5File& file, const TrialsCli& cli, const Dataset& dataset, const Xi& reference) {
  file.set_attribute("/", "experiment", cli.experiment);
  file.set_attribute("/", "reference_xi", std::vector<double>(reference.begin(), reference.end()));
  file.set_attribute("/", "reference_source", cli.reference);
  file.set_attribute("/", "parameter_names", std::vector<std::string>(kXiNames.begin(), kXiNames.end()));
  file.set_attribute("/", "mount", dataset.mount.name);
  file.set_attribute("/", "dataset", dataset.root);
  file.set_attribute("/", "liraco_version", std::string(LIRACO_VERSION));
  file.set_attribute("/", "seed", static_cast<std::int64_t>(cli.trials.seed));
  file.set_attribute("/", "trials", static_cast<std::int64_t>(cli.trials.trials));
  file.set_attribute("/", "spread_deg", cli.trials.spread_deg);
  file.set_attribute("/", "spread_m", cli.trials.spread_m);
  file.set_attribute("/", "algorithm", cli.trials.calibration.algorithm);
  file.set_attribute("/", "random_starts", static_cast<std::int64_t>(cli.trials.calibration.random_starts));
  file.set_attribute("/", "restrainer", cli.engine.restrainer);
  file.set_attribute("/", "objective", std::string(objective_name(cli.engine.cost.objective)));
  file.set_attribute("/", "coverage_saturation", cli.engine.cost.coverage.saturation_weight);
  file.set_attribute("/", "false_alarm_weight", cli.engine.cost.coverage.false_alarm_weight);
  file.set_attribute("/", "phi_stage", static_cast<std::int64_t>(cli.trials.calibration.phi_stage));
  file.set_attribute("/", "polish_rounds", static_cast<std::int64_t>(cli.trials.calibration.polish_rounds));
  file.set_attribute("/", "v_threshold", cli.engine.prepare.occupancy.v_threshold);
  file.set_attribute("/", "w_threshold", cli.engine.prepare.occupancy.w_threshold);
  file.set_attribute("/", "success_tolerance",
                     std::vector<double>(cli.trials.success_tolerance.begin(), cli.trials.success_tolerance.end()));
  file.set_attribute("/", "locked", cli.lock.empty() ? std::string("none") : cli.lock);
  file.set_attribute("/", "height_refinement", static_cast<std::int64_t>(!cli.no_height_refinement));
  file.set_attribute("/", "antenna_tilt_sigma_deg", cli.trials.antenna_tilt_sigma_deg);
  file.set_attribute("/", "echo_cell_bins", static_cast<std::int64_t>(cli.echo.bins_per_cell));
}

// Six 1-D curves of the cost around the reference (+-5 deg, +-1 m, 41 samples each).
void write_curves(Hdf5File& file, const std::string& group, const CostFunction& cost, const MountRotation& mount,
                  const Xi& reference) {
  file.create_group(group + "/curves");
  for (int k = 0; k < 6; ++k) {
    std::vector<double> axis, phi;
    for (int s = -20; s <= 20; ++s) {
      Xi xi = reference;
      xi[k] += s * (xi_param_is_angle(k) ? 0.25 : 0.05);
      axis.push_back(xi[k]);
      phi.push_back(cost.evaluate(T_from_xi(xi, mount)).phi);
    }
    const std::string base = group + "/curves/" + kXiNames[k];
    file.create_group(base);
    file.create_double_dataset(base + "/axis0", {axis.size()});
    file.write_double_row(base + "/axis0", 0, axis);
    file.create_double_dataset(base + "/phi", {phi.size()});
    file.write_double_row(base + "/phi", 0, phi);
  }
}

void print_table(const TrialsCli& cli, const TrialsResult& r) {
  std::cout << "error against the reference over " << r.ends.size()
            << " trials, mean (std); the sigma calibrate reported (median, root mean square of the finite ones) and\n"
            << "how many trials lie within twice their own sigma of the mean error, and of the reference:\n" << std::fixed;
  for (int k = 0; k < 6; ++k) {
    std::cout << std::setw(10) << kXiNames[k] << std::setprecision(xi_param_is_angle(k) ? 3 : 4) << std::setw(10)
              << r.mean_error[k] << " (" << r.std_error[k] << ")";
    if (!r.reported_sigma.empty() && !cli.trials.calibration.locked[k])
      std::cout << "  sigma " << r.median_reported_sigma[k] << ", rms " << r.rms_reported_sigma[k] << ", "
                << r.within_two_sigma[k] << " / " << r.truth_within_two_sigma[k] << " of " << r.ends.size() << " within 2 sigma";
    std::cout << (cli.trials.calibration.locked[k] ? "  locked" : "") << '\n';
  }
  std::cout << "success (|error| <= " << std::setprecision(2);
  for (int k = 0; k < 6; ++k) std::cout << (k ? ", " : "") << cli.trials.success_tolerance[k];
  std::cout << "): " << r.successes() << " of " << r.ends.size() << '\n';
  if (!r.certified_gap.empty()) {
    double widest = 0.0, shortfall = 0.0;
    for (double gap : r.certified_gap) widest = std::max(widest, gap);
    for (double s : r.search_shortfall) shortfall = std::max(shortfall, s);
    std::cout << "certified (phi's branch-and-bound, gaps up to " << std::setprecision(3) << 100.0 * widest
              << "%): the search was already at the certified optimum in " << r.searches_within_gap() << " of "
              << r.ends.size() << " trials (its end at most " << 100.0 * shortfall << "% below the best found)\n";
  }
}

}  // namespace

CommandRunner add_trials_command(CLI::App& app) {
  auto cli = std::make_shared<TrialsCli>();
  CLI::App* command = app.add_subcommand("trials", "calibrate from N seeded random initial guesses; HDF5 and a table");
  cli->dataset.add_to(*command);
  cli->dataset.add_streaming_to(*command);
  cli->engine.add_to(*command);
  TrialsOptions& t = cli->trials;
  command->add_option("--trials", t.trials, "number of initial guesses")->capture_default_str();
  command->add_option("--spread-deg", t.spread_deg, "guesses within reference +- this [deg]")->capture_default_str();
  command->add_option("--spread-m", t.spread_m, "guesses within reference +- this [m]")->capture_default_str();
  command->add_option("--seed", t.seed, "seed of the guesses and of each calibration's starts")->capture_default_str();
  add_optimiser_options(*command, t.calibration);
  cli->certify.add_to(*command);
  command->add_option("--reference", cli->reference, "truth, a result FILE, or xi")->capture_default_str();
  command->add_option("--lock", cli->lock, "parameters held at the reference");
  command->add_flag("!--no-profile", t.profile, "skip the profile intervals (faster; a better point on them is not adopted)");
  command->add_option("--prior", cli->prior, "Gaussian prior NAME=VALUE:SIGMA,... as calibrate --prior (deg / m)");
  command->add_option("--antenna-tilt-sigma", t.antenna_tilt_sigma_deg, "as calibrate --antenna-tilt-sigma [deg]")
      ->capture_default_str();
  add_echo_options(*command, cli->echo);
  command->add_flag("--no-height-refinement", cli->no_height_refinement,
                    "keep the objective's own roll, pitch and t_z (no refinement on the echo objective)");
  command->add_flag("--no-model-spread", cli->no_model_spread,
                    "leave the alternative sensor models' optima out of each trial's sigma (faster; sigma then misses "
                    "the model's bias)");
  command->add_option("--tolerance", cli->tolerance,
                      "success: |error| within these roll,pitch,yaw [deg],x,y,z [m]; 'inf' ignores one")
      ->capture_default_str();
  command->add_option("--out", cli->out, "HDF5 file")->capture_default_str();
  command->add_option("--experiment", cli->experiment,
                      "guesses (random initial guesses), noise (the LiDAR cloud moved by a random transform) or "
                      "thresholds (guesses for each V_th:W_th pair, with cost curves)")
      ->capture_default_str();
  command->add_option("--thresholds", cli->thresholds, "V_th:W_th pairs for the thresholds experiment")->capture_default_str();
  cli->budget.add_to(*command);
  return [cli, command]() {
    if (cli->trials.trials < 1) throw std::invalid_argument("--trials must be at least 1");
    if (cli->trials.trials > kUnforcedTrials && !cli->budget.force)
      throw std::invalid_argument("--trials " + std::to_string(cli->trials.trials) + ": beyond 100000 trials; give --force to run them anyway");
    const bool root = is_root_process();  // under mpirun the root alone writes and prints
    if (root) {
      check_output_writable(cli->out);
      check_checkpoint_path(cli->out + ".partial");  // a link there is refused before any work
    }
    if (cli->experiment != "guesses" && cli->experiment != "noise" && cli->experiment != "thresholds")
      throw std::invalid_argument("--experiment: guesses, noise or thresholds");
    if (!cli->prior.empty()) cli->trials.prior = parse_prior(cli->prior);
    cli->trials.certify = cli->certify.resolve();
    if (cli->trials.certify) {
      PipelineSettings check;
      check.certify = cli->trials.certify;
      check.validate_with(cli->engine);
    }
    check_antenna_tilt_sigma(cli->trials.antenna_tilt_sigma_deg);
    cli->trials.calibration.locked = parse_locked_parameters(cli->lock);
    cli->trials.success_tolerance = parse_tolerance(cli->tolerance);
    cli->trials.calibration.bound_deg = std::max(cli->trials.calibration.bound_deg, 2.0 * cli->trials.spread_deg);
    cli->trials.calibration.bound_m = std::max(cli->trials.calibration.bound_m, 2.0 * cli->trials.spread_m);
    cli->trials.calibration.validate();
    cli->engine.resolve();
    const Dataset dataset = load_dataset(cli->dataset.root, cli->dataset.options(cli->engine.prepare.occupancy));
    const MountRotation mount = cli->mount.empty() ? dataset.mount : mount_from_name(cli->mount);
    const Xi reference = resolve_xi(cli->reference, dataset, mount);
    Progress progress("trials", 0);
    auto on_trial = [&progress](int done, int total) {
      progress.set_total(static_cast<std::size_t>(total));
      progress.update(static_cast<std::size_t>(done));
    };
    std::optional<PendingOutput> output;
    std::optional<Hdf5File> file;
    if (root) {
      output.emplace(cli->out);
      file.emplace(Hdf5File::create_output(*output));
      write_settings(*file, *cli, dataset, reference);
    }
    // Finished trials go to OUT.partial (on the root) as they come back; a rerun of the same
    // command resumes them. Opened with the first cost: its value at the reference keys the data.
    std::optional<TaskCheckpoint> checkpoint;
    const auto resume_at = [&](const CostFunction& cost, std::size_t section) -> TrialsResume {
      if (!root) return {};
      if (!checkpoint) {
        checkpoint.emplace(cli->out + ".partial", run_digest(*command, cost_fingerprint(cost, T_from_xi(reference, mount))));
        if (checkpoint->resumed_count() > 0)
          std::cout << "trials: " << checkpoint->resumed_count() << " finished trials resumed from " << checkpoint->path() << '\n';
      }
      return {&*checkpoint, section};
    };
    std::string index_name;
    std::size_t section = 0;
    if (cli->experiment == "thresholds") {
      if (root) file->create_group("/thresholds");
      for (const auto& [v, w] : parse_threshold_pairs(cli->thresholds)) {
        EngineCli engine = cli->engine;
        engine.prepare.occupancy.v_threshold = v;
        engine.prepare.occupancy.w_threshold = w;
        const CostFunction cost = build_cost(dataset, engine);
        index_name = cost.frames().front().index_name();
        TrialsOptions options = cli->trials;
        const ModelVariants variants = model_variants_of(dataset, engine);
        if (!cli->no_model_spread) options.model_variants = &variants;
        std::optional<EchoCorrelation> echo;
        if (!cli->no_height_refinement)
          echo = echo_objective_of(dataset, engine, options.calibration.locked, cli->echo);
        options.echo_objective = echo ? &*echo : nullptr;
        const TrialsResult result =
            run_trials(cost, mount, reference, options, on_trial, process_farm(), resume_at(cost, section++));
        if (!root) continue;
        std::ostringstream group;
        group << "/thresholds/v" << v << "_w" << w;
        file->create_group(group.str());
        write_trials_result(*file, group.str(), result);
        file->set_attribute(group.str(), "v_threshold", v);
        file->set_attribute(group.str(), "w_threshold", w);
        write_curves(*file, group.str(), cost, mount, reference);
        progress.finish();
        std::cout << std::defaultfloat << "V_th " << v << ", W_th " << w << ":\n";
        print_table(*cli, result);
      }
    } else {
      const CostFunction cost = build_cost(dataset, cli->engine);
      index_name = cost.frames().front().index_name();
      TrialsOptions options = cli->trials;
      const ModelVariants variants = model_variants_of(dataset, cli->engine);
      if (!cli->no_model_spread) options.model_variants = &variants;
      // The noise experiment moves the clouds; the echo objective holds them as recorded.
      std::optional<EchoCorrelation> echo;
      if (!cli->no_height_refinement && cli->experiment != "noise")
        echo = echo_objective_of(dataset, cli->engine, options.calibration.locked, cli->echo);
      options.echo_objective = echo ? &*echo : nullptr;
      const TrialsResume resume = resume_at(cost, section);
      const TrialsResult result = cli->experiment == "noise"
                                      ? run_noise_trials(cost, mount, reference, options, on_trial, process_farm(), resume)
                                      : run_trials(cost, mount, reference, options, on_trial, process_farm(), resume);
      if (!root) return 0;
      write_trials_result(*file, "", result);
      progress.finish();
      print_table(*cli, result);
    }
    if (!root) return 0;
    file->close();
    output->commit();
    if (checkpoint) checkpoint->remove();
    std::cout << "wrote " << cli->out << " (" << cli->experiment << " experiment, index " << index_name << ", seed "
              << cli->trials.seed << ")\n";
    return 0;
  };
}

}  // namespace liraco::app
