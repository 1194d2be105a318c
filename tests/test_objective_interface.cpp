// The searches see only ExtrinsicObjective: an analytic objective that is not a CostFunction --
// a quadratic bowl in xi over four "sweeps" -- goes through the optimiser, the global search, a
// landscape, the curvature and the profiles, and each finds what the formula says.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "liraco/cost/extrinsic_objective.hpp"
#include "liraco/search/calibration.hpp"
#include "liraco/search/global_search.hpp"
#include "liraco/search/landscape.hpp"
#include "liraco/search/profile_uncertainty.hpp"
#include "liraco/search/uncertainty.hpp"

using namespace liraco;

namespace {

const Xi kPeak{0.4, -0.3, 2.5, 0.3, -0.2, 0.1};
const Xi kWidth{1.5, 2.0, 1.0, 0.4, 0.5, 0.3};  // deg / m
constexpr double kHeight = 1000.0;
constexpr double kTimeOffsetWidthS = 0.02;
constexpr int kSweeps = 4;

// phi = kHeight * (1 - q / 2), q = sum ((xi - peak) / width)^2 (+ the time offset's term), shared
// equally by kSweeps sweeps; band weight = kHeight, so normalised = phi / kHeight.
class QuadraticBowl final : public ExtrinsicObjective {
 public:
  explicit QuadraticBowl(double time_offset_s = 0.0) { options_.lidar_time_offset_s = time_offset_s; }

  CostValue evaluate_at(const Eigen::Isometry3d& T_radar_lidar, double lidar_time_offset_s) const override {
    ++evaluations_;
    const Xi xi = xi_from_T(T_radar_lidar, mount_from_name("rx180"));
    double q = std::pow(lidar_time_offset_s / kTimeOffsetWidthS, 2);
    for (int k = 0; k < 6; ++k) q += std::pow((xi[k] - kPeak[k]) / kWidth[k], 2);
    CostValue value;
    value.phi = kHeight * (1.0 - 0.5 * q);
    value.band_weight = kHeight;
    value.contained_points = 1;
    return value;
  }
  std::vector<CostValue> evaluate_sectors(const Eigen::Isometry3d& T_radar_lidar, int& sectors) const override {
    sectors = 1;
    CostValue share = evaluate(T_radar_lidar);
    share.phi /= kSweeps;
    share.band_weight /= kSweeps;
    return std::vector<CostValue>(kSweeps, share);
  }
  std::vector<std::size_t> sweep_of_frame() const override { return {0, 1, 2, 3}; }
  std::size_t point_count() const override { return 1000; }
  double objective_as(const Eigen::Isometry3d& T_radar_lidar, Objective objective) const override {
    CostOptions as = options_;
    as.objective = objective;
    return evaluate(T_radar_lidar).objective(as);
  }
  const CostOptions& options() const override { return options_; }
  std::unique_ptr<ExtrinsicObjective> coarsened(int, int) const override {
    ++coarsened_;
    return std::make_unique<QuadraticBowl>(options_.lidar_time_offset_s);
  }
  int evaluations() const { return evaluations_; }
  int coarsened_calls() const { return coarsened_; }

 private:
  CostOptions options_;
  mutable int evaluations_ = 0;
  mutable int coarsened_ = 0;
};

const MountRotation& mount() {
  static const MountRotation m = mount_from_name("rx180");
  return m;
}

}  // namespace

TEST(ObjectiveInterface, TheOptimiserClimbsAnyObjectiveToItsPeak) {
  const QuadraticBowl bowl;
  CalibrationOptions options;
  options.random_starts = 1;
  const Xi guess{-1.0, 1.0, 1.0, -0.1, 0.2, 0.4};
  const CalibrationResult result = calibrate(bowl, mount(), guess, options);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(result.xi[k], kPeak[k], 0.02 * kWidth[k]) << "parameter " << k;
  EXPECT_NEAR(result.objective, kHeight, 1e-3 * kHeight);
  EXPECT_GT(bowl.evaluations(), 0);
}

TEST(ObjectiveInterface, TheGlobalSearchUsesTheObjectivesOwnCoarserLevels) {
  const QuadraticBowl bowl;
  GlobalSearchOptions options;
  options.grid_steps = 3;
  options.candidates = 2;
  options.middle_evaluations = 100;
  options.refinement.bound_deg = 4.0;
  options.refinement.bound_m = 0.8;
  options.refinement.locked = parse_locked_parameters("roll,pitch,z");
  const Xi centre{kPeak[0], kPeak[1], 0.0, 0.0, 0.0, kPeak[5]};
  const GlobalSearchResult result = global_search(bowl, mount(), centre, options);
  EXPECT_EQ(bowl.coarsened_calls(), 2);  // the coarse and the middle level
  EXPECT_NEAR(result.xi[2], kPeak[2], 0.05);
  EXPECT_NEAR(result.xi[3], kPeak[3], 0.01);
  EXPECT_NEAR(result.xi[4], kPeak[4], 0.01);
}

TEST(ObjectiveInterface, ALandscapeSamplesTheFormula) {
  const QuadraticBowl bowl;
  LandscapeSpec spec;
  spec.centre = kPeak;
  spec.mount = mount();
  add_curves(spec, {2, 3}, 1.0, 0.2, 0.5, 0.1);
  const std::vector<SweepValues> values = sample_landscape(bowl, spec);
  ASSERT_EQ(values.size(), spec.sweeps.size());
  for (std::size_t s = 0; s < spec.sweeps.size(); ++s) {
    const LandscapeAxis& axis = spec.sweeps[s].axes.front();
    ASSERT_EQ(values[s].phi.size(), axis.offsets.size());
    for (std::size_t i = 0; i < axis.offsets.size(); ++i) {
      const double z = axis.offsets[i] / kWidth[axis.parameter];
      EXPECT_NEAR(values[s].phi[i], kHeight * (1.0 - 0.5 * z * z), 1e-9 * kHeight);
      EXPECT_NEAR(values[s].normalised[i], 1.0 - 0.5 * z * z, 1e-12);
    }
  }
}

TEST(ObjectiveInterface, TheCurvatureAndTheProfilesMeasureTheFormulasWidth) {
  const QuadraticBowl bowl;
  const std::vector<int> free{2, 3, 4};
  const Uncertainty u = estimate_uncertainty(bowl, mount(), kPeak, free, 0.5, 0.1);
  EXPECT_EQ(u.sweeps, kSweeps);
  // -d2 phi / dxi_k^2 at the peak is kHeight / width_k^2.
  for (int i = 0; i < 3; ++i) {
    const double width = kWidth[free[i]];
    EXPECT_NEAR(-u.hessian(i, i), kHeight / (width * width), 1e-6 * kHeight / (width * width)) << "parameter " << free[i];
    for (int j = 0; j < 3; ++j) {
      if (j != i) {
        EXPECT_NEAR(u.hessian(i, j), 0.0, 1e-6 * kHeight);
      }
    }
  }
  CalibrationOptions calibration;
  calibration.locked = parse_locked_parameters("roll,pitch,z");
  calibration.random_starts = 0;
  ProfileOptions steps;
  steps.first_step_deg = 0.05;
  steps.first_step_m = 0.01;
  const ProfileResult profile = profile_intervals(bowl, mount(), kPeak, kHeight, calibration, steps);
  for (int k : free) {
    // phi stays within the tolerance t of its peak while |d| <= width * sqrt(2 t); the
    // interval ends halfway between two steps sqrt(2) apart around that: within 0.85 .. 1.21 of it.
    const ProfileInterval& interval = profile.interval[k];
    const double reach = kWidth[k] * std::sqrt(2.0 * profile.tolerance);
    EXPECT_GE(interval.upper_offset, 0.8 * reach) << "parameter " << k;
    EXPECT_LE(interval.upper_offset, 1.25 * reach) << "parameter " << k;
    EXPECT_LE(interval.lower_offset, -0.8 * reach) << "parameter " << k;
    EXPECT_GE(interval.lower_offset, -1.25 * reach) << "parameter " << k;
  }
}
