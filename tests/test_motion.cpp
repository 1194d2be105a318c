// Driving data: the constant-twist ego-motion, the motion-compensated (posed) frusta, the
// deskewed cost, the azimuth-based LiDAR firing times and the LiDAR time offset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "liraco/cost/cost_function.hpp"
#include "liraco/index/polar_index.hpp"
#include "liraco/index/posed_frusta_index.hpp"
#include "liraco/index/posed_row_table.hpp"
#include "liraco/lidar/spin_times.hpp"
#include "liraco/motion/firing_times.hpp"
#include "liraco/motion/planar_motion.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/util/seeded_random.hpp"
#include "test_support.hpp"

using namespace liraco;

namespace {

EgoMotion twist(double vx, double vy, double yaw_rate_degps) {
  EgoMotion m;
  m.vx_mps = vx;
  m.vy_mps = vy;
  m.speed_mps = std::hypot(vx, vy);
  m.yaw_rate_radps = deg_to_rad(yaw_rate_degps);
  return m;
}

// A sweep of blobs of strong and weak cells, 400 x 600 at 0.1 m.
RadarSweep blob_sweep(std::uint64_t seed) {
  SeededRandom random(seed);
  RadarSweep sweep;
  sweep.num_rows = 400;
  sweep.num_bins = 600;
  sweep.range = {0.1, 0.0, 0.5};
  for (int r = 0; r < 400; ++r) {
    sweep.encoder_count.push_back(static_cast<std::uint16_t>(3 + 14 * r));
    sweep.encoder_angle_rad.push_back((3 + 14 * r) * 2.0 * kPi / 5600);
    sweep.row_time_us.push_back(10'000'000 + 625 * r);
    sweep.row_flag.push_back(255);
    sweep.row_valid.push_back(true);
  }
  sweep.power.assign(400 * 600, 0);
  for (int blob = 0; blob < 300; ++blob) {
    const int row = static_cast<int>(random.below(400)), bin = 30 + static_cast<int>(random.below(560));
    const std::uint8_t value = static_cast<std::uint8_t>(random.uniform01() < 0.5 ? 120 : 250);
    for (int dr = -2; dr <= 2; ++dr)
      for (int db = -3; db <= 3; ++db)
        sweep.power[((row + dr + 400) % 400) * 600 + std::min(599, bin + db)] = value;
  }
  return sweep;
}

OccupancyGrid blob_grid(std::uint64_t seed) {
  OccupancyOptions options;
  options.max_range_m = 58.0;
  options.min_range_m = 2.0;
  return build_occupancy_grid(blob_sweep(seed), options, 0.0);
}

std::vector<RowPose> twist_row_poses(const RadarSweep& sweep, const EgoMotion& motion,
                                     std::int64_t reference_us) {
  std::vector<RowPose> poses;
  for (int row = 0; row < sweep.num_rows; ++row) {
    const Eigen::Isometry3d T =
        radar_pose_after(motion, static_cast<double>(sweep.row_time_us[row] - reference_us) * 1e-6);
    poses.push_back({T.linear()(0, 0), T.linear()(1, 0), T.translation().x(), T.translation().y()});
  }
  return poses;
}

struct Point {
  double x, y, z;
};

std::vector<Point> random_points(std::uint64_t seed, int n, double max_range_m, double tan_half) {
  SeededRandom random(seed);
  std::vector<Point> points;
  for (int i = 0; i < n; ++i) {
    const double r = random.uniform(0.0, max_range_m), a = random.uniform(-kPi, kPi);
    points.push_back({r * std::cos(a), r * std::sin(a), random.uniform(-1.3, 1.3) * r * tan_half});
  }
  return points;
}

}  // namespace

TEST(PlanarMotion, EqualsTheIntegratedTwist) {
  const EgoMotion m = twist(9.0, -0.4, 25.0);
  Eigen::Isometry3d integrated = Eigen::Isometry3d::Identity();
  const int steps = 200000;
  const double dt = 0.25 / steps;
  for (int k = 0; k < steps; ++k) {  // many tiny first-order steps, composed
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = Eigen::AngleAxisd(m.yaw_rate_radps * dt, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    step.translation() = Eigen::Vector3d(m.vx_mps * dt, m.vy_mps * dt, 0.0);
    integrated = integrated * step;
  }
  const Eigen::Isometry3d exact = radar_pose_after(m, 0.25);
  EXPECT_LT((exact.translation() - integrated.translation()).norm(), 1e-4);
  EXPECT_LT((exact.linear() - integrated.linear()).norm(), 1e-9);
  // A one-parameter group: later(a + b) = later(a) * later(b); straight driving is linear.
  const Eigen::Isometry3d composed = radar_pose_after(m, 0.1) * radar_pose_after(m, -0.03);
  EXPECT_LT((composed.matrix() - radar_pose_after(m, 0.07).matrix()).norm(), 1e-12);
  EXPECT_LT((radar_pose_after(twist(8, 1, 0), 0.5).translation() - Eigen::Vector3d(4, 0.5, 0)).norm(), 1e-12);
  EXPECT_LE(radar_pose_after(m, 0.2).translation().norm(),
            std::hypot(m.vx_mps, m.vy_mps) * 0.2 + 1e-12);  // chord <= arc
}

TEST(PlanarMotion, TheDeskewSeriesIsTheExactExponential) {
  // Up to the series' limit (91.7 deg of turn) and at zero turn, against sin / cos in double.
  for (const EgoMotion& m :
       {twist(9.0, -0.4, 25.0), twist(8.0, 0.0, 0.0), twist(-3.0, 1.0, -360.0), twist(0.0, 0.0, 900.0)})
    for (double dt : {-0.11, -0.05, 0.0, 1e-7, 0.0371, 0.1, 0.2}) {
      if (std::abs(m.yaw_rate_radps * dt) > kMaxSeriesTurnRad) continue;
      const Eigen::Isometry3d exact = radar_pose_after(m, dt);
      const PlanarStep step = planar_step({m.vx_mps, m.vy_mps, m.yaw_rate_radps}, dt);
      EXPECT_NEAR(step.c, exact.linear()(0, 0), 1e-12);
      EXPECT_NEAR(step.s, exact.linear()(1, 0), 1e-12);
      EXPECT_NEAR(step.tx_m, exact.translation().x(), 1e-12);
      EXPECT_NEAR(step.ty_m, exact.translation().y(), 1e-12);
    }
}

TEST(PlanarMotion, TheTwistFromARelativePoseReproducesIt) {
  for (const EgoMotion& m : {twist(9.0, -0.4, 25.0), twist(8.0, 0.0, 0.0), twist(-3.0, 1.0, -90.0)}) {
    const Eigen::Isometry3d T = radar_pose_after(m, 0.25);
    const double yaw = std::atan2(T.linear()(1, 0), T.linear()(0, 0));
    const EgoMotion back = twist_from_relative_pose(T.translation().x(), T.translation().y(), yaw, 0.25);
    EXPECT_NEAR(back.vx_mps, m.vx_mps, 1e-9);
    EXPECT_NEAR(back.vy_mps, m.vy_mps, 1e-9);
    EXPECT_NEAR(back.yaw_rate_radps, m.yaw_rate_radps, 1e-12);
  }
  // Dividing the chord by the time would tilt the velocity by half the turn.
  const EgoMotion turning = twist_from_relative_pose(2.5, 0.0, deg_to_rad(0.6), 0.25);
  EXPECT_NEAR(std::atan2(turning.vy_mps, turning.vx_mps), -deg_to_rad(0.3), 1e-6);
}

// Points exactly on the azimuth and range edges of every occupied cell, just inside the band's
// faces and in its middle, in the cell's own row frame. (Not on the faces: there the parabolic
// restrainer is 0, and the posed index reports a frustum only where H * I > 0.)
std::vector<Point> cell_edge_points(const OccupancyGrid& grid) {
  std::vector<Point> points;
  for (const OccupiedCell& cell : grid.cells) {
    const double lower_a = grid.row_centre_rad[cell.row] - grid.half_horizontal_rad;
    for (double r :
         {grid.bin_lower_m(cell.bin), grid.range.range_of_bin_m(cell.bin), grid.bin_upper_m(cell.bin)})
      for (double a : {lower_a, lower_a + 2.0 * grid.half_horizontal_rad, grid.row_centre_rad[cell.row]})
        for (double z_fraction : {0.0, 0.999999, -0.999999})
          points.push_back({r * std::cos(a), r * std::sin(a), z_fraction * r * grid.tan_half_vertical});
  }
  return points;
}

TEST(PosedFrusta, UnmovedRowsEqualThePolarIndex) {
  const OccupancyGrid grid = blob_grid(3);
  const PolarIndex polar(grid);
  const PosedFrustaIndex posed(grid, std::vector<RowPose>(400));
  int contained = 0;
  std::vector<Point> points = random_points(5, 40000, 60.0, grid.tan_half_vertical);
  for (const Point& p : cell_edge_points(grid)) points.push_back(p);
  for (const Point& p : points) {
    const BandSample sample = band_sample(grid, p.x, p.y, p.z);
    const Containment expected = sample.in_band ? polar.locate(p.x, p.y, p.z, sample) : Containment{};
    const PosedContainment got = posed.locate(p.x, p.y, p.z, Restrainer::kParabolic);
    ASSERT_EQ(got.weight, expected.weight) << p.x << "," << p.y << "," << p.z;
    if (expected.weight > 0) {
      ASSERT_EQ(got.row, expected.row);
      ASSERT_EQ(got.bin, expected.bin);
      ASSERT_EQ(got.value,
                restrainer_value(Restrainer::kParabolic, p.z, sample.half_height_m) * expected.weight);
      ++contained;
    }
  }
  EXPECT_GT(contained, 200);
}

TEST(PosedFrusta, ARigidlyMovedSweepEqualsTheIndependentReferenceInItsOwnFrame) {
  const OccupancyGrid grid = blob_grid(4);
  const double theta = deg_to_rad(7.0), tx = 1.3, ty = -0.6;
  const RowPose pose{std::cos(theta), std::sin(theta), tx, ty};
  const PosedFrustaIndex posed(grid, std::vector<RowPose>(400, pose));
  int contained = 0;
  for (const Point& p : random_points(6, 40000, 60.0, grid.tan_half_vertical)) {
    const double dx = p.x - tx, dy = p.y - ty;
    const double qx = pose.cos_theta * dx + pose.sin_theta * dy,
                 qy = -pose.sin_theta * dx + pose.cos_theta * dy;
    const Containment expected = test::reference_locate(grid, qx, qy, p.z);
    const PosedContainment got = posed.locate(p.x, p.y, p.z, Restrainer::kBox);
    ASSERT_EQ(got.weight, expected.weight) << p.x << "," << p.y << "," << p.z;
    contained += expected.weight > 0;
  }
  EXPECT_GT(contained, 200);
}

// Also with frusta wider than the row spacing (1.3 deg): neighbouring rows' frusta overlap, and the
// exact test is each row's own azimuth interval rather than the regular row lookup.
class DrivingSweep : public ::testing::TestWithParam<double> {};

TEST_P(DrivingSweep, EqualsTheBruteForceOverEveryCell) {
  const RadarSweep sweep = blob_sweep(5);
  OccupancyOptions options;
  options.max_range_m = 58.0;
  options.horizontal_beamwidth_deg = GetParam();
  const OccupancyGrid grid = build_occupancy_grid(sweep, options, 0.0);
  EXPECT_EQ(polar_index_applies(grid), GetParam() <= 0.9);
  for (const EgoMotion& m : {twist(10.0, 0.0, 5.0), twist(20.0, 1.0, -40.0)}) {
    const std::vector<RowPose> poses = twist_row_poses(sweep, m, sweep.row_time_us[130]);
    const PosedFrustaIndex posed(grid, poses);
    EXPECT_GT(posed.max_shift_m(), 0.5);
    int contained = 0, seam = 0;
    std::vector<Point> points = random_points(7, 20000, 60.0, grid.tan_half_vertical);
    // Occupied frusta's centres and azimuth edges, posed, and points just inside and outside the
    // edges, where the exact test's shortcut (1e-6 rad inside the interval) must give way to it.
    for (const OccupiedCell& cell : grid.cells) {
      if (cell.row != 0 && cell.row != 399 && cell.bin % 7 != 0) continue;
      const double r = grid.range.range_of_bin_m(cell.bin), centre = grid.row_centre_rad[cell.row];
      const RowPose& pose = poses[cell.row];
      const double lower = centre - grid.half_horizontal_rad, upper = centre + grid.half_horizontal_rad;
      for (double a : {centre, lower, upper, lower + 1e-7, lower - 1e-7, upper + 1e-7, upper - 1e-7,
                       lower + 1e-6, upper - 1e-6, lower + 2e-6, lower - 2e-6, upper + 2e-6, upper - 2e-6}) {
        const double x = r * std::cos(a), y = r * std::sin(a);
        points.push_back({pose.cos_theta * x - pose.sin_theta * y + pose.tx_m,
                          pose.sin_theta * x + pose.cos_theta * y + pose.ty_m, 0.0});
      }
    }
    for (const Point& p : points) {
      const PosedContainment expected =
          locate_posed_brute_force(grid, poses, Restrainer::kPaper, p.x, p.y, p.z);
      const PosedContainment got = posed.locate(p.x, p.y, p.z, Restrainer::kPaper);
      ASSERT_EQ(got.value, expected.value);
      ASSERT_EQ(got.row, expected.row);
      ASSERT_EQ(got.bin, expected.bin);
      contained += expected.value > 0;
      seam += expected.row == 0 || expected.row == 399;
    }
    EXPECT_GT(contained, 1000);
    EXPECT_GT(seam, 10) << "the first and last rows, where the sweep's seam lies, must be exercised";
    // As one batch (the cost kernel's call), where neighbouring points share a ball query: the
    // posed centres above come in rows, and clusters of neighbours within 0.4 m are added.
    SeededRandom jitter(3);
    for (const Point& p : random_points(9, 2000, 60.0, grid.tan_half_vertical))
      for (int k = 0; k < 6; ++k)
        points.push_back({p.x + jitter.uniform(-0.4, 0.4), p.y + jitter.uniform(-0.4, 0.4),
                          p.z * jitter.uniform(0.8, 1.0)});
    std::vector<double> xs, ys, zs;
    for (const Point& p : points) xs.push_back(p.x), ys.push_back(p.y), zs.push_back(p.z);
    std::vector<PosedContainment> batch(points.size());
    posed.locate_all(xs.data(), ys.data(), zs.data(), points.size(), Restrainer::kPaper, batch.data());
    std::vector<double> values(points.size());
    posed.locate_values(xs.data(), ys.data(), zs.data(), points.size(), Restrainer::kPaper, values.data());
    int batch_contained = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const PosedContainment expected =
          locate_posed_brute_force(grid, poses, Restrainer::kPaper, points[k].x, points[k].y, points[k].z);
      ASSERT_EQ(batch[k].value, expected.value) << k;
      ASSERT_EQ(values[k], expected.value) << k;
      ASSERT_EQ(batch[k].row, expected.row) << k;
      batch_contained += expected.value > 0;
    }
    EXPECT_GT(batch_contained, contained);
  }
}

INSTANTIATE_TEST_SUITE_P(PosedFrusta, DrivingSweep, ::testing::Values(0.9, 1.3),
                         [](const ::testing::TestParamInfo<double>& beam) {
                           return beam.param <= 0.9 ? std::string("exclusive_rows")
                                                    : std::string("wide_frusta");
                         });

// The table's candidates are a superset: every row whose exact test holds a point is among the
// rows of the point's cell. Fast drives and turns, rows stamped in packets (the pose jumps between
// them), points nearer than the sweep's largest shift and beyond the table's far cell (64 m), and
// points on the posed cells' azimuth and range edges.
TEST(PosedRowTable, ListsEveryRowWhoseFrustumHoldsThePoint) {
  RadarSweep sweep = blob_sweep(11);
  sweep.range = {0.25, 0.0, 0.5};         // 150 m
  for (int row = 0; row < 400; row += 7)  // occupied cells within the largest shift (3.8 m)
    for (int bin = 2; bin < 14; ++bin) sweep.power[row * 600 + bin] = 250;
  OccupancyOptions options;
  options.max_range_m = 149.0;
  options.min_range_m = 0.5;
  const OccupancyGrid grid = build_occupancy_grid(sweep, options, 0.0);
  ASSERT_TRUE(polar_index_applies(grid));
  const std::vector<RowWedge> wedges = row_wedges(grid);
  RadarSweep packets = sweep;
  for (int r = 0; r < 400; ++r) packets.row_time_us[r] = sweep.row_time_us[(r / 12) * 12];
  int accepted = 0, moved = 0, near = 0, everywhere_rows = 0;
  const std::vector<std::pair<const RadarSweep*, EgoMotion>> cases{
      {&sweep, twist(30.0, 2.0, 120.0)}, {&packets, twist(15.0, 0.0, -30.0)}, {&sweep, twist(5.0, 0.0, 0.0)}};
  for (const auto& [times, motion] : cases) {
    const std::vector<RowPose> poses = twist_row_poses(*times, motion, times->row_time_us[200]);
    const PosedRowTable table(grid, poses, wedges);
    std::vector<Point> points = random_points(13, 20000, 160.0, grid.tan_half_vertical);
    for (const Point& p : random_points(14, 5000, 6.0, grid.tan_half_vertical)) points.push_back(p);
    for (std::size_t c = 0; c < grid.cells.size(); c += 5) {
      const OccupiedCell& cell = grid.cells[c];
      const RowPose& pose = poses[cell.row];
      const double lower = grid.row_centre_rad[cell.row] - grid.half_horizontal_rad;
      const double upper = lower + 2.0 * grid.half_horizontal_rad;
      for (double r : {grid.bin_lower_m(cell.bin) + 1e-9, grid.range.range_of_bin_m(cell.bin),
                       grid.bin_upper_m(cell.bin) - 1e-9})
        for (double a : {lower + 1e-7, lower + 1e-9, upper - 1e-9, upper - 1e-7}) {
          const double x = r * std::cos(a), y = r * std::sin(a);
          points.push_back({pose.cos_theta * x - pose.sin_theta * y + pose.tx_m,
                            pose.sin_theta * x + pose.cos_theta * y + pose.ty_m, 0.0});
        }
    }
    for (const Point& p : points) {
      std::int32_t cell = 0;
      float azimuth = 0.0f;
      table.cells_of(&p.x, &p.y, &p.z, 1, &cell, &azimuth);
      for (int row = 0; row < grid.num_rows; ++row) {
        const RowPose::Planar q = poses[row].into_row(p.x, p.y);
        const BandSample sample = band_sample(grid, q.x, q.y, p.z);
        if (!sample.in_band || grid.weight_at(row, sample.bin) == 0.0f ||
            regular_row_of(grid, q.x, q.y) != row)
          continue;
        ASSERT_GE(cell, 0) << p.x << "," << p.y << "," << p.z;
        const auto rows = table.rows_of(cell);
        const auto everywhere = table.rows_everywhere(cell);
        const bool listed_here =
            std::find_if(rows.begin(), rows.end(), [&](const PosedRowTable::CellRow& listed) {
              return listed.row == static_cast<std::uint32_t>(row) && listed.may_hold(azimuth);
            }) != rows.end();
        const bool listed_for_the_band = std::find(everywhere.begin(), everywhere.end(),
                                                   static_cast<std::uint32_t>(row)) != everywhere.end();
        ASSERT_TRUE(listed_here || listed_for_the_band)
            << "row " << row << " holds " << p.x << "," << p.y << "," << p.z;
        everywhere_rows += listed_for_the_band;
        ++accepted;
        moved += regular_row_of(grid, p.x, p.y) != row;
        near += std::hypot(p.x, p.y) < std::hypot(poses[row].tx_m, poses[row].ty_m);
      }
    }
  }
  EXPECT_GT(accepted, 5000);
  EXPECT_GT(moved, 1000) << "the motion must move points out of their reference-frame row";
  EXPECT_GT(near, 5) << "points nearer than their row's shift must be exercised";
  EXPECT_GT(everywhere_rows, 5) << "rows listed for a whole band of ranges must be exercised";
}

TEST(DeskewedCost, WithoutMotionEqualsTheUncompensatedCost) {
  auto grid = std::make_shared<OccupancyGrid>(blob_grid(8));
  PreparedFrame plain, posed;
  plain.grid = posed.grid = grid;
  plain.index = std::make_shared<PolarIndex>(*grid);
  posed.posed = std::make_shared<PosedFrustaIndex>(*grid, std::vector<RowPose>(400));
  posed.index = posed.posed;
  for (const Point& p : random_points(9, 50000, 60.0, grid->tan_half_vertical)) {
    for (PreparedFrame* f : {&plain, &posed}) {
      f->x_m.push_back(static_cast<float>(p.x));
      f->y_m.push_back(static_cast<float>(p.y));
      f->z_m.push_back(static_cast<float>(p.z));
    }
    posed.deskew_times.ticks.push_back(0);
  }
  const CostFunction a({plain}, {}), b({posed}, {});
  const Eigen::Isometry3d T = T_from_xi({0.3, -0.2, 4.0, 0.5, -0.4, 0.1}, mount_from_name("identity"));
  const CostValue va = a.evaluate(T), vb = b.evaluate(T);
  EXPECT_EQ(va.phi, vb.phi);
  EXPECT_EQ(va.contained_points, vb.contained_points);
  EXPECT_EQ(va.band_weight, vb.band_weight);
  EXPECT_GT(va.contained_points, 100);
}

TEST(SpinTimes, RecoversTheFiringTimesOfARingOrderedScan) {
  // 4 rings, each one clockwise-or-not turn from 93.7 deg, stored ring after ring (ORR's order).
  for (double direction : {1.0, -1.0}) {
    LidarScan scan;
    std::vector<double> truth_s;
    SeededRandom random(3);
    for (int ring = 0; ring < 4; ++ring)
      for (int column = 0; column < 1000; ++column) {
        if (random.uniform01() < 0.3) continue;  // dropouts leave gaps
        const double share = (column + random.uniform(-0.2, 0.2) * (column > 0)) / 1000.0;
        const double azimuth = deg_to_rad(93.7) + direction * 2.0 * kPi * share;
        scan.x_m.push_back(static_cast<float>(10 * std::cos(azimuth)));
        scan.y_m.push_back(static_cast<float>(10 * std::sin(azimuth)));
        scan.z_m.push_back(static_cast<float>(ring));
        truth_s.push_back((share - 0.5) / 20.0);
      }
    const std::vector<float> t = estimate_spin_times_s(scan, 20.0, SpinStamp::kMiddle);
    ASSERT_EQ(t.size(), truth_s.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) worst = std::max(worst, std::abs(t[i] - truth_s[i]));
    EXPECT_LT(worst, 1e-4) << "direction " << direction;  // the half-degree start margin: 69 us
  }
  EXPECT_TRUE(estimate_spin_times_s(LidarScan{}, 20.0, SpinStamp::kEnd).empty());
}

TEST(DrivingData, CompensationAndTheTrueTimeOffsetRaiseTheCostAtTheTruth) {
  const std::string dir = test::scratch_dir("driving");
  const SyntheticDatasetOptions sim = test::small_drive(3, 5.0);
  const Eigen::Isometry3d truth = write_synthetic_dataset(dir, sim);
  DatasetOptions dataset_options;
  dataset_options.pairing = Pairing::kOverlap;
  const Dataset dataset = load_dataset(dir, dataset_options);
  PrepareOptions plain;
  PrepareOptions compensated;
  compensated.motion.compensate = true;
  CostFunction off(prepare_frames(dataset.frames, plain, dataset.radar_min_range_m), {});
  CostFunction on(prepare_frames(dataset.frames, compensated, dataset.radar_min_range_m), {});
  EXPECT_GT(on.frames().size(), off.frames().size());
  const double at_truth_on = on.evaluate(truth).phi, at_truth_off = off.evaluate(truth).phi;
  EXPECT_GT(at_truth_on, 1.05 * at_truth_off);
  for (double offset_s : {-0.02, 0.02}) {
    EXPECT_LT(on.with_lidar_time_offset_s(offset_s).evaluate(truth).phi, at_truth_on)
        << "offset " << offset_s;
    EXPECT_EQ(on.evaluate_at(truth, offset_s).phi, on.with_lidar_time_offset_s(offset_s).evaluate(truth).phi);
  }
  // Ego-motion that turns the radar by more than the deskew series holds within one scan is
  // refused naming the scan.
  std::vector<Frame> spinning{dataset.frames.front()};
  spinning.front().ego_motion->yaw_rate_radps = 40.0;
  try {
    prepare_frames(spinning, compensated, dataset.radar_min_range_m);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), spinning.front().lidar_scans.front().source_path);
    EXPECT_NE(std::string(error.what()).find("91 deg"), std::string::npos) << error.what();
  }
}

TEST(FiringTimes, PackedTimesAreWithinHalfAStepOfTheScansOwn) {
  SeededRandom random(11);
  std::vector<float> times_s;
  for (int i = 0; i < 20000; ++i) times_s.push_back(static_cast<float>(random.uniform(-0.05, 0.05)));
  times_s.push_back(-0.07f);  // the earliest and latest are kept exactly
  times_s.push_back(0.06f);
  const FiringTimes packed = pack_firing_times(times_s);
  ASSERT_EQ(packed.size(), times_s.size());
  EXPECT_EQ(packed.bytes(), 2 * times_s.size());
  const double span_s = 0.06 - (-0.07);
  double worst_s = 0.0;
  for (std::size_t i = 0; i < times_s.size(); ++i)
    worst_s = std::max(worst_s, std::abs(packed.at_s(i) - times_s[i]));
  EXPECT_LE(worst_s, span_s / (2.0 * kFiringTimeSteps) * (1.0 + 1e-6));
  EXPECT_GT(worst_s, span_s / (2.0 * kFiringTimeSteps) * 0.9);  // the bound is the real one
  EXPECT_EQ(packed.at_s(times_s.size() - 2), double(-0.07f));
  EXPECT_NEAR(packed.at_s(times_s.size() - 1), double(0.06f), 1e-15);

  const FiringTimes together = pack_firing_times({0.01f, 0.01f});
  EXPECT_EQ(together.at_s(0), double(0.01f));
  EXPECT_EQ(together.at_s(1), double(0.01f));
  EXPECT_TRUE(pack_firing_times({}).empty());
  EXPECT_THROW(pack_firing_times({0.0f, std::numeric_limits<float>::quiet_NaN()}), std::invalid_argument);
}
