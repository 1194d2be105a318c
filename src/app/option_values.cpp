#include "option_values.hpp"

#include <cmath>
#include <cstdlib>
#include <set>
#include <string>

namespace liraco::app {
namespace {

// Options whose documented values include 'inf' (a tolerance ignored, no range limit).
const std::set<std::string> kInfinityAllowed = {"--tolerance", "--lidar-max-range"};

// Whether strtod reads the whole token as a number that is NaN, or (unless infinities are
// allowed) infinite -- "1e999" overflows to one.
bool is_refused_number(const std::string& token, bool infinity_allowed) {
  if (token.empty()) return false;
  char* end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size()) return false;
  return infinity_allowed ? std::isnan(value) : !std::isfinite(value);
}

}  // namespace

void check_option_values(const CLI::App& command) {
  for (const CLI::Option* option : command.get_options()) {
    if (option->get_lnames().empty()) continue;  // positional (a path) or short-only
    const std::string long_name = "--" + option->get_lnames().front();
    const bool infinity_allowed = kInfinityAllowed.count(long_name) > 0;
    for (const std::string& value : option->results()) {
      std::string token;
      for (std::size_t i = 0; i <= value.size(); ++i) {
        if (i < value.size() && value[i] != ',' && value[i] != ':') {
          token += value[i];
          continue;
        }
        if (is_refused_number(token, infinity_allowed))
          throw OptionValueError(long_name + ": '" + value + "' is not a finite number");
        token.clear();
      }
    }
  }
}

}  // namespace liraco::app
