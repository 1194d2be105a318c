// liraco compare DATASET --methods liraco,icp,tm,fmt --trials N: every method from the same
// seeded guesses; compare.h5 (every start and estimate) and compare.md (the paper's table).
#include <filesystem>
#include <iostream>
#include <sstream>

#include "baseline_cli.hpp"
#include "calibrate_cli.hpp"
#include "dataset_cli.hpp"
#include "engine_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/hdf5_file.hpp"
#include "liraco/io/pending_output.hpp"
#include "liraco/pipeline/compare.hpp"
#include "progress.hpp"
#include "xi_source.hpp"

namespace liraco::app {
namespace {

struct CompareCli {
  DatasetCli dataset;
  EngineCli engine;
  CompareOptions compare;
  std::string methods = "liraco,icp,tm,fmt";
  std::string reference = "truth";
  std::string lock;
  std::string mount;
  std::string out;
};

std::vector<std::string> split_methods(const std::string& text) {
  std::vector<std::string> methods;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');)
    if (!item.empty()) methods.push_back(item);
  return methods;
}

std::vector<double> row_of(const Xi& xi) { return {xi.begin(), xi.end()}; }

void write_hdf5(const std::string& path, const CompareCli& cli, const Dataset& dataset,
                const CompareResult& result) {
  PendingOutput output(path);
  Hdf5File file = Hdf5File::create_output(output);
  file.set_attribute("/", "dataset", dataset.root);
  file.set_attribute("/", "liraco_version", std::string(LIRACO_VERSION));
  file.set_attribute("/", "parameter_names", std::vector<std::string>(kXiNames.begin(), kXiNames.end()));
  file.set_attribute("/", "reference_xi", row_of(result.reference));
  file.set_attribute("/", "reference_source", cli.reference);
  file.set_attribute("/", "mount", dataset.mount.name);
  file.set_attribute("/", "seed", static_cast<std::int64_t>(cli.compare.seed));
  file.set_attribute("/", "spread_deg", cli.compare.spread_deg);
  file.set_attribute("/", "spread_m", cli.compare.spread_m);
  file.set_attribute("/", "methods", cli.compare.methods);
  const hsize_t trials = result.starts.size();
  file.create_double_dataset("/starts", {trials, 6});
  for (std::size_t t = 0; t < result.starts.size(); ++t)
    file.write_double_row("/starts", t, row_of(result.starts[t]));
  file.create_group("/methods");
  for (const MethodTrials& method : result.methods) {
    const std::string group = "/methods/" + method.method;
    file.create_group(group);
    std::vector<double> estimated;
    for (bool e : method.estimated) estimated.push_back(e ? 1.0 : 0.0);
    file.set_attribute(group, "estimated", estimated);
    file.set_attribute(group, "mean_xi", std::vector<double>(method.mean.begin(), method.mean.end()));
    file.set_attribute(group, "std_xi", std::vector<double>(method.std.begin(), method.std.end()));
    file.set_attribute(group, "mean_seconds", method.mean_seconds);
    file.create_double_dataset(group + "/ends", {trials, 6});
    for (std::size_t t = 0; t < method.ends.size(); ++t)
      file.write_double_row(group + "/ends", t, row_of(method.ends[t]));
    file.create_double_dataset(group + "/seconds", {trials});
    file.write_double_row(group + "/seconds", 0, method.seconds);
  }
  file.close();
  output.commit();
}

}  // namespace

CommandRunner add_compare_command(CLI::App& app) {
  auto cli = std::make_shared<CompareCli>();
  CLI::App* command = app.add_subcommand(
      "compare", "LiRaCo and the baselines from the same seeded guesses: HDF5 and the paper's table");
  cli->dataset.add_to(*command);
  cli->engine.add_to(*command);
  command->add_option("--methods", cli->methods, "comma-separated: liraco, icp, icp-plane, tm, fmt")
      ->capture_default_str();
  command->add_option("--trials", cli->compare.trials, "seeded initial guesses per method")
      ->capture_default_str();
  command->add_option("--spread-deg", cli->compare.spread_deg, "guesses within reference +- this [deg]")
      ->capture_default_str();
  command->add_option("--spread-m", cli->compare.spread_m, "guesses within reference +- this [m]")
      ->capture_default_str();
  command->add_option("--seed", cli->compare.seed, "seed of the guesses (and of liraco's starts)")
      ->capture_default_str();
  command
      ->add_option("--reference", cli->reference,
                   "the guesses' centre and the table's top row: truth, FILE or xi")
      ->capture_default_str();
  command->add_option("--lock", cli->lock, "parameters liraco holds at the guess");
  command->add_option("--mount", cli->mount, "nominal mount rotation (default: the dataset's)");
  cli->compare.liraco.profile = false;
  cli->compare.liraco.model_spread = false;
  add_optimiser_options(*command, cli->compare.liraco.calibration);
  add_baseline_options(*command, cli->compare.baseline, false);
  command->add_option("--out", cli->out, "output folder (compare.h5, compare.md)")->required();
  return [cli]() {
    cli->compare.methods = split_methods(cli->methods);
    check_compare_methods(cli->compare.methods);  // before anything is written
    if (cli->compare.trials < 1 || cli->compare.trials > 10000)
      throw std::invalid_argument("--trials must be 1 to 10000");
    if (!(cli->compare.spread_deg >= 0.0 && cli->compare.spread_deg <= 30.0 && cli->compare.spread_m >= 0.0 &&
          cli->compare.spread_m <= 10.0))
      throw std::invalid_argument("--spread-deg must be in [0, 30] and --spread-m in [0, 10]");
    check_baseline_options(cli->compare.baseline);
    cli->compare.liraco.calibration.locked = parse_locked_parameters(cli->lock);
    cli->compare.liraco.calibration.bound_deg =
        std::max(cli->compare.liraco.calibration.bound_deg, 2.0 * cli->compare.spread_deg);
    cli->compare.liraco.calibration.bound_m =
        std::max(cli->compare.liraco.calibration.bound_m, 2.0 * cli->compare.spread_m);
    cli->compare.liraco.validate();
    cli->engine.resolve();
    create_output_folder(cli->out);
    const std::string h5 = (std::filesystem::path(cli->out) / "compare.h5").string();
    const std::string md = (std::filesystem::path(cli->out) / "compare.md").string();
    check_output_writable(h5);
    check_output_writable(md);
    const Dataset dataset = load_dataset(cli->dataset.root, cli->dataset.options(cli->engine.prepare.occupancy));
    const MountRotation mount = cli->mount.empty() ? dataset.mount : mount_from_name(cli->mount);
    const Xi reference = resolve_xi(cli->reference, dataset, mount);
    Progress progress("compare", 0);
    const CompareResult result =
        run_compare(dataset, cli->engine, mount, reference, cli->compare, [&](int done, int total) {
          progress.set_total(static_cast<std::size_t>(total));
          progress.update(static_cast<std::size_t>(done));
        });
    progress.finish();
    write_hdf5(h5, *cli, dataset, result);
    std::ostringstream text;
    text << "# Comparison on " << dataset.root << "\n\n"
         << result.starts.size() << " seeded guesses (seed " << cli->compare.seed << ") within +-"
         << cli->compare.spread_deg << " deg / +-" << cli->compare.spread_m << " m of the " << cli->reference
         << "; mean (std) of each method's estimates, '-' where it cannot estimate the parameter (it stays "
            "at the guess), "
            "the mean closest to the reference in bold.\n\n"
         << compare_table_markdown(result, cli->reference) << "\nliraco " << LIRACO_VERSION
         << "; every start and estimate in " << h5 << "; analysis/compare.py draws them.\n";
    write_file_atomically(md, text.str());
    std::cout << compare_table_markdown(result, cli->reference) << "wrote " << h5 << " and " << md << '\n';
    return 0;
  };
}

}  // namespace liraco::app
