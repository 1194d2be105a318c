#include "liraco/synth/scene_preset.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "liraco/io/file_bytes.hpp"
#include "liraco/synth/embedded_presets.hpp"

namespace liraco {
namespace {

using nlohmann::json;

double number(const json& object, const char* key, double fallback) {
  if (!object.contains(key)) return fallback;
  if (!object[key].is_number()) throw std::invalid_argument(std::string("'") + key + "' is not a number");
  return object[key].get<double>();
}

TerrainOptions parse_terrain(const json& j) {
  TerrainOptions t;
  t.grade_max = number(j, "grade_max", t.grade_max);
  t.grade_period_m = number(j, "grade_period_m", t.grade_period_m);
  t.crown_slope = number(j, "crown_slope", t.crown_slope);
  t.road_half_width_m = number(j, "road_half_width_m", t.road_half_width_m);
  t.curb_height_m = number(j, "curb_height_m", t.curb_height_m);
  t.pavement_slope = number(j, "pavement_slope", t.pavement_slope);
  t.pavement_width_m = number(j, "pavement_width_m", t.pavement_width_m);
  if (!(t.grade_period_m > 0.0) || !(t.road_half_width_m > 0.0) || t.curb_height_m < 0.0 || t.pavement_width_m < 0.0 || std::abs(t.grade_max) > 0.2)
    throw std::invalid_argument("terrain: needs grade_period_m > 0, road_half_width_m > 0, curb_height_m >= 0, pavement_width_m >= 0, |grade_max| <= 0.2");
  return t;
}

SurfaceMaterial parse_material(const std::string& role, const json& j) {
  SurfaceMaterial m;
  m.name = role;
  m.lidar_reflectivity = number(j, "lidar_reflectivity", m.lidar_reflectivity);
  m.radar_reflectivity = number(j, "radar_reflectivity", m.radar_reflectivity);
  m.radar_roughness = number(j, "radar_roughness", m.radar_roughness);
  for (double v : {m.lidar_reflectivity, m.radar_reflectivity, m.radar_roughness})
    if (!(v >= 0.0 && v <= 1.0)) throw std::invalid_argument("material '" + role + "': values must lie in [0, 1]");
  return m;
}

ScenePreset parse_scene_preset(const std::string& text, const std::string& source) {
  try {
    const json j = json::parse(text);
    ScenePreset preset;
    preset.source = source;
    preset.name = j.at("name").get<std::string>();
    preset.layout = j.at("layout").get<std::string>();
    if (preset.layout != "street" && preset.layout != "suburban" && preset.layout != "parking-lot" && preset.layout != "open-road")
      throw std::invalid_argument("unknown layout '" + preset.layout + "' (street, suburban, parking-lot or open-road)");
    preset.terrain = parse_terrain(j.value("terrain", json::object()));
    for (const auto& [role, material] : j.at("materials").items()) preset.materials[role] = parse_material(role, material);
    for (const auto& [key, range] : j.at("ranges").items()) {
      if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number() || range[0] > range[1])
        throw std::invalid_argument("range '" + key + "' must be [lo, hi] with lo <= hi");
      preset.ranges[key] = {range[0].get<double>(), range[1].get<double>()};
    }
    return preset;
  } catch (const json::exception& e) {
    throw std::invalid_argument(source + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

}  // namespace

const SurfaceMaterial& ScenePreset::material(const std::string& role) const {
  const auto it = materials.find(role);
  if (it == materials.end()) throw std::invalid_argument(source + ": no material '" + role + "' for the " + layout + " layout");
  return it->second;
}

const std::array<double, 2>& ScenePreset::range(const std::string& key) const {
  const auto it = ranges.find(key);
  if (it == ranges.end()) throw std::invalid_argument(source + ": no range '" + key + "' for the " + layout + " layout");
  return it->second;
}

ScenePreset load_scene_preset(const std::string& name_or_path) {
  const auto embedded = embedded_presets().find("scenes/" + name_or_path + ".json");
  if (embedded != embedded_presets().end()) return parse_scene_preset(embedded->second, "data/scenes/" + name_or_path + ".json");
  if (std::filesystem::path(name_or_path).extension() == ".json") {
    if (!std::filesystem::is_regular_file(name_or_path)) throw std::invalid_argument(name_or_path + ": no such scene file");
    return parse_scene_preset(read_file_text(name_or_path), name_or_path);
  }
  std::string names;
  for (const auto& [path, text] : embedded_presets())
    if (path.rfind("scenes/", 0) == 0) names += (names.empty() ? "" : ", ") + path.substr(7, path.size() - 12);
  throw std::invalid_argument("unknown scene '" + name_or_path + "' (expected " + names + ", or a .json file)");
}

}  // namespace liraco
