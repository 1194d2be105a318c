// The layouts beyond ORR and Boreas: the hand-made fixtures in tests/fixtures (values chosen in
// make_layout_fixtures.py), simulate -> load round trips for every built-in layout, and the
// layout description's YAML (read, printed, read back; every fault refused).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "liraco/cost/cost_function.hpp"
#include "liraco/geometry/rotation.hpp"
#include "liraco/io/bare_polar_image.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/layout_description.hpp"
#include "liraco/io/lidar_pcd.hpp"
#include "liraco/io/lidar_text.hpp"
#include "liraco/io/stamp_files.hpp"
#include "liraco/synth/synthetic_dataset.hpp"
#include "liraco/util/input_error.hpp"
#include "test_support.hpp"

namespace liraco {
namespace {

namespace fs = std::filesystem;

const std::string kFixtures = "tests/fixtures/";

void expect_input_error(const std::function<void()>& call, const std::string& fragment) {
  try {
    call();
    ADD_FAILURE() << "no InputError; expected one containing '" << fragment << "'";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
  }
}

TEST(Layouts, RadiateFixtureIsReadTransposedWithStampFilesAndEveryLidarLine) {
  const Dataset dataset = load_dataset(kFixtures + "radiate", {});
  EXPECT_EQ(dataset.layout.name, "radiate");
  EXPECT_EQ(dataset.mount.name, "rz90*rx180");
  ASSERT_EQ(dataset.frames.size(), 2u);
  const RadarSweep& sweep = dataset.frames[0].radar;
  EXPECT_EQ(sweep.num_rows, 8);  // the image's 8 columns are its azimuths
  EXPECT_EQ(sweep.num_bins, 6);
  EXPECT_EQ(sweep.power_at(2, 4), 200);  // column 2, row 4
  EXPECT_EQ(dataset.frames[1].radar.power_at(5, 4), 200);
  EXPECT_EQ(sweep.power_at(3, 4), 10);
  EXPECT_NEAR(sweep.range.resolution_m, 100.0 / 576.0, 1e-12);
  EXPECT_DOUBLE_EQ(sweep.range.range_of_bin_m(3), 3 * 100.0 / 576.0);
  // The stamp (a time of arrival) is the sweep's last row; the rows span 7/8 of 0.25 s before it.
  EXPECT_EQ(sweep.file_time_us, 1574859771744660LL);
  EXPECT_EQ(sweep.row_time_us.back(), 1574859771744660LL);
  EXPECT_EQ(sweep.row_time_us.front(), 1574859771744660LL - 218750);
  EXPECT_NEAR(sweep.row_centre_azimuth_rad(2), deg_to_rad(90.0), 1e-12);
  // Pairing by the stamp files: sweep 1's middle is 1574859771.635, nearest scan 000001 (.640).
  ASSERT_EQ(dataset.frames[0].lidar_scans.size(), 1u);
  const LidarScan& scan = dataset.frames[0].lidar_scans[0];
  EXPECT_NE(scan.source_path.find("000001.csv"), std::string::npos);
  ASSERT_EQ(scan.size(), 2u);  // the first line is a point, not a header
  EXPECT_FLOAT_EQ(scan.x_m[0], 1.5f);
  EXPECT_FLOAT_EQ(scan.y_m[0], -2.25f);
  EXPECT_FLOAT_EQ(scan.intensity[0], 17.0f);
  EXPECT_EQ(scan.ring[0], 3);
  EXPECT_EQ(scan.time_us, 1574859771640000LL);
  EXPECT_NE(dataset.frames[1].lidar_scans[0].source_path.find("000003.csv"), std::string::npos);
  // default-calib.yaml (with OpenCV's %YAML:1.0 line): T and R (deg) after the mount.
  ASSERT_TRUE(dataset.T_radar_lidar_truth.has_value());
  const Xi xi = xi_from_T(*dataset.T_radar_lidar_truth, dataset.mount);
  EXPECT_NEAR(xi[3], 0.6003, 1e-9);
  EXPECT_NEAR(xi[4], -0.120102, 1e-9);
  EXPECT_NEAR(xi[5], 0.250012, 1e-9);
  EXPECT_NEAR(xi[2], 0.000934, 1e-9);
  // A return at azimuth az, range r lies near LiDAR (r sin az, r cos az): LiDAR +y is azimuth 0.
  const Eigen::Vector3d ahead = dataset.T_radar_lidar_truth->linear() * Eigen::Vector3d(0.0, 10.0, 0.0);
  EXPECT_NEAR(std::atan2(ahead.y(), ahead.x()), 0.0, 1e-3);
  const Eigen::Vector3d right = dataset.T_radar_lidar_truth->linear() * Eigen::Vector3d(10.0, 0.0, 0.0);
  EXPECT_NEAR(std::atan2(right.y(), right.x()), deg_to_rad(90.0), 1e-3);
}

TEST(Layouts, MulranFixtureHasNanosecondNamesAndXyziScans) {
  const Dataset dataset = load_dataset(kFixtures + "mulran", {});
  EXPECT_EQ(dataset.layout.name, "mulran");
  ASSERT_EQ(dataset.frames.size(), 2u);
  const RadarSweep& sweep = dataset.frames[0].radar;
  EXPECT_EQ(sweep.num_rows, 4);
  EXPECT_EQ(sweep.num_bins, 3360);
  EXPECT_DOUBLE_EQ(sweep.range.resolution_m, 0.0596);  // by the bin count
  EXPECT_EQ(sweep.power_at(1, 100), 250);
  EXPECT_EQ(sweep.file_time_us, 1566535940250000LL);
  EXPECT_EQ(sweep.row_time_us.front(), 1566535940250000LL);  // the stamp starts the sweep
  const LidarScan& scan = dataset.frames[0].lidar_scans.at(0);
  ASSERT_EQ(scan.size(), 2u);
  EXPECT_FLOAT_EQ(scan.z_m[1], 7.0f);
  EXPECT_EQ(scan.time_us, 1566535940260000LL);
  EXPECT_FALSE(dataset.T_radar_lidar_truth.has_value());  // MulRan ships none: --calib
}

TEST(Layouts, BareJpegFixtureIsDetectedBesideBoreasLidar) {
  const Dataset dataset = load_dataset(kFixtures + "polar_jpeg", {});
  EXPECT_EQ(dataset.layout.name, "polar-images");
  ASSERT_EQ(dataset.frames.size(), 1u);
  const RadarSweep& sweep = dataset.frames[0].radar;
  EXPECT_EQ(sweep.num_rows, 4);
  EXPECT_EQ(sweep.num_bins, 3360);
  EXPECT_NEAR(sweep.power_at(2, 1000), 255, 12);  // JPEG: near, not exact
  EXPECT_NEAR(sweep.power_at(0, 10), 10, 3);
  EXPECT_EQ(sweep.row_time_us[2] - sweep.row_time_us[1], 62500);  // 0.25 s over 4 rows
  EXPECT_NEAR(0.5 * static_cast<double>(sweep.row_time_us.front() + sweep.row_time_us.back()),
              1606400000125000.0, 1.0);
  const LidarScan& scan = dataset.frames[0].lidar_scans.at(0);
  ASSERT_EQ(scan.point_time_s.size(), 2u);
  EXPECT_FLOAT_EQ(scan.point_time_s[1], 0.02f);
  ASSERT_TRUE(dataset.T_radar_lidar_truth.has_value());
  EXPECT_NEAR(dataset.T_radar_lidar_truth->translation().z(), 0.21, 1e-12);
}

TEST(Layouts, BarePngsBesideBoreasLidarAreDetectedByTheirMissingMetadata) {
  const std::string dir = test::scratch_dir("bare-png");
  fs::create_directories(dir + "/radar");
  fs::copy(kFixtures + "polar_jpeg/lidar", dir + "/lidar", fs::copy_options::recursive);
  GrayImage image{3360, 4, std::vector<std::uint8_t>(4 * 3360, 10)};
  image.pixels[2 * 3360 + 1000] = 255;
  const std::vector<std::uint8_t> png = encode_gray_png(image, "bare.png");
  write_file_atomically(dir + "/radar/1606400000125000.png", std::string(png.begin(), png.end()));
  const Dataset dataset = load_dataset(dir, {});
  EXPECT_EQ(dataset.layout.name, "polar-images");
  EXPECT_EQ(dataset.layout.radar.extension, ".png");
  ASSERT_EQ(dataset.frames.size(), 1u);
  EXPECT_EQ(dataset.frames[0].radar.power_at(2, 1000), 255);
}

TEST(Layouts, DescribedFixtureReadsItsYamlPcdAndTruth) {
  const Dataset dataset = load_dataset(kFixtures + "described", {});
  EXPECT_EQ(dataset.layout.name, "described");
  EXPECT_NE(dataset.layout_source.find("liraco.yaml"), std::string::npos);
  ASSERT_EQ(dataset.frames.size(), 2u);
  const RadarSweep& sweep = dataset.frames[0].radar;
  EXPECT_EQ(sweep.num_rows, 4);
  EXPECT_EQ(sweep.num_bins, 5);
  EXPECT_EQ(sweep.power_at(0, 4), 99);
  EXPECT_NEAR(sweep.row_centre_azimuth_rad(0), deg_to_rad(90.0), 1e-12);
  EXPECT_NEAR(std::remainder(sweep.row_centre_azimuth_rad(3) - deg_to_rad(0.0), 2 * kPi), 0.0,
              1e-12);                         // 90 + 3 * 90
  EXPECT_TRUE(sweep.has_regular_azimuths());  // through the encoder's wrap
  EXPECT_DOUBLE_EQ(sweep.range.range_of_bin_m(2), 0.125);
  EXPECT_EQ(sweep.row_time_us[1] - sweep.row_time_us[0], 125000);
  const LidarScan& ascii = dataset.frames[0].lidar_scans.at(0);
  ASSERT_EQ(ascii.size(), 2u);  // the NaN point is dropped
  EXPECT_FLOAT_EQ(ascii.x_m[1], -1.0f);
  EXPECT_FLOAT_EQ(ascii.intensity[1], 5.0f);
  const LidarScan& binary = dataset.frames[1].lidar_scans.at(0);
  ASSERT_EQ(binary.size(), 2u);
  EXPECT_FLOAT_EQ(binary.z_m[1], -0.125f);
  ASSERT_EQ(binary.ring.size(), 2u);
  EXPECT_EQ(binary.ring[1], 5);
  ASSERT_TRUE(dataset.T_radar_lidar_truth.has_value());
  EXPECT_NEAR(dataset.T_radar_lidar_truth->translation().y(), -0.25, 1e-12);
}

TEST(Layouts, ACalibFileOverridesTheLayoutsGroundTruth) {
  DatasetOptions options;
  options.calib_file = kFixtures + "described/truth.txt";
  const Dataset dataset = load_dataset(kFixtures + "mulran", options);
  ASSERT_TRUE(dataset.T_radar_lidar_truth.has_value());
  EXPECT_NEAR(dataset.T_radar_lidar_truth->translation().x(), 0.5, 1e-12);
  EXPECT_EQ(dataset.truth_source, options.calib_file);
}

TEST(Layouts, PrintedDescriptionsReadBackTheSame) {
  for (const std::string& name : builtin_layout_names()) {
    const LayoutDescription layout = builtin_layout(name);
    const std::string yaml = layout_yaml(layout);
    const LayoutDescription back = parse_layout_yaml(yaml, name + ".yaml");
    const auto body = [](const std::string& text) {
      return text.substr(text.find('\n'));
    };  // not the name line
    EXPECT_EQ(body(layout_yaml(back)), body(yaml)) << name;
    EXPECT_EQ(back.radar.boreas_date_rule, layout.radar.boreas_date_rule) << name;
  }
}

TEST(Layouts, EveryFaultInADescriptionIsOneLineNamingTheKey) {
  const auto parse = [](const std::string& text) { return [text] { parse_layout_yaml(text, "rig.yaml"); }; };
  expect_input_error(parse("radar:\n  folder: r\n  colour: red\n"), "radar.colour: unknown key");
  expect_input_error(parse("radar:\n  resolution_m: fast\n"), "radar.resolution_m: must be a number");
  expect_input_error(parse("radar:\n  resolution_m: -1\n"), "radar.resolution_m: must lie in");
  expect_input_error(parse("radar:\n  azimuths: diagonal\n"), "radar.azimuths: must be rows or columns");
  expect_input_error(parse("radar:\n  time: stamp-file\n"), "radar.stamp_file: time: stamp-file needs");
  expect_input_error(parse("radar:\n  folder: /etc\n"), "radar.folder: must be relative");
  expect_input_error(parse("radar:\n  folder: ../../x\n"), "radar.folder: must lie inside");
  expect_input_error(parse("lidar:\n  format: las\n"), "lidar.format: unknown value 'las'");
  expect_input_error(parse("mount: rz45\n"), "mount: unknown mount rotation");
  expect_input_error(parse("base: kitti\n"), "base: unknown layout 'kitti'");
  expect_input_error(parse("ground_truth:\n  format: orr-extrinsics\n  files: [a.txt]\n"), "needs 2 file(s)");
  expect_input_error(parse("radar: [1, 2\n"), "not YAML");
  expect_input_error(parse(""), "is empty");
  expect_input_error(parse(std::string(100, '[') + std::string(100, ']')), "nests deeper than");
  expect_input_error(parse(std::string(200, '-') + " x\n"), "nests deeper than");
  expect_input_error(parse(std::string(70000, '#')), "bytes; a layout or calibration file is at most");
}

TEST(Layouts, MountsAreProductsOfQuarterTurns) {
  const MountRotation radiate = mount_from_name("rz90*rx180");
  Eigen::Matrix3d expected;
  expected << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  EXPECT_TRUE(radiate.R.isApprox(expected, 1e-15)) << radiate.R;
  EXPECT_TRUE(mount_from_name("ry180").R.isApprox(rot_x(kPi) * rot_z(kPi), 1e-15));
  EXPECT_TRUE(mount_from_name("rz180").R.isApprox(rot_z(kPi), 1e-15));
  for (const char* bad : {"rz45", "rq90", "rz90*", "", "*rx180", "rx"})
    EXPECT_THROW(mount_from_name(bad), std::invalid_argument) << bad;
}

TEST(Layouts, StampFilesAndTextScansRefuseWhatTheyCannotRead) {
  std::int64_t us = 0;
  ASSERT_TRUE(parse_seconds_as_us("1574859771.744660772", us));
  EXPECT_EQ(us, 1574859771744661LL);  // rounded
  EXPECT_FALSE(parse_seconds_as_us("-1.5", us));
  expect_input_error([] { parse_frame_stamps("Frame: 1 Time: x\n", "s.txt"); }, "s.txt: line 1: expected");
  expect_input_error([] { parse_frame_stamps("Frame: 1 Time: 1.0\nFrame: 1 Time: 2.0\n", "s.txt"); },
                     "stamped twice");
  expect_input_error([] { parse_lidar_text("1,2,3\n4,5\n", "p.csv"); },
                     "p.csv: line 2: 2 field(s), expected 3");
  expect_input_error([] { parse_lidar_text("1,2,nan\n", "p.csv"); }, "is not a finite 32-bit number");
  expect_input_error([] { parse_lidar_text("1.5,-2.3e108,0\n", "p.csv"); }, "is not a finite 32-bit number");  // fuzz finding
  expect_input_error([] { parse_lidar_text("\n\n", "p.csv"); }, "empty LiDAR scan");
  const LidarScan headed = parse_lidar_text("intensity x y z\n9 1 2 3\n", "h.txt");
  ASSERT_EQ(headed.size(), 1u);
  EXPECT_FLOAT_EQ(headed.x_m[0], 1.0f);
  EXPECT_FLOAT_EQ(headed.intensity[0], 9.0f);
  const std::string pcd = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 3\nDATA binary\n";
  std::vector<std::uint8_t> truncated(pcd.begin(), pcd.end());
  truncated.resize(truncated.size() + 20);
  expect_input_error([&] { decode_lidar_pcd(truncated, "c.pcd"); }, "(truncated?)");
  // A fuzz finding: the DATA line the file's last, without its newline (read past the end before).
  for (const char* data : {"binary", "ascii"}) {
    const std::string unterminated = std::string("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA ") + data;
    expect_input_error([&] { decode_lidar_pcd({unterminated.begin(), unterminated.end()}, "u.pcd"); }, "u.pcd");
  }
  const std::string compressed = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA binary_compressed\n";
  expect_input_error(
      [&] {
        decode_lidar_pcd({compressed.begin(), compressed.end()}, "c.pcd");
      },
      "binary_compressed is not read");
}

TEST(Layouts, BareImagesRefuseTheWrongShape) {
  GrayImage image{3, 400, std::vector<std::uint8_t>(1200, 0)};
  RadarLayoutDescription reading;
  reading.azimuth_count = 400;
  EXPECT_NO_THROW(sweep_from_bare_image(image, reading, 0, "ok.png"));
  reading.azimuths_in_columns = true;
  expect_input_error([&] { sweep_from_bare_image(image, reading, 0, "t.png"); },
                     "the layout says 400 (transposed image?)");
  const std::vector<std::uint8_t> not_an_image = {'G', 'I', 'F', '8', '9', 'a'};
  expect_input_error([&] { decode_gray_image(not_an_image, "x.gif"); }, "not a PNG or JPEG");
  // A header claiming 20000 x 20000 (400 Mi pixels) is refused before anything is allocated.
  std::vector<std::uint8_t> bomb = encode_gray_png({16, 16, std::vector<std::uint8_t>(256, 7)}, "b.png");
  for (int at : {16, 20}) {
    bomb[at] = 0, bomb[at + 1] = 0, bomb[at + 2] = 0x4e, bomb[at + 3] = 0x20;  // 20000, big-endian
  }
  expect_input_error([&] { decode_gray_image(bomb, "bomb.png"); }, "20000 x 20000 is not a radar image");
  std::vector<std::uint8_t> jpeg = encode_gray_jpeg({16, 16, std::vector<std::uint8_t>(256, 7)}, 90, "j.jpg");
  jpeg.resize(jpeg.size() / 2);
  expect_input_error([&] { decode_gray_image(jpeg, "half.jpg"); }, "half.jpg: cannot decode JPEG");
}

// Simulate -> load: the loaders read back what the simulator wrote in each layout.
struct RoundTrip {
  DatasetLayout layout;
  int rows, bins;
};

TEST(Layouts, SimulatedLayoutsLoadBackWithTheirTruthAtTheCostPeak) {
  for (const RoundTrip& trip :
       {RoundTrip{DatasetLayout::kRadiate, 400, 576}, RoundTrip{DatasetLayout::kMulran, 400, 3360},
        RoundTrip{DatasetLayout::kPolarImages, 400, 3360}}) {
    SCOPED_TRACE(dataset_layout_name(trip.layout));
    const std::string dir = test::scratch_dir(std::string("layout-") + dataset_layout_name(trip.layout));
    fs::remove_all(dir);
    SyntheticDatasetOptions sim;
    sim.layout = trip.layout;
    sim.frames = 2;
    sim.lidar_beams = 12;
    sim.seed = 5;
    sim.truth_xi = default_truth_xi(trip.layout);
    const Eigen::Isometry3d truth = write_synthetic_dataset(dir, sim);
    const Dataset dataset = load_dataset(dir, {});
    EXPECT_EQ(dataset.layout.name, dataset_layout_name(trip.layout));
    ASSERT_EQ(dataset.frames.size(), 2u);
    EXPECT_EQ(dataset.frames[0].radar.num_rows, trip.rows);
    EXPECT_EQ(dataset.frames[0].radar.num_bins, trip.bins);
    ASSERT_TRUE(dataset.T_radar_lidar_truth.has_value());
    EXPECT_TRUE(dataset.T_radar_lidar_truth->isApprox(truth, 1e-9));
    // The cost peaks at the truth: a quarter-degree yaw or 0.3 m off scores less.
    const CostFunction cost(prepare_frames(dataset.frames, PrepareOptions{}, dataset.radar_min_range_m), {});
    const double at_truth = cost.evaluate(truth).phi;
    for (int param : {2, 3, 4}) {
      Xi off = xi_from_T(truth, dataset.mount);
      off[param] += param == 2 ? 1.0 : 0.3;
      EXPECT_LT(cost.evaluate(T_from_xi(off, dataset.mount)).phi, at_truth) << kXiNames[param];
    }
  }
}

TEST(Layouts, MulranOxfordFormIsSimulatedAndDetected) {
  const std::string dir = test::scratch_dir("layout-mulran-oxford");
  fs::remove_all(dir);
  SyntheticDatasetOptions sim;
  sim.described = builtin_layout("mulran-oxford");
  sim.frames = 1;
  sim.lidar_beams = 8;
  sim.truth_xi = default_truth_xi(DatasetLayout::kMulran);
  const Eigen::Isometry3d truth = write_synthetic_dataset(dir, sim);
  fs::create_directories(dir + "/calib");
  write_file_atomically(dir + "/calib/T_radar_lidar.txt", format_boreas_transform(truth));
  const Dataset dataset = load_dataset(dir, {});
  EXPECT_EQ(dataset.layout.name, "mulran-oxford");
  ASSERT_EQ(dataset.frames.size(), 1u);
  EXPECT_EQ(dataset.frames[0].radar.encoder_count.front(), 7);  // the Oxford rows' own counts
  const std::string stem = fs::path(dataset.frames[0].radar.source_path).stem().string();
  EXPECT_EQ(stem, std::to_string(dataset.frames[0].radar.file_time_us * 1000));  // named in ns, read in us
  ASSERT_TRUE(dataset.T_radar_lidar_truth.has_value());
  EXPECT_TRUE(dataset.T_radar_lidar_truth->isApprox(truth, 1e-9));
}

TEST(Layouts, ADescribedLayoutIsSimulatedWithItsDescriptionAndLoadsBack) {
  const std::string dir = test::scratch_dir("layout-described");
  fs::remove_all(dir);
  SyntheticDatasetOptions sim;
  sim.described =
      load_layout_yaml(kFixtures + "described/liraco.yaml");  // ns names, PCD, 0.5 s sweeps from 90 deg
  sim.frames = 2;
  sim.lidar_beams = 12;
  sim.seed = 3;
  sim.truth_xi = {0.0, 0.0, 3.0, 0.4, -0.2, 0.1};
  const Eigen::Isometry3d truth = write_synthetic_dataset(dir, sim);
  EXPECT_TRUE(fs::exists(dir + "/liraco.yaml"));
  EXPECT_TRUE(fs::exists(dir + "/truth.txt"));
  const Dataset dataset = load_dataset(dir, {});
  EXPECT_EQ(dataset.layout.name, "described");
  ASSERT_EQ(dataset.frames.size(), 2u);
  const RadarSweep& sweep = dataset.frames[0].radar;
  EXPECT_NEAR(sweep.row_centre_azimuth_rad(0), deg_to_rad(90.0), 1e-12);
  EXPECT_NEAR(sweep.last_row_time_s() - sweep.first_row_time_s(), 0.5 * 399.0 / 400.0, 1e-5);
  EXPECT_DOUBLE_EQ(sweep.range.resolution_m, 0.05);
  EXPECT_NE(dataset.frames[0].lidar_scans.at(0).source_path.find(".pcd"), std::string::npos);
  ASSERT_TRUE(dataset.T_radar_lidar_truth.has_value());
  EXPECT_TRUE(dataset.T_radar_lidar_truth->isApprox(truth, 1e-9));
  const CostFunction cost(prepare_frames(dataset.frames, PrepareOptions{}, dataset.radar_min_range_m), {});
  Xi off = sim.truth_xi;
  off[2] += 1.0;
  EXPECT_LT(cost.evaluate(T_from_xi(off, dataset.mount)).phi, cost.evaluate(truth).phi);
}

TEST(Layouts, BareJpegsLoadAsTheSameSweepsAsTheBoreasPngsTheyStandFor) {
  // Same scene, seed, models, mount and truth: only the radar's file form differs.
  const auto simulate = [](DatasetLayout layout) {
    const std::string dir = test::scratch_dir(std::string("same-") + dataset_layout_name(layout));
    fs::remove_all(dir);
    SyntheticDatasetOptions sim;
    sim.layout = layout;
    sim.frames = 2;
    sim.lidar_beams = 8;
    sim.seed = 9;
    write_synthetic_dataset(dir, sim);
    return load_dataset(dir, {});
  };
  const Dataset boreas = simulate(DatasetLayout::kBoreas);
  const Dataset jpeg = simulate(DatasetLayout::kPolarImages);
  ASSERT_EQ(boreas.frames.size(), jpeg.frames.size());
  for (std::size_t k = 0; k < boreas.frames.size(); ++k) {
    const RadarSweep& a = boreas.frames[k].radar;
    const RadarSweep& b = jpeg.frames[k].radar;
    ASSERT_EQ(a.power.size(), b.power.size());
    double error = 0.0;
    for (std::size_t i = 0; i < a.power.size(); ++i) error += std::abs(int(a.power[i]) - int(b.power[i]));
    EXPECT_LT(error / static_cast<double>(a.power.size()), 1.5);  // JPEG at quality 95
    for (int row : {0, 1, 200, 399}) {
      EXPECT_NEAR(a.row_centre_azimuth_rad(row), b.row_centre_azimuth_rad(row), 1e-12);
      EXPECT_NEAR(static_cast<double>(a.row_time_us[row]), static_cast<double>(b.row_time_us[row]), 2.0);
    }
    EXPECT_EQ(a.range.resolution_m, b.range.resolution_m);
    EXPECT_EQ(a.range.offset_m, b.range.offset_m);
    ASSERT_EQ(boreas.frames[k].lidar_scans.size(), jpeg.frames[k].lidar_scans.size());
    EXPECT_EQ(boreas.frames[k].lidar_scans[0].x_m, jpeg.frames[k].lidar_scans[0].x_m);
  }
}

}  // namespace
}  // namespace liraco
