#pragma once
// Every fault in user input is an InputError whose message names the file and the problem.
#include <stdexcept>
#include <string>
#include <string_view>

namespace liraco {

// Text from a file or an option made fit for a one-line message: control bytes (NUL, newlines)
// become \xNN escapes and anything past `max_chars` is cut, marked by "...".
std::string printable_excerpt(std::string_view text, std::size_t max_chars = 160);

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& path, const std::string& problem)
      : std::runtime_error(printable_excerpt(path, 400) + ": " + printable_excerpt(problem, 400)),
        path_(printable_excerpt(path, 400)),
        problem_(printable_excerpt(problem, 400)) {}
  const std::string& path() const { return path_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string path_;
  std::string problem_;
};

}  // namespace liraco
