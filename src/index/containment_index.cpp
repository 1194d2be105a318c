#include "liraco/index/containment_index.hpp"

#include <stdexcept>

#include "liraco/index/embree_index.hpp"
#include "liraco/index/polar_index.hpp"

namespace liraco {

bool polar_index_applies(const OccupancyGrid& grid) {
  return grid.regular_azimuths && 2.0 * grid.half_horizontal_rad <= grid.azimuth_spacing_rad * (1.0 + 1e-12);
}

IndexKind index_kind_from_name(const std::string& name) {
  if (name == "auto") return IndexKind::kAuto;
  if (name == "polar") return IndexKind::kPolar;
  if (name == "embree") return IndexKind::kEmbree;
  throw std::invalid_argument("unknown index '" + name + "' (expected auto, polar or embree)");
}

const char* index_kind_name(IndexKind kind) {
  switch (kind) {
    case IndexKind::kAuto: return "auto";
    case IndexKind::kPolar: return "polar";
    case IndexKind::kEmbree: return "embree";
  }
  return "?";
}

std::unique_ptr<ContainmentIndex> make_containment_index(const OccupancyGrid& grid, IndexKind kind) {
  if (kind == IndexKind::kPolar || (kind == IndexKind::kAuto && polar_index_applies(grid)))
    return std::make_unique<PolarIndex>(grid);
  return std::make_unique<EmbreeIndex>(grid);
}

}  // namespace liraco
