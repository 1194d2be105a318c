#pragma once
// Procedural static worlds from a scene preset and a seed: a street along +x from x = -60 to
// route_length_m + 60 (the route the rig follows at y ~ 0), as triangle meshes on the terrain.
#include <cstdint>

#include "liraco/synth/scene_mesh.hpp"
#include "liraco/synth/scene_preset.hpp"
#include "liraco/synth/terrain.hpp"

namespace liraco {

struct SimulatedWorld {
  Terrain terrain;
  SceneMesh mesh;
};

// Throws std::invalid_argument (naming the preset's file) when the preset lacks a range or a
// material its layout needs.
SimulatedWorld make_world(const ScenePreset& preset, double route_length_m, std::uint64_t seed);

}  // namespace liraco
