// Loaders on files the tests write themselves, on every bad input, and on the real files.
#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "liraco/geometry/rotation.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/io/csv_table.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/io/extrinsic_file.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/io/lidar_bin.hpp"
#include "liraco/io/gray_image.hpp"
#include "liraco/io/radar_png.hpp"
#include "test_support.hpp"

using namespace liraco;

namespace {

RadarSweep small_sweep(int rows, int bins) {
  RadarSweep sweep;
  sweep.num_rows = rows;
  sweep.num_bins = bins;
  for (int r = 0; r < rows; ++r) {
    sweep.row_time_us.push_back(1547131046353776LL + 631LL * r);
    sweep.encoder_count.push_back(static_cast<std::uint16_t>(13 + r * (5600 / rows)));
    sweep.row_flag.push_back(r % 7 == 0 ? 0 : 255);
  }
  for (int i = 0; i < rows * bins; ++i) sweep.power.push_back(static_cast<std::uint8_t>((i * 37) % 256));
  return sweep;
}

std::vector<std::uint8_t> png_of(png_uint_32 format, int width, int height, std::uint8_t first_byte = 7) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = format;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image), 7);
  pixels[0] = first_byte;
  png_alloc_size_t size = 0;
  png_image_write_get_memory_size(image, size, 0, pixels.data(), 0, nullptr);
  std::vector<std::uint8_t> out(size);
  png_image_write_to_memory(&image, out.data(), &size, 0, pixels.data(), 0, nullptr);
  out.resize(size);
  return out;
}

void expect_input_error(const std::function<void()>& action, const std::string& fragment) {
  try {
    action();
    ADD_FAILURE() << "expected an InputError mentioning '" << fragment << "'";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
    EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos) << "one line";
  }
}

LidarScan small_scan() {
  LidarScan scan;
  for (int i = 0; i < 10; ++i) {
    scan.x_m.push_back(static_cast<float>(i));
    scan.y_m.push_back(static_cast<float>(-i) * 0.5f);
    scan.z_m.push_back(0.25f * static_cast<float>(i));
    scan.intensity.push_back(static_cast<float>(10 * i));
    scan.ring.push_back(static_cast<std::uint16_t>(i % 4));
    scan.point_time_s.push_back(-0.05f + 0.01f * static_cast<float>(i));
  }
  return scan;
}

}  // namespace

TEST(RadarPng, RoundTripsTheOxfordLayout) {
  const RadarSweep sweep = small_sweep(400, 40);
  const RadarSweep back = decode_oxford_radar_png(encode_oxford_radar_png(sweep), "memory");
  EXPECT_EQ(back.num_rows, 400);
  EXPECT_EQ(back.num_bins, 40);
  EXPECT_EQ(back.row_time_us, sweep.row_time_us);
  EXPECT_EQ(back.encoder_count, sweep.encoder_count);
  EXPECT_EQ(back.row_flag, sweep.row_flag);
  EXPECT_EQ(back.power, sweep.power);
  EXPECT_NEAR(back.encoder_angle_rad[1], (13 + 14) * 2 * kPi / 5600, 1e-12);
  EXPECT_TRUE(back.has_regular_azimuths());
}

TEST(RadarPng, RejectsBadFiles) {
  const std::vector<std::uint8_t> good = encode_oxford_radar_png(small_sweep(400, 40));
  expect_input_error([] { decode_oxford_radar_png({1, 2, 3}, "a.png"); }, "a.png: not a PNG");
  std::vector<std::uint8_t> truncated(good.begin(), good.begin() + static_cast<long>(good.size() / 2));
  expect_input_error([&] { decode_oxford_radar_png(truncated, "t.png"); }, "t.png");
  expect_input_error([] { decode_oxford_radar_png(png_of(PNG_FORMAT_LINEAR_Y, 40, 400), "d.png"); }, "bit depth 16");
  expect_input_error([] { decode_oxford_radar_png(png_of(PNG_FORMAT_GA, 40, 400), "c.png"); }, "colour type 4");
  // Colour is read only when every pixel is grey (a grey image saved as RGB).
  const GrayImage grey_rgb = decode_gray_image(png_of(PNG_FORMAT_RGB, 40, 4), "g.png");
  EXPECT_EQ(grey_rgb.width, 40);
  EXPECT_EQ(grey_rgb.at(3, 39), 7);
  expect_input_error([] { decode_gray_image(png_of(PNG_FORMAT_RGB, 40, 4, 9), "c.png"); }, "pixel 0 is not grey");
  expect_input_error([] { decode_oxford_radar_png(png_of(PNG_FORMAT_GRAY, 11, 400), "w.png"); }, "at least 12");
  RadarSweep bad = small_sweep(400, 40);
  bad.encoder_count[5] = 6000;
  expect_input_error([&] { decode_oxford_radar_png(encode_oxford_radar_png(bad), "e.png"); }, "encoder count");
  expect_input_error([] { load_oxford_radar_png("/nonexistent/1.png"); }, "cannot open");
}

TEST(RadarPng, ChirpByteIsNotAValidityFlag) {
  RadarSweep sweep = small_sweep(400, 20);
  for (int r = 0; r < 400; ++r) sweep.row_flag[r] = r % 2 ? 0 : 255;
  EXPECT_TRUE(flag_byte_alternates(sweep));
  apply_flag_meaning(sweep, RadarFlagMeaning::kChirpDirection);
  EXPECT_EQ(std::count(sweep.row_valid.begin(), sweep.row_valid.end(), true), 400);
  apply_flag_meaning(sweep, RadarFlagMeaning::kValidFlag);
  EXPECT_EQ(std::count(sweep.row_valid.begin(), sweep.row_valid.end(), true), 200);
}

TEST(RadarPng, BoreasResolutionSwitchesByDate) {
  EXPECT_DOUBLE_EQ(boreas_range_resolution_m(1632182400LL * 1000000 - 1), 0.0596);
  EXPECT_DOUBLE_EQ(boreas_range_resolution_m(1632182400LL * 1000000), 0.04381);
}

TEST(RadarPng, RealOrrSweep) {
  LIRACO_REQUIRE_SHARED(dir, "orr-2019-01-10-14-36-48");
  const RadarSweep sweep = load_oxford_radar_png(dir + "/radar/1547131046353776.png");
  EXPECT_EQ(sweep.num_rows, 400);
  EXPECT_EQ(sweep.num_bins, 3768);
  EXPECT_EQ(sweep.encoder_count.front(), 13);
  EXPECT_EQ(sweep.encoder_count[1] - sweep.encoder_count[0], 14);
  EXPECT_EQ(sweep.encoder_count.back(), 5599);
  EXPECT_TRUE(sweep.has_regular_azimuths());
  EXPECT_NEAR(sweep.last_row_time_s() - sweep.first_row_time_s(), 0.2525, 0.002);
  EXPECT_EQ(sweep.row_time_us.front(), sweep.file_time_us);  // ORR names a sweep by its first row
}

TEST(RadarPng, RealBoreasRtSweep) {
  LIRACO_REQUIRE_SHARED(path, "boreas-rt-radar-frame/test_frame.png");
  RadarSweep sweep = decode_oxford_radar_png(read_file_bytes(path), path);
  EXPECT_EQ(sweep.num_rows, 400);
  EXPECT_EQ(sweep.num_bins, 6848);
  EXPECT_EQ(sweep.encoder_count.front(), 7);
  EXPECT_TRUE(flag_byte_alternates(sweep));
  EXPECT_DOUBLE_EQ(boreas_range_resolution_m(sweep.row_time_us.front()), 0.04381);
}

TEST(LidarBin, LayoutsRoundTrip) {
  const LidarScan scan = small_scan();
  for (LidarBinLayout layout : {LidarBinLayout::kOrrPlanar, LidarBinLayout::kBoreas6, LidarBinLayout::kXyzi}) {
    const LidarScan back = decode_lidar_bin(encode_lidar_bin(scan, layout), layout, "memory");
    EXPECT_EQ(back.x_m, scan.x_m);
    EXPECT_EQ(back.y_m, scan.y_m);
    EXPECT_EQ(back.z_m, scan.z_m);
    EXPECT_EQ(back.intensity, scan.intensity);
    if (layout == LidarBinLayout::kBoreas6) {
      EXPECT_EQ(back.ring, scan.ring);
      EXPECT_EQ(back.point_time_s, scan.point_time_s);
    }
  }
}

TEST(LidarBin, PlanarIsNotInterleaved) {
  // ORR's planar layout: all x first. Reading it as interleaved scrambles the fields.
  const LidarScan scan = small_scan();
  const auto bytes = encode_lidar_bin(scan, LidarBinLayout::kOrrPlanar);
  float first_four[4];
  std::memcpy(first_four, bytes.data(), sizeof(first_four));
  EXPECT_EQ(first_four[1], scan.x_m[1]);
  EXPECT_EQ(first_four[2], scan.x_m[2]);
}

TEST(LidarBin, RejectsBadFiles) {
  const auto bytes = encode_lidar_bin(small_scan(), LidarBinLayout::kXyzi);
  std::vector<std::uint8_t> cut(bytes.begin(), bytes.end() - 3);
  expect_input_error([&] { decode_lidar_bin(cut, LidarBinLayout::kXyzi, "cut.bin"); }, "not a whole number");
  expect_input_error([] { decode_lidar_bin({}, LidarBinLayout::kXyzi, "empty.bin"); }, "empty LiDAR scan");
  LidarScan nan_scan = small_scan();
  nan_scan.y_m[3] = std::numeric_limits<float>::quiet_NaN();
  expect_input_error([&] { decode_lidar_bin(encode_lidar_bin(nan_scan, LidarBinLayout::kBoreas6), LidarBinLayout::kBoreas6, "nan.bin"); },
                     "point 3 has a NaN");
  LidarScan inf_scan = small_scan();
  inf_scan.z_m[0] = std::numeric_limits<float>::infinity();
  expect_input_error([&] { decode_lidar_bin(encode_lidar_bin(inf_scan, LidarBinLayout::kOrrPlanar), LidarBinLayout::kOrrPlanar, "inf.bin"); },
                     "infinite");
  expect_input_error([] { load_lidar_bin("/nonexistent/12.bin", LidarBinLayout::kXyzi); }, "cannot open");
}

TEST(LidarBin, RealOrrScanIsPlanar) {
  LIRACO_REQUIRE_SHARED(dir, "orr-2019-01-10-14-36-48");
  const LidarScan scan = load_lidar_bin(dir + "/velodyne_left/1547131046260961.bin", LidarBinLayout::kOrrPlanar);
  EXPECT_GT(scan.size(), 20000u);
  EXPECT_LT(scan.size(), 22500u);
  double max_range = 0.0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    max_range = std::max(max_range, std::hypot(double(scan.x_m[i]), double(scan.y_m[i]), double(scan.z_m[i])));
    ASSERT_GE(scan.intensity[i], 0.0f);
    ASSERT_LE(scan.intensity[i], 255.0f);
  }
  EXPECT_LT(max_range, 130.0);  // HDL-32E reach: the interleaved reading gives nonsense
  EXPECT_GT(max_range, 20.0);
}

TEST(CalibFiles, OrrExtrinsicRoundTripsAndRejectsBadText) {
  const Eigen::Isometry3d T = parse_orr_extrinsic("0.1 -0.2 0.3 0.01 -0.02 3.1", "x.txt");
  const Eigen::Isometry3d back = parse_orr_extrinsic(format_orr_extrinsic(T), "y.txt");
  EXPECT_LT((T.matrix() - back.matrix()).norm(), 1e-9);
  expect_input_error([] { parse_orr_extrinsic("1 2 3", "short.txt"); }, "expected 6 numbers");
  expect_input_error([] { parse_orr_extrinsic("1 2 3 a b c", "bad.txt"); }, "not a finite number");
}

TEST(CalibFiles, BoreasTransformChecksItsMatrix) {
  expect_input_error([] { parse_boreas_transform("1 0 0 0 0 1 0 0 0 0 1 0", "short.txt"); }, "16 numbers");
  expect_input_error([] { parse_boreas_transform("2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1", "scaled.txt"); }, "not a rotation");
  expect_input_error([] { parse_boreas_transform("1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1", "row.txt"); }, "last row");
}

TEST(ExtrinsicFile, JsonRoundTrip) {
  const MountRotation mount = mount_from_name("rx180");
  const Eigen::Isometry3d T = T_from_xi({0.3, -0.2, -2.25, 0.01, 0.02, 0.21}, mount);
  const std::string dir = test::scratch_dir("extrinsic");
  write_extrinsic_file(dir + "/e.json", T, mount, {{"note", "test"}});
  EXPECT_LT((load_extrinsic_file(dir + "/e.json").matrix() - T.matrix()).norm(), 1e-12);
  write_boreas_transform(dir + "/T.txt", T);
  EXPECT_LT((load_extrinsic_file(dir + "/T.txt").matrix() - T.matrix()).norm(), 1e-9);
  std::ofstream(dir + "/broken.json") << "{\"T_radar_lidar\": [1, 2";
  expect_input_error([&] { load_extrinsic_file(dir + "/broken.json"); }, "invalid JSON");
  EXPECT_FALSE(std::filesystem::exists(dir + "/e.json.partial"));
}

TEST(CsvTable, RejectsRaggedAndNonNumericRows) {
  EXPECT_EQ(parse_csv_table("a,b\n1,2\n3,4\n", "ok.csv").rows.size(), 2u);
  expect_input_error([] { parse_csv_table("a,b\n1,2,3\n", "ragged.csv"); }, "line 2 has 3 cells");
  expect_input_error([] { parse_csv_table("a,b\n1,x\n", "text.csv"); }, "'x' is not a finite number");
  expect_input_error([] { parse_csv_table("", "empty.csv"); }, "empty CSV");
  expect_input_error([] { parse_csv_table("a,b\n", "cols.csv").column("c"); }, "no column 'c'");
}
