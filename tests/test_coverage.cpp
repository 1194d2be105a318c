// The coverage objective: a brute-force per-cell reference, thread invariance (also with
// motion-compensated frusta), and an analytic scene where phi is pulled off the truth by an
// object whose top edge lies inside the radar band while coverage peaks at the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "liraco/cost/cost_function.hpp"
#include "liraco/geometry/rotation.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/search/calibration.hpp"
#include "liraco/util/seeded_random.hpp"
#include "test_support.hpp"

using namespace liraco;

namespace {

const Xi kTruth{0.4, -0.3, -2.0, 0.05, -0.04, 0.2};

CostOptions coverage_options(int threads, double false_alarm_weight = 1.0) {
  CostOptions options;
  options.objective = Objective::kCoverage;
  options.coverage.false_alarm_weight = false_alarm_weight;
  options.num_threads = threads;
  return options;
}

// The regular row whose azimuth interval holds the point (-1 between rows), from std::atan2.
int reference_row(const OccupancyGrid& grid, double x, double y) {
  double past = std::atan2(y, x) - grid.first_row_lower_rad;
  past = std::fmod(std::fmod(past, 2.0 * kPi) + 2.0 * kPi, 2.0 * kPi);
  const int row = static_cast<int>(std::floor(past / grid.azimuth_spacing_rad)) % grid.num_rows;
  return past - row * grid.azimuth_spacing_rad < 2.0 * grid.half_horizontal_rad ? row : -1;
}

// Per frame, every in-band point's weight H summed in its cell, then sum over cells of
// I * (1 - exp(-S / s0)) (occupied) and of (1 - exp(-S / s0)) (empty).
CoverageSums reference_coverage(const std::vector<PreparedFrame>& frames, const Eigen::Isometry3d& T,
                                double s0) {
  CoverageSums sums;
  for (const PreparedFrame& frame : frames) {
    const OccupancyGrid& grid = *frame.grid;
    std::map<std::pair<int, int>, double> cells;
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const Eigen::Vector3d p = T * Eigen::Vector3d(frame.x_m[i], frame.y_m[i], frame.z_m[i]);
      const double r = std::hypot(p.x(), p.y()), half = r * grid.tan_half_vertical;
      if (std::abs(p.z()) > half || r < grid.min_range_edge_m() || r >= grid.max_range_edge_m()) continue;
      const int row = reference_row(grid, p.x(), p.y());
      if (row < 0) continue;
      const int bin = static_cast<int>(std::floor((r - grid.range.offset_m) / grid.range.resolution_m -
                                                  grid.range.bin_centre_fraction + 0.5));
      const double du = half - p.z(), dl = p.z() + half;
      cells[{row, bin}] += 4 * du * dl / (4 * half * half);  // the parabolic restrainer
    }
    for (const auto& [cell, weight] : cells) {
      const double covered = 1.0 - std::exp(-weight / s0);
      const float I = grid.weight_at(cell.first, cell.second);
      if (I > 0.0f)
        sums.occupied += I * covered;
      else
        sums.empty += covered;
    }
  }
  return sums;
}

std::vector<PreparedFrame> synthetic_frames(IndexKind kind) {
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kBoreas, 3, 16, 7, kTruth);
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  PrepareOptions options;
  options.index = kind;
  return prepare_frames(dataset.frames, options, dataset.radar_min_range_m);
}

// Vertical faces seen by the radar (its cells occupied) and by the LiDAR (points spread over a
// height range), in the radar frame; the radar sees a face only where it crosses the band.
struct Face {
  double x0, y0, x1, y1;  // a vertical segment in the plane
  double z_low, z_high;   // the LiDAR points' heights [m]
};

bool crosses_band(const Face& face, double half_height_m) {
  return face.z_low < half_height_m && face.z_high > -half_height_m;
}

// Range along azimuth a to the segment, or a negative number when it misses.
double range_to(const Face& face, double a) {
  const double dx = std::cos(a), dy = std::sin(a);
  const double ex = face.x1 - face.x0, ey = face.y1 - face.y0;
  const double det = dx * (-ey) - dy * (-ex);
  if (std::abs(det) < 1e-12) return -1.0;
  const double t = (face.x0 * (-ey) - face.y0 * (-ex)) / det;
  const double s = (dx * face.y0 - dy * face.x0) / det;
  return t > 0.0 && s >= 0.0 && s <= 1.0 ? t : -1.0;
}

PreparedFrame faces_frame(const std::vector<Face>& faces) {
  const double tan_half = std::tan(deg_to_rad(0.9));
  PreparedFrame frame = test::polar_frame_of_walls([&](double azimuth_rad) {
    std::vector<double> ranges;
    for (const Face& face : faces) {
      const double range = range_to(face, azimuth_rad);
      if (range > 0.0 && crosses_band(face, range * tan_half)) ranges.push_back(range);
    }
    return ranges;
  });
  SeededRandom random(2);
  for (const Face& face : faces) {
    const double length = std::hypot(face.x1 - face.x0, face.y1 - face.y0);
    const int points = static_cast<int>(length * (face.z_high - face.z_low) * 2500.0);
    for (int i = 0; i < points; ++i) {
      const double s = random.uniform01();
      frame.x_m.push_back(static_cast<float>(face.x0 + s * (face.x1 - face.x0)));
      frame.y_m.push_back(static_cast<float>(face.y0 + s * (face.y1 - face.y0)));
      frame.z_m.push_back(static_cast<float>(random.uniform(face.z_low, face.z_high)));
    }
  }
  return frame;
}

}  // namespace

TEST(Coverage, MatchesABruteForcePerCellSum) {
  for (IndexKind kind : {IndexKind::kPolar, IndexKind::kEmbree}) {
    const std::vector<PreparedFrame> frames = synthetic_frames(kind);
    const CostFunction cost(frames, coverage_options(0));
    SeededRandom random(3);
    for (int trial = 0; trial < 3; ++trial) {
      Xi xi = kTruth;
      for (double& v : xi) v += random.uniform(-0.3, 0.3);
      const Eigen::Isometry3d T = T_from_xi(xi, mount_from_name("rx180"));
      const CostValue value = cost.evaluate(T);
      const CoverageSums reference = reference_coverage(frames, T, cost.options().coverage.saturation_weight);
      EXPECT_GT(reference.occupied, 100.0);
      EXPECT_GT(reference.empty, 10.0);
      EXPECT_NEAR(value.coverage_sums.occupied, reference.occupied, 1e-9 * reference.occupied)
          << index_kind_name(kind);
      EXPECT_NEAR(value.coverage_sums.empty, reference.empty, 1e-9 * reference.empty)
          << index_kind_name(kind);
      EXPECT_EQ(value.objective(cost.options()), value.coverage_sums.occupied - value.coverage_sums.empty);
      // phi and the band counts are the plain kernel's.
      const CostValue plain = CostFunction(frames, {}).evaluate(T);
      EXPECT_NEAR(value.phi, plain.phi, 1e-12 * plain.phi);
      EXPECT_EQ(value.contained_points, plain.contained_points);
      EXPECT_EQ(value.band_points, plain.band_points);
    }
  }
}

TEST(Coverage, IdenticalForOneAndTwoThreadsAlsoWithPosedFrusta) {
  const std::string dir = test::scratch_dir("coverage-driving");
  SyntheticDatasetOptions sim;
  sim.frames = 3;
  sim.lidar_beams = 32;
  sim.lidar_azimuth_step_deg = 0.4;
  sim.driving = true;
  sim.yaw_rate_degps = 5.0;
  sim.truth_xi = kTruth;
  const Eigen::Isometry3d truth = write_synthetic_dataset(dir, sim);
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  for (bool compensate : {false, true}) {
    PrepareOptions prepare;
    prepare.motion.compensate = compensate;
    const std::vector<PreparedFrame> frames =
        prepare_frames(dataset.frames, prepare, dataset.radar_min_range_m);
    const CostValue one = CostFunction(frames, coverage_options(1)).evaluate(truth);
    const CostValue two = CostFunction(frames, coverage_options(2)).evaluate(truth);
    EXPECT_GT(one.coverage_sums.occupied, 100.0);
    EXPECT_EQ(one.coverage_sums.occupied, two.coverage_sums.occupied);  // bitwise
    EXPECT_EQ(one.coverage_sums.empty, two.coverage_sums.empty);
    EXPECT_EQ(one.phi, two.phi);
    const CostValue plain = CostFunction(frames, {}).evaluate(truth);
    EXPECT_NEAR(one.phi, plain.phi, 1e-12 * plain.phi) << "compensated " << compensate;
    EXPECT_EQ(one.contained_points, plain.contained_points);
  }
}

// Walls that fill the band (neutral to t_z), a hedge whose top edge (5 cm) lies inside the band
// (the radar sees it), and behind the rig a low car roof (-17 cm) and a canopy (+17 cm) just
// outside it (the radar sees neither). phi gains by lifting the hedge's points into its cells;
// coverage loses either way: lifting covers the car's empty cells, lowering the canopy's.
TEST(Coverage, PeaksAtTheTruthWherePhiIsPulledByAnEdgeInTheBand) {
  const std::vector<Face> faces = {
      {12.0, -6.0, 12.0, 6.0, -0.6, 0.6},    // wall ahead
      {0.5, 9.0, 12.0, 9.0, -0.6, 0.6},      // wall to the left
      {2.0, -9.0, 10.0, -9.0, -0.6, 0.05},   // hedge to the right, top inside the band
      {-8.0, -4.0, -8.0, 4.0, -0.8, -0.17},  // car behind, roof below the band (half-height 0.13-0.14 m)
      {-8.5, -4.0, -8.5, 4.0, 0.17, 1.2},    // canopy behind, bottom above the band
  };
  const CostFunction phi({faces_frame(faces)}, {});
  const CostFunction coverage({faces_frame(faces)}, coverage_options(0));
  const MountRotation identity = mount_from_name("identity");
  auto at_tz = [&](const CostFunction& cost, double tz) {
    return cost.objective(T_from_xi({0, 0, 0, 0, 0, tz}, identity));
  };
  EXPECT_GT(at_tz(phi, 0.08), 1.01 * at_tz(phi, 0.0));  // phi prefers the hedge lifted
  const double at_truth = at_tz(coverage, 0.0);
  for (double tz : {-0.2, -0.15, -0.1, 0.1, 0.15, 0.2})
    EXPECT_LT(at_tz(coverage, tz), at_truth) << "t_z " << tz;
}

TEST(Coverage, ObjectiveNamesAndBadOptions) {
  EXPECT_EQ(objective_from_name("coverage"), Objective::kCoverage);
  EXPECT_STREQ(objective_name(Objective::kNormalised), "normalised");
  EXPECT_THROW(objective_from_name("likelihood"), std::invalid_argument);
  CoverageOptions bad;
  bad.saturation_weight = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = {};
  bad.false_alarm_weight = std::nan("");
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// The same scene calibrated in t_z alone: phi settles with the hedge lifted, coverage (climbing
// phi first, then coverage from there) returns to the truth.
TEST(Coverage, StagedCalibrationReturnsToTheTruthWherePhiStaysOff) {
  const std::vector<Face> faces = {
      {12.0, -6.0, 12.0, 6.0, -0.6, 0.6},    {0.5, 9.0, 12.0, 9.0, -0.6, 0.6},   {2.0, -9.0, 10.0, -9.0, -0.6, 0.05},
      {-8.0, -4.0, -8.0, 4.0, -0.8, -0.17}, {-8.5, -4.0, -8.5, 4.0, 0.17, 1.2},
  };
  const MountRotation identity = mount_from_name("identity");
  CalibrationOptions options;
  options.locked = {true, true, true, true, true, false};
  options.random_starts = 0;
  options.initial_step_m = 0.05;
  const Xi start{0, 0, 0, 0, 0, 0.12};
  const CalibrationResult phi = calibrate(CostFunction({faces_frame(faces)}, {}), identity, start, options);
  const CalibrationResult coverage =
      calibrate(CostFunction({faces_frame(faces)}, coverage_options(0)), identity, start, options);
  EXPECT_GT(phi.xi[5], 0.06) << phi.xi[5];
  EXPECT_LT(std::abs(coverage.xi[5]), 0.045) << "phi ended at " << phi.xi[5] << ", coverage at " << coverage.xi[5];  // the plateau: car roof and canopy 4.4 cm outside
  EXPECT_GT(coverage.evaluations, coverage.starts.front().evaluations - 1);
}
