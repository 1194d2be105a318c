// liraco: targetless LiDAR / scanning-radar extrinsic calibration. Errors become one line on
// stderr and a non-zero exit: 2 for a command line the parser rejects, 1 for everything else.
#include <iostream>
#include <map>

#include "liraco/app/commands.hpp"
#include "liraco/util/input_error.hpp"
#include "option_values.hpp"

namespace {

constexpr int kUsageExit = 2;
constexpr int kFailureExit = 1;

int usage_error(const std::string& message) {
  std::cerr << "liraco: error: " << liraco::printable_excerpt(message, 400) << " (see --help)\n";
  return kUsageExit;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"liraco " LIRACO_VERSION
               ": targetless 6-DoF LiDAR / 360-degree radar calibration by cylindrical occupancy"};
  app.require_subcommand(1);
  std::map<std::string, liraco::app::CommandRunner> runners;
  runners["inspect"] = liraco::app::add_inspect_command(app);
  runners["cost"] = liraco::app::add_cost_command(app);
  runners["calibrate"] = liraco::app::add_calibrate_command(app);
  runners["bench"] = liraco::app::add_bench_command(app);
  runners["demo"] = liraco::app::add_demo_command(app);
  runners["landscape"] = liraco::app::add_landscape_command(app);
  runners["convexity"] = liraco::app::add_convexity_command(app);
  runners["trials"] = liraco::app::add_trials_command(app);
  runners["study"] = liraco::app::add_study_command(app);
  runners["baseline"] = liraco::app::add_baseline_command(app);
  runners["compare"] = liraco::app::add_compare_command(app);
  runners["report"] = liraco::app::add_report_command(app);
  runners["simulate"] = liraco::app::add_simulate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(error);  // --help
    return usage_error(error.what());
  }
  try {
    for (CLI::App* command : app.get_subcommands()) {
      liraco::app::check_option_values(*command);
      return runners.at(command->get_name())();
    }
  } catch (const liraco::app::OptionValueError& error) {
    return usage_error(error.what());
  } catch (const std::exception& error) {
    std::cerr << "liraco: error: " << liraco::printable_excerpt(error.what(), 600) << '\n';
    return kFailureExit;
  }
  return kFailureExit;
}
