#pragma once
// Occupancy, preprocessing and cost options shared by the commands that evaluate the cost.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "liraco/cost/cost_function.hpp"
#include "liraco/io/dataset.hpp"

namespace liraco::app {

struct EngineCli {
  PrepareOptions prepare;
  CostOptions cost;
  std::string restrainer = "parabolic";
  std::string objective = "phi";
  bool normalised = false;
  std::string index = "auto";
  double min_range_m = 0.0;  // read only when given (min_range_option)
  CLI::Option* min_range_option = nullptr;
  bool no_ground_removal = false;
  double time_offset_ms = 0.0;
  std::string motion_compensation = "auto";

  void add_to(CLI::App& command);
  // Resolves names; throws std::invalid_argument on bad options.
  void resolve();
  nlohmann::json to_json() const;
};

// Whether any frame's ego-motion is faster than the paper's stationary threshold.
bool dataset_moves(const Dataset& dataset);

// Loads the dataset and prepares its frames (deciding "auto" motion compensation); prints nothing.
CostFunction build_cost(const Dataset& dataset, EngineCli& engine);

}  // namespace liraco::app
