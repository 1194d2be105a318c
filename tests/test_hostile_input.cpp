// Hostile and broken input in the library: every reader refuses what is not finite or in range,
// outputs never follow a planted link, degenerate sweeps are faults, one bad LiDAR point does
// not move every point's time. Each case failed before its fix.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "liraco/cost/cost_function.hpp"
#include "liraco/geometry/rotation.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/io/csv_table.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/io/ego_motion_files.hpp"
#include "liraco/io/extrinsic_file.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/hdf5_file.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/io/landscape_checkpoint.hpp"
#include "liraco/io/task_checkpoint.hpp"
#include "liraco/io/pending_output.hpp"
#include "liraco/io/radar_png.hpp"
#include "liraco/lidar/spin_times.hpp"
#include "liraco/util/checked_number.hpp"
#include "liraco/util/seeded_random.hpp"
#include "test_support.hpp"

using namespace liraco;
namespace fs = std::filesystem;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string message_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const std::exception& error) {
    return error.what();
  }
  return "";
}

const std::string kOrrHeader =
    "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,destination_radar_timestamp\n";
const std::string kOrrRow = "1500000000250000,1500000000000000,2.5,-0.01,0,0,0,-0.004,1500000000125000,1499999999875000\n";

}  // namespace

TEST(CheckedNumber, OnlyWholeFiniteNumbersPass) {
  EXPECT_EQ(parse_finite_number("1.5"), 1.5);
  EXPECT_EQ(parse_finite_number("+2e3"), 2000.0);
  EXPECT_EQ(parse_finite_number("-0.25"), -0.25);
  for (const char* bad : {"nan", "-nan", "inf", "-inf", "infinity", "1e300000", "1e999", "", "+", "++1", "1.5x", " 1",
                          "0x10", "1,5"})
    EXPECT_FALSE(parse_finite_number(bad).has_value()) << bad;
  EXPECT_FALSE(parse_number_in("101", -100, 100).has_value());
  EXPECT_EQ(parse_number_in("100", -100, 100), 100.0);
}

TEST(InputErrors, MessagesAreOneLineOfBoundedLength) {
  const InputError error("a\nb.json", std::string("bad byte \0 here\nand a second line", 34) + std::string(5000, 'x'));
  const std::string what = error.what();
  EXPECT_EQ(what.find('\n'), std::string::npos);
  EXPECT_NE(what.find("\\x00 here\\x0aand"), std::string::npos) << what;  // the NUL no longer cuts it
  EXPECT_LT(what.size(), 1000u);
  EXPECT_EQ(what.substr(what.size() - 3), "...");
}

TEST(CsvNumbers, NonFiniteAndOverflowingCellsAreRefusedWithTheirLine) {
  for (const char* cell : {"nan", "inf", "-inf", "1e999", "NaN"}) {
    const std::string text = "a,b\n1,2\n3," + std::string(cell) + "\n";
    const std::string what = message_of([&] { parse_csv_table(text, "t.csv"); });
    EXPECT_NE(what.find("t.csv: line 3"), std::string::npos) << cell << ": " << what;
  }
  EXPECT_EQ(parse_csv_table("a,b\n1,2\n\n3,4\n", "t.csv").line_numbers, (std::vector<std::size_t>{2, 4}));
}

TEST(EgoMotionFiles, ImplausibleRowsAreRefusedNamingTheLine) {
  // 1e300 m in 0.25 s, a timestamp of 1e300 us, a yaw of 100 rad in 0.25 s.
  const std::string far = "1500000000250000,1500000000000000,1e300,0,0,0,0,0,1500000000125000,1499999999875000\n";
  const std::string late = "1500000000250000,1500000000000000,2.5,0,0,0,0,0,1e300,1499999999875000\n";
  const std::string spin = "1500000000250000,1500000000000000,2.5,0,0,0,0,100,1500000000125000,1499999999875000\n";
  for (const std::string& row : {far, late, spin}) {
    const std::string what = message_of([&] { orr_radar_odometry_from_table(parse_csv_table(kOrrHeader + kOrrRow + row, "o.csv")); });
    EXPECT_NE(what.find("o.csv: line 3"), std::string::npos) << what;
  }
  EXPECT_EQ(orr_radar_odometry_from_table(parse_csv_table(kOrrHeader + kOrrRow, "o.csv")).size(), 1u);
  const std::string boreas = "GPSTime,vel_east,vel_north,vel_up,angvel_z\n1600000000000000,5,0,0,0.01\n";
  EXPECT_EQ(boreas_radar_poses_from_table(parse_csv_table(boreas, "b.csv")).size(), 1u);
  EXPECT_THROW(boreas_radar_poses_from_table(parse_csv_table(boreas + "1600000000250000,1e200,0,0,0\n", "b.csv")), InputError);
}

TEST(EgoMotionFiles, AHeaderWithoutRowsIsAWarningLikeAMissingFile) {
  const std::string source = test::small_synthetic_dataset(DatasetLayout::kBoreas, 3, 8, 5, {0.4, -0.3, -2.0, 0.05, -0.04, 0.2});
  const std::string dir = test::scratch_dir("header-only");
  fs::copy(source, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  const std::string poses = dir + "/applanix/radar_poses.csv";
  const std::string text = read_text(poses);
  write_text(poses, text.substr(0, text.find('\n') + 1));
  const Dataset dataset = read_dataset(dir, DatasetOptions{});
  const auto problem = std::find_if(dataset.problems.begin(), dataset.problems.end(),
                                    [](const DatasetProblem& p) { return p.line().find("has no rows") != std::string::npos; });
  ASSERT_NE(problem, dataset.problems.end());
  EXPECT_FALSE(problem->fatal);
  write_text(poses, text + "1600000000000000,nan,0,0,0,0,0,0,0,0,0,0,0\n");
  EXPECT_THROW(load_dataset(dir, DatasetOptions{}), InputError);
}

TEST(Extrinsics, FarTranslationsAndAnglesAreRefused) {
  EXPECT_THROW(parse_boreas_transform("1 0 0 0\n0 1 0 0\n0 0 1 1e300\n0 0 0 1\n", "T.txt"), InputError);
  EXPECT_THROW(parse_boreas_transform("1 0 0 0\n0 1 0 0\n0 0 1 150\n0 0 0 1\n", "T.txt"), InputError);
  EXPECT_NO_THROW(parse_boreas_transform("1 0 0 0\n0 1 0 0\n0 0 1 2.5\n0 0 0 1\n", "T.txt"));
  EXPECT_THROW(parse_orr_extrinsic("0 0 1e300 0 0 0", "e.txt"), InputError);
  EXPECT_THROW(parse_orr_extrinsic("0 0 0 0 0 1e20", "e.txt"), InputError);
  EXPECT_THROW(parse_xi("0,0,1e20,0,0,0"), std::invalid_argument);
  EXPECT_THROW(parse_xi("0,0,0,0,0,1e300"), std::invalid_argument);
  EXPECT_THROW(parse_xi("0,0,0,0,0,nan"), std::invalid_argument);
  EXPECT_THROW(parse_extrinsic_text("{\"T_radar_lidar\": [[1,0,0,0],[0,1,0,0],[0,0,1,1e300],[0,0,0,1]]}", "g.json"),
               InputError);
  EXPECT_THROW(parse_extrinsic_text("[1, 2]", "g.json"), InputError);
  EXPECT_THROW(parse_result_guess("{}", "r.json"), InputError);
}

TEST(PendingOutput, NeverWritesThroughAPlantedLink) {
  const std::string dir = test::scratch_dir("planted");
  const std::string victim = dir + "/victim.txt";
  write_text(victim, "precious");
  // A link at the old fixed temporary name, and one at the final name itself.
  fs::create_symlink(victim, dir + "/out.json.partial");
  write_file_atomically(dir + "/out.json", "{}\n");
  EXPECT_EQ(read_text(victim), "precious");
  fs::create_symlink(victim, dir + "/linked.json");
  write_file_atomically(dir + "/linked.json", "new\n");
  EXPECT_EQ(read_text(victim), "precious");
  EXPECT_FALSE(fs::is_symlink(dir + "/linked.json"));  // the link is replaced, its target untouched
  EXPECT_EQ(read_text(dir + "/linked.json"), "new\n");
  // An HDF5 file created at an output's temporary name, with the name pre-empted by a link.
  PendingOutput output(dir + "/x.h5");
  output.release_name();
  fs::create_symlink(victim, output.temporary_path());
  EXPECT_THROW(Hdf5File::create_new(output.temporary_path()), InputError);
  EXPECT_EQ(read_text(victim), "precious");
  fs::remove(output.temporary_path());
}

TEST(PendingOutput, BadTargetsAreRefusedAndNothingIsLeftBehind) {
  const std::string dir = test::scratch_dir("targets");
  EXPECT_THROW(PendingOutput{""}, InputError);
  EXPECT_THROW(PendingOutput{dir}, InputError);
  EXPECT_THROW(check_output_writable("/proc/liraco-cannot-write-here"), InputError);
  EXPECT_THROW(check_output_writable(dir + "/no/such/folder/x.json"), InputError);
  { PendingOutput abandoned(dir + "/a.json"); abandoned.write("half"); }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::create_directories(dir + "/real");
  fs::create_directory_symlink(dir + "/real", dir + "/sub");
  EXPECT_THROW(create_output_folder(dir + "/sub"), InputError);
}

TEST(FileReading, NonRegularFilesAndHugeTimestampsAreFaults) {
  const std::string dir = test::scratch_dir("fifo");
  ASSERT_EQ(mkfifo((dir + "/guess.json").c_str(), 0600), 0);
  EXPECT_THROW(read_file_text(dir + "/guess.json"), InputError);  // would block forever
  EXPECT_THROW(read_file_bytes(dir), InputError);
  EXPECT_THROW(timestamp_from_file_name("9999999999999999999.png"), InputError);
  EXPECT_EQ(timestamp_from_file_name("01547131046353776.png"), 1547131046353776);
}

TEST(RadarSweeps, AnEncoderThatDoesNotTurnIsAFault) {
  RadarSweep sweep;
  sweep.num_rows = 40;
  sweep.num_bins = 20;
  for (int r = 0; r < sweep.num_rows; ++r) {
    sweep.row_time_us.push_back(1547131046353776LL + 631LL * r);
    sweep.encoder_count.push_back(700);
    sweep.row_flag.push_back(255);
  }
  sweep.power.assign(static_cast<std::size_t>(sweep.num_rows * sweep.num_bins), 100);
  const std::string what = message_of([&] { decode_oxford_radar_png(encode_oxford_radar_png(sweep), "s.png"); });
  EXPECT_NE(what.find("s.png: the encoder counts do not advance"), std::string::npos) << what;
  for (int r = 0; r < sweep.num_rows; ++r) sweep.encoder_count[r] = static_cast<std::uint16_t>((300 + 140 * r) % 5600);
  EXPECT_NO_THROW(decode_oxford_radar_png(encode_oxford_radar_png(sweep), "s.png"));  // one wrap is a turn
}

TEST(DatasetFaults, DegenerateSweepsAreFaultsNamingTheFile) {
  const std::string source = test::small_synthetic_dataset(DatasetLayout::kOrr, 3, 8, 7, {-0.3, 0.45, 0.45, 0.1, -0.46, 0.28});
  std::vector<fs::path> radar;
  for (const auto& entry : fs::directory_iterator(source + "/radar")) radar.push_back(entry.path());
  std::sort(radar.begin(), radar.end());
  const auto problem_with = [](const Dataset& dataset, const std::string& fragment) {
    return std::any_of(dataset.problems.begin(), dataset.problems.end(), [&](const DatasetProblem& p) {
      return p.fatal && p.line().find(fragment) != std::string::npos;
    });
  };
  {  // every row flagged invalid
    const std::string dir = test::scratch_dir("all-invalid");
    fs::copy(source, dir, fs::copy_options::recursive);
    const std::string path = dir + "/radar/" + radar[1].filename().string();
    RadarSweep sweep = load_oxford_radar_png(path);
    std::fill(sweep.row_flag.begin(), sweep.row_flag.end(), 0);
    write_oxford_radar_png(path, sweep);
    EXPECT_TRUE(problem_with(read_dataset(dir, DatasetOptions{}), radar[1].filename().string() + ": every row is flagged invalid"));
  }
  {  // one sweep narrower than the others
    const std::string dir = test::scratch_dir("narrow");
    fs::copy(source, dir, fs::copy_options::recursive);
    const std::string path = dir + "/radar/" + radar[2].filename().string();
    RadarSweep sweep = load_oxford_radar_png(path);
    RadarSweep narrow = sweep;
    narrow.num_bins = sweep.num_bins - 10;
    narrow.power.clear();
    for (int r = 0; r < sweep.num_rows; ++r)
      narrow.power.insert(narrow.power.end(), sweep.power.begin() + r * sweep.num_bins,
                          sweep.power.begin() + r * sweep.num_bins + narrow.num_bins);
    write_oxford_radar_png(path, narrow);
    EXPECT_TRUE(problem_with(read_dataset(dir, DatasetOptions{}), "the dataset's first sweep"));
  }
  {  // the same time twice: 0154... beside 154...
    const std::string dir = test::scratch_dir("twice");
    fs::copy(source, dir, fs::copy_options::recursive);
    fs::copy_file(radar[0], dir + "/radar/0" + radar[0].filename().string());
    EXPECT_TRUE(problem_with(read_dataset(dir, DatasetOptions{}), "names the same time as"));
  }
}

TEST(SpinTimes, OneBadFirstPointDoesNotMoveEveryPointsTime) {
  LidarScan scan;
  SeededRandom random(5);
  for (int ring = 0; ring < 4; ++ring)
    for (int column = 0; column < 1000; ++column) {
      if (random.uniform01() < 0.3) continue;
      const double azimuth = deg_to_rad(93.7) + 2.0 * kPi * column / 1000.0;
      scan.x_m.push_back(static_cast<float>(10 * std::cos(azimuth)));
      scan.y_m.push_back(static_cast<float>(10 * std::sin(azimuth)));
      scan.z_m.push_back(static_cast<float>(ring));
    }
  const std::vector<float> clean = estimate_spin_times_s(scan, 20.0, SpinStamp::kMiddle);
  for (const auto& [x, y] : {std::pair{0.0f, 0.0f}, {-300.0f, 20.0f}, {5.0f, -1.0f}}) {
    LidarScan bad = scan;
    bad.x_m[0] = x;
    bad.y_m[0] = y;
    bad.z_m[0] = 0.0f;
    const std::vector<float> times = estimate_spin_times_s(bad, 20.0, SpinStamp::kMiddle);
    double worst = 0.0;
    for (std::size_t i = 1; i < times.size(); ++i) worst = std::max(worst, double(std::abs(times[i] - clean[i])));
    EXPECT_LT(worst, 1e-4) << "first point at (" << x << ", " << y << ")";  // a column: 50 us
  }
}

TEST(CostOptions, AThreadCountNoMachineHasIsRefused) {
  CostOptions options;
  options.num_threads = kMaxThreads + 1;
  EXPECT_THROW(CostFunction({}, options), std::invalid_argument);
  options.num_threads = -1;
  EXPECT_THROW(CostFunction({}, options), std::invalid_argument);
}

TEST(TaskCheckpoint, RecordsInAnyOrderCountUntilTheFirstBadOne) {
  const std::vector<double> a{1.5, -2.0, 3.25}, b{0.0}, c{7.0, 8.0};
  std::vector<std::uint8_t> bytes = encode_task_checkpoint_header(77);
  for (const auto& record : {encode_task_record(0, 2, a), encode_task_record(1, 0, b), encode_task_record(0, 2, c),
                             encode_task_record(0, 0, c)})
    bytes.insert(bytes.end(), record.begin(), record.end());
  const TaskCheckpointContents contents = parse_task_checkpoint(bytes, 77);
  ASSERT_TRUE(contents.same_run);
  EXPECT_EQ(contents.good_bytes, bytes.size());
  ASSERT_EQ(contents.results.size(), 3u);
  EXPECT_EQ(contents.results.at({0, 2}), a);  // a task recorded twice keeps its first result
  EXPECT_EQ(contents.results.at({1, 0}), b);
  EXPECT_EQ(contents.results.at({0, 0}), c);
  const std::vector<std::uint8_t> cut(bytes.begin(), bytes.end() - 3);  // killed mid-write
  EXPECT_EQ(parse_task_checkpoint(cut, 77).results.size(), 2u);  // (0, 0) was the record cut
  EXPECT_EQ(parse_task_checkpoint(cut, 77).good_bytes, bytes.size() - encode_task_record(0, 0, c).size());
  std::vector<std::uint8_t> flipped = bytes;
  flipped[kCheckpointHeaderBytes + 20] ^= 1;  // a changed value fails its checksum: nothing after it counts
  EXPECT_TRUE(parse_task_checkpoint(flipped, 77).results.empty());
  EXPECT_EQ(parse_task_checkpoint(flipped, 77).good_bytes, kCheckpointHeaderBytes);
  std::vector<std::uint8_t> huge = encode_task_checkpoint_header(77);  // a length no result has
  for (int i = 0; i < 16; ++i) huge.push_back(0xff);
  EXPECT_TRUE(parse_task_checkpoint(huge, 77).results.empty());
  EXPECT_FALSE(parse_task_checkpoint(bytes, 78).same_run);
  const std::vector<std::uint8_t> landscape = encode_checkpoint_header(77);  // another kind's header
  EXPECT_FALSE(parse_task_checkpoint(landscape, 77).same_run);
}

TEST(TaskCheckpoint, ResumesItsOwnRunStartsAfreshOnAnotherAndRefusesALink) {
  const std::string dir = test::scratch_dir("task-checkpoint");
  const std::string path = dir + "/t.h5.partial";
  {
    TaskCheckpoint checkpoint(path, 5);
    EXPECT_EQ(checkpoint.resumed_count(), 0u);
    checkpoint.append(0, 3, {1.0, 2.0});
    checkpoint.append(2, 1, {4.0});
  }
  {
    TaskCheckpoint checkpoint(path, 5);
    EXPECT_EQ(checkpoint.resumed_count(), 2u);
    EXPECT_EQ(checkpoint.resumed(0), (std::map<std::size_t, std::vector<double>>{{3, {1.0, 2.0}}}));
    EXPECT_EQ(checkpoint.resumed(2).at(1), std::vector<double>{4.0});
    EXPECT_TRUE(checkpoint.resumed(1).empty());
  }
  {
    TaskCheckpoint other(path, 6);  // another run's settings: its records are not used
    EXPECT_EQ(other.resumed_count(), 0u);
    other.remove();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  const std::string victim = dir + "/victim";
  std::ofstream(victim) << "precious";
  std::filesystem::create_symlink(victim, path);
  EXPECT_THROW(TaskCheckpoint(path, 5), InputError);
  const std::vector<std::uint8_t> kept = read_file_bytes(victim);
  EXPECT_EQ(std::string(kept.begin(), kept.end()), "precious");
}

TEST(LandscapeCheckpoint, OnlyWholeInOrderRecordsWithTheirChecksumCount) {
  CheckpointShape shape;
  shape.digest = 77;
  shape.rows_per_sweep = {2, 1};
  shape.row_length = {3, 2};
  const CheckpointRow a{{1, 2, 3}, {0.1, 0.2, 0.3}, {1, 2, 3}, {4, 5, 6}}, b{{4, 5, 6}, {0.4, 0.5, 0.6}, {4, 5, 6}, {7, 8, 9}};
  std::vector<std::uint8_t> bytes = encode_checkpoint_header(77);
  for (const auto& record : {encode_checkpoint_row(0, 0, a), encode_checkpoint_row(0, 1, b)})
    bytes.insert(bytes.end(), record.begin(), record.end());
  CheckpointContents contents = parse_landscape_checkpoint(bytes, shape);
  ASSERT_TRUE(contents.same_run);
  EXPECT_EQ(contents.rows[0].size(), 2u);
  EXPECT_EQ(contents.rows[0][1].phi, b.phi);
  EXPECT_EQ(contents.good_bytes, bytes.size());
  std::vector<std::uint8_t> cut(bytes.begin(), bytes.end() - 3);  // killed mid-write
  EXPECT_EQ(parse_landscape_checkpoint(cut, shape).rows[0].size(), 1u);
  std::vector<std::uint8_t> flipped = bytes;
  flipped[flipped.size() - 20] ^= 1;  // a changed value fails its checksum
  EXPECT_EQ(parse_landscape_checkpoint(flipped, shape).rows[0].size(), 1u);
  std::vector<std::uint8_t> skipped = encode_checkpoint_header(77);  // row 1 without row 0
  const auto record = encode_checkpoint_row(0, 1, b);
  skipped.insert(skipped.end(), record.begin(), record.end());
  EXPECT_TRUE(parse_landscape_checkpoint(skipped, shape).rows[0].empty());
  shape.digest = 78;
  EXPECT_FALSE(parse_landscape_checkpoint(bytes, shape).same_run);
}
