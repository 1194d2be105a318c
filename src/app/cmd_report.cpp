// liraco report RESULT_DIR: one self-contained HTML page (analysis/report.py).
#include <filesystem>
#include <iostream>

#include "analysis_scripts.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/io/input_error.hpp"

namespace liraco::app {

CommandRunner add_report_command(CLI::App& app) {
  auto folder = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand("report", "write RESULT_DIR/report.html with the estimate and every figure");
  command->add_option("result_dir", *folder, "a liraco calibrate --out folder (landscapes, trials beside it)")->required();
  return [folder]() {
    if (!std::filesystem::is_directory(*folder)) throw InputError(*folder, "not a folder");
    const int status = run_analysis_script("report.py", {*folder}, false);
    if (status != 0)
      throw InputError(*folder, "analysis/report.py failed (exit " + std::to_string(status) +
                                    "); it needs Debian's python3-numpy, python3-h5py and python3-matplotlib");
    return 0;
  };
}

}  // namespace liraco::app
