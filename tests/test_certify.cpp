// The certified optimum: the weight pyramid against a brute force, phi's upper bound never below
// the objective anywhere in its box (dense sampling on simulated frames and on a tiny hand-made
// sweep), the branch-and-bound on an analytic function with two peaks, and on a simulated set
// against an exhaustive grid plus refinement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "liraco/cost/cost_function.hpp"
#include "liraco/cost/phi_bound.hpp"
#include "liraco/occupancy/weight_pyramid.hpp"
#include "liraco/search/branch_and_bound.hpp"
#include "liraco/util/seeded_random.hpp"
#include "test_support.hpp"

using namespace liraco;

namespace {

const Xi kTruth{0.3, -0.2, -2.0, 0.05, -0.04, 0.2};

CostFunction small_cost(Restrainer restrainer = Restrainer::kParabolic) {
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kBoreas, 3, 32, 12, kTruth);
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  CostOptions options;
  options.restrainer = restrainer;
  return CostFunction(prepare_frames(dataset.frames, PrepareOptions{}, dataset.radar_min_range_m), options);
}

OccupancyGrid random_grid(int rows, int bins, std::array<float, 3> weights, std::uint64_t seed) {
  OccupancyGrid grid;
  grid.num_rows = rows;
  grid.num_bins = bins;
  grid.max_bin = bins - 1;
  grid.weight_of_code = weights;
  grid.weight_code.assign_empty(static_cast<std::size_t>(rows) * bins);
  SeededRandom random(seed);
  for (int r = 0; r < rows; ++r)
    for (int b = 0; b < bins; ++b) {
      const double u = random.uniform01();
      const std::uint8_t code = u < 0.9 ? 0 : u < 0.96 ? 1 : 2;
      if (!code) continue;
      grid.weight_code.set(grid.cell_of(r, b), code);
      grid.cells.push_back({r, b, weights[code]});
    }
  return grid;
}

// phi at `samples` seeded points of the box (its centre and corners of the free parameters among them).
double sampled_max(const CostFunction& cost, const MountRotation& mount, const Xi& centre, const Xi& half, int samples,
                   std::uint64_t seed) {
  SeededRandom random(seed);
  double best = -1.0;
  for (int s = 0; s < samples; ++s) {
    Xi xi = centre;
    for (int k = 0; k < 6; ++k) {
      const double u = s == 0 ? 0.0 : s < 9 ? (random.uniform01() < 0.5 ? -1.0 : 1.0) : random.uniform(-1.0, 1.0);
      xi[k] += u * half[k];
    }
    best = std::max(best, cost.objective(T_from_xi(xi, mount)));
  }
  return best;
}

// A small simulated drive, read with overlap pairing, and its frames motion-compensated.
Dataset small_drive_dataset(const std::string& name, const SyntheticDatasetOptions& sim) {
  const std::string dir = test::scratch_dir(name);
  write_synthetic_dataset(dir, sim);
  DatasetOptions reading;
  reading.pairing = Pairing::kOverlap;
  return load_dataset(dir, reading);
}

CostFunction compensated_cost(const Dataset& dataset, const std::vector<Frame>& frames) {
  PrepareOptions compensated;
  compensated.motion.compensate = true;
  return CostFunction(prepare_frames(frames, compensated, dataset.radar_min_range_m), {});
}

}  // namespace

TEST(WeightPyramid, BoundsEveryRectangleAndIsExactOnCells) {
  for (const std::array<float, 3>& weights : {std::array<float, 3>{0.0f, 1.0f, 1.5f}, std::array<float, 3>{0.0f, 2.0f, 0.5f}}) {
    const OccupancyGrid grid = random_grid(37, 53, weights, 4);
    const WeightPyramid pyramid(grid);
    SeededRandom random(9);
    for (int trial = 0; trial < 3000; ++trial) {
      int r0 = static_cast<int>(random.uniform(0, 37)), r1 = static_cast<int>(random.uniform(0, 37));
      int b0 = static_cast<int>(random.uniform(0, 53)), b1 = static_cast<int>(random.uniform(0, 53));
      if (trial % 3 == 0) r1 = r0, b1 = b0;
      if (r0 > r1) std::swap(r0, r1);
      if (b0 > b1) std::swap(b0, b1);
      float brute = 0.0f;
      for (int r = r0; r <= r1; ++r)
        for (int b = b0; b <= b1; ++b) brute = std::max(brute, grid.weight_at(r, b));
      const float bound = pyramid.max_weight(r0, r1, b0, b1);
      ASSERT_GE(bound, brute) << r0 << ".." << r1 << " x " << b0 << ".." << b1;
      if (r0 == r1 && b0 == b1) {
        ASSERT_EQ(bound, brute);
      }
    }
    EXPECT_EQ(pyramid.max_weight(0, 36, 0, 52), std::max(weights[1], weights[2]));
  }
}

TEST(PhiUpperBound, NeverBelowPhiInsideRandomBoxes) {
  for (Restrainer restrainer : {Restrainer::kParabolic, Restrainer::kAuthors, Restrainer::kBox, Restrainer::kPaper}) {
    const CostFunction cost = small_cost(restrainer);
    const MountRotation mount = mount_from_name("rx180");
    const PhiUpperBound bound(cost);
    SeededRandom random(17 + static_cast<int>(restrainer));
    for (int trial = 0; trial < 8; ++trial) {
      Xi centre = kTruth, half{};
      for (int k = 0; k < 6; ++k) {
        const bool angle = xi_param_is_angle(k);
        centre[k] += random.uniform(-1.0, 1.0) * (angle ? 1.0 : 0.15);
        const bool held = random.uniform01() < 0.3;
        half[k] = held ? 0.0 : random.uniform(0.0, 1.0) * (angle ? 0.6 : 0.1) * (trial < 2 ? 0.02 : 1.0);
      }
      const double upper = bound.over_box(centre, half, mount);
      const double sampled = sampled_max(cost, mount, centre, half, 40, 100 + trial);
      EXPECT_GE(upper, sampled * (1.0 - 1e-12)) << restrainer_name(restrainer) << " trial " << trial;
    }
  }
}

TEST(PhiUpperBound, NeverBelowPhiOnMotionCompensatedFrames) {
  const SyntheticDatasetOptions sim = test::small_drive(2, 8.0);
  const Dataset dataset = small_drive_dataset("certify-driving", sim);
  const CostFunction cost = compensated_cost(dataset, dataset.frames);
  ASSERT_TRUE(cost.frames().front().posed);
  const MountRotation mount = mount_from_name("rx180");
  const CostFunction shifted = cost.with_lidar_time_offset_s(0.02);  // the frames move rigidly by the offset's motion
  PhiUpperBound bound(cost), shifted_bound(shifted);
  SeededRandom random(41);
  for (int trial = 0; trial < 8; ++trial) {
    const CostFunction& at = trial < 4 ? cost : shifted;
    PhiUpperBound& bound_at = trial < 4 ? bound : shifted_bound;
    Xi centre = sim.truth_xi, half{};
    for (int k = 0; k < 6; ++k) {
      const bool angle = xi_param_is_angle(k);
      centre[k] += random.uniform(-1.0, 1.0) * (angle ? 0.5 : 0.1);
      half[k] = random.uniform01() < 0.3 ? 0.0 : random.uniform(0.0, 1.0) * (angle ? 0.3 : 0.05) * (trial % 2 ? 0.05 : 1.0);
    }
    const double upper = bound_at.over_box(centre, half, mount);
    EXPECT_GE(upper, sampled_max(at, mount, centre, half, 30, 200 + trial) * (1.0 - 1e-12)) << "trial " << trial;
  }
  // At a point the bound is phi, row by row as the posed index scores it.
  const double phi = cost.objective(T_from_xi(sim.truth_xi, mount));
  const double at_point = bound.over_box(sim.truth_xi, Xi{}, mount);
  EXPECT_GE(at_point, phi * (1.0 - 1e-12));
  EXPECT_LE(at_point, phi * 1.001);
}

// One point's bound against the densest sampling: summed over many points a bound that
// under-counts a point's reach would hide behind the others' slack; alone it shows. Small yaw /
// t_x / t_y boxes (some with roll and pitch a little free), on frames as recorded, compensated,
// and moved by a LiDAR time offset; the LiDAR offset from the radar makes yaw move points along
// their range too.
CostFunction one_point_cost(const CostFunction& cost, std::size_t frame_index, std::size_t i) {
  std::vector<PreparedFrame> frames;
  frames.push_back(frame_with_points(cost.frames()[frame_index], {static_cast<std::uint32_t>(i)}));
  return CostFunction(std::move(frames), cost.options());
}

TEST(PhiUpperBound, OnePointNeverBelowItsBestInsideSmallBoxes) {
  const CostFunction still = small_cost();
  const SyntheticDatasetOptions sim = test::small_drive(2, 8.0);
  const Dataset dataset = small_drive_dataset("certify-one-point", sim);
  const CostFunction moving = compensated_cost(dataset, dataset.frames);
  const CostFunction shifted = moving.with_lidar_time_offset_s(-0.03);
  // A fast turn and a long time offset: the offset's motion turns the translation box's axes by 27 deg.
  const SyntheticDatasetOptions turning_sim = test::small_drive(2, 90.0);
  const Dataset turning = small_drive_dataset("certify-one-point-turning", turning_sim);
  const CostFunction turned = compensated_cost(turning, turning.frames).with_lidar_time_offset_s(0.3);
  // Rows stamped in packets of 12, as the Navtech does: one pose segment a packet.
  std::vector<Frame> packeted = dataset.frames;
  for (Frame& frame : packeted)
    for (std::size_t k = 0; k < frame.radar.row_time_us.size(); ++k)
      frame.radar.row_time_us[k] = frame.radar.row_time_us[k - k % 12];
  const CostFunction packets = compensated_cost(dataset, packeted);
  // A sweep stamped all at once: every row has one pose, and one segment holds them all.
  std::vector<Frame> at_once = dataset.frames;
  for (Frame& frame : at_once)
    for (std::int64_t& stamp : frame.radar.row_time_us) stamp = frame.radar.row_time_us[0];
  const CostFunction one_pose = compensated_cost(dataset, at_once);
  const MountRotation mount = mount_from_name("rx180");
  int case_index = 0, tested = 0;
  for (const auto& [cost, truth] : {std::pair<const CostFunction*, Xi>{&still, kTruth}, {&moving, sim.truth_xi},
                                    {&shifted, sim.truth_xi}, {&packets, sim.truth_xi},
                                    {&one_pose, sim.truth_xi}, {&turned, turning_sim.truth_xi}}) {
    SeededRandom random(61 + case_index++);
    // The points drawn from those that can score near the truth.
    PhiUpperBound near_truth(*cost);
    near_truth.restrict_to(truth, Xi{0.05, 0.05, 0.6, 0.1, 0.1, 0.0}, mount);
    const CostFunction scoring = near_truth.cost_of_kept_points();
    for (int trial = 0; trial < 400 && tested < 60 * case_index; ++trial) {
      const double frames = static_cast<double>(scoring.frames().size());
      const std::size_t f = static_cast<std::size_t>(random.uniform(0.0, 0.999) * frames);
      const PreparedFrame& frame = scoring.frames()[f];
      std::size_t i = 0;
      // Every other point within 0.5 deg of the sweep's seam, where rows at both ends can hold it.
      for (int draw = 0; draw < 500; ++draw) {
        i = static_cast<std::size_t>(random.uniform(0.0, 0.999) * static_cast<double>(frame.size()));
        const Eigen::Vector3d p = frame.radar_point(i, T_from_xi(truth, mount));
        const double off = std::remainder(std::atan2(p.y(), p.x()) - frame.grid->first_row_lower_rad, 2.0 * M_PI);
        if (trial % 2 == 1 || std::abs(off) < deg_to_rad(0.5)) break;
      }
      const CostFunction one = one_point_cost(scoring, f, i);
      Xi centre = truth, half{};
      for (int k = 2; k < 5; ++k) centre[k] += random.uniform(-1.0, 1.0) * (k == 2 ? 0.2 : 0.03);
      const double scale = trial % 2 ? 1.0 : 0.2;
      half[2] = random.uniform(0.0, 0.3) * scale;
      half[3] = random.uniform(0.0, 0.05) * scale;
      half[4] = random.uniform(0.0, 0.05) * scale;
      if (trial % 3 == 2) half[0] = half[1] = 0.5 * scale;
      const PhiUpperBound bound(one);
      const double upper = bound.over_box(centre, half, mount);
      if (upper == 0.0 && one.objective(T_from_xi(centre, mount)) == 0.0 && trial % 4) continue;
      double best = 0.0;
      for (int a = -6; a <= 6; ++a)
        for (int b = -6; b <= 6; ++b)
          for (int c = -6; c <= 6; ++c) {
            Xi xi = centre;
            xi[2] += half[2] * a / 6.0, xi[3] += half[3] * b / 6.0, xi[4] += half[4] * c / 6.0;
            xi[0] += half[0] * ((a + b) % 2 ? 1.0 : -1.0), xi[1] += half[1] * ((b + c) % 2 ? 1.0 : -1.0);
            best = std::max(best, one.objective(T_from_xi(xi, mount)));
          }
      ++tested;
      ASSERT_GE(upper, best * (1.0 - 1e-12)) << "case " << case_index - 1 << " point " << f << ":" << i;
    }
  }
  EXPECT_EQ(tested, 360);
}

TEST(PhiUpperBound, TightAtZeroWidthAndRestrictionKeepsItValid) {
  const CostFunction cost = small_cost();
  const MountRotation mount = mount_from_name("rx180");
  PhiUpperBound bound(cost);
  const Xi zero{};
  const double phi = cost.objective(T_from_xi(kTruth, mount));
  const double at_point = bound.over_box(kTruth, zero, mount);
  EXPECT_GE(at_point, phi * (1.0 - 1e-12));
  EXPECT_LE(at_point, phi * 1.001);
  // Restricted to a box, the bounds of boxes inside it still hold and do not grow.
  const Xi root_half{0.5, 0.5, 2.0, 0.2, 0.2, 0.1};
  const Xi inner_centre{kTruth[0] + 0.2, kTruth[1] - 0.1, kTruth[2] + 1.0, kTruth[3], kTruth[4] + 0.05, kTruth[5]};
  const Xi inner_half{0.1, 0.1, 0.3, 0.05, 0.05, 0.02};
  const double before = bound.over_box(inner_centre, inner_half, mount);
  const std::size_t kept_points = bound.restrict_to(kTruth, root_half, mount);
  EXPECT_LT(kept_points, cost.point_count());
  const double after = bound.over_box(inner_centre, inner_half, mount);
  EXPECT_LE(after, before * (1.0 + 1e-12));
  EXPECT_GE(after, sampled_max(cost, mount, inner_centre, inner_half, 60, 5) * (1.0 - 1e-12));
  // The points kept score what all do inside the box, and no more outside it.
  const CostFunction kept = bound.cost_of_kept_points();
  EXPECT_EQ(kept.point_count(), kept_points);
  SeededRandom random(12);
  for (int trial = 0; trial < 20; ++trial) {
    Xi xi = kTruth;
    const double reach = trial < 14 ? 1.0 : 2.5;  // the last ones mostly outside the box
    for (int k = 0; k < 6; ++k) xi[k] += reach * random.uniform(-1.0, 1.0) * root_half[k];
    const double all = cost.objective(T_from_xi(xi, mount)), some = kept.objective(T_from_xi(xi, mount));
    if (trial < 14) {
      EXPECT_NEAR(some, all, 1e-9 * std::max(all, 1.0)) << "trial " << trial;
    } else {
      EXPECT_LE(some, all * (1.0 + 1e-9) + 1e-12) << "trial " << trial;
    }
  }
}

TEST(PhiUpperBound, AboveTheBruteForceMaximumOnATinySweep) {
  // Two walls (x = 12 m, y = 9 m) and 600 LiDAR points on them: yaw x t_x on a 201 x 201 grid.
  PreparedFrame frame = test::polar_frame_of_walls([](double azimuth_rad) {
    std::vector<double> hits;
    const double c = std::cos(azimuth_rad), s = std::sin(azimuth_rad);
    if (c > 1e-9 && std::abs(12.0 * s / c) <= 6.0) hits.push_back(12.0 / c);
    if (s > 1e-9 && 9.0 * c / s >= 0.5 && 9.0 * c / s <= 12.0) hits.push_back(9.0 / s);
    return hits;
  });
  SeededRandom random(3);
  for (int i = 0; i < 600; ++i) {
    const bool first = random.uniform01() < 0.5;
    frame.x_m.push_back(static_cast<float>(first ? 12.0 : random.uniform(0.5, 12.0)));
    frame.y_m.push_back(static_cast<float>(first ? random.uniform(-6.0, 6.0) : 9.0));
    frame.z_m.push_back(static_cast<float>(random.uniform(-0.3, 0.3)));
  }
  std::vector<PreparedFrame> frames{frame};
  const CostFunction cost(std::move(frames), CostOptions{});
  const MountRotation mount;
  const PhiUpperBound bound(cost);
  // The last centre puts the LiDAR 2.9 m from the radar: yaw then moves points along the range too.
  for (const Xi& centre : {Xi{0, 0, 0.0, 0.0, 0, 0}, Xi{0, 0, 1.5, 0.2, 0, 0}, Xi{0, 0, -3.0, -0.4, 0, 0},
                           Xi{0, 0, 1.0, 2.5, -1.5, 0}}) {
    for (double scale : {1.0, 0.1, 0.01}) {
      const Xi half{0, 0, 2.0 * scale, 0.3 * scale, 0, 0};
      double brute = 0.0;
      for (int a = -100; a <= 100; ++a)
        for (int b = -100; b <= 100; ++b) {
          Xi xi = centre;
          xi[2] += half[2] * a / 100.0;
          xi[3] += half[3] * b / 100.0;
          brute = std::max(brute, cost.objective(T_from_xi(xi, mount)));
        }
      EXPECT_GE(bound.over_box(centre, half, mount), brute * (1.0 - 1e-12)) << "scale " << scale;
    }
  }
}

// A posed sweep whose only wall lies just before the seam (rows 395-399), and one point just after
// it (row 0) at the box's centre: the yaw box turns the point across the seam into the wall, so the
// bound must reach the last rows from the first -- with every row in one pose segment, and with the
// rows drifting apart into several.
TEST(PhiUpperBound, PosedRowsAcrossTheSeam) {
  PreparedFrame base = test::polar_frame_of_walls([](double azimuth_rad) {
    const double a = std::remainder(azimuth_rad, 2.0 * kPi);
    if (a > deg_to_rad(-5.0) && a < deg_to_rad(-0.5)) return std::vector<double>{10.0 / std::cos(a)};
    return std::vector<double>{};
  });
  base.x_m = {10.0f}, base.y_m = {0.05f}, base.z_m = {0.0f};
  base.deskew_times.ticks = {0};
  const MountRotation mount;
  for (const double drift_m : {0.0, 2e-4}) {
    std::vector<RowPose> poses(static_cast<std::size_t>(base.grid->num_rows));
    for (std::size_t k = 0; k < poses.size(); ++k) poses[k].ty_m = drift_m * static_cast<double>(k);
    PreparedFrame frame = base;
    frame.posed = std::make_shared<PosedFrustaIndex>(*frame.grid, poses);
    frame.index = frame.posed;
    std::vector<PreparedFrame> frames{frame};
    const CostFunction cost(std::move(frames), CostOptions{});
    const PhiUpperBound bound(cost);
    const Xi centre{}, half{0, 0, 1.0, 0, 0, 0};
    double brute = 0.0;
    for (int a = -200; a <= 200; ++a) {
      Xi xi = centre;
      xi[2] += half[2] * a / 200.0;
      brute = std::max(brute, cost.objective(T_from_xi(xi, mount)));
    }
    ASSERT_GT(brute, 0.0) << "drift " << drift_m;
    EXPECT_EQ(cost.objective(T_from_xi(centre, mount)), 0.0);
    EXPECT_GE(bound.over_box(centre, half, mount), brute * (1.0 - 1e-12)) << "drift " << drift_m;
  }
}

TEST(PhiUpperBound, RefusesWhatItCannotBound) {
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kBoreas, 3, 32, 12, kTruth);
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  CostOptions coverage;
  coverage.objective = Objective::kCoverage;
  const CostFunction cost(prepare_frames(dataset.frames, PrepareOptions{}, dataset.radar_min_range_m), coverage);
  EXPECT_THROW(PhiUpperBound{cost}, std::invalid_argument);
  EXPECT_STRNE(PhiUpperBound::refusal(Objective::kNormalised), "");
  EXPECT_STREQ(PhiUpperBound::refusal(Objective::kPhi), "");
}

TEST(BranchAndBound, FindsTheHigherOfTwoPeaksFromTheLowerAndNamesBoth) {
  // f = max of two bumps in (yaw, t_x); Lipschitz with L = 1 per scaled metre, so
  // f(centre) + |half width| (scaled) bounds the box. The incumbent sits on the lower peak.
  const double range_m = 20.0;
  const auto scaled = [&](const Xi& d) {
    return std::hypot(deg_to_rad(d[2]) * range_m, d[3]);
  };
  const Xi peak_a{0, 0, 2.0, 0.3, 0, 0}, peak_b{0, 0, -3.0, -0.5, 0, 0};
  const auto f = [&](const Xi& xi) {
    Xi da{}, db{};
    for (int k = 0; k < 6; ++k) da[k] = xi[k] - peak_a[k], db[k] = xi[k] - peak_b[k];
    return std::max(10.0 - scaled(da), 9.97 - scaled(db));
  };
  BranchAndBoundProblem problem;
  problem.evaluate = f;
  problem.upper_bound = [&](const Xi& centre, const Xi& half) { return f(centre) + scaled(half); };
  XiBox box{{0, 0, -6, -1, 0, 0}, {0, 0, 6, 1, 0, 0}};
  const std::array<bool, 6> locked{true, true, false, false, true, true};
  CertifyOptions options;
  options.gap = 0.005;
  options.characteristic_range_m = range_m;
  options.min_width_m = 1e-6;
  const Certificate c = branch_and_bound(problem, box, locked, peak_b, options);
  EXPECT_TRUE(c.certified) << c.stop_reason;
  EXPECT_EQ(c.stop_reason, "gap reached");
  EXPECT_GE(c.best, 10.0 * (1.0 - 0.005));
  EXPECT_LE(c.gap, 0.005);
  EXPECT_GE(c.upper_bound, 10.0);  // the true maximum lies under the certified bound
  EXPECT_NEAR(c.optimum[2], 2.0, 0.2);
  // Both peaks are within 0.3% of each other and the gap is 0.5%: two regions, the higher first.
  ASSERT_GE(c.regions.size(), 2u);
  EXPECT_NEAR(c.regions[0].best_xi[2], 2.0, 0.3);
  bool lower_found = false;
  for (const CertifiedRegion& region : c.regions) lower_found |= std::abs(region.best_xi[2] + 3.0) < 0.3;
  EXPECT_TRUE(lower_found);
  EXPECT_EQ(c.tree.size(), c.boxes);
  // A budget ends it honestly: not certified, the gap reached reported.
  CertifyOptions tight = options;
  tight.max_boxes = 9;
  const Certificate cut = branch_and_bound(problem, box, locked, peak_b, tight);
  EXPECT_FALSE(cut.certified);
  EXPECT_EQ(cut.stop_reason, "box budget");
  EXPECT_GT(cut.gap, 0.005);
  EXPECT_GE(cut.upper_bound, 10.0);
}

namespace {

// Reports three processes and hands results back in reverse order, as ranks might: what
// map_tasks returns must not depend on it.
class ReversingFarm final : public TaskFarm {
 public:
  bool is_root() const override { return true; }
  int processes() const override { return 3; }
  void run(const std::vector<std::size_t>& tasks, const TaskBody& body, const TaskSink& sink) const override {
    for (auto it = tasks.rbegin(); it != tasks.rend(); ++it) sink(*it, body(*it));
  }
  void broadcast(std::vector<double>&) const override {}
};

// Yaw, t_x and t_y free in +-1.5 deg / +-0.25 m around a guess 0.6 deg / 0.1 m / 0.08 m off the
// truth, on the small simulated set.
struct YawXyProblem {
  CostFunction cost = small_cost();
  MountRotation mount = mount_from_name("rx180");
  std::array<bool, 6> locked{true, true, false, false, false, true};
  Xi guess{kTruth[0], kTruth[1], kTruth[2] + 0.6, kTruth[3] - 0.1, kTruth[4] + 0.08, kTruth[5]};
  XiBox box;
  YawXyProblem() : box{guess, guess} {
    box.lower[2] -= 1.5, box.upper[2] += 1.5;
    for (int k : {3, 4}) box.lower[k] -= 0.25, box.upper[k] += 0.25;
  }
};

}  // namespace

TEST(BranchAndBound, ABatchOfBoxesCertifiesTooAndDoesNotDependOnTheProcesses) {
  const YawXyProblem problem;
  const auto& [cost, mount, locked, guess, box] = problem;
  CalibrationOptions refinement;
  CertifyOptions options;
  options.gap = 0.02;
  const Certificate one = certify_phi(cost, mount, box, locked, guess, refinement, options);
  options.batch = 8;
  const Certificate serial = certify_phi(cost, mount, box, locked, guess, refinement, options);
  const Certificate farmed = certify_phi(cost, mount, box, locked, guess, refinement, options, {}, ReversingFarm());
  ASSERT_TRUE(one.certified) << one.stop_reason;
  ASSERT_TRUE(serial.certified) << serial.stop_reason;
  EXPECT_EQ(serial.batch, 8);
  EXPECT_NEAR(serial.best, one.best, options.gap * one.best);  // both certified: within the gap of each other
  EXPECT_EQ(farmed.optimum, serial.optimum);
  EXPECT_EQ(farmed.best, serial.best);
  EXPECT_EQ(farmed.upper_bound, serial.upper_bound);
  EXPECT_EQ(farmed.boxes, serial.boxes);
  EXPECT_EQ(farmed.evaluations, serial.evaluations);
  ASSERT_EQ(farmed.tree.size(), serial.tree.size());
  for (std::size_t i = 0; i < serial.tree.size(); ++i) {
    EXPECT_EQ(farmed.tree[i].bound, serial.tree[i].bound);
    EXPECT_EQ(farmed.tree[i].fate, serial.tree[i].fate);
  }
  options.batch = 0;
  EXPECT_THROW(certify_phi(cost, mount, box, locked, guess, refinement, options), std::invalid_argument);
}

TEST(BranchAndBound, CertifiedOptimumMatchesAnExhaustiveGridPlusRefinement) {
  const YawXyProblem problem;
  const auto& [cost, mount, locked, guess, box] = problem;
  CalibrationOptions refinement;
  refinement.locked = locked;
  // The exhaustive grid (13^3) and a refinement from its best.
  double grid_best = -1.0;
  Xi grid_xi = guess;
  for (int a = 0; a <= 12; ++a)
    for (int b = 0; b <= 12; ++b)
      for (int c = 0; c <= 12; ++c) {
        Xi xi = guess;
        xi[2] = box.lower[2] + (box.upper[2] - box.lower[2]) * a / 12.0;
        xi[3] = box.lower[3] + (box.upper[3] - box.lower[3]) * b / 12.0;
        xi[4] = box.lower[4] + (box.upper[4] - box.lower[4]) * c / 12.0;
        const double value = cost.objective(T_from_xi(xi, mount));
        if (value > grid_best) grid_best = value, grid_xi = xi;
      }
  const LocalResult refined = refine_locally(cost, mount, grid_xi, box.lower, box.upper, refinement);
  CertifyOptions options;
  options.gap = 0.01;
  // Seeded with the guess, not the grid's optimum: the certificate finds its own.
  const Certificate c = certify_phi(cost, mount, box, locked, guess, refinement, options);
  ASSERT_TRUE(c.certified) << c.stop_reason << ", gap " << c.gap;
  EXPECT_GE(c.best, refined.objective * (1.0 - c.target_gap));
  EXPECT_GE(c.upper_bound, refined.objective);
  EXPECT_NEAR(c.optimum[2], kTruth[2], 0.1);
  EXPECT_NEAR(c.optimum[3], kTruth[3], 0.03);
  EXPECT_NEAR(c.optimum[4], kTruth[4], 0.03);
}

namespace {

// The best of an exhaustive grid over the box's free parameters (`steps` a parameter), then a
// bounded local search from it.
double grid_plus_refinement(const CostFunction& cost, const MountRotation& mount, const XiBox& box,
                            const std::array<bool, 6>& locked, int steps) {
  std::vector<int> free;
  for (int k = 0; k < 6; ++k)
    if (!locked[k]) free.push_back(k);
  double best = -1.0;
  Xi best_xi = box.lower;
  std::vector<int> index(free.size(), 0);
  while (true) {
    Xi xi = box.lower;
    for (std::size_t j = 0; j < free.size(); ++j)
      xi[free[j]] = box.lower[free[j]] + (box.upper[free[j]] - box.lower[free[j]]) * index[j] / (steps - 1.0);
    const double value = cost.objective(T_from_xi(xi, mount));
    if (value > best) best = value, best_xi = xi;
    std::size_t j = 0;
    while (j < free.size() && ++index[j] == steps) index[j++] = 0;
    if (j == free.size()) break;
  }
  CalibrationOptions refinement;
  refinement.locked = locked;
  return std::max(best, refine_locally(cost, mount, best_xi, box.lower, box.upper, refinement).objective);
}

}  // namespace

TEST(BranchAndBound, SixDofOnASmallSimulatedSetMatchesAGridPlusRefinement) {
  const CostFunction cost = small_cost();
  const MountRotation mount = mount_from_name("rx180");
  const std::array<bool, 6> locked{};
  XiBox box{kTruth, kTruth};
  for (int k = 0; k < 6; ++k) {
    const double w = xi_param_is_angle(k) ? 0.04 : 0.008;
    box.lower[k] -= w, box.upper[k] += w;
  }
  const double reference = grid_plus_refinement(cost, mount, box, locked, 4);
  CertifyOptions options;
  options.gap = 0.05;
  options.max_boxes = 30000;
  const Xi guess{kTruth[0] + 0.03, kTruth[1] - 0.03, kTruth[2] + 0.03, kTruth[3], kTruth[4] + 0.005, kTruth[5] - 0.005};
  const Certificate c = certify_phi(cost, mount, box, locked, guess, CalibrationOptions{}, options);
  ASSERT_TRUE(c.certified) << c.stop_reason << ", gap " << c.gap << " after " << c.boxes << " boxes";
  EXPECT_GE(c.best, reference * (1.0 - c.target_gap));
  EXPECT_GE(c.upper_bound, reference);
}

TEST(BranchAndBound, OrrYawAndTranslationMatchAGridPlusRefinement) {
  LIRACO_REQUIRE_SHARED(dir, "orr-2019-01-10-14-36-48");
  DatasetOptions reading;
  reading.pairing = Pairing::kOverlap;
  const Dataset dataset = load_dataset(dir, reading);
  const CostFunction cost(prepare_frames(dataset.frames, PrepareOptions{}, dataset.radar_min_range_m), {});
  const std::array<bool, 6> locked{true, true, false, false, false, true};
  // Around the optimum of the frusta as recorded (docs/performance.md, "Certified optimum").
  const Xi centre{-0.2865, 0.4584, 0.41, -0.33, -0.52, 0.2819};
  XiBox box{centre, centre};
  box.lower[2] -= 0.3, box.upper[2] += 0.3;
  for (int k : {3, 4}) box.lower[k] -= 0.06, box.upper[k] += 0.06;
  const double reference = grid_plus_refinement(cost, dataset.mount, box, locked, 9);
  CertifyOptions options;
  options.gap = 0.03;
  CalibrationOptions refinement;
  const Certificate c = certify_phi(cost, dataset.mount, box, locked, centre, refinement, options);
  ASSERT_TRUE(c.certified) << c.stop_reason << ", gap " << c.gap << " after " << c.boxes << " boxes";
  EXPECT_GE(c.best, reference * (1.0 - c.target_gap));
  EXPECT_GE(c.upper_bound, reference);
}
