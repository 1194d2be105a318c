// liraco inspect DATASET: what a user checks first about a dataset.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "dataset_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/geometry/rotation.hpp"
#include "liraco/io/extrinsic_file.hpp"
#include "report_format.hpp"

namespace liraco::app {
namespace {

struct InspectCli {
  DatasetCli dataset;
  bool json = false;
  bool print_layout = false;
};

nlohmann::json mount_json(const MountRotation& mount) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({mount.R(r, 0) + 0.0, mount.R(r, 1) + 0.0, mount.R(r, 2) + 0.0});  // + 0.0: no -0
  return {{"name", mount.name}, {"R_mount", rows}};
}

nlohmann::json radar_summary(const Dataset& dataset) {
  nlohmann::json radar;
  radar["files_found"] = dataset.radar_files_found;
  if (dataset.frames.empty()) return radar;
  const RadarSweep& sweep = dataset.frames.front().radar;
  radar["rows"] = sweep.num_rows;
  radar["bins"] = sweep.num_bins;
  radar["resolution_m"] = sweep.range.resolution_m;
  radar["range_offset_m"] = sweep.range.offset_m;
  radar["bin_centre_fraction"] = sweep.range.bin_centre_fraction;
  radar["max_range_m"] = sweep.max_range_m();
  radar["azimuth_reading"] = azimuth_reading_name(sweep.azimuth_reading);
  radar["first_encoder_count"] = sweep.encoder_count.front();
  radar["encoder_step"] = sweep.num_rows > 1 ? sweep.encoder_count[1] - sweep.encoder_count[0] : 0;
  radar["regular_azimuths"] = sweep.has_regular_azimuths();
  radar["sweep_duration_s"] = sweep.last_row_time_s() - sweep.first_row_time_s();
  radar["min_range_m"] = dataset.radar_min_range_m;
  return radar;
}

nlohmann::json frame_summary(const Frame& frame) {
  nlohmann::json out;
  out["radar_file"] = frame.radar.source_path;
  out["middle_time_s"] = frame.radar.middle_time_s();
  out["valid_rows"] = std::count(frame.radar.row_valid.begin(), frame.radar.row_valid.end(), true);
  nlohmann::json scans = nlohmann::json::array();
  for (const LidarScan& scan : frame.lidar_scans)
    scans.push_back({{"file", scan.source_path},
                     {"points", scan.size()},
                     {"gap_to_sweep_middle_ms", (scan.time_s() - frame.radar.middle_time_s()) * 1e3}});
  out["lidar_scans"] = scans;
  out["speed_mps"] = frame.ego_motion ? nlohmann::json(frame.ego_motion->speed_mps) : nlohmann::json();
  out["stationary"] = frame.stationary;
  return out;
}

nlohmann::json inspect_report(const Dataset& dataset, const DatasetOptions& options) {
  nlohmann::json report;
  report["dataset"] = dataset.root;
  report["layout"] = dataset.layout.name;
  report["mount"] = dataset.mount.name;
  report["mount_rotation"] = mount_json(dataset.mount);
  report["layout_source"] = dataset.layout_source;
  report["layout_description"] = layout_yaml(dataset.layout);
  report["pairing"] = pairing_name(options.pairing);
  report["radar"] = radar_summary(dataset);
  std::vector<std::size_t> points;
  for (const Frame& frame : dataset.frames)
    for (const LidarScan& scan : frame.lidar_scans) points.push_back(scan.size());
  nlohmann::json lidar;
  lidar["files_found"] = dataset.lidar_files_found;
  lidar["layout"] = lidar_file_format_name(dataset.layout.lidar.format);
  lidar["scans_paired"] = points.size();
  lidar["scans_unpaired"] = dataset.lidar_scans_unpaired;
  if (!points.empty()) {
    double sum = 0.0;
    for (std::size_t n : points) sum += static_cast<double>(n);
    lidar["points_per_scan"] = {{"min", *std::min_element(points.begin(), points.end())},
                                {"mean", sum / static_cast<double>(points.size())},
                                {"max", *std::max_element(points.begin(), points.end())}};
  }
  report["lidar"] = lidar;
  nlohmann::json frames = nlohmann::json::array();
  int stationary = 0;
  for (std::size_t k = 0; k < dataset.frames.size(); ++k) {
    nlohmann::json summary = frame_summary(dataset.frames[k]);
    summary["log_index"] = dataset.frame_log_index[k];
    if (k < dataset.frame_score.size()) summary["structure_score"] = dataset.frame_score[k];
    frames.push_back(summary);
    stationary += dataset.frames[k].stationary ? 1 : 0;
  }
  report["frames"] = frames;
  report["frame_count"] = dataset.frames.size();
  report["stationary_frames"] = stationary;
  if (dataset.frames.size() > 1) {
    const double span = dataset.frames.back().radar.middle_time_s() - dataset.frames.front().radar.middle_time_s();
    report["mean_sweep_period_s"] = span / static_cast<double>(dataset.frames.size() - 1);
  }
  if (dataset.T_radar_lidar_truth) {
    nlohmann::json truth = extrinsic_to_json(*dataset.T_radar_lidar_truth, dataset.mount);
    truth["source"] = dataset.truth_source;
    truth["euler_zyx_deg"] = euler_json(dataset.T_radar_lidar_truth->linear());
    report["ground_truth"] = truth;
  } else {
    report["ground_truth"] = nullptr;
  }
  nlohmann::json problems = nlohmann::json::array();
  for (const DatasetProblem& problem : dataset.problems)
    problems.push_back({{"where", problem.where}, {"what", problem.what}, {"fatal", problem.fatal}});
  report["problems"] = problems;
  return report;
}

void print_frames(const nlohmann::json& report) {
  std::cout << "frames: " << report["frame_count"] << " (stationary: " << report["stationary_frames"]
            << ")\n";
  for (const auto& frame : report["frames"]) {
    std::cout << "  " << frame["radar_file"].get<std::string>() << "  scans " << frame["lidar_scans"].size();
    for (const auto& scan : frame["lidar_scans"])
      std::cout << " [" << scan["points"] << " pts, " << std::fixed << std::setprecision(1)
                << scan["gap_to_sweep_middle_ms"].get<double>() << " ms]";
    if (!frame["speed_mps"].is_null())
      std::cout << "  speed " << std::setprecision(2) << frame["speed_mps"].get<double>() << " m/s";
    std::cout << (frame["stationary"].get<bool>() ? "  stationary" : "");
    if (frame.contains("structure_score"))
      std::cout << "  structure " << std::setprecision(1) << frame["structure_score"].get<double>();
    std::cout << '\n';
  }
}

void print_text(const nlohmann::json& report) {
  std::cout << "dataset: " << report["dataset"].get<std::string>() << "\nlayout: "
            << report["layout"].get<std::string>() << " (mount " << report["mount"].get<std::string>()
            << ", pairing " << report["pairing"].get<std::string>() << "; from "
            << report["layout_source"].get<std::string>() << ")\n";
  const auto& R = report["mount_rotation"]["R_mount"];
  std::cout << "mount: LiDAR axes in radar axes (x = azimuth 0, y = azimuth 90 deg), R_mount = [";
  for (int r = 0; r < 3; ++r)
    std::cout << (r ? "; " : "") << R[r][0].get<double>() << ' ' << R[r][1].get<double>() << ' ' << R[r][2].get<double>();
  std::cout << "]\n";
  const auto& radar = report["radar"];
  std::cout << "radar: " << radar["files_found"] << " files";
  if (radar.contains("rows"))
    std::cout << ", " << radar["rows"] << " x " << radar["bins"] << " bins at " << std::setprecision(6)
              << radar["resolution_m"].get<double>() << " m (offset " << radar["range_offset_m"].get<double>()
              << " m, max range " << std::setprecision(4) << radar["max_range_m"].get<double>()
              << " m), azimuths regular: " << (radar["regular_azimuths"].get<bool>() ? "yes" : "no")
              << ", encoder first " << radar["first_encoder_count"] << " step " << radar["encoder_step"]
              << ", reading " << radar["azimuth_reading"].get<std::string>() << ", sweep "
              << radar["sweep_duration_s"].get<double>() << " s";
  const auto& lidar = report["lidar"];
  std::cout << "\nlidar: " << lidar["files_found"] << " files (" << lidar["layout"].get<std::string>()
            << "), " << lidar["scans_paired"] << " paired, " << lidar["scans_unpaired"] << " unpaired";
  if (lidar.contains("points_per_scan"))
    std::cout << ", points per scan min " << lidar["points_per_scan"]["min"] << " mean "
              << std::setprecision(0) << std::fixed << lidar["points_per_scan"]["mean"].get<double>()
              << " max " << lidar["points_per_scan"]["max"];
  std::cout << "\n";
  print_frames(report);
  if (report["ground_truth"].is_null()) {
    std::cout << "ground truth: none\n";
  } else {
    print_extrinsic("ground truth T_radar_lidar (" + report["ground_truth"]["source"].get<std::string>() + ")",
                    report["ground_truth"]);
  }
  std::cout << "problems: " << report["problems"].size() << '\n';
  for (const auto& problem : report["problems"])
    std::cout << "  " << (problem["fatal"].get<bool>() ? "error: " : "warning: ")
              << problem["where"].get<std::string>() << ": " << problem["what"].get<std::string>() << '\n';
  std::cout << "layout description (inspect --print-layout > liraco.yaml to keep and edit it):\n"
            << report["layout_description"].get<std::string>();
}

}  // namespace

CommandRunner add_inspect_command(CLI::App& app) {
  auto cli = std::make_shared<InspectCli>();
  CLI::App* command = app.add_subcommand("inspect", "report what a dataset holds and every problem found");
  cli->dataset.add_to(*command);
  command->add_flag("--json", cli->json, "print the report as JSON");
  command->add_flag("--print-layout", cli->print_layout,
                    "print only the effective layout description (YAML, for --layout FILE or liraco.yaml)");
  return [cli]() {
    const DatasetOptions options = cli->dataset.options();
    if (cli->print_layout) {
      std::string source;
      std::cout << layout_yaml(resolve_layout(cli->dataset.root, options, source));
      return 0;
    }
    const Dataset dataset = read_dataset(cli->dataset.root, options);
    const nlohmann::json report = inspect_report(dataset, options);
    if (cli->json)
      std::cout << report.dump(2) << '\n';
    else
      print_text(report);
    for (const DatasetProblem& problem : dataset.problems)
      if (problem.fatal) std::cerr << "liraco: error: " << problem.line() << '\n';
    return dataset.has_fatal_problem() ? 1 : 0;
  };
}

}  // namespace liraco::app
