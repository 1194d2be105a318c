#pragma once
// The calibrate command's settings, shared with the demo that runs the same flow.
#include <string>

#include "certify_cli.hpp"
#include "dataset_cli.hpp"
#include "engine_cli.hpp"
#include "work_budget.hpp"
#include "liraco/cost/echo_correlation.hpp"
#include "liraco/search/calibration.hpp"
#include "liraco/search/global_search.hpp"
#include "liraco/search/model_spread.hpp"

namespace liraco::app {

struct CalibrateCli {
  DatasetCli dataset;
  EngineCli engine;
  CalibrationOptions calibration;
  std::string init_file;
  std::string init_xi;
  std::string lock;
  std::string mount;
  std::string out_dir = "liraco-result";
  bool global = false;
  bool no_figures = false;
  bool no_curves = false;
  bool no_profile = false;
  bool no_model_spread = false;
  bool no_height_refinement = false;
  double antenna_tilt_sigma_deg = kAntennaTiltSigmaDeg;
  EchoOptions echo;
  std::string prior;
  int overlay_frame = 0;
  GlobalSearchOptions global_options;
  WorkBudget budget;
  std::string estimate_time_offset;   // "RANGE_MS:STEP_MS" around --lidar-time-offset-ms
  std::string estimate_range_offset;  // "RANGE_M:STEP_M" around the dataset's range offset
  CertifyCli certify;
};

// --algorithm, --max-evals, --initial-step-deg/-m, --starts and --no-phi-stage: every command that calibrates.
void add_optimiser_options(CLI::App& command, CalibrationOptions& calibration);

// --echo-cell-bins: every command that refines the heights on the echo objective.
void add_echo_options(CLI::App& command, EchoOptions& echo);

// Loads, calibrates, writes DIR/calibration.json and DIR/T_radar_lidar.txt, prints a summary.
int run_calibrate(CalibrateCli& cli);

}  // namespace liraco::app
