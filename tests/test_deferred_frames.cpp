// Deferred frames (--stream-frames): a dataset held without pixels and points reads each frame
// back exactly as the whole load holds it, prepares to the same costs, and names a file that
// changed or vanished since it was read.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>

#include "liraco/cost/cost_function.hpp"
#include "liraco/cost/prepared_frame.hpp"
#include "liraco/geometry/extrinsic.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/io/radar_png.hpp"
#include "liraco/synth/synthetic_dataset.hpp"
#include "liraco/util/input_error.hpp"
#include "test_support.hpp"

using namespace liraco;
namespace fs = std::filesystem;

namespace {

std::string driving_dataset() {
  const std::string dir = test::scratch_dir("deferred-drive");
  fs::remove_all(dir);
  SyntheticDatasetOptions sim;
  sim.layout = DatasetLayout::kOrr;  // no per-point times in the files: read_frame estimates them
  sim.frames = 3;
  sim.lidar_beams = 8;
  sim.driving = true;
  sim.yaw_rate_degps = 6.0;
  sim.seed = 5;
  write_synthetic_dataset(dir, sim);
  return dir;
}

DatasetOptions overlap(bool deferred) {
  DatasetOptions options;
  options.pairing = Pairing::kOverlap;
  options.defer_frames = deferred;
  return options;
}

}  // namespace

TEST(DeferredFrames, ReadBackAsTheWholeLoadHoldsThemAndPrepareToTheSameCosts) {
  const std::string dir = driving_dataset();
  const Dataset whole = load_dataset(dir, overlap(false));
  const Dataset deferred = load_dataset(dir, overlap(true));
  ASSERT_TRUE(deferred.frames_deferred);
  ASSERT_EQ(deferred.frames.size(), whole.frames.size());
  for (std::size_t k = 0; k < whole.frames.size(); ++k) {
    const Frame& held = deferred.frames[k];
    EXPECT_TRUE(held.radar.power.empty());
    ASSERT_EQ(held.lidar_scans.size(), whole.frames[k].lidar_scans.size());
    for (const LidarScan& scan : held.lidar_scans) EXPECT_TRUE(scan.empty());
    const Frame read = read_frame(deferred, k);
    EXPECT_EQ(read.radar.power, whole.frames[k].radar.power);
    EXPECT_EQ(read.radar.row_time_us, whole.frames[k].radar.row_time_us);
    ASSERT_TRUE(read.ego_motion.has_value());
    for (std::size_t s = 0; s < read.lidar_scans.size(); ++s) {
      const LidarScan &a = read.lidar_scans[s], &b = whole.frames[k].lidar_scans[s];
      EXPECT_EQ(a.source_path, b.source_path);
      EXPECT_EQ(a.x_m, b.x_m);
      EXPECT_EQ(a.z_m, b.z_m);
      EXPECT_EQ(a.point_time_s, b.point_time_s);
    }
  }
  PrepareOptions prepare;
  prepare.motion.compensate = true;
  const CostFunction a(prepare_frames(whole, prepare), {}), b(prepare_frames(deferred, prepare), {});
  ASSERT_EQ(a.point_count(), b.point_count());
  const Eigen::Isometry3d T = T_from_xi(default_truth_xi(DatasetLayout::kOrr), whole.mount);
  const CostValue va = a.evaluate(T), vb = b.evaluate(T);
  EXPECT_EQ(va.phi, vb.phi);
  EXPECT_EQ(va.contained_points, vb.contained_points);
  EXPECT_GT(va.contained_points, 50);
}

TEST(DeferredFrames, AFileChangedOrGoneSinceTheLoadIsNamed) {
  const std::string dir = driving_dataset();
  const Dataset deferred = load_dataset(dir, overlap(true));
  const std::string scan = deferred.frames[1].lidar_scans.front().source_path;
  fs::remove(scan);
  EXPECT_NO_THROW(read_frame(deferred, 0));
  try {
    read_frame(deferred, 1);
    FAIL() << "a vanished scan was read";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), scan);
  }
  // A sweep replaced by one with fewer range bins.
  Frame frame = read_frame(deferred, 2);
  RadarSweep& shorter = frame.radar;
  const int bins = shorter.num_bins - 100;
  std::vector<std::uint8_t> power;
  for (int row = 0; row < shorter.num_rows; ++row)
    for (int bin = 0; bin < bins; ++bin) power.push_back(shorter.power_at(row, bin));
  shorter.num_bins = bins;
  shorter.power = power;
  write_oxford_radar_png(shorter.source_path, shorter);
  try {
    read_frame(deferred, 2);
    FAIL() << "a sweep of another size was read";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), shorter.source_path);
    EXPECT_NE(std::string(error.what()).find("changed on disk"), std::string::npos) << error.what();
  }
}

TEST(DeferredFrames, ASelectionWhoseFilesExceedTheThresholdIsDeferred) {
  const std::string dir = driving_dataset();
  DatasetOptions options = overlap(false);
  options.defer_frames_above_bytes = 1;  // any file is more
  EXPECT_TRUE(load_dataset(dir, options).frames_deferred);
  options.defer_frames_above_bytes = std::uintmax_t{1} << 40;
  EXPECT_FALSE(load_dataset(dir, options).frames_deferred);
  options.max_frames = 1;  // the selection's files count, not the folder's
  std::uintmax_t one_frame = 0;
  const Dataset first = load_dataset(dir, options);
  one_frame += std::filesystem::file_size(first.frames[0].radar.source_path);
  for (const LidarScan& scan : first.frames[0].lidar_scans) one_frame += std::filesystem::file_size(scan.source_path);
  options.defer_frames_above_bytes = one_frame;
  EXPECT_FALSE(load_dataset(dir, options).frames_deferred);
  options.defer_frames_above_bytes = one_frame - 1;
  EXPECT_TRUE(load_dataset(dir, options).frames_deferred);
}
