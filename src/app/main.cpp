// liraco: targetless LiDAR / scanning-radar extrinsic calibration. Errors become one line on
// stderr and a non-zero exit: 2 for a command line the parser rejects, 1 for everything else.
#include <chrono>
#include <iostream>
#include <thread>
#include <map>

#include "liraco/app/commands.hpp"
#include "liraco/util/input_error.hpp"
#include "option_values.hpp"
#include "processes.hpp"

namespace {

constexpr int kUsageExit = 2;
constexpr int kFailureExit = 1;

// Every rank parses the same command line, so all of them refuse it alike and end together.
int usage_error(const std::string& message) {
  std::cerr << "liraco: error: " << liraco::printable_excerpt(message, 400) << " (see --help)\n";
  liraco::app::finish_processes();
  return kUsageExit;
}

// A failure may be one rank's alone: the others are ended rather than left waiting for it. The
// other ranks wait first, so that an error every rank meets is told once, by the root (whose
// abort ends them), unless the root is seconds behind.
int failure(const std::string& message) {
  if (!liraco::app::is_root_process()) std::this_thread::sleep_for(std::chrono::seconds(3));
  liraco::app::error_stream() << "liraco: error: " << liraco::app::rank_prefix() << liraco::printable_excerpt(message, 600)
                              << std::endl;
  if (liraco::app::process_count() > 1) liraco::app::abort_processes(kFailureExit);
  liraco::app::finish_processes();
  return kFailureExit;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    liraco::app::start_processes(argc, argv);
  } catch (const std::exception& error) {
    return failure(error.what());
  }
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
    if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {  // --help
      const int exit_code = app.exit(error);
      liraco::app::finish_processes();
      return exit_code;
    }
    return usage_error(error.what());
  }
  try {
    for (CLI::App* command : app.get_subcommands()) {
      liraco::app::check_option_values(*command);
      liraco::app::check_runs_on_processes(command->get_name());
      const int exit_code = runners.at(command->get_name())();
      liraco::app::finish_processes();
      return exit_code;
    }
  } catch (const liraco::app::OptionValueError& error) {
    return usage_error(error.what());
  } catch (const std::exception& error) {
    return failure(error.what());
  }
  return failure("no command");
}
