#pragma once
// yaml-cpp parses nesting by recursion, so a hostile file of deep `[[[[...` or of ever-deeper
// indentation overflows the stack. Every YAML text passes this check before it is parsed.
#include <string>

namespace liraco {

constexpr std::size_t kMaxYamlBytes = 64 * 1024;
constexpr int kMaxYamlDepth = 32;

// Throws InputError naming `name` when the text is longer than kMaxYamlBytes, or its flow
// brackets or its indentation nest deeper than kMaxYamlDepth levels.
void check_yaml_nesting(const std::string& text, const std::string& name);

}  // namespace liraco
