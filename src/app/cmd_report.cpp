// liraco report RESULT_DIR: one self-contained HTML page (analysis/report.py).
#include <filesystem>
#include <iostream>

#include "analysis_scripts.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/util/input_error.hpp"

namespace liraco::app {
namespace {

// analysis/report.py's exit codes when it has printed the one line itself.
constexpr int kReportedBadInput = 3;
constexpr int kReportedMissingModules = 4;

}  // namespace

CommandRunner add_report_command(CLI::App& app) {
  auto folder = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand("report", "write RESULT_DIR/report.html with the estimate and every figure");
  command->add_option("result_dir", *folder, "a liraco calibrate --out folder (landscapes, trials beside it)")->required();
  return [folder]() {
    if (!std::filesystem::is_directory(*folder)) throw InputError(*folder, "not a folder");
    const int status = run_analysis_script("report.py", {*folder}, false);
    if (status == 0) return 0;
    if (status == kReportedBadInput || status == kReportedMissingModules) return 1;  // its one line is printed
    throw InputError(*folder, "analysis/report.py failed (exit " + std::to_string(status) + ")");
  };
}

}  // namespace liraco::app
