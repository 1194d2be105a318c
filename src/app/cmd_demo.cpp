// liraco demo: the embedded default. Simulates a Boreas-like rig in a synthetic street
// (stationary frames), perturbs the truth into an initial guess and calibrates.
#include <filesystem>
#include <iostream>

#include "calibrate_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/synth/synthetic_dataset.hpp"

namespace liraco::app {
namespace {

struct DemoCli {
  std::string out_dir = "results";
  int frames = 16;
  int lidar_beams = 64;
  std::uint64_t seed = 1;
  std::string truth_xi = "0.6,-0.4,-2.25,0.05,-0.08,0.21";
  std::string perturbation = "2,-2,3,0.5,0.5,0.3";
  std::string layout = "boreas";
  int starts = 2;
  std::string objective = "coverage";  // phi pulls roll, pitch and t_z on this rig (docs/design.md)
};

}  // namespace

CommandRunner add_demo_command(CLI::App& app) {
  auto cli = std::make_shared<DemoCli>();
  CLI::App* command = app.add_subcommand("demo", "simulate a Boreas-like rig, calibrate it and compare with the truth");
  command->add_option("--out", cli->out_dir, "results folder (the data goes to OUT/data)")->capture_default_str();
  command->add_option("--frames", cli->frames, "stationary frames")->capture_default_str();
  command->add_option("--lidar-beams", cli->lidar_beams, "LiDAR beams")->capture_default_str();
  command->add_option("--seed", cli->seed, "scene, noise and random starts")->capture_default_str();
  command->add_option("--truth-xi", cli->truth_xi, "ground truth xi")->capture_default_str();
  command->add_option("--perturbation", cli->perturbation, "initial guess = truth + this")->capture_default_str();
  command->add_option("--layout", cli->layout, "boreas or orr")->capture_default_str();
  command->add_option("--starts", cli->starts, "random starts besides the guess")->capture_default_str();
  command->add_option("--objective", cli->objective, "phi, normalised or coverage")->capture_default_str();
  return [cli]() {
    if (cli->frames < 1 || cli->frames > 10000 || cli->lidar_beams < 4)
      throw std::invalid_argument("--frames must be 1 to 10000 and --lidar-beams at least 4");
    SyntheticDatasetOptions sim;
    if (cli->layout != "orr" && cli->layout != "boreas") throw std::invalid_argument("--layout: boreas or orr");
    sim.layout = dataset_layout_from_name(cli->layout);
    sim.frames = cli->frames;
    sim.lidar_beams = cli->lidar_beams;
    sim.seed = cli->seed;
    sim.truth_xi = parse_xi(cli->truth_xi);
    const std::string data_dir = (std::filesystem::path(cli->out_dir) / "data").string();
    std::filesystem::remove_all(data_dir);
    std::cout << "simulating " << cli->frames << " stationary frames (" << cli->layout << " layout, urban scene, seed "
              << cli->seed << ") into " << data_dir << '\n';
    write_synthetic_dataset(data_dir, sim);
    const Xi delta = parse_xi(cli->perturbation);
    Xi initial = sim.truth_xi;
    for (int i = 0; i < 6; ++i) initial[i] += delta[i];
    CalibrateCli calibrate;
    calibrate.dataset.root = data_dir;
    calibrate.init_xi = format_xi(initial, 6);
    calibrate.out_dir = cli->out_dir;
    calibrate.calibration.seed = cli->seed;
    calibrate.calibration.random_starts = cli->starts;
    calibrate.engine.objective = cli->objective;
    std::cout << "initial guess = truth + (" << cli->perturbation << ")\n";
    return run_calibrate(calibrate);
  };
}

}  // namespace liraco::app
