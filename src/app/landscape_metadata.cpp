#include "landscape_metadata.hpp"

#include <nlohmann/json.hpp>

namespace liraco::app {

LandscapeMetadata landscape_metadata(const Dataset& dataset, const EngineCli& engine, const std::string& pairing,
                                     const CostFunction& cost, const std::string& centre_source) {
  LandscapeMetadata m;
  m.text = {{"liraco_version", LIRACO_VERSION},
            {"dataset", dataset.root},
            {"layout", dataset.layout.name},
            {"pairing", pairing},
            {"index", cost.frames().front().index_name()},
            {"ground_removal", engine.prepare.lidar.ground.enabled ? "on" : "off"},
            {"centre_source", centre_source}};
  const nlohmann::json settings = engine.to_json();
  for (const auto& [key, value] : settings.items()) {
    if (value.is_number()) m.numbers.push_back({key, value.get<double>()});
    else if (value.is_string()) m.text.push_back({key, value.get<std::string>()});
    else if (value.is_boolean() && key != "ground_removal") m.text.push_back({key, value.get<bool>() ? "on" : "off"});
  }
  m.numbers.push_back({"seed", static_cast<double>(engine.prepare.lidar.ground.seed)});
  m.numbers.push_back({"frames", static_cast<double>(cost.frames().size())});
  m.numbers.push_back({"lidar_points", static_cast<double>(cost.point_count())});
  return m;
}

}  // namespace liraco::app
