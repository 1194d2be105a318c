#pragma once
// Checks every option value given on a command line before a command runs: a number that is
// not finite ("nan", "inf", "1e999") is refused wherever it appears, except in the options
// that document 'inf' as a value.
#include <CLI/CLI.hpp>
#include <stdexcept>

namespace liraco::app {

class OptionValueError : public std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Throws OptionValueError naming the option and the value.
void check_option_values(const CLI::App& command);

}  // namespace liraco::app
