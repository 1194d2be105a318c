#include "liraco/pipeline/model_variants.hpp"

#include <memory>

namespace liraco {

std::vector<std::pair<std::string, EngineSettings>> model_variant_settings(const EngineSettings& engine) {
  std::vector<std::pair<std::string, EngineSettings>> variants;
  for (const double scale : {0.78, 1.33}) {
    EngineSettings variant = engine;
    variant.prepare.occupancy.vertical_beamwidth_deg *= scale;
    variants.emplace_back(scale < 1.0 ? "vertical beamwidth x0.78" : "vertical beamwidth x1.33", variant);
  }
  EngineSettings response = engine;
  response.cost.restrainer = engine.cost.restrainer == Restrainer::kBox ? Restrainer::kParabolic : Restrainer::kBox;
  variants.emplace_back(std::string("restrainer ") + restrainer_name(response.cost.restrainer), response);
  EngineSettings density = engine;
  density.prepare.lidar.beam_density_weighting = !engine.prepare.lidar.beam_density_weighting;
  variants.emplace_back(density.prepare.lidar.beam_density_weighting ? "beam-density weighting on"
                                                                     : "beam-density weighting off",
                        density);
  EngineSettings objective = engine;
  objective.cost.objective = engine.cost.objective == Objective::kCoverage ? Objective::kPhi : Objective::kCoverage;
  variants.emplace_back(std::string("objective ") + objective_name(objective.cost.objective), objective);
  return variants;
}

ModelVariants model_variants_of(const Dataset& dataset, const EngineSettings& engine) {
  auto settings = std::make_shared<std::vector<std::pair<std::string, EngineSettings>>>(model_variant_settings(engine));
  ModelVariants variants;
  for (const auto& [name, unused] : *settings) variants.names.push_back(name);
  // A variant that prepares the frames as the engine does (another restrainer or objective) scores
  // the estimate's own frames: no second preparation, no second set of indexes in memory.
  variants.build = [&dataset, settings, prepared = engine.prepare](std::size_t v, const CostFunction& estimate) {
    EngineSettings used = (*settings)[v].second;
    if (used.prepare == prepared) {
      used.validate();
      return estimate.with_options(used.cost);
    }
    return build_cost_function(dataset, used);
  };
  return variants;
}

}  // namespace liraco
