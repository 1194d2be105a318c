#include "liraco/synth/scene_preset.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "liraco/synth/preset_json.hpp"

namespace liraco {
namespace {

using nlohmann::json;

TerrainOptions parse_terrain(const json& j) {
  TerrainOptions t;
  read_json_numbers(j, t, {{"grade_max", &TerrainOptions::grade_max},
                           {"grade_period_m", &TerrainOptions::grade_period_m},
                           {"crown_slope", &TerrainOptions::crown_slope},
                           {"road_half_width_m", &TerrainOptions::road_half_width_m},
                           {"curb_height_m", &TerrainOptions::curb_height_m},
                           {"pavement_slope", &TerrainOptions::pavement_slope},
                           {"pavement_width_m", &TerrainOptions::pavement_width_m}});
  if (!(t.grade_period_m > 0.0) || !(t.road_half_width_m > 0.0) || t.curb_height_m < 0.0 || t.pavement_width_m < 0.0 || std::abs(t.grade_max) > 0.2)
    throw std::invalid_argument("terrain: needs grade_period_m > 0, road_half_width_m > 0, curb_height_m >= 0, pavement_width_m >= 0, |grade_max| <= 0.2");
  return t;
}

SurfaceMaterial parse_material(const std::string& role, const json& j) {
  SurfaceMaterial m;
  m.name = role;
  read_json_numbers(j, m, {{"lidar_reflectivity", &SurfaceMaterial::lidar_reflectivity},
                           {"radar_reflectivity", &SurfaceMaterial::radar_reflectivity},
                           {"radar_roughness", &SurfaceMaterial::radar_roughness}});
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
  const PresetText preset = find_preset("scenes", name_or_path, "scene");
  return parse_scene_preset(preset.text, preset.source);
}

}  // namespace liraco
