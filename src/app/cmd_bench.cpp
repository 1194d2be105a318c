// liraco bench: cost evaluations per second and ns per LiDAR point, for both containment
// indexes and 1 / 2 threads, on a dataset and on a Boreas-sized simulated workload.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/cost/cost_function.hpp"
#include "liraco/index/posed_polar_lookup.hpp"
#include "liraco/synth/synthetic_dataset.hpp"
#include "liraco/util/seeded_random.hpp"

namespace liraco::app {
namespace {

struct BenchCli {
  std::vector<std::string> datasets;
  bool boreas_sized = true;
  int boreas_frames = 28;
  double seconds = 2.0;
  std::string work_dir = "build/bench-data";
  bool json = false;
  std::vector<std::string> indexes{"polar", "embree", "posed"};
  bool stream_frames = false;
};

struct Workload {
  std::string name;
  Dataset dataset;
};

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

Workload boreas_sized_workload(const BenchCli& cli) {
  const std::string dir = (std::filesystem::path(cli.work_dir) / ("boreas-sized-v3-" + std::to_string(cli.boreas_frames))).string();
  if (!std::filesystem::exists(dir + "/calib/T_radar_lidar.txt")) {
    std::cerr << "simulating the Boreas-sized workload (" << cli.boreas_frames << " frames, 128 beams) into " << dir << '\n';
    std::filesystem::remove_all(dir);
    SyntheticDatasetOptions options;
    options.frames = cli.boreas_frames;
    options.frame_spacing_m = 6.0;
    options.lidar_azimuth_step_deg = 0.18;  // ~220k points per scan, as the Alpha-Prime gives
    write_synthetic_dataset(dir, options);
  }
  return {"boreas-sized (simulated, " + std::to_string(cli.boreas_frames) + " frames)", load_dataset(dir, DatasetOptions{})};
}

// The two indexes over the sweeps as recorded, and the motion-compensated (posed) frusta.
enum class BenchIndex { kPolar, kEmbree, kPosed };

nlohmann::json bench_one(const Workload& workload, BenchIndex which, int threads, double seconds) {
  PrepareOptions prepare;
  prepare.index = which == BenchIndex::kPolar ? IndexKind::kPolar : IndexKind::kEmbree;
  prepare.motion.compensate = which == BenchIndex::kPosed;
  const auto build_start = std::chrono::steady_clock::now();
  const CostFunction cost(prepare_frames(workload.dataset, prepare),
                          {Restrainer::kParabolic, Objective::kPhi, {}, threads});
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - build_start).count();
  const Xi centre = workload.dataset.T_radar_lidar_truth ? xi_from_T(*workload.dataset.T_radar_lidar_truth, workload.dataset.mount) : Xi{};
  SeededRandom random(7);
  int evaluations = 0;
  double checksum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  while (elapsed < seconds || evaluations < 3) {
    Xi xi = centre;
    for (int k = 0; k < 6; ++k) xi[k] += random.uniform(-1.0, 1.0) * (xi_param_is_angle(k) ? 2.0 : 0.3);
    checksum += cost.evaluate(T_from_xi(xi, workload.dataset.mount)).phi;
    ++evaluations;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  const double per_eval_s = elapsed / evaluations;
  const double ns_per_point = per_eval_s * 1e9 / static_cast<double>(cost.point_count());
  return {{"workload", workload.name},
          {"index", cost.frames().front().index_name()},
          {"threads", threads},
          {"frames", cost.frames().size()},
          {"points", cost.point_count()},
          {"evaluations_per_s", 1.0 / per_eval_s},
          {"ns_per_point", ns_per_point},
          {"ns_per_point_per_core", ns_per_point * threads},
          {"index_build_s", build_s},
          {"bytes_per_point", static_cast<double>(cost.point_bytes()) / static_cast<double>(cost.point_count())},
          {"checksum", checksum}};
}

// The restrainer the cost uses by default (what the bench's cost rows evaluate).
constexpr Restrainer kBenchRestrainer = CostOptions{}.restrainer;

// The exact posed index against the polar approximation, point by point: the in-band candidates
// of every compensated frame at the truth, located by both; time per candidate and disagreements.
nlohmann::json compare_posed_lookups(const Workload& workload) {
  PrepareOptions prepare;
  prepare.motion.compensate = true;
  const std::vector<PreparedFrame> frames = prepare_frames(workload.dataset, prepare);
  const Eigen::Isometry3d T = workload.dataset.T_radar_lidar_truth.value_or(T_from_xi(Xi{}, workload.dataset.mount));
  std::size_t candidates = 0, contained = 0, disagreements = 0;
  double exact_s = 0.0, approximate_s = 0.0, checksum = 0.0;
  for (const PreparedFrame& frame : frames) {
    const PosedPolarLookup approximate(*frame.grid, frame.posed->row_poses(), kBenchRestrainer);
    std::vector<Eigen::Vector3d> points;
    const double tan_half = frame.grid->tan_half_vertical, shift = frame.posed->max_shift_m() + 0.01;
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const Eigen::Vector3d p = frame.radar_point(i, T);
      if (std::abs(p.z()) <= (std::hypot(p.x(), p.y()) + shift) * tan_half) points.push_back(p);
    }
    std::vector<PosedContainment> a(points.size()), b(points.size());
    auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < points.size(); ++i) a[i] = frame.posed->locate(points[i].x(), points[i].y(), points[i].z(), kBenchRestrainer);
    exact_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < points.size(); ++i) b[i] = approximate.locate(points[i].x(), points[i].y(), points[i].z());
    approximate_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (std::size_t i = 0; i < points.size(); ++i) {
      contained += a[i].value > 0.0;
      disagreements += a[i].value != b[i].value;
      checksum += a[i].value + b[i].value;
    }
    candidates += points.size();
  }
  return {{"workload", workload.name},
          {"candidates", candidates},
          {"contained_exact", contained},
          {"disagreements", disagreements},
          {"exact_ns_per_candidate", exact_s * 1e9 / static_cast<double>(std::max<std::size_t>(1, candidates))},
          {"polar_approximation_ns_per_candidate", approximate_s * 1e9 / static_cast<double>(std::max<std::size_t>(1, candidates))},
          {"checksum", checksum}};
}

bool wanted(const BenchCli& cli, BenchIndex which) {
  const char* name = which == BenchIndex::kPolar ? "polar" : which == BenchIndex::kEmbree ? "embree" : "posed";
  return std::find(cli.indexes.begin(), cli.indexes.end(), name) != cli.indexes.end();
}

void print_row(const nlohmann::json& row) {
  const std::string workload = row["workload"].get<std::string>();
  std::cout << std::left << std::setw(40) << (workload.size() < 40 ? workload : workload + ' ') << std::setw(14)
            << row["index"].get<std::string>() << std::right << std::setw(4) << row["threads"].get<int>() << std::setw(10)
            << row["points"].get<std::size_t>() << std::fixed << std::setprecision(1) << std::setw(12)
            << row["evaluations_per_s"].get<double>() << std::setprecision(2) << std::setw(10)
            << row["ns_per_point"].get<double>() << std::setw(12) << row["ns_per_point_per_core"].get<double>()
            << std::setw(10) << row["index_build_s"].get<double>() << std::setw(8) << std::setprecision(1)
            << row["bytes_per_point"].get<double>();
  if (row.contains("vs_polar")) std::cout << std::setw(9) << std::setprecision(2) << row["vs_polar"].get<double>() << 'x';
  std::cout << '\n';
}

}  // namespace

CommandRunner add_bench_command(CLI::App& app) {
  auto cli = std::make_shared<BenchCli>();
  CLI::App* command = app.add_subcommand("bench", "cost evaluations per second for both indexes and 1 / 2 threads");
  command->add_option("datasets", cli->datasets, "datasets to benchmark besides the Boreas-sized workload");
  command->add_flag("!--no-boreas-sized", cli->boreas_sized, "skip the simulated Boreas-sized workload");
  command->add_option("--boreas-frames", cli->boreas_frames, "frames of the Boreas-sized workload")->capture_default_str();
  command->add_option("--seconds", cli->seconds, "time per measurement")->capture_default_str();
  command->add_option("--work-dir", cli->work_dir, "where the simulated workload is cached")->capture_default_str();
  command->add_flag("--json", cli->json, "print JSON");
  command->add_flag("--stream-frames", cli->stream_frames,
                    "hold the datasets' frames without pixels and points, read while preparing (the build s column "
                    "then includes the reading)");
  command->add_option("--indexes", cli->indexes, "which indexes to measure (polar, embree, posed)")
      ->delimiter(',')
      ->check(CLI::IsMember({"polar", "embree", "posed"}))
      ->capture_default_str();
  return [cli]() {
    std::vector<Workload> workloads;
    nlohmann::json loads = nlohmann::json::array();
    for (const std::string& root : cli->datasets) {
      const auto start = std::chrono::steady_clock::now();
      DatasetOptions options;
      options.defer_frames = cli->stream_frames;
      workloads.push_back({root, load_dataset(root, options)});
      loads.push_back({{"workload", root},
                       {"frames", workloads.back().dataset.frames.size()},
                       {"load_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}});
      if (!cli->json)
        std::cout << "read " << root << ": " << loads.back()["frames"].get<std::size_t>() << " frames in " << std::fixed
                  << std::setprecision(1) << loads.back()["load_s"].get<double>() << " s\n";
    }
    if (cli->boreas_sized) workloads.push_back(boreas_sized_workload(*cli));
    nlohmann::json rows = nlohmann::json::array();
    if (!cli->json)
      std::cout << std::left << std::setw(40) << "workload" << std::setw(14) << "index" << std::right << std::setw(4) << "thr"
                << std::setw(10) << "points" << std::setw(12) << "evals/s" << std::setw(10) << "ns/pt" << std::setw(12)
                << "ns/pt/core" << std::setw(10) << "build s" << std::setw(8) << "B/pt" << std::setw(10) << "vs polar"
                << '\n';
    for (const Workload& workload : workloads)
      for (BenchIndex which : {BenchIndex::kPolar, BenchIndex::kEmbree, BenchIndex::kPosed}) {
        if (which == BenchIndex::kPosed && !dataset_moves(workload.dataset)) continue;
        if (!wanted(*cli, which)) continue;
        for (int threads : {1, 2}) {
          rows.push_back(bench_one(workload, which, threads, cli->seconds));
          // The same workload's polar row at the same thread count, when it was measured.
          for (const nlohmann::json& row : rows)
            if (which != BenchIndex::kPolar && row["workload"] == workload.name && row["threads"] == threads &&
                row["index"] == "polar")
              rows.back()["vs_polar"] = rows.back()["ns_per_point"].get<double>() / row["ns_per_point"].get<double>();
          if (!cli->json) print_row(rows.back());
        }
      }
    nlohmann::json posed = nlohmann::json::array();
    for (const Workload& workload : workloads) {
      if (!dataset_moves(workload.dataset) || !wanted(*cli, BenchIndex::kPosed)) continue;
      posed.push_back(compare_posed_lookups(workload));
      if (!cli->json) {
        const nlohmann::json& c = posed.back();
        std::cout << "posed frusta, " << c["workload"].get<std::string>() << ": " << c["candidates"].get<std::size_t>()
                  << " in-band candidates, exact posed index " << std::setprecision(1)
                  << c["exact_ns_per_candidate"].get<double>() << " ns each, polar approximation "
                  << c["polar_approximation_ns_per_candidate"].get<double>() << " ns; they disagree on "
                  << c["disagreements"].get<std::size_t>() << " (of " << c["contained_exact"].get<std::size_t>()
                  << " contained)\n";
      }
    }
    const double peak = peak_rss_mib();
    if (cli->json)
      std::cout << nlohmann::json{{"rows", rows}, {"loads", loads}, {"posed_lookups", posed}, {"peak_rss_mib", peak}}.dump(2)
                << '\n';
    else
      std::cout << "peak resident memory: " << std::setprecision(0) << peak << " MiB\n";
    return 0;
  };
}

}  // namespace liraco::app
