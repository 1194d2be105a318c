#pragma once
// What the scene and sensor presets share: finding a preset (compiled in from data/FOLDER, or a
// .json path) and reading optional numbers with one-line errors.
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace liraco {

struct PresetText {
  std::string text;
  std::string source;  // "data/scenes/urban.json" or the path given, for messages
};

// The compiled-in data/FOLDER/NAME.json, or the file at a .json path. `accepts` picks which
// compiled-in presets are listed when the name is unknown. Throws std::invalid_argument.
PresetText find_preset(const std::string& folder, const std::string& name_or_path, const std::string& what,
                       bool (*accepts)(const std::string& text) = nullptr);

double json_number(const nlohmann::json& object, const char* key, double fallback);
std::vector<double> json_numbers(const nlohmann::json& object, const char* key, const std::vector<double>& fallback);

// Each optional number `key` of `object` into its member of `target`, whose current value is the
// default: one table row per field instead of one json_number line each.
template <typename T>
void read_json_numbers(const nlohmann::json& object, T& target,
                       std::initializer_list<std::pair<const char*, double T::*>> fields) {
  for (const auto& [key, member] : fields) target.*member = json_number(object, key, target.*member);
}

}  // namespace liraco
