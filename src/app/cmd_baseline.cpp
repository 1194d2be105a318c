// liraco baseline DATASET --method icp|icp-plane|tm|fmt: one of the paper's baselines from a
// guess, written as calibrate writes its result (calibration.json, T_radar_lidar.txt).
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "baseline_cli.hpp"
#include "dataset_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/pending_output.hpp"
#include "liraco/pipeline/baseline_record.hpp"
#include "xi_source.hpp"

namespace liraco::app {
namespace {

struct BaselineCli {
  DatasetCli dataset;
  std::string method = "icp";
  std::string init;
  std::string mount;
  std::string out;
  BaselineOptions options;
};

}  // namespace

CommandRunner add_baseline_command(CLI::App& app) {
  auto cli = std::make_shared<BaselineCli>();
  CLI::App* command = app.add_subcommand(
      "baseline", "calibrate with one of the paper's baselines: icp, icp-plane, tm or fmt");
  cli->dataset.add_to(*command);
  command
      ->add_option(
          "--method", cli->method,
          "icp (point-to-point, all six), icp-plane (point-to-plane), tm (template matching: x, y) or fmt "
          "(Fourier-Mellin: yaw, x, y)")
      ->capture_default_str();
  command
      ->add_option("--init", cli->init,
                   "initial guess: truth, a result or calibration FILE, or roll,pitch,yaw,x,y,z")
      ->required();
  command->add_option("--mount", cli->mount, "nominal mount rotation (default: the dataset's)");
  command->add_option("--out", cli->out, "output folder (calibration.json, T_radar_lidar.txt)")->required();
  add_baseline_options(*command, cli->options, true);
  return [cli]() {
    const BaselineMethod method = baseline_method_from_name(cli->method);
    check_baseline_options(cli->options);
    create_output_folder(cli->out);
    const std::string path = (std::filesystem::path(cli->out) / "calibration.json").string();
    check_output_writable(path);
    const Dataset dataset = load_dataset(cli->dataset.root, cli->dataset.options());
    const MountRotation mount = cli->mount.empty() ? dataset.mount : mount_from_name(cli->mount);
    const Xi initial = resolve_xi(cli->init, dataset, mount);
    BaselineOptions options = cli->options;
    options.min_range_m = dataset.radar_min_range_m;
    const BaselineResult result = run_baseline(method, dataset.frames, mount, initial, options);
    const nlohmann::json out = baseline_record(dataset, mount, result, options, cli->init);
    write_file_atomically(path, out.dump(2) + "\n");
    write_file_atomically((std::filesystem::path(cli->out) / "T_radar_lidar.txt").string(),
                          format_boreas_transform(T_from_xi(result.xi, mount)));
    std::cout << std::fixed << cli->method << " on " << dataset.frames.size() << " frames in "
              << std::setprecision(2) << result.seconds << " s\n     param     initial    estimate"
              << (dataset.T_radar_lidar_truth ? "       error\n" : "\n");
    for (int k = 0; k < 6; ++k) {
      std::cout << std::setw(10) << kXiNames[k] << std::setprecision(4) << std::setw(12) << result.initial[k]
                << std::setw(12) << result.xi[k];
      if (!result.estimated[k])
        std::cout << "   (not estimated)";
      else if (dataset.T_radar_lidar_truth)
        std::cout << std::setw(12) << out["error_vs_truth"]["estimate"][kXiNames[k]].get<double>();
      std::cout << '\n';
    }
    std::cout << "wrote " << path << '\n';
    return 0;
  };
}

}  // namespace liraco::app
