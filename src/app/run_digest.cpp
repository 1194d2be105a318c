#include "run_digest.hpp"

#include <sstream>

#include "liraco/io/checkpoint_file.hpp"

namespace liraco::app {

namespace {

// --threads (results do not depend on it), --out (the checkpoint is beside it) and --force (it
// only lets the run start).
bool changes_no_result(const std::string& option_line) {
  for (const char* name : {"threads=", "out=", "force="})
    if (option_line.rfind(name, 0) == 0) return true;
  return false;
}

}  // namespace

std::uint64_t run_digest(const CLI::App& command, const std::string& data_fingerprint) {
  std::istringstream options(command.config_to_str(true, false));
  std::ostringstream description;
  description << command.get_name() << '|' << LIRACO_VERSION << '|' << data_fingerprint;
  for (std::string line; std::getline(options, line);)
    if (!changes_no_result(line)) description << '|' << line;
  return checkpoint_digest(description.str());
}

}  // namespace liraco::app
