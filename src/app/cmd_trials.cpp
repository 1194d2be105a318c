// liraco trials DATASET: N seeded random initial guesses, each calibrated; HDF5 and the
// paper's table (mean (std) error per parameter) with the success rate.
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "dataset_cli.hpp"
#include "engine_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/io/hdf5_file.hpp"
#include "liraco/search/trials.hpp"
#include "report_format.hpp"
#include "xi_source.hpp"

namespace liraco::app {
namespace {

struct TrialsCli {
  DatasetCli dataset;
  EngineCli engine;
  TrialsOptions trials;
  std::string reference = "truth";
  std::string lock;
  std::string mount;
  std::string out = "trials.h5";
};

void write_trials(const std::string& path, const TrialsCli& cli, const Dataset& dataset, const Xi& reference,
                  const TrialsResult& r) {
  const std::string partial = path + ".partial";
  {
    Hdf5File file = Hdf5File::create(partial);
    const std::size_t n = r.starts.size();
    auto write_matrix = [&](const std::string& name, const std::vector<Xi>& rows) {
      file.create_double_dataset(name, {n, 6});
      for (std::size_t i = 0; i < n; ++i) file.write_double_row(name, i, std::vector<double>(rows[i].begin(), rows[i].end()));
    };
    auto write_vector = [&](const std::string& name, const std::vector<double>& values) {
      file.create_double_dataset(name, {n});
      file.write_double_row(name, 0, values);
    };
    write_matrix("/start_xi", r.starts);
    write_matrix("/end_xi", r.ends);
    write_vector("/objective_start", r.objective_start);
    write_vector("/objective_end", r.objective_end);
    write_vector("/evaluations", std::vector<double>(r.evaluations.begin(), r.evaluations.end()));
    std::vector<double> success;
    for (bool s : r.success) success.push_back(s ? 1.0 : 0.0);
    write_vector("/success", success);
    file.set_attribute("/", "reference_xi", std::vector<double>(reference.begin(), reference.end()));
    file.set_attribute("/", "reference_source", cli.reference);
    file.set_attribute("/", "parameter_names", std::vector<std::string>(kXiNames.begin(), kXiNames.end()));
    file.set_attribute("/", "mount", dataset.mount.name);
    file.set_attribute("/", "dataset", dataset.root);
    file.set_attribute("/", "liraco_version", std::string(LIRACO_VERSION));
    file.set_attribute("/", "seed", static_cast<std::int64_t>(cli.trials.seed));
    file.set_attribute("/", "spread_deg", cli.trials.spread_deg);
    file.set_attribute("/", "spread_m", cli.trials.spread_m);
    file.set_attribute("/", "algorithm", cli.trials.calibration.algorithm);
    file.set_attribute("/", "random_starts", static_cast<std::int64_t>(cli.trials.calibration.random_starts));
    file.set_attribute("/", "restrainer", cli.engine.restrainer);
    file.set_attribute("/", "objective", std::string(cli.engine.cost.normalised ? "normalised" : "phi"));
    file.set_attribute("/", "success_tolerance",
                       std::vector<double>(cli.trials.success_tolerance.begin(), cli.trials.success_tolerance.end()));
    file.set_attribute("/", "locked", cli.lock.empty() ? std::string("none") : cli.lock);
  }
  std::filesystem::rename(partial, path);
}

void print_table(const TrialsCli& cli, const TrialsResult& r) {
  std::cout << "error against the reference over " << r.ends.size() << " trials, mean (std):\n" << std::fixed;
  for (int k = 0; k < 6; ++k) {
    std::cout << std::setw(10) << kXiNames[k] << std::setprecision(xi_param_is_angle(k) ? 3 : 4) << std::setw(10)
              << r.mean_error[k] << " (" << r.std_error[k] << ")";
    std::cout << (cli.trials.calibration.locked[k] ? "  locked" : "") << '\n';
  }
  std::cout << "success (|error| <= " << std::setprecision(2);
  for (int k = 0; k < 6; ++k) std::cout << (k ? ", " : "") << cli.trials.success_tolerance[k];
  std::cout << "): " << r.successes() << " of " << r.ends.size() << '\n';
}

}  // namespace

CommandRunner add_trials_command(CLI::App& app) {
  auto cli = std::make_shared<TrialsCli>();
  CLI::App* command = app.add_subcommand("trials", "calibrate from N seeded random initial guesses; HDF5 and a table");
  cli->dataset.add_to(*command);
  cli->engine.add_to(*command);
  TrialsOptions& t = cli->trials;
  command->add_option("--trials", t.trials, "number of initial guesses")->capture_default_str();
  command->add_option("--spread-deg", t.spread_deg, "guesses within reference +- this [deg]")->capture_default_str();
  command->add_option("--spread-m", t.spread_m, "guesses within reference +- this [m]")->capture_default_str();
  command->add_option("--seed", t.seed, "seed of the guesses and of each calibration's starts")->capture_default_str();
  command->add_option("--starts", t.calibration.random_starts, "random starts per calibration")->capture_default_str();
  command->add_option("--algorithm", t.calibration.algorithm)->capture_default_str();
  command->add_option("--max-evals", t.calibration.max_evaluations, "evaluation budget per start")->capture_default_str();
  command->add_option("--reference", cli->reference, "truth, a result FILE, or xi")->capture_default_str();
  command->add_option("--lock", cli->lock, "parameters held at the reference");
  command->add_option("--out", cli->out, "HDF5 file")->capture_default_str();
  return [cli]() {
    if (cli->trials.trials < 1) throw std::invalid_argument("--trials must be at least 1");
    cli->trials.calibration.locked = parse_locked_parameters(cli->lock);
    cli->trials.calibration.bound_deg = std::max(cli->trials.calibration.bound_deg, 2.0 * cli->trials.spread_deg);
    cli->trials.calibration.bound_m = std::max(cli->trials.calibration.bound_m, 2.0 * cli->trials.spread_m);
    cli->trials.calibration.validate();
    cli->engine.resolve();
    const Dataset dataset = load_dataset(cli->dataset.root, cli->dataset.options());
    const MountRotation mount = cli->mount.empty() ? dataset.mount : mount_from_name(cli->mount);
    const Xi reference = resolve_xi(cli->reference, dataset, mount);
    const CostFunction cost = build_cost(dataset, cli->engine);
    Progress progress("trials", static_cast<std::size_t>(cli->trials.trials));
    const TrialsResult result = run_trials(cost, mount, reference, cli->trials,
                                           [&progress](int done, int) { progress.update(static_cast<std::size_t>(done)); });
    progress.finish();
    write_trials(cli->out, *cli, dataset, reference, result);
    print_table(*cli, result);
    std::cout << "wrote " << cli->out << " (index " << cost.frames().front().index->name() << ", seed " << cli->trials.seed
              << ")\n";
    return 0;
  };
}

}  // namespace liraco::app
