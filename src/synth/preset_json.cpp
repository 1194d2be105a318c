#include "liraco/synth/preset_json.hpp"

#include <filesystem>
#include <stdexcept>

#include "liraco/io/file_bytes.hpp"
#include "liraco/synth/embedded_presets.hpp"

namespace liraco {

PresetText find_preset(const std::string& folder, const std::string& name_or_path, const std::string& what,
                       bool (*accepts)(const std::string& text)) {
  const std::string prefix = folder + "/";
  const auto embedded = embedded_presets().find(prefix + name_or_path + ".json");
  if (embedded != embedded_presets().end()) return {embedded->second, "data/" + prefix + name_or_path + ".json"};
  if (std::filesystem::path(name_or_path).extension() == ".json") {
    if (!std::filesystem::is_regular_file(name_or_path)) throw std::invalid_argument(name_or_path + ": no such " + what + " file");
    return {read_file_text(name_or_path), name_or_path};
  }
  std::string names;
  for (const auto& [path, text] : embedded_presets())
    if (path.rfind(prefix, 0) == 0 && (!accepts || accepts(text)))
      names += (names.empty() ? "" : ", ") + std::filesystem::path(path).stem().string();
  throw std::invalid_argument("unknown " + what + " '" + name_or_path + "' (expected " + names + ", or a .json file)");
}

double json_number(const nlohmann::json& object, const char* key, double fallback) {
  if (!object.contains(key)) return fallback;
  if (!object[key].is_number()) throw std::invalid_argument(std::string("'") + key + "' is not a number");
  return object[key].get<double>();
}

std::vector<double> json_numbers(const nlohmann::json& object, const char* key, const std::vector<double>& fallback) {
  if (!object.contains(key)) return fallback;
  std::vector<double> out;
  for (const nlohmann::json& v : object.at(key)) {
    if (!v.is_number()) throw std::invalid_argument(std::string("'") + key + "' must be a list of numbers");
    out.push_back(v.get<double>());
  }
  return out;
}

}  // namespace liraco
