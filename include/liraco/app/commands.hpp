#pragma once
// Each CLI command registers its options on the shared app and runs when selected.
#include <CLI/CLI.hpp>
#include <functional>

namespace liraco::app {

using CommandRunner = std::function<int()>;

CommandRunner add_inspect_command(CLI::App& app);
CommandRunner add_cost_command(CLI::App& app);
CommandRunner add_calibrate_command(CLI::App& app);
CommandRunner add_bench_command(CLI::App& app);
CommandRunner add_demo_command(CLI::App& app);
CommandRunner add_landscape_command(CLI::App& app);
CommandRunner add_convexity_command(CLI::App& app);
CommandRunner add_trials_command(CLI::App& app);
CommandRunner add_study_command(CLI::App& app);
CommandRunner add_report_command(CLI::App& app);
CommandRunner add_simulate_command(CLI::App& app);
CommandRunner add_baseline_command(CLI::App& app);
CommandRunner add_compare_command(CLI::App& app);

}  // namespace liraco::app
