// The baselines where each is supposed to work: template matching recovers a pure bird's-eye
// shift to a fraction of a pixel, Fourier-Mellin a pure rotation to 0.2 deg, ICP yaw / t_x / t_y
// on a simulated street with the radar's points at z = 0.
#include <gtest/gtest.h>

#include <cmath>

#include "liraco/baseline/baseline.hpp"
#include "liraco/baseline/image_registration.hpp"
#include "liraco/geometry/rotation.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/util/seeded_random.hpp"
#include "test_support.hpp"

namespace liraco {
namespace {

// Walls and posts as a radar would see a street: bright segments and blobs on black.
BevImage street_image(std::uint64_t seed) {
  BevImage image{{0.3, 30.0}, {}};
  const int n = image.grid.size();
  image.pixels.assign(static_cast<std::size_t>(n) * n, 0.0f);
  SeededRandom random(seed);
  for (int wall = 0; wall < 25; ++wall) {
    const double r0 = random.uniform(20, n - 20), c0 = random.uniform(20, n - 20);
    const double heading = random.uniform(0, 2 * kPi), length = random.uniform(5, 40);
    for (double t = 0; t < length; t += 0.5) {
      const int r = static_cast<int>(r0 + t * std::cos(heading)),
                c = static_cast<int>(c0 + t * std::sin(heading));
      if (r >= 0 && r < n && c >= 0 && c < n) image.pixels[static_cast<std::size_t>(r) * n + c] = 1.0f;
    }
  }
  for (int post = 0; post < 60; ++post) {
    const int r = static_cast<int>(random.uniform(5, n - 5)), c = static_cast<int>(random.uniform(5, n - 5));
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) image.pixels[static_cast<std::size_t>(r + dr) * n + c + dc] = 0.8f;
  }
  return image;
}

TEST(Baselines, TemplateMatchingRecoversAPureShiftToAFractionOfAPixel) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const BevImage fixed = street_image(seed);
    const double k = static_cast<double>(seed), rows = 3.4 - k, columns = -2.3 + 0.7 * k;
    const BevImage moving = shifted(fixed, -rows, -columns);  // moved back by (rows, columns): lies on fixed
    const ImageShift found = template_matching_shift({fixed}, {moving}, 10);
    EXPECT_NEAR(found.rows, rows, 0.35) << seed;
    EXPECT_NEAR(found.columns, columns, 0.35) << seed;
    EXPECT_GT(found.score, 0.5);
  }
}

TEST(Baselines, FourierMellinRecoversAPureRotationTo0p2Deg) {
  for (double angle_deg : {-7.0, 2.5, 11.0, 100.0}) {
    const BevImage fixed = street_image(5);
    const BevImage moving = rotated(fixed, deg_to_rad(-angle_deg));
    const ImageRotation found = fourier_mellin(fixed, moving);
    EXPECT_NEAR(rad_to_deg(found.angle_rad), angle_deg, 0.2) << angle_deg;
    EXPECT_NEAR(found.shift.rows, 0.0, 0.5) << angle_deg;
    EXPECT_NEAR(found.shift.columns, 0.0, 0.5) << angle_deg;
  }
}

TEST(Baselines, FourierMellinRecoversARotationAndAShift) {
  const BevImage fixed = street_image(7);
  const BevImage moving = shifted(rotated(fixed, deg_to_rad(-4.0)), -2.0, 3.0);
  const ImageRotation found = fourier_mellin(fixed, moving);
  EXPECT_NEAR(rad_to_deg(found.angle_rad), 4.0, 0.2);
  // moving = shift(turn(fixed, -4 deg), s): turning it back by 4 deg turns s too, so the shift
  // that then lays it on fixed is -R(4 deg) s.
  const double c = std::cos(deg_to_rad(4.0)), sn = std::sin(deg_to_rad(4.0));
  EXPECT_NEAR(found.shift.rows, -(c * -2.0 - sn * 3.0), 0.3);
  EXPECT_NEAR(found.shift.columns, -(sn * -2.0 + c * 3.0), 0.3);
}

TEST(Baselines, IcpRecoversYawAndTranslationOnASimulatedStreet) {
  const Xi truth{0.0, 0.0, -2.25, 0.0, 0.0, 0.21};
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kBoreas, 3, 16, 11, truth);
  const Dataset dataset = load_dataset(dir, {});
  Xi guess = truth;
  guess[2] += 1.5;
  guess[3] += 0.3;
  guess[4] -= 0.3;
  BaselineOptions options;
  options.min_range_m = dataset.radar_min_range_m;
  for (BaselineMethod method : {BaselineMethod::kIcp, BaselineMethod::kIcpPlane}) {
    const BaselineResult result = run_baseline(method, dataset.frames, dataset.mount, guess, options);
    SCOPED_TRACE(baseline_method_name(method));
    EXPECT_NEAR(result.xi[2], truth[2], 0.5);
    EXPECT_NEAR(result.xi[3], truth[3], 0.15);
    EXPECT_NEAR(result.xi[4], truth[4], 0.15);
    EXPECT_GT(result.iterations, 1);
  }
}

TEST(Baselines, ImageMethodsKeepWhatTheyCannotEstimateAtTheGuess) {
  const Xi truth{0.0, 0.0, -2.25, 0.0, 0.0, 0.21};
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kBoreas, 3, 16, 11, truth);
  const Dataset dataset = load_dataset(dir, {});
  Xi guess{0.7, -0.4, -1.0, 0.8, -0.6, 0.5};
  BaselineOptions options;
  options.min_range_m = dataset.radar_min_range_m;
  const BaselineResult tm =
      run_baseline(BaselineMethod::kTemplateMatching, dataset.frames, dataset.mount, guess, options);
  for (int k : {0, 1, 2, 5}) EXPECT_EQ(tm.xi[k], guess[k]) << kXiNames[k];
  EXPECT_LT(std::abs(tm.xi[3] - truth[3]), std::abs(guess[3] - truth[3]));
  EXPECT_LT(std::abs(tm.xi[4] - truth[4]), std::abs(guess[4] - truth[4]));
  const BaselineResult fmt =
      run_baseline(BaselineMethod::kFourierMellin, dataset.frames, dataset.mount, guess, options);
  for (int k : {0, 1, 5}) EXPECT_EQ(fmt.xi[k], guess[k]) << kXiNames[k];
  EXPECT_LT(std::abs(fmt.xi[2] - truth[2]), std::abs(guess[2] - truth[2]));
  EXPECT_EQ(baseline_method_from_name("fmt"), BaselineMethod::kFourierMellin);
  EXPECT_THROW(baseline_method_from_name("ndt"), std::invalid_argument);
}

}  // namespace
}  // namespace liraco
