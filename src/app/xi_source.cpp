#include "xi_source.hpp"

#include <filesystem>

#include "liraco/io/extrinsic_file.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/util/input_error.hpp"

namespace liraco::app {

Xi resolve_xi(const std::string& source, const Dataset& dataset, const MountRotation& mount) {
  if (source == "truth") {
    if (!dataset.T_radar_lidar_truth) throw InputError(dataset.root, "has no ground truth: give a file or xi");
    return xi_from_T(*dataset.T_radar_lidar_truth, mount);
  }
  const std::string suffix = ":initial";
  if (source.size() > suffix.size() && source.ends_with(suffix)) {
    const std::string path = source.substr(0, source.size() - suffix.size());
    return xi_from_T(parse_result_guess(read_file_text(path), path), mount);
  }
  if (std::filesystem::exists(source)) return xi_from_T(load_extrinsic_file(source), mount);
  return parse_xi(source);
}

}  // namespace liraco::app
