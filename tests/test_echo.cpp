// The echo objective and the height refinement on a scene whose radar image is drawn here, in
// long double, from the same surfaces the LiDAR samples (an independent forward model: its own
// cell arithmetic, no code of the objective's).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liraco/cost/echo_correlation.hpp"
#include "liraco/geometry/rotation.hpp"
#include "liraco/pipeline/calibrate_dataset.hpp"
#include "liraco/search/echo_refinement.hpp"
#include "liraco/search/model_spread.hpp"

namespace liraco {
namespace {

constexpr int kRows = 400, kBins = 500;
constexpr double kResolution = 0.1;  // 50 m

// A skyline around the radar: one surface per direction, its range and its top's elevation
// changing smoothly with azimuth (tops -1 .. 1 deg: within the beam's reach), sampled by LiDAR
// rings 0.2 deg apart every 0.25 deg of azimuth, in the radar frame (z down).
struct SkylinePoints {
  std::vector<Eigen::Vector3d> radar;
  std::vector<std::uint16_t> ring;
};

SkylinePoints radar_points() {
  SkylinePoints points;
  for (int a = 0; a < 1440; ++a) {
    const double azimuth = deg_to_rad(0.25 * a);
    const double range = 22.0 + 12.0 * std::sin(2.0 * azimuth) + 5.0 * std::sin(5.0 * azimuth + 1.0);
    const double top_deg = 0.7 * std::sin(3.0 * azimuth + 0.5) + 0.3 * std::sin(7.0 * azimuth);
    for (int ring = -30; 0.2 * ring <= top_deg; ++ring) {
      const double height = range * std::tan(deg_to_rad(0.2 * ring));
      points.radar.emplace_back(range * std::cos(azimuth), range * std::sin(azimuth), -height);
      points.ring.push_back(static_cast<std::uint16_t>(ring + 30));
    }
  }
  return points;
}

Eigen::Isometry3d truth_T(const MountRotation& mount) {
  return T_from_xi({0.3, -0.4, 1.0, 0.2, -0.1, 0.25}, mount);
}

// The image: every point's surface (range^2 x its ring's 0.2 deg) times a Gaussian beam 1.8 deg
// wide, summed per (nearest row, bin), as pixels 20 + 3 dB-per-unit of log(1 + power).
RadarSweep drawn_sweep(const std::vector<Eigen::Vector3d>& points) {
  RadarSweep sweep;
  sweep.num_rows = kRows;
  sweep.num_bins = kBins;
  sweep.range.resolution_m = kResolution;
  sweep.range.bin_centre_fraction = 0.0;
  std::vector<long double> power(static_cast<std::size_t>(kRows) * kBins, 0.0L);
  for (const Eigen::Vector3d& p : points) {
    const long double r = std::hypot((long double)p.x(), (long double)p.y());
    const long double elevation_deg =
        std::atan2(-(long double)p.z(), r) * 180.0L / std::numbers::pi_v<long double>;
    const long double gain = std::exp(-4.0L * std::log(2.0L) * elevation_deg * elevation_deg / (1.8L * 1.8L));
    long double azimuth = std::atan2((long double)p.y(), (long double)p.x());
    if (azimuth < 0) azimuth += 2.0L * std::numbers::pi_v<long double>;
    const int row =
        static_cast<int>(std::lround(azimuth / (2.0L * std::numbers::pi_v<long double>)*kRows)) % kRows;
    const int bin = static_cast<int>(std::floor(r / kResolution + 0.5L));
    if (bin < 0 || bin >= kBins) continue;
    power[static_cast<std::size_t>(row) * kBins + bin] += r * r * deg_to_rad(0.2) * gain;
  }
  for (int row = 0; row < kRows; ++row) {
    sweep.encoder_count.push_back(static_cast<std::uint16_t>(row * 14));
    sweep.encoder_angle_rad.push_back(row * 2.0 * kPi / kRows);
    sweep.row_time_us.push_back(row * 625);
    sweep.row_flag.push_back(255);
    sweep.row_valid.push_back(true);
  }
  for (long double value : power)
    sweep.power.push_back(
        static_cast<std::uint8_t>(std::min(255.0L, 20.0L + 30.0L * std::log10(1.0L + value))));
  return sweep;
}

Dataset drawn_dataset() {
  Dataset dataset;
  dataset.mount = mount_from_name("rx180");
  const SkylinePoints points = radar_points();
  Frame frame;
  frame.radar = drawn_sweep(points.radar);
  LidarScan scan;
  const Eigen::Isometry3d lidar_from_radar = truth_T(dataset.mount).inverse();
  scan.ring = points.ring;
  for (const Eigen::Vector3d& p : points.radar) {
    const Eigen::Vector3d q = lidar_from_radar * p;
    scan.x_m.push_back(static_cast<float>(q.x()));
    scan.y_m.push_back(static_cast<float>(q.y()));
    scan.z_m.push_back(static_cast<float>(q.z()));
    scan.intensity.push_back(1.0f);
  }
  frame.lidar_scans.push_back(scan);
  frame.stationary = true;
  dataset.frames.push_back(frame);
  dataset.radar_min_range_m = 2.5;
  return dataset;
}

LidarPreprocessOptions no_ground() {
  LidarPreprocessOptions lidar;
  lidar.ground.enabled = false;
  return lidar;
}

const EchoCorrelation& drawn_echo() {
  static const EchoCorrelation echo = [] {
    EchoOptions options;
    options.max_range_m = 50.0;
    // 0.4 m cells on this 0.1 m-bin image: the default's size on a Navtech's 4.4-6 cm bins.
    options.bins_per_cell = 4;
    return EchoCorrelation::build(drawn_dataset(), no_ground(), options);
  }();
  return echo;
}

// Every parameter moved either way by 0.3 deg / 0.08 m from `truth` lowers the objective.
void expect_peak_at(const EchoCorrelation& echo, const Xi& truth, const MountRotation& mount) {
  const double at_truth = echo.evaluate(T_from_xi(truth, mount));
  for (int k : {0, 1, 2, 3, 4, 5})
    for (double sign : {-1.0, 1.0}) {
      Xi moved = truth;
      moved[static_cast<std::size_t>(k)] += sign * (xi_param_is_angle(k) ? 0.3 : 0.08);
      EXPECT_LT(echo.evaluate(T_from_xi(moved, mount)), at_truth) << kXiNames[k] << " moved by " << sign;
    }
}

TEST(EchoCorrelation, PeaksAtTheExtrinsicThatDrewTheImage) {
  const EchoCorrelation& echo = drawn_echo();
  ASSERT_EQ(echo.frames(), 1u);
  const MountRotation mount = mount_from_name("rx180");
  const Xi truth = xi_from_T(truth_T(mount), mount);
  const double at_truth = echo.evaluate(T_from_xi(truth, mount));
  EXPECT_GT(at_truth, 0.5);
  expect_peak_at(echo, truth, mount);
}

TEST(EchoCorrelation, SectorSharesAddUpToTheObjectiveAndThreadsDoNotChangeIt) {
  const MountRotation mount = mount_from_name("rx180");
  const Eigen::Isometry3d T = T_from_xi({0.5, -0.2, 1.1, 0.18, -0.12, 0.2}, mount);
  const EchoCorrelation& echo = drawn_echo();
  const EchoSums at = echo.sums(T);
  double n = 0.0, d = 0.0;
  for (std::size_t s = 0; s < at.weight.size(); ++s) {
    n += at.weighted[s];
    d += at.weight[s];
  }
  EXPECT_NEAR(n / d, echo.evaluate(T), 1e-12);
  // Linearised about themselves the shares sum to 0; about another pose, their sum moves as the
  // objective does to first order.
  double zero = 0.0;
  for (double share : at.linearised_shares(at)) zero += share;
  EXPECT_NEAR(zero, 0.0, 1e-12);
  const EchoSums near = echo.sums(T_from_xi({0.5, -0.19, 1.1, 0.18, -0.12, 0.2}, mount));
  double moved = 0.0;
  for (double share : near.linearised_shares(at)) moved += share;
  const double change = near.objective() - at.objective();
  EXPECT_NEAR(moved, change, 0.05 * std::abs(change) + 1e-9);
  EchoOptions one_thread = echo.options();
  one_thread.num_threads = 1;
  const EchoCorrelation serial = EchoCorrelation::build(drawn_dataset(), no_ground(), one_thread);
  EXPECT_EQ(serial.evaluate(T), echo.evaluate(T));
}

TEST(EchoCorrelation, RefusesBadOptionsAndSkipsIrregularSweeps) {
  EchoOptions options;
  options.beam.fwhm_deg = 0.0;
  EXPECT_THROW(options.validate(), std::invalid_argument);
  options = EchoOptions{};
  options.sectors = 1;
  EXPECT_THROW(options.validate(), std::invalid_argument);
  options = EchoOptions{};
  options.bins_per_cell = 0;
  EXPECT_THROW(options.validate(), std::invalid_argument);
  Dataset dataset = drawn_dataset();
  dataset.frames[0].radar.encoder_count[7] += 3;
  const EchoCorrelation echo = EchoCorrelation::build(dataset, no_ground(), EchoOptions{});
  EXPECT_EQ(echo.frames(), 0u);
  EXPECT_EQ(echo.skipped(), 1u);
}

// The same skyline seen from a radar driving along x at 10 m/s through a 0.25 s sweep: row i
// fires at i x 625 us and sees the skyline from where the radar then is; the LiDAR scan (one
// stamp, 0.1 s into the sweep) from where it was then.
Dataset driven_dataset(bool with_motion) {
  constexpr double kSpeed = 10.0, kLidarTime = 0.1;
  Dataset dataset;
  dataset.mount = mount_from_name("rx180");
  const SkylinePoints world = radar_points();  // in the world frame: the radar's at time 0
  std::vector<Eigen::Vector3d> seen;           // each point where the row that looks at it sees it
  for (const Eigen::Vector3d& w : world.radar)
    for (int row = 0; row < kRows; ++row) {
      const Eigen::Vector3d p(w.x() - kSpeed * row * 625e-6, w.y(), w.z());
      long double azimuth = std::atan2((long double)p.y(), (long double)p.x());
      if (azimuth < 0) azimuth += 2.0L * std::numbers::pi_v<long double>;
      if (static_cast<int>(std::lround(azimuth / (2.0L * std::numbers::pi_v<long double>)*kRows)) % kRows ==
          row) {
        seen.push_back(p);
        break;
      }
    }
  Frame frame;
  frame.radar = drawn_sweep(seen);
  if (with_motion) frame.ego_motion = EgoMotion{kSpeed, kSpeed, 0.0, 0.0, 0.0};
  LidarScan scan;
  scan.time_us = static_cast<std::int64_t>(kLidarTime * 1e6);
  scan.ring = world.ring;
  const Eigen::Isometry3d lidar_from_radar = truth_T(dataset.mount).inverse();
  for (const Eigen::Vector3d& w : world.radar) {
    const Eigen::Vector3d q = lidar_from_radar * Eigen::Vector3d(w.x() - kSpeed * kLidarTime, w.y(), w.z());
    scan.x_m.push_back(static_cast<float>(q.x()));
    scan.y_m.push_back(static_cast<float>(q.y()));
    scan.z_m.push_back(static_cast<float>(q.z()));
    scan.intensity.push_back(1.0f);
  }
  frame.lidar_scans.push_back(scan);
  dataset.frames.push_back(frame);
  dataset.radar_min_range_m = 2.5;
  return dataset;
}

TEST(EchoCorrelation, ScoresAMovingSweepWhereEachRowSawItsPoints) {
  EchoOptions options;
  options.max_range_m = 50.0;
  const EchoCorrelation moving = EchoCorrelation::build(driven_dataset(true), no_ground(), options);
  const EchoCorrelation as_if_still = EchoCorrelation::build(driven_dataset(false), no_ground(), options);
  const MountRotation mount = mount_from_name("rx180");
  const Xi truth = xi_from_T(truth_T(mount), mount);
  const double at_truth = moving.evaluate(T_from_xi(truth, mount));
  EXPECT_GT(at_truth, 0.9);
  EXPECT_GT(at_truth, as_if_still.evaluate(T_from_xi(truth, mount)) + 0.05);
  expect_peak_at(moving, truth, mount);
}

TEST(EchoRefinement, RecoversRollPitchAndHeightWithYawAndShiftHeld) {
  const MountRotation mount = mount_from_name("rx180");
  const Xi truth = xi_from_T(truth_T(mount), mount);
  Xi start = truth;
  start[0] += 0.6;
  start[1] -= 0.5;
  start[5] += 0.12;
  const EchoRefinement refined =
      refine_heights(drawn_echo(), mount, start, {}, kAntennaTiltSigmaDeg, {0, 0, 0, 0, 0, 0.02});
  ASSERT_EQ(refined.parameters, (std::vector<int>{0, 1, 5}));
  // The single skyline leaves a second, lower t_z peak within a few cm (the surface's tops trade
  // against its bottoms): the start's 0.6 / 0.5 deg / 0.12 m shrink to a fraction.
  EXPECT_NEAR(refined.xi[0], truth[0], 0.15);
  EXPECT_NEAR(refined.xi[1], truth[1], 0.15);
  EXPECT_NEAR(refined.xi[5], truth[5], 0.08);
  for (int k : {2, 3, 4})
    EXPECT_EQ(refined.xi[static_cast<std::size_t>(k)], start[static_cast<std::size_t>(k)]);
  EXPECT_GT(refined.objective, refined.start_objective);
  EXPECT_EQ(refined.variants.size(), 5u);  // three beam shapes, two tilts
  for (int k : {0, 1, 5}) {
    const std::size_t i = static_cast<std::size_t>(k);
    EXPECT_GE(refined.sigma[i], std::hypot(refined.model_sigma[i], refined.tilt_sigma[i]));
  }
  EXPECT_GE(refined.sigma[5], 0.02);  // the extra term joins in quadrature
  // A cone tilt of the beam raises its centre by range x tan(tilt) everywhere: t_z follows by
  // about that at the skyline's 5-39 m.
  const double rise_m = std::tan(deg_to_rad(kAntennaTiltSigmaDeg));
  EXPECT_GT(refined.tilt_sigma[5], 5.0 * rise_m);
  EXPECT_LT(refined.tilt_sigma[5], 40.0 * rise_m);
  const EchoRefinement level = refine_heights(drawn_echo(), mount, start, {}, 0.0, {0, 0, 0, 0, 0, 0.02});
  EXPECT_EQ(level.variants.size(), 3u);
  EXPECT_EQ(level.tilt_sigma[5], 0.0);
  const EchoRefinement locked = refine_heights(
      drawn_echo(), mount, start, {true, false, false, false, false, true}, kAntennaTiltSigmaDeg, {});
  EXPECT_EQ(locked.parameters, std::vector<int>{1});
  EXPECT_EQ(locked.xi[0], start[0]);
  EXPECT_EQ(locked.xi[5], start[5]);
}

TEST(EchoRefinement, ThePriorCorrelatesRefinedParametersAsTheRefinementsResamplingSays) {
  CalibrationReport report;
  report.uncertainty.parameters = {0, 1, 2, 3, 4, 5};
  report.uncertainty.data_covariance = Eigen::MatrixXd::Identity(6, 6);
  report.uncertainty.data_covariance(0, 3) = report.uncertainty.data_covariance(3, 0) = 0.9;   // roll, t_x
  report.uncertainty.data_covariance(2, 4) = report.uncertainty.data_covariance(4, 2) = -0.5;  // yaw, t_y
  EXPECT_NEAR(estimate_correlation(report)(0, 3), 0.9, 1e-12);

  EchoRefinement heights;
  heights.parameters = {0, 1, 5};
  heights.uncertainty.parameters = heights.parameters;
  heights.uncertainty.data_covariance = Eigen::Matrix3d{{4.0, 1.0, 0.0}, {1.0, 1.0, 0.0}, {0.0, 0.0, 9.0}};
  report.heights = heights;
  const Eigen::MatrixXd c = estimate_correlation(report);
  EXPECT_NEAR(c(0, 1), 0.5, 1e-12);  // 1 / sqrt(4 * 1)
  EXPECT_NEAR(c(1, 0), 0.5, 1e-12);
  EXPECT_EQ(c(0, 3), 0.0);  // the search's roll-t_x correlation is not the refined roll's
  EXPECT_EQ(c(3, 0), 0.0);
  EXPECT_EQ(c(0, 5), 0.0);
  EXPECT_NEAR(c(2, 4), -0.5, 1e-12);  // the held parameters keep the search's
  for (int k = 0; k < 6; ++k) EXPECT_EQ(c(k, k), 1.0);
}

}  // namespace
}  // namespace liraco
