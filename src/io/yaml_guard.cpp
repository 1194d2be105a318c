#include "liraco/io/yaml_guard.hpp"

#include <vector>

#include "liraco/util/input_error.hpp"

namespace liraco {

void check_yaml_nesting(const std::string& text, const std::string& name) {
  if (text.size() > kMaxYamlBytes)
    throw InputError(name, "is " + std::to_string(text.size()) +
                               " bytes; a layout or calibration file is at most " +
                               std::to_string(kMaxYamlBytes));
  const auto too_deep = [&](std::size_t line) {
    return InputError(name, "line " + std::to_string(line) + ": nests deeper than " +
                                std::to_string(kMaxYamlDepth) + " levels (not a layout or calibration file)");
  };
  int brackets = 0;
  std::vector<std::size_t> indents;  // of the open block levels
  std::size_t line = 1, column = 0;
  bool line_has_content = false, in_quote = false, in_comment = false, leading = true;
  int indicators = 0;  // "- - - x" and "? ? x" nest on one line
  char quote = 0;
  for (char c : text) {
    if (c == '\n') {
      ++line;
      column = 0;
      line_has_content = in_comment = false;
      leading = true;
      indicators = 0;
      continue;
    }
    if (leading && (c == '-' || c == '?')) {
      if (static_cast<int>(indents.size()) + ++indicators > kMaxYamlDepth) throw too_deep(line);
    } else if (leading && c != ' ' && c != '\t') {
      leading = false;
    }
    if (!line_has_content && c != ' ' && c != '\t') {
      line_has_content = true;
      while (!indents.empty() && indents.back() >= column) indents.pop_back();
      indents.push_back(column);
      if (static_cast<int>(indents.size()) > kMaxYamlDepth) throw too_deep(line);
    }
    ++column;
    if (in_comment) continue;
    if (in_quote) {
      if (c == quote) in_quote = false;
      continue;
    }
    if (c == '"' || c == '\'') {
      in_quote = true;
      quote = c;
    } else if (c == '#') {
      in_comment = true;
    } else if (c == '[' || c == '{') {
      if (++brackets > kMaxYamlDepth) throw too_deep(line);
    } else if ((c == ']' || c == '}') && brackets > 0) {
      --brackets;
    }
  }
}

}  // namespace liraco
