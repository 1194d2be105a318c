#include "analysis_scripts.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fcntl.h>
#include <filesystem>

namespace liraco::app {

std::string analysis_dir() {
  const char* override_dir = std::getenv("LIRACO_ANALYSIS_DIR");
  return override_dir ? override_dir : LIRACO_ANALYSIS_DIR;
}

int run_analysis_script(const std::string& script, const std::vector<std::string>& args, bool quiet) {
  const char* python_override = std::getenv("LIRACO_PYTHON");
  const std::string python = python_override ? python_override : LIRACO_PYTHON_EXE;
  const std::string path = (std::filesystem::path(analysis_dir()) / script).string();
  if (!std::filesystem::exists(path)) return 127;
  std::vector<std::string> argv_strings = {python, path};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t child = fork();
  if (child < 0) return 127;
  if (child == 0) {  // no shell: arguments are passed as they are
    if (quiet) {
      const int null_fd = open("/dev/null", O_WRONLY);
      if (null_fd >= 0) dup2(null_fd, STDOUT_FILENO);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(child, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

}  // namespace liraco::app
