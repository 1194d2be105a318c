#pragma once
// Occupancy, preprocessing and cost options shared by the commands that evaluate the cost.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "liraco/cost/cost_function.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/pipeline/engine_settings.hpp"

namespace liraco::app {

// The names and raw values of the options; resolve() turns them into the library's settings.
struct EngineCli : EngineSettings {
  std::string restrainer = "parabolic";
  std::string objective = "phi";
  bool normalised = false;
  std::string index = "auto";
  double min_range_m = 0.0;  // read only when given (min_range_option)
  CLI::Option* min_range_option = nullptr;
  bool no_ground_removal = false;
  double time_offset_ms = 0.0;
  std::string motion_compensation_text = "auto";

  void add_to(CLI::App& command);
  // Resolves names into the settings and validates them; throws std::invalid_argument.
  void resolve();
  nlohmann::json to_json() const;
};

// Resolves the options and prepares the dataset's frames (pipeline/engine_settings); prints nothing.
CostFunction build_cost(const Dataset& dataset, EngineCli& engine);

}  // namespace liraco::app
