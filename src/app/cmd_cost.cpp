// liraco cost DATASET --xi ...: phi and the contained point count at one parameter vector.
#include <iomanip>
#include <iostream>

#include "dataset_cli.hpp"
#include "engine_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/util/input_error.hpp"

namespace liraco::app {
namespace {

struct CostCli {
  DatasetCli dataset;
  EngineCli engine;
  std::string xi_text;
  std::string mount;
  bool json = false;
};

}  // namespace

CommandRunner add_cost_command(CLI::App& app) {
  auto cli = std::make_shared<CostCli>();
  CLI::App* command = app.add_subcommand("cost", "print phi at one parameter vector");
  cli->dataset.add_to(*command);
  cli->engine.add_to(*command);
  command->add_option("--xi", cli->xi_text, "roll,pitch,yaw [deg],x,y,z [m] (default: the ground truth)");
  command->add_option("--mount", cli->mount, "nominal mount rotation (default: the dataset's)");
  command->add_flag("--json", cli->json, "print JSON");
  return [cli]() {
    const Dataset dataset = load_dataset(cli->dataset.root, cli->dataset.options(cli->engine.prepare.occupancy));
    const MountRotation mount = cli->mount.empty() ? dataset.mount : mount_from_name(cli->mount);
    Xi xi{};
    if (!cli->xi_text.empty()) {
      xi = parse_xi(cli->xi_text);
    } else if (dataset.T_radar_lidar_truth) {
      xi = xi_from_T(*dataset.T_radar_lidar_truth, mount);
    } else {
      throw InputError(dataset.root, "has no ground truth; give --xi");
    }
    const CostFunction cost = build_cost(dataset, cli->engine);
    const CostValue value = cost.evaluate(T_from_xi(xi, mount));
    const char* index = cost.frames().front().index_name();
    if (cli->json) {
      nlohmann::json out = {{"xi", xi},
                            {"mount", mount.name},
                            {"phi", value.phi},
                            {"normalised", value.normalised()},
                            {"contained_points", value.contained_points},
                            {"band_points", value.band_points},
                            {"band_weight", value.band_weight},
                            {"objective", objective_name(cost.options().objective)},
                            {"objective_value", value.objective(cost.options())},
                            {"frames", cost.frames().size()},
                            {"lidar_points", cost.point_count()},
                            {"index", index},
                            {"options", cli->engine.to_json()}};
      std::cout << out.dump(2) << '\n';
    } else {
      std::cout << std::setprecision(10) << "xi " << format_xi(xi) << " (mount " << mount.name << ")\nphi "
                << value.phi << "\ncontained_points " << value.contained_points << "\nnormalised "
                << value.normalised() << "\nband_points " << value.band_points << "\nobjective "
                << objective_name(cost.options().objective) << ' ' << value.objective(cost.options()) << "\nframes "
                << cost.frames().size() << ", lidar points " << cost.point_count() << ", index " << index << '\n';
    }
    return 0;
  };
}

}  // namespace liraco::app
