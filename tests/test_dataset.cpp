// The dataset reader: layout detection, pairing, ego-motion, truth, stationary frames, faults.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "liraco/geometry/rotation.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/occupancy/sweep_structure.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/synth/sensor_models.hpp"
#include "liraco/synth/synthetic_dataset.hpp"
#include "test_support.hpp"

using namespace liraco;
namespace fs = std::filesystem;

namespace {

const Xi kBoreasTruth{0.4, -0.3, -2.0, 0.05, -0.04, 0.2};
const Xi kOrrTruth{-0.3, 0.45, 0.45, 0.1, -0.46, 0.28};

std::string copy_dataset(const std::string& source, const std::string& label) {
  const std::string dir = test::scratch_dir(label);
  fs::copy(source, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  return dir;
}

const DatasetProblem* find_problem(const Dataset& dataset, const std::string& fragment) {
  for (const auto& problem : dataset.problems)
    if (problem.line().find(fragment) != std::string::npos) return &problem;
  return nullptr;
}

}  // namespace

TEST(Dataset, StationaryNeedsFiveSlowSweepsAroundTheFrame) {
  std::vector<std::optional<double>> speeds = {0.0, 0.01, 0.02, 0.0, 0.01, 0.04, 0.2, 0.0, std::nullopt, 0.0};
  const std::vector<bool> stationary = stationary_frames(speeds);
  const std::vector<bool> expected = {false, false, true, true, false, false, false, false, false, false};
  EXPECT_EQ(stationary, expected);
}

TEST(Dataset, RealOrrSample) {
  LIRACO_REQUIRE_SHARED(dir, "orr-2019-01-10-14-36-48");
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  EXPECT_EQ(dataset.layout.name, "orr");
  EXPECT_EQ(dataset.radar_files_found, 5u);
  EXPECT_EQ(dataset.lidar_files_found, 28u);
  ASSERT_EQ(dataset.frames.size(), 5u);
  for (const Frame& frame : dataset.frames) {
    EXPECT_EQ(frame.radar.num_rows, 400);
    EXPECT_EQ(frame.radar.num_bins, 3768);
    EXPECT_DOUBLE_EQ(frame.radar.range.resolution_m, 0.0432);
    ASSERT_EQ(frame.lidar_scans.size(), 1u);
    EXPECT_NEAR(static_cast<double>(frame.lidar_scans[0].size()), 21000.0, 600.0);
    ASSERT_TRUE(frame.ego_motion.has_value());
    EXPECT_GT(frame.ego_motion->speed_mps, 7.0);
    EXPECT_LT(frame.ego_motion->speed_mps, 10.0);
    EXPECT_FALSE(frame.stationary);
  }
  ASSERT_TRUE(dataset.T_radar_lidar_truth.has_value());
  EXPECT_NEAR(dataset.T_radar_lidar_truth->translation().y(), -0.461, 1e-3);
}

TEST(Dataset, RealOrrOverlapPairingTakesEveryScanDuringTheSweep) {
  LIRACO_REQUIRE_SHARED(dir, "orr-2019-01-10-14-36-48");
  DatasetOptions options;
  options.pairing = Pairing::kOverlap;
  const Dataset dataset = load_dataset(dir, options);
  for (const Frame& frame : dataset.frames) {
    EXPECT_GE(frame.lidar_scans.size(), 4u);  // 20 Hz during a 0.25 s sweep
    EXPECT_LE(frame.lidar_scans.size(), 6u);
    for (const LidarScan& scan : frame.lidar_scans) {
      EXPECT_GE(scan.time_s(), frame.radar.first_row_time_s());
      EXPECT_LE(scan.time_s(), frame.radar.last_row_time_s());
    }
  }
}

TEST(Dataset, SimulatedBoreasLayoutReadsBack) {
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kBoreas, 6, 16, 3, kBoreasTruth);
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  EXPECT_EQ(dataset.layout.name, "boreas");
  EXPECT_EQ(dataset.mount.name, "rx180");
  ASSERT_EQ(dataset.frames.size(), 6u);
  EXPECT_DOUBLE_EQ(dataset.frames[0].radar.range.resolution_m, 0.0596);
  EXPECT_DOUBLE_EQ(dataset.frames[0].radar.range.offset_m, -0.31);
  EXPECT_EQ(dataset.frames[0].radar.num_bins, 3360);
  EXPECT_FALSE(dataset.frames[0].lidar_scans[0].point_time_s.empty());
  const Xi truth = xi_from_T(*dataset.T_radar_lidar_truth, dataset.mount);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(truth[k], kBoreasTruth[k], 1e-9);
  // Zero speed everywhere: the frames with two neighbours each side are stationary.
  EXPECT_FALSE(dataset.frames[1].stationary);
  EXPECT_TRUE(dataset.frames[2].stationary);
  EXPECT_TRUE(dataset.frames[3].stationary);
  DatasetOptions stationary;
  stationary.stationary_only = true;
  EXPECT_EQ(load_dataset(dir, stationary).frames.size(), 2u);
  // Every second frame from frame 1, at most two: frames 1 and 3.
  DatasetOptions thinned;
  thinned.first_frame = 1;
  thinned.frame_stride = 2;
  thinned.max_frames = 2;
  const Dataset every_second = load_dataset(dir, thinned);
  ASSERT_EQ(every_second.frames.size(), 2u);
  EXPECT_EQ(every_second.frames[0].radar.source_path, dataset.frames[1].radar.source_path);
  EXPECT_EQ(every_second.frames[1].radar.source_path, dataset.frames[3].radar.source_path);
  thinned.max_frames = 0;
  thinned.frame_stride = 4;
  EXPECT_EQ(load_dataset(dir, thinned).frames.size(), 2u);  // frames 1 and 5
}

TEST(Dataset, ChosenFramesAreTheBestOfEachStretchAndOnlyTheyAreRead) {
  const std::string source = test::small_synthetic_dataset(DatasetLayout::kBoreas, 6, 16, 3, kBoreasTruth);
  const std::string dir = copy_dataset(source, "chosen");
  const Dataset all = load_dataset(dir, DatasetOptions{});
  ASSERT_EQ(all.frames.size(), 6u);
  EXPECT_EQ(all.frame_log_index, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_TRUE(all.frame_score.empty());  // scores only when frames were chosen by them
  const std::vector<double> scores{1.0, 5.0, 2.0, 3.0, 0.0, 9.0};
  DatasetOptions chosen;
  chosen.select_frames = 2;
  int scored_with_pixels = 0;
  chosen.frame_score = [&](const RadarSweep& sweep, double) {
    scored_with_pixels += sweep.power.empty() ? 0 : 1;
    for (std::size_t k = 0; k < all.frames.size(); ++k)
      if (all.frames[k].radar.file_time_us == sweep.file_time_us) return scores[k];
    return -1.0;
  };
  // Stretches {0, 1, 2} and {3, 4, 5}: frames 1 and 5.
  std::vector<fs::path> lidar;
  for (const auto& entry : fs::directory_iterator(dir + "/lidar")) lidar.push_back(entry.path());
  std::sort(lidar.begin(), lidar.end());
  fs::resize_file(lidar[0], fs::file_size(lidar[0]) - 5);  // frame 0's scan: never read when not chosen
  const Dataset best = load_dataset(dir, chosen);
  EXPECT_EQ(scored_with_pixels, 6);
  ASSERT_EQ(best.frames.size(), 2u);
  EXPECT_EQ(best.frames[0].radar.source_path, all.frames[1].radar.source_path);
  EXPECT_EQ(best.frames[1].radar.source_path, all.frames[5].radar.source_path);
  EXPECT_EQ(best.frame_log_index, (std::vector<std::size_t>{1, 5}));
  EXPECT_EQ(best.frame_score, (std::vector<double>{5.0, 9.0}));
  EXPECT_EQ(best.frames[0].radar.power.size(), all.frames[1].radar.power.size());
  EXPECT_EQ(best.frames[1].lidar_scans[0].x_m, all.frames[5].lidar_scans[0].x_m);
  // Chosen among the first four only (--frames 4): stretches {0, 1} and {2, 3}.
  chosen.max_frames = 4;
  EXPECT_EQ(load_dataset(dir, chosen).frame_log_index, (std::vector<std::size_t>{1, 3}));
  // The truncated scan is a fault once its frame is chosen.
  DatasetOptions first;
  first.max_frames = 1;
  try {
    load_dataset(dir, first);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), lidar[0].string());
  }
  DatasetOptions unscored;
  unscored.select_frames = 2;
  EXPECT_THROW(load_dataset(dir, unscored), std::invalid_argument);
}

TEST(FrameSelection, StructureAllAroundOutscoresOneWallOfTheSameWeight) {
  OccupancyGrid grid;
  grid.num_rows = 64;
  for (int row = 0; row < 64; ++row) grid.row_centre_rad.push_back((row + 0.5) * 2.0 * std::numbers::pi / 64 - std::numbers::pi);
  OccupancyGrid spread = grid, wall = grid;
  for (int sector = 0; sector < kStructureSectors; ++sector) spread.cells.push_back({sector * 4, 10, 1.0f});
  for (int k = 0; k < kStructureSectors; ++k) wall.cells.push_back({0, 10 + k, 1.0f});
  EXPECT_NEAR(sweep_structure_score(spread), kStructureSectors * std::log(2.0), 1e-12);
  EXPECT_NEAR(sweep_structure_score(wall), std::log(1.0 + kStructureSectors), 1e-12);
  EXPECT_EQ(sweep_structure_score(grid), 0.0);
  // Azimuths wrap: -pi + 0.5 step and pi - 0.5 step fall in the two sectors beside the seam.
  OccupancyGrid seam = grid;
  seam.cells = {{0, 1, 1.0f}, {63, 1, 1.0f}};
  EXPECT_NEAR(sweep_structure_score(seam), 2.0 * std::log(2.0), 1e-12);
}

TEST(SimulatedSensors, AlphaPrimeBeamsAreDenseNearTheHorizonOrEvenWhenAsked) {
  const LidarModel dense = load_lidar_model("velodyne-alpha-prime"), even = load_lidar_model("velodyne-alpha-prime", 0, true);
  ASSERT_EQ(dense.elevations_deg.size(), 128u);
  ASSERT_EQ(even.elevations_deg.size(), 128u);
  for (std::size_t b = 1; b < 128; ++b) EXPECT_NEAR(even.elevations_deg[b] - even.elevations_deg[b - 1], 40.0 / 128, 1e-12);
  EXPECT_NEAR(even.elevations_deg.front(), -25.0 + 20.0 / 128, 1e-12);
  EXPECT_NEAR(even.elevations_deg.back(), 15.0 - 20.0 / 128, 1e-12);
  // The dense model's beams just above the horizon are 15 * 0.5 * 2 / 128 apart: a third of the
  // even spacing, and its range still spans about -25..+15.
  EXPECT_NEAR(dense.elevations_deg[65] - dense.elevations_deg[64], 15.0 * 0.5 * 2.0 / 128, 1e-3);
  EXPECT_LT(dense.elevations_deg.front(), -24.0);
  EXPECT_GT(dense.elevations_deg.back(), 14.0);
}

TEST(Dataset, SimulatedOrrLayoutReadsBack) {
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kOrr, 3, 8, 4, kOrrTruth);
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  EXPECT_EQ(dataset.layout.name, "orr");
  ASSERT_EQ(dataset.frames.size(), 3u);
  EXPECT_EQ(dataset.frames[0].radar.file_time_us, dataset.frames[0].radar.row_time_us.front());
  const Xi truth = xi_from_T(*dataset.T_radar_lidar_truth, dataset.mount);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(truth[k], kOrrTruth[k], 1e-6);
}

TEST(Dataset, UnknownLayoutIsOneLineNamingTheFolder) {
  const std::string dir = test::scratch_dir("unknown");
  fs::create_directories(dir + "/images");
  try {
    read_dataset(dir, DatasetOptions{});
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), dir);
    EXPECT_NE(std::string(error.what()).find("unknown dataset layout"), std::string::npos);
  }
  EXPECT_THROW(read_dataset(dir + "/missing", DatasetOptions{}), InputError);
}

TEST(Dataset, FaultsInsideTheFolderAreReportedPerFile) {
  const std::string source = test::small_synthetic_dataset(DatasetLayout::kBoreas, 3, 8, 5, kBoreasTruth);
  const std::string dir = copy_dataset(source, "faults");
  std::vector<fs::path> radar, lidar;
  for (const auto& entry : fs::directory_iterator(dir + "/radar")) radar.push_back(entry.path());
  for (const auto& entry : fs::directory_iterator(dir + "/lidar")) lidar.push_back(entry.path());
  std::sort(radar.begin(), radar.end());
  std::sort(lidar.begin(), lidar.end());
  std::ofstream(radar[0], std::ios::binary | std::ios::trunc) << "not a png";  // corrupt sweep
  fs::resize_file(lidar[1], fs::file_size(lidar[1]) - 5);                      // truncated scan
  fs::remove(dir + "/calib/T_radar_lidar.txt");                                // missing calibration
  const Dataset dataset = read_dataset(dir, DatasetOptions{});
  ASSERT_NE(find_problem(dataset, radar[0].string() + ": not a PNG"), nullptr);
  ASSERT_NE(find_problem(dataset, lidar[1].string() + ": size"), nullptr);
  const DatasetProblem* calib = find_problem(dataset, "T_radar_lidar.txt: missing calibration");
  ASSERT_NE(calib, nullptr);
  EXPECT_FALSE(calib->fatal);
  EXPECT_FALSE(dataset.T_radar_lidar_truth.has_value());
  EXPECT_TRUE(dataset.has_fatal_problem());
  EXPECT_THROW(load_dataset(dir, DatasetOptions{}), InputError);
}

TEST(Dataset, SweepWithoutLidarInTimeIsAFault) {
  const std::string source = test::small_synthetic_dataset(DatasetLayout::kBoreas, 3, 8, 6, kBoreasTruth);
  const std::string dir = copy_dataset(source, "unpaired");
  std::vector<fs::path> lidar;
  for (const auto& entry : fs::directory_iterator(dir + "/lidar")) lidar.push_back(entry.path());
  std::sort(lidar.begin(), lidar.end());
  fs::remove(lidar[2]);
  const Dataset dataset = read_dataset(dir, DatasetOptions{});
  ASSERT_NE(find_problem(dataset, "no LiDAR scan in time"), nullptr);
  EXPECT_THROW(load_dataset(dir, DatasetOptions{}), InputError);
  DatasetOptions drop;
  drop.drop_unpaired = true;
  EXPECT_EQ(load_dataset(dir, drop).frames.size(), 2u);
}
