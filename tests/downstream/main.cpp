// Uses liraco as a library: simulates a tiny rig, loads it, calibrates yaw / t_x / t_y from a
// perturbed guess with the pipeline `liraco calibrate` runs, and checks the estimate.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "liraco/pipeline/calibrate_dataset.hpp"
#include "liraco/synth/synthetic_dataset.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string folder = argv[1];
  std::filesystem::remove_all(folder);
  liraco::SyntheticDatasetOptions simulated;
  simulated.frames = 3;
  simulated.lidar_beams = 16;
  liraco::write_synthetic_dataset(folder, simulated);
  const liraco::Dataset dataset = liraco::load_dataset(folder, liraco::DatasetOptions{});
  const liraco::Xi truth = liraco::xi_from_T(*dataset.T_radar_lidar_truth, dataset.mount);
  liraco::Xi guess = truth;
  guess[2] += 1.5;
  guess[3] += 0.2;
  liraco::PipelineSettings settings;
  settings.calibration.locked = liraco::parse_locked_parameters("roll,pitch,z");
  settings.calibration.random_starts = 1;
  settings.profile = false;
  const liraco::DatasetCalibration result =
      liraco::calibrate_dataset(dataset, liraco::EngineSettings{}, dataset.mount, guess, settings);
  const liraco::Xi& estimate = result.report.result.xi;
  std::printf("yaw error %.4f deg, t_x error %.4f m, t_y error %.4f m\n", estimate[2] - truth[2], estimate[3] - truth[3],
              estimate[4] - truth[4]);
  const bool ok = std::abs(estimate[2] - truth[2]) < 0.2 && std::abs(estimate[3] - truth[3]) < 0.05 &&
                  std::abs(estimate[4] - truth[4]) < 0.05;
  return ok ? 0 : 1;
}
