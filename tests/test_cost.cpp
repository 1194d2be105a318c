// The cost: restrainer formulas, a brute-force per-point reference, thread invariance, an
// analytic corner that peaks at the truth, and ground removal on the real ORR sample.
#include <gtest/gtest.h>

#include <cmath>

#include "liraco/cost/cost_function.hpp"
#include "liraco/geometry/rotation.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/lidar/beam_density.hpp"
#include "liraco/lidar/ground_removal.hpp"
#include "liraco/util/seeded_random.hpp"
#include "test_support.hpp"

using namespace liraco;

namespace {

const Xi kTruth{0.4, -0.3, -2.0, 0.05, -0.04, 0.2};

std::vector<PreparedFrame> synthetic_frames(IndexKind kind, bool ground_removal = true) {
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kBoreas, 3, 16, 7, kTruth);
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  PrepareOptions options;
  options.index = kind;
  options.lidar.ground.enabled = ground_removal;
  return prepare_frames(dataset.frames, options, dataset.radar_min_range_m);
}

// An L-shaped corner in the radar frame: walls x = 12 m (|y| < 6) and y = 9 m (0 < x < 12).
bool hits_corner(double azimuth_rad, double& range_m) {
  const double c = std::cos(azimuth_rad), s = std::sin(azimuth_rad);
  double best = 1e9;
  if (c > 1e-9) {
    const double t = 12.0 / c;
    if (std::abs(t * s) < 6.0) best = std::min(best, t);
  }
  if (s > 1e-9) {
    const double t = 9.0 / s;
    if (t * c > 0.0 && t * c < 12.0) best = std::min(best, t);
  }
  range_m = best;
  return best < 1e8;
}

PreparedFrame corner_frame() {
  PreparedFrame frame = test::polar_frame_of_walls([](double azimuth_rad) {
    double range = 0;
    return hits_corner(azimuth_rad, range) ? std::vector<double>{range} : std::vector<double>{};
  });
  SeededRandom random(2);
  for (int i = 0; i < 40000; ++i) {  // LiDAR points on the walls, heights in [-0.6, 0.6] m
    const double z = random.uniform(-0.6, 0.6);
    const bool first = random.uniform01() < 0.5;
    const double x = first ? 12.0 : random.uniform(0.5, 12.0);
    const double y = first ? random.uniform(-6.0, 6.0) : 9.0;
    frame.x_m.push_back(static_cast<float>(x));
    frame.y_m.push_back(static_cast<float>(y));
    frame.z_m.push_back(static_cast<float>(z));
  }
  return frame;
}

}  // namespace

TEST(Restrainer, FormulasAsInTheDesign) {
  const double half = 0.25, h = 0.5;
  EXPECT_DOUBLE_EQ(restrainer_value(Restrainer::kParabolic, 0.0, half), 1.0);
  EXPECT_NEAR(restrainer_value(Restrainer::kParabolic, half, half), 0.0, 1e-15);
  EXPECT_NEAR(restrainer_value(Restrainer::kParabolic, 0.1, half), 4 * (half - 0.1) * (0.1 + half) / (h * h), 1e-12);
  EXPECT_DOUBLE_EQ(restrainer_value(Restrainer::kBox, 0.2, half), 1.0);
  // As printed: h^2 / (2 d_u^2 d_l^2); 8 / h^2 at the centre.
  EXPECT_NEAR(restrainer_value(Restrainer::kPaper, 0.0, half), 8.0 / (h * h), 1e-12);
  const double z = 0.07, du = half - z, dl = z + half;
  EXPECT_NEAR(restrainer_value(Restrainer::kPaper, z, half), h * h / (2 * du * du * dl * dl), 1e-9);
  // The guard caps the divergence at the faces.
  const double g = kPaperRestrainerGuard * h, cap_du = g, cap_dl = h;
  EXPECT_NEAR(restrainer_value(Restrainer::kPaper, half, half), h * h / (2 * cap_du * cap_du * cap_dl * cap_dl), 1e-6);
  EXPECT_TRUE(std::isfinite(restrainer_value(Restrainer::kPaper, -half, half)));
  EXPECT_EQ(restrainer_from_name("paper"), Restrainer::kPaper);
  EXPECT_DOUBLE_EQ(restrainer_value(Restrainer::kAuthors, 0.0, half), 1.0);
  EXPECT_NEAR(restrainer_value(Restrainer::kAuthors, half, half), 0.5, 1e-15);
  EXPECT_NEAR(restrainer_value(Restrainer::kAuthors, 0.1, half), half * half / (half * half + 0.01), 1e-15);
  EXPECT_EQ(restrainer_from_name("authors"), Restrainer::kAuthors);
  EXPECT_THROW(restrainer_from_name("cubic"), std::invalid_argument);
}

TEST(Cost, MatchesABruteForcePerPointSum) {
  const std::vector<PreparedFrame> frames = synthetic_frames(IndexKind::kAuto);
  const Eigen::Isometry3d T = T_from_xi(kTruth, mount_from_name("rx180"));
  for (Restrainer restrainer : {Restrainer::kParabolic, Restrainer::kPaper, Restrainer::kBox, Restrainer::kAuthors}) {
    const CostValue value = CostFunction(frames, {restrainer, Objective::kPhi, {}, 0}).evaluate(T);
    double phi = 0.0, band = 0.0;
    std::int64_t contained = 0;
    for (const PreparedFrame& frame : frames) {
      const OccupancyGrid& grid = *frame.grid;
      for (std::size_t i = 0; i < frame.size(); ++i) {
        const Eigen::Vector3d p = T * Eigen::Vector3d(frame.x_m[i], frame.y_m[i], frame.z_m[i]);
        const double r = std::hypot(p.x(), p.y()), half = r * grid.tan_half_vertical;
        if (std::abs(p.z()) > half || r < grid.min_range_edge_m() || r >= grid.max_range_edge_m()) continue;
        const double du = half - p.z(), dl = p.z() + half, hh = 2 * half;
        const double H = restrainer == Restrainer::kBox ? 1.0
                         : restrainer == Restrainer::kParabolic ? 4 * du * dl / (hh * hh)
                         : restrainer == Restrainer::kAuthors
                             ? 1.0 / (1.0 + std::pow((dl - du) / hh, 2))
                             : hh * hh / (2 * std::pow(std::max(du, 0.05 * hh), 2) * std::pow(std::max(dl, 0.05 * hh), 2));
        band += H;
        const Containment c = test::reference_locate(grid, p.x(), p.y(), p.z());
        if (c.weight == 0.0f) continue;
        phi += H * c.weight;
        ++contained;
      }
    }
    EXPECT_GT(contained, 1000);
    EXPECT_NEAR(value.phi, phi, 1e-9 * phi) << restrainer_name(restrainer);
    EXPECT_NEAR(value.band_weight, band, 1e-9 * band);
    EXPECT_EQ(value.contained_points, contained);
    EXPECT_DOUBLE_EQ(value.normalised(), value.phi / value.band_weight);
  }
}

// The kernel guesses each point's row from a single-precision angle and leaves every point within
// kFastAngleFloatSafeRad of a row edge to the exact lookup: points on, and 1e-9 .. 1e-4 rad either
// side of, every edge of a sweep whose rows alternate between occupied and empty score as the
// exact per-point reference says, under a pose that turns and shifts them.
TEST(Cost, PointsBesideRowEdgesScoreAsTheExactReference) {
  constexpr double kSpacingRad = 2 * kPi / 400;
  PreparedFrame frame = test::polar_frame_of_walls([](double azimuth_rad) {
    const long row = std::lround(std::fmod(azimuth_rad + 4 * kPi, 2 * kPi) / kSpacingRad);
    return row % 2 == 0 ? std::vector<double>{8.05, 30.05, 37.55} : std::vector<double>{};
  });
  const OccupancyGrid& grid = *frame.grid;
  const Eigen::Isometry3d T = T_from_xi({0.0, 0.0, 17.0, 0.3, -0.2, 0.0}, mount_from_name("identity"));
  const Eigen::Isometry3d lidar_of_radar = T.inverse();
  for (int row = 0; row < grid.num_rows; ++row)
    for (double delta :
         {0.0, 1e-9, -1e-9, 1e-7, -1e-7, 1e-6, -1e-6, 3e-6, -3e-6, 1e-5, -1e-5, 2e-5, -2e-5, 1e-4, -1e-4})
      for (double range_m : {8.05, 30.05, 37.55}) {
        const double a = grid.row_centre_rad[row] - grid.half_horizontal_rad + delta;
        const Eigen::Vector3d p = lidar_of_radar * Eigen::Vector3d(range_m * std::cos(a), range_m * std::sin(a), 0.01);
        frame.x_m.push_back(static_cast<float>(p.x()));
        frame.y_m.push_back(static_cast<float>(p.y()));
        frame.z_m.push_back(static_cast<float>(p.z()));
      }
  double phi = 0.0;
  std::int64_t contained = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const Eigen::Vector3d p = T * Eigen::Vector3d(frame.x_m[i], frame.y_m[i], frame.z_m[i]);
    const Containment c = test::reference_locate(grid, p.x(), p.y(), p.z());
    const double s = p.z() / (std::hypot(p.x(), p.y()) * grid.tan_half_vertical);
    phi += (1.0 - s * s) * c.weight;
    contained += c.weight != 0.0f;
  }
  ASSERT_GT(contained, 2000);
  ASSERT_LT(contained, static_cast<std::int64_t>(frame.size()) - 2000);
  for (IndexKind kind : {IndexKind::kPolar, IndexKind::kEmbree}) {
    PreparedFrame indexed = frame;
    indexed.index = make_containment_index(grid, kind);
    const CostValue value = CostFunction({indexed}, {Restrainer::kParabolic, Objective::kPhi, {}, 1}).evaluate(T);
    EXPECT_EQ(value.contained_points, contained) << index_kind_name(kind);
    EXPECT_NEAR(value.phi, phi, 1e-9 * phi) << index_kind_name(kind);
  }
}

TEST(Cost, IdenticalForOneAndTwoThreads) {
  const std::vector<PreparedFrame> frames = synthetic_frames(IndexKind::kEmbree);
  SeededRandom random(4);
  for (int trial = 0; trial < 5; ++trial) {
    Xi xi = kTruth;
    for (double& v : xi) v += random.uniform(-0.5, 0.5);
    const Eigen::Isometry3d T = T_from_xi(xi, mount_from_name("rx180"));
    const CostValue one = CostFunction(frames, {Restrainer::kParabolic, Objective::kPhi, {}, 1}).evaluate(T);
    const CostValue two = CostFunction(frames, {Restrainer::kParabolic, Objective::kPhi, {}, 2}).evaluate(T);
    EXPECT_EQ(one.phi, two.phi);  // bitwise: fixed-order reduction
    EXPECT_EQ(one.band_weight, two.band_weight);
    EXPECT_EQ(one.contained_points, two.contained_points);
  }
}

TEST(Cost, AnalyticCornerPeaksAtTheTruth) {
  const CostFunction cost({corner_frame()}, {Restrainer::kParabolic, Objective::kPhi, {}, 0});
  const MountRotation identity = mount_from_name("identity");
  const double at_truth = cost.objective(T_from_xi({0, 0, 0, 0, 0, 0}, identity));
  EXPECT_GT(at_truth, 100.0);
  for (int k : {2, 3, 4}) {  // yaw, x, y are fixed by two walls
    for (double delta : {-0.6, -0.3, -0.15, 0.15, 0.3, 0.6}) {
      Xi xi{};
      xi[k] = delta;
      EXPECT_LT(cost.objective(T_from_xi(xi, identity)), at_truth) << kXiNames[k] << " " << delta;
    }
  }
}

TEST(Cost, GroundRemovalOnTheRealOrrSample) {
  LIRACO_REQUIRE_SHARED(dir, "orr-2019-01-10-14-36-48");
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  auto cost_with = [&](bool ground_removal) {
    PrepareOptions options;
    options.lidar.ground.enabled = ground_removal;
    return CostFunction(prepare_frames(dataset.frames, options, dataset.radar_min_range_m), {});
  };
  const CostFunction kept = cost_with(false), removed = cost_with(true);
  const Xi truth = xi_from_T(*dataset.T_radar_lidar_truth, dataset.mount);
  auto at_tz = [&](const CostFunction& cost, double tz) {
    Xi xi = truth;
    xi[5] = tz;
    return cost.objective(T_from_xi(xi, dataset.mount));
  };
  const double truth_kept = at_tz(kept, truth[5]), truth_removed = at_tz(removed, truth[5]);
  // With the ground kept, lifting it into the radar band beats the truth ...
  double best_lifted = 0.0;
  for (double tz = -2.0; tz <= -1.0; tz += 0.1) best_lifted = std::max(best_lifted, at_tz(kept, tz));
  EXPECT_GT(best_lifted, truth_kept);
  // ... and with it removed, the ground-lift positions fall far below the truth.
  for (double tz : {-1.6, -1.8, -2.0}) EXPECT_LT(at_tz(removed, tz), 0.5 * truth_removed) << "t_z " << tz;
  EXPECT_NEAR(truth_removed, truth_kept, 0.01 * truth_kept);  // the ground is not in the band at the truth
}

// A crowned road with curbs and sloped pavements, a wall behind the pavement, and a dense disc of
// points through the sensor (what a ring of beams at 0 deg elevation returns): the disc is not
// the ground, the whole ground is removed, and the wall is kept from 0.3 m above its foot.
TEST(GroundRemoval, IgnoresTheDiscOfAHorizontalBeamAndFollowsTheCurbs) {
  const auto ground_z = [](double y) {
    const double across = std::abs(y);
    return across < 4.5 ? -2.0 - 0.02 * across : -2.09 + 0.12 + 0.02 * std::min(across - 4.5, 3.0);
  };
  LidarScan scan;
  const auto add = [&](double x, double y, double z) {
    scan.x_m.push_back(static_cast<float>(x));
    scan.y_m.push_back(static_cast<float>(y));
    scan.z_m.push_back(static_cast<float>(z));
    scan.intensity.push_back(10.0f);
    scan.ring.push_back(0);
    scan.point_time_s.push_back(0.0f);
  };
  for (double x = -30.0; x <= 30.0; x += 0.25)
    for (double y = -10.5; y <= 10.5; y += 0.25) add(x, y, ground_z(y));
  const std::size_t ground_points = scan.size();
  for (int k = 0; k < 40000; ++k) {  // the disc: 40k points at z = 0 between 3 and 38 m
    const double r = 3.0 + 35.0 * (k % 1000) / 1000.0, a = 2.0 * kPi * (k / 1000) / 40.0 + 0.001 * k;
    add(r * std::cos(a), r * std::sin(a), 0.0);
  }
  std::size_t wall_above_foot = 0;
  for (double x = -20.0; x <= 20.0; x += 0.25)
    for (double z = ground_z(-11.0); z <= 3.0; z += 0.1) {
      add(x, -11.0, z);
      wall_above_foot += z >= ground_z(-11.0) + 0.35 ? 1 : 0;
    }
  const std::size_t total = scan.size();
  GroundRemovalOptions options;
  const std::size_t removed = remove_ground(scan, options);
  std::size_t disc = 0, wall = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    disc += scan.z_m[i] == 0.0f && std::abs(scan.y_m[i] + 11.0f) > 1e-3f ? 1 : 0;
    wall += std::abs(scan.y_m[i] + 11.0f) < 1e-3f ? 1 : 0;
    ASSERT_FALSE(std::abs(scan.z_m[i] - ground_z(scan.y_m[i])) < 0.01 && std::abs(scan.y_m[i] + 11.0f) > 1e-3f)
        << "a ground point survived at y " << scan.y_m[i];
  }
  EXPECT_GE(removed, ground_points);
  EXPECT_EQ(disc, 40000u);
  EXPECT_GE(wall, wall_above_foot);
  EXPECT_LE(wall, wall_above_foot + 2 * 161u);  // at most the two rows nearest the 0.3 m line
  EXPECT_EQ(total - removed, scan.size());
}

TEST(BeamDensity, WeightsFollowTheRingSpacing) {
  // Rings at -2, -1, -0.5, 0, 0.5, 1, 3 deg: spacing 1, 0.75, 0.5, 0.5, 0.5, 1.25, 2.
  const std::vector<double> rings_deg = {-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 3.0};
  const std::vector<double> spacing = {1.0, 0.75, 0.5, 0.5, 0.5, 1.25, 2.0};
  double mean = 0.0;
  for (double s : spacing) mean += s / 7.0;
  for (bool with_ring_field : {true, false}) {
    LidarScan scan;
    for (std::size_t k = 0; k < rings_deg.size(); ++k)
      for (int a = 0; a < 360; ++a) {
        const double e = deg_to_rad(rings_deg[k]), az = deg_to_rad(a), r = 20.0;
        scan.x_m.push_back(static_cast<float>(r * std::cos(e) * std::cos(az)));
        scan.y_m.push_back(static_cast<float>(r * std::cos(e) * std::sin(az)));
        scan.z_m.push_back(static_cast<float>(r * std::sin(e)));
        scan.intensity.push_back(1.0f);
        if (with_ring_field) scan.ring.push_back(static_cast<std::uint16_t>(k));
      }
    const std::vector<float> w = beam_density_weights(scan);
    for (std::size_t k = 0; k < rings_deg.size(); ++k)
      EXPECT_NEAR(w[k * 360], spacing[k] / mean, 1e-3) << "ring " << k << (with_ring_field ? " (field)" : " (clustered)");
  }
}
