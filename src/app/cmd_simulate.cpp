// liraco simulate: a simulated rig and scene written in a real layout (ORR, Boreas, RADIATE, MulRan, polar images).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "liraco/app/commands.hpp"
#include "liraco/synth/synthetic_dataset.hpp"

namespace liraco::app {
namespace {

struct SimulateCli {
  std::string rig = "boreas";
  std::string scene = "urban";
  int frames = 8;
  double frame_spacing_m = 12.0;
  std::string truth_xi;
  std::string layout_file;
  std::uint64_t radar_variant_seed = 0;
  std::string drive;
  double drive_sweep_spacing_m = 0.0;
  std::uint64_t seed = 1;
  std::string lidar_model, radar_model;
  bool radar_multipath = false;
  int lidar_beams = 0;
  bool lidar_uniform_beams = false;
  std::string out;
};

// "SPEED,YAWRATE" in m/s and deg/s.
std::pair<double, double> parse_drive(const std::string& text) {
  std::stringstream stream(text);
  std::string speed, yaw_rate;
  if (!std::getline(stream, speed, ',') || !std::getline(stream, yaw_rate, ','))
    throw std::invalid_argument("--drive must be SPEED,YAWRATE (m/s, deg/s)");
  try {
    return {std::stod(speed), std::stod(yaw_rate)};
  } catch (const std::exception&) {
    throw std::invalid_argument("--drive must be SPEED,YAWRATE (m/s, deg/s), got '" + text + "'");
  }
}

}  // namespace

CommandRunner add_simulate_command(CLI::App& app) {
  auto cli = std::make_shared<SimulateCli>();
  CLI::App* command = app.add_subcommand("simulate", "simulate a rig in a procedural scene, written in a real layout");
  command->add_option("--rig", cli->rig, "boreas (Alpha-Prime + CIR304-H), orr (HDL-32E + CTS350-X), radiate (HDL-32E + CTS350-X at 576 bins), "
                      "mulran (Alpha-Prime + CIR304-H, bare PNG, ns names) or polar-images (Boreas as bare JPEGs); each "
                      "written in that dataset's layout")->capture_default_str();
  command->add_option("--scene", cli->scene, "urban, suburban, parking-lot, open-road (data/scenes) or a scene .json file")
      ->capture_default_str();
  command->add_option("--lidar", cli->lidar_model,
                      "LiDAR model: velodyne-hdl32e, velodyne-alpha-prime (data/sensors) or a .json file (default: the rig's)");
  command->add_option("--radar", cli->radar_model,
                      "radar model: navtech-cts350x, navtech-cir304h (data/sensors) or a .json file (default: the rig's)");
  command->add_flag("--radar-multipath", cli->radar_multipath, "add multipath ghosts behind smooth surfaces");
  command->add_option("--frames", cli->frames, "radar sweeps")->capture_default_str();
  command->add_option("--frame-spacing", cli->frame_spacing_m, "distance between stationary frames along the route [m]")
      ->capture_default_str();
  command->add_option("--truth-xi", cli->truth_xi, "ground truth roll,pitch,yaw [deg],x,y,z [m] around the rig's mount (default: the dataset's published values)");
  command->add_option("--drive", cli->drive, "SPEED,YAWRATE (m/s, deg/s): continuous driving instead of stationary frames, weaving along the street (the yaw rate switches sign every 2 s)");
  command->add_option("--sweep-spacing", cli->drive_sweep_spacing_m,
                      "driving: keep one sweep (and its LiDAR scans) per this many metres of the drive, a thinned log "
                      "covering more street (0: every sweep)")
      ->capture_default_str();
  command->add_option("--seed", cli->seed, "scene, noise and poses")->capture_default_str();
  command->add_option("--lidar-beams", cli->lidar_beams, "fewer LiDAR beams (0: the model's)")->capture_default_str();
  command->add_flag("--lidar-uniform-beams", cli->lidar_uniform_beams,
                    "the LiDAR's beams evenly spaced over its span (the Alpha-Prime's -25..+15 deg instead of dense near 0)");
  command->add_option("--radar-variant", cli->radar_variant_seed,
                      "not 0: draw the radar's beam (elevation lobe shape and width, side lobes, tilt), range spread, "
                      "speckle and noise floor from the sensor family by this seed (docs/simulation.md)")
      ->capture_default_str();
  command->add_option("--layout", cli->layout_file,
                      "write the rig in this layout instead of its own: a built-in one (e.g. mulran-oxford) or a YAML "
                      "description (as inspect --print-layout prints), saved as the folder's liraco.yaml");
  command->add_option("--out", cli->out, "dataset folder to write")->required();
  return [cli]() {
    SyntheticDatasetOptions options;
    options.layout = dataset_layout_from_name(cli->rig);
    if (!cli->layout_file.empty()) options.described = layout_by_name_or_file(cli->layout_file);
    options.scene = cli->scene;
    options.lidar_model = cli->lidar_model;
    options.radar_model = cli->radar_model;
    options.radar_multipath = cli->radar_multipath;
    options.radar_variant_seed = cli->radar_variant_seed;
    if (cli->frames < 1 || cli->frames > 10000) throw std::invalid_argument("--frames must be 1 to 10000");
    options.frames = cli->frames;
    if (!(cli->frame_spacing_m > 0.0 && cli->frame_spacing_m <= 1000.0))
      throw std::invalid_argument("--frame-spacing must be in (0, 1000] m");
    options.frame_spacing_m = cli->frame_spacing_m;
    options.truth_xi = cli->truth_xi.empty() ? default_truth_xi(options.layout) : parse_xi(cli->truth_xi);
    if (!cli->drive.empty()) {
      const auto [speed, yaw_rate] = parse_drive(cli->drive);
      options.driving = true;
      options.speed_mps = speed;
      options.yaw_rate_degps = yaw_rate;
      if (!(speed > 0.0)) throw std::invalid_argument("--drive: the speed must be positive");
      if (!(speed <= 100.0 && std::abs(yaw_rate) <= 360.0))
        throw std::invalid_argument("--drive: a vehicle's speed is at most 100 m/s and its yaw rate 360 deg/s");
    }
    if (!(cli->drive_sweep_spacing_m >= 0.0 && cli->drive_sweep_spacing_m <= 1000.0))
      throw std::invalid_argument("--sweep-spacing must be in [0, 1000] m");
    if (cli->drive_sweep_spacing_m > 0.0 && !options.driving) throw std::invalid_argument("--sweep-spacing needs --drive");
    options.drive_sweep_spacing_m = cli->drive_sweep_spacing_m;
    options.seed = cli->seed;
    options.lidar_beams = cli->lidar_beams;
    options.lidar_uniform_beams = cli->lidar_uniform_beams;
    if (std::filesystem::exists(cli->out) && !std::filesystem::is_empty(cli->out))
      throw std::invalid_argument(cli->out + ": exists and is not empty (simulate writes a new dataset)");
    write_synthetic_dataset(cli->out, options);
    std::cout << "wrote " << cli->out << ": " << cli->rig << " rig in the " << (options.described ? cli->layout_file : cli->rig) << " layout, " << cli->scene << " scene, " << cli->frames
              << (options.driving ? " driving sweeps" : " stationary frames") << ", truth xi " << format_xi(options.truth_xi)
              << " (mount " << (options.described ? options.described->mount : builtin_layout(cli->rig).mount) << "), seed " << cli->seed << '\n';
    return 0;
  };
}

}  // namespace liraco::app
