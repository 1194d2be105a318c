#include "liraco/pipeline/baseline_record.hpp"

#include "liraco/io/extrinsic_file.hpp"

namespace liraco {
namespace {

nlohmann::json error_json(const Xi& xi, const Xi& truth, const std::array<bool, 6>& estimated) {
  nlohmann::json out;
  for (int k = 0; k < 6; ++k)
    out[kXiNames[k]] = estimated[k] ? nlohmann::json(xi[k] - truth[k]) : nlohmann::json();
  return out;
}

}  // namespace

nlohmann::json baseline_record(const Dataset& dataset, const MountRotation& mount,
                               const BaselineResult& result, const BaselineOptions& options,
                               const std::string& init_source) {
  nlohmann::json out;
  out["liraco_version"] = LIRACO_VERSION;
  out["method"] = baseline_method_name(result.method);
  out["dataset"] = dataset.root;
  out["layout"] = dataset.layout.name;
  out["frames"] = dataset.frames.size();
  out["estimate"] = extrinsic_to_json(T_from_xi(result.xi, mount), mount);
  out["initial_guess"] = extrinsic_to_json(T_from_xi(result.initial, mount), mount);
  out["initial_guess"]["source"] = init_source;
  nlohmann::json estimated = nlohmann::json::array(), kept = nlohmann::json::array();
  for (int k = 0; k < 6; ++k) (result.estimated[k] ? estimated : kept).push_back(kXiNames[k]);
  out["estimated_parameters"] = estimated;
  out["not_estimated"] = kept;  // left at the initial guess: the method cannot estimate them
  out["score"] = result.score;
  out["score_meaning"] = result.method == BaselineMethod::kIcp || result.method == BaselineMethod::kIcpPlane
                             ? "rms distance of the last iteration's correspondences [m]"
                             : "peak correlation of the bird's-eye images";
  out["iterations"] = result.iterations;
  out["seconds"] = result.seconds;
  out["options"] = {{"bev_resolution_m", options.grid.resolution_m},
                    {"bev_half_extent_m", options.grid.half_extent_m},
                    {"band_m", options.band_m},
                    {"max_shift_m", options.max_shift_m},
                    {"v_threshold", options.v_threshold},
                    {"min_range_m", options.min_range_m},
                    {"icp_iterations", options.icp.iterations},
                    {"icp_max_distance_m", options.icp.max_distance_m},
                    {"icp_final_distance_m", options.icp.final_distance_m}};
  if (dataset.T_radar_lidar_truth) {
    const Xi truth = xi_from_T(*dataset.T_radar_lidar_truth, mount);
    out["ground_truth"] = extrinsic_to_json(*dataset.T_radar_lidar_truth, mount);
    out["ground_truth"]["source"] = dataset.truth_source;
    const std::array<bool, 6> all{true, true, true, true, true, true};
    out["error_vs_truth"] = {{"initial", error_json(result.initial, truth, all)},
                             {"estimate", error_json(result.xi, truth, result.estimated)}};
  }
  return out;
}

}  // namespace liraco
