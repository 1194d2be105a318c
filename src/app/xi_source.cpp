#include "xi_source.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "liraco/io/extrinsic_file.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/input_error.hpp"

namespace liraco::app {

Xi resolve_xi(const std::string& source, const Dataset& dataset, const MountRotation& mount) {
  if (source == "truth") {
    if (!dataset.T_radar_lidar_truth) throw InputError(dataset.root, "has no ground truth: give a file or xi");
    return xi_from_T(*dataset.T_radar_lidar_truth, mount);
  }
  const std::string suffix = ":initial";
  if (source.size() > suffix.size() && source.ends_with(suffix)) {
    const std::string path = source.substr(0, source.size() - suffix.size());
    nlohmann::json result;
    try {
      result = nlohmann::json::parse(read_file_text(path));
    } catch (const nlohmann::json::exception& error) {
      throw InputError(path, std::string("invalid JSON: ") + error.what());
    }
    if (!result.contains("initial_guess")) throw InputError(path, "has no initial_guess");
    return xi_from_T(extrinsic_from_json(result["initial_guess"], path), mount);
  }
  if (std::filesystem::exists(source)) return xi_from_T(load_extrinsic_file(source), mount);
  return parse_xi(source);
}

}  // namespace liraco::app
