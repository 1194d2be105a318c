#pragma once
// A scene type as a readable preset (data/scenes/*.json): which generator lays it out, its
// terrain, its surfaces' reflectivities, and the ranges the generator draws sizes and spacings
// from. The presets under data/ are compiled in; a path to a .json file loads another.
#include <array>
#include <map>
#include <string>

#include "liraco/synth/scene_mesh.hpp"
#include "liraco/synth/terrain.hpp"

namespace liraco {

struct ScenePreset {
  std::string name;
  std::string layout;  // street | suburban | parking-lot | open-road
  TerrainOptions terrain;
  std::map<std::string, SurfaceMaterial> materials;      // by role: "road", "car", "canopy", ...
  std::map<std::string, std::array<double, 2>> ranges;  // "facade.setback_m": [lo, hi]
  std::string source;                                    // the file it came from, for messages

  const SurfaceMaterial& material(const std::string& role) const;    // throws naming source and role
  const std::array<double, 2>& range(const std::string& key) const;  // throws naming source and key
};

// A compiled-in preset by name (urban, suburban, parking-lot, open-road) or a .json file.
// Throws std::invalid_argument with one line naming the file or name and the problem.
ScenePreset load_scene_preset(const std::string& name_or_path);

}  // namespace liraco
