// NLopt calibration: recovery on simulated data with truth, locks, options, determinism, and
// improvement on the real ORR sample.
#include <gtest/gtest.h>

#include "liraco/cost/cost_function.hpp"
#include "liraco/search/calibration.hpp"
#include "test_support.hpp"

using namespace liraco;

namespace {

const Xi kTruth{0.5, -0.4, -2.1, 0.06, -0.05, 0.22};

CostFunction synthetic_cost(int threads = 0) {
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kBoreas, 6, 32, 8, kTruth);
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  return CostFunction(prepare_frames(dataset.frames, PrepareOptions{}, dataset.radar_min_range_m),
                      {Restrainer::kParabolic, Objective::kPhi, {}, threads});
}

Xi perturbed(const Xi& xi, const Xi& delta) {
  Xi out = xi;
  for (int k = 0; k < 6; ++k) out[k] += delta[k];
  return out;
}

}  // namespace

TEST(Calibration, RecoversYawAndTranslationOnSimulatedData) {
  const CostFunction cost = synthetic_cost();
  const MountRotation mount = mount_from_name("rx180");
  CalibrationOptions options;
  const Xi guess = perturbed(kTruth, {1.5, -1.5, 3.0, 0.4, -0.4, 0.2});
  const CalibrationResult result = calibrate(cost, mount, guess, options);
  EXPECT_GT(result.objective, result.objective_initial);
  EXPECT_EQ(result.starts.size(), static_cast<std::size_t>(1 + options.random_starts));  // the guess and the random starts
  EXPECT_NEAR(result.xi[2], kTruth[2], 0.1);
  EXPECT_NEAR(result.xi[3], kTruth[3], 0.03);
  EXPECT_NEAR(result.xi[4], kTruth[4], 0.03);
}

TEST(Calibration, LockedParametersStayAtTheGuess) {
  const CostFunction cost = synthetic_cost();
  CalibrationOptions options;
  options.locked = parse_locked_parameters("roll,pitch,z");
  options.random_starts = 1;
  const Xi guess = perturbed(kTruth, {0.3, -0.2, 2.0, 0.3, 0.2, 0.05});
  const CalibrationResult result = calibrate(cost, mount_from_name("rx180"), guess, options);
  EXPECT_EQ(result.xi[0], guess[0]);
  EXPECT_EQ(result.xi[1], guess[1]);
  EXPECT_EQ(result.xi[5], guess[5]);
  for (const LocalResult& start : result.starts) EXPECT_EQ(start.start[5], guess[5]);
  EXPECT_NEAR(result.xi[2], kTruth[2], 0.15);
}

TEST(Calibration, SameSeedSameResultWhateverTheThreads) {
  CalibrationOptions options;
  options.random_starts = 1;
  options.max_evaluations = 150;
  options.seed = 42;
  const Xi guess = perturbed(kTruth, {1, 1, 1, 0.2, 0.2, 0.1});
  const CalibrationResult one = calibrate(synthetic_cost(1), mount_from_name("rx180"), guess, options);
  const CalibrationResult two = calibrate(synthetic_cost(2), mount_from_name("rx180"), guess, options);
  EXPECT_EQ(one.xi, two.xi);
  EXPECT_EQ(one.objective, two.objective);
  EXPECT_EQ(one.starts[1].start, two.starts[1].start);
  options.seed = 43;
  const CalibrationResult other = calibrate(synthetic_cost(2), mount_from_name("rx180"), guess, options);
  EXPECT_NE(other.starts[1].start, one.starts[1].start);
}

TEST(Calibration, BadOptionsAreRefused) {
  CalibrationOptions options;
  options.algorithm = "newton";
  EXPECT_THROW(options.validate(), std::invalid_argument);
  options = {};
  options.locked = parse_locked_parameters("roll,pitch,yaw,x,y,z");
  EXPECT_THROW(options.validate(), std::invalid_argument);
  options = {};
  options.bound_deg = 0.0;
  EXPECT_THROW(options.validate(), std::invalid_argument);
  options = {};
  options.start_spread_m = 3.0;  // starts outside the bounds
  EXPECT_THROW(options.validate(), std::invalid_argument);
  EXPECT_THROW(parse_locked_parameters("roll,heave"), std::invalid_argument);
  for (const char* algorithm : {"bobyqa", "sbplx", "neldermead", "cobyla"}) {
    options = {};
    options.algorithm = algorithm;
    EXPECT_NO_THROW(options.validate()) << algorithm;
  }
}

TEST(Calibration, EveryAlgorithmImprovesTheCost) {
  const CostFunction cost = synthetic_cost();
  const Xi guess = perturbed(kTruth, {1, -1, 2, 0.3, -0.3, 0.1});
  for (const char* algorithm : {"bobyqa", "sbplx", "neldermead", "cobyla"}) {
    CalibrationOptions options;
    options.algorithm = algorithm;
    options.random_starts = 0;
    options.max_evaluations = 300;
    const CalibrationResult result = calibrate(cost, mount_from_name("rx180"), guess, options);
    EXPECT_GT(result.objective, result.objective_initial) << algorithm;
    EXPECT_LE(result.starts[0].evaluations, 302) << algorithm;
  }
}

TEST(Calibration, ImprovesOnTheRealOrrSampleFromAPerturbedTruth) {
  LIRACO_REQUIRE_SHARED(dir, "orr-2019-01-10-14-36-48");
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  const CostFunction cost(prepare_frames(dataset.frames, PrepareOptions{}, dataset.radar_min_range_m), {});
  const Xi truth = xi_from_T(*dataset.T_radar_lidar_truth, dataset.mount);
  const CalibrationResult result = calibrate(cost, dataset.mount, perturbed(truth, {2, 2, 3, 0.5, 0.5, 0.3}), {});
  EXPECT_GT(result.objective, result.objective_initial);
  EXPECT_NEAR(result.xi[2], truth[2], 1.5);  // yaw is well constrained even while driving
}

TEST(Calibration, AStartOnABoundIsRefinedNotRefused) {
  const CostFunction cost = synthetic_cost();
  const Xi start = perturbed(kTruth, {0.5, 0.5, 1.0, 0.1, 0.1, 0.05});
  Xi lower = start, upper = start;
  for (int k = 0; k < 6; ++k) lower[k] -= xi_param_is_angle(k) ? 5.0 : 1.0;  // start on every upper bound
  CalibrationOptions options;
  options.max_evaluations = 200;
  const LocalResult result = refine_locally(cost, mount_from_name("rx180"), start, lower, upper, options);
  EXPECT_EQ(result.nlopt_status.find("failure"), std::string::npos) << result.nlopt_status;
  EXPECT_GE(result.objective, result.objective_start);
  for (int k = 0; k < 6; ++k) EXPECT_LE(result.xi[k], upper[k]);
}
