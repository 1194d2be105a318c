#pragma once
// Runs the Python scripts of analysis/ (Debian's python3 with numpy, h5py, matplotlib).
#include <string>
#include <vector>

namespace liraco::app {

// analysis/ of the source tree, or $LIRACO_ANALYSIS_DIR.
std::string analysis_dir();
// Runs `python3 analysis/<script> args...`; returns its exit status (127: not runnable).
int run_analysis_script(const std::string& script, const std::vector<std::string>& args, bool quiet);

}  // namespace liraco::app
