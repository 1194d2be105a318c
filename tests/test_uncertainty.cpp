// The reported uncertainty's parts against analytic cases: the resampling (sandwich) sigma of a
// sum of per-sweep parabolas is the standard error of their peaks' mean; the MAP with a
// Gaussian prior is the textbook product of Gaussians; the model variants' spread; the
// per-frame evaluation the resampling is built on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "liraco/cost/cost_function.hpp"
#include "liraco/pipeline/model_variants.hpp"
#include "liraco/search/model_spread.hpp"
#include "liraco/search/prior.hpp"
#include "liraco/search/reported_uncertainty.hpp"
#include "liraco/search/ring_spacing.hpp"
#include "liraco/search/uncertainty.hpp"
#include "test_support.hpp"

using namespace liraco;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// f_s(d) = -a/2 (d - mu_s)^2 sampled on the 1-D design d in {0, +-s, +-2s}.
struct ParabolaSweeps {
  std::vector<Eigen::VectorXd> offsets;
  std::vector<double> values;
  Eigen::MatrixXd shares;
};

ParabolaSweeps parabolas(const std::vector<double>& mu, double a, double step) {
  ParabolaSweeps out;
  const std::vector<double> design{0.0, -2 * step, -step, step, 2 * step};
  out.shares.resize(static_cast<Eigen::Index>(design.size()), static_cast<Eigen::Index>(mu.size()));
  for (std::size_t i = 0; i < design.size(); ++i) {
    out.offsets.push_back(Eigen::VectorXd::Constant(1, design[i]));
    double total = 0.0;
    for (std::size_t s = 0; s < mu.size(); ++s) {
      const double v = 1000.0 - 0.5 * a * std::pow(design[i] - mu[s], 2);
      out.shares(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(s)) = v;
      total += v;
    }
    out.values.push_back(total);
  }
  return out;
}

}  // namespace

TEST(StudentT, QuantilesMatchTheTable) {
  EXPECT_NEAR(student_t975(1), 12.706, 1e-3);
  EXPECT_NEAR(student_t975(4), 2.776, 1e-3);
  EXPECT_NEAR(student_t975(20), 2.086, 2e-3);
  EXPECT_NEAR(student_t975(100), 1.984, 2e-3);
  EXPECT_GT(student_t975(11), student_t975(12));
}

TEST(ResamplingSigma, IsTheStandardErrorOfTheSweepsPeaksMean) {
  // Eight sweeps peaking at mu_s: the sum peaks at their mean, and the sandwich's variance is
  // var(mu) / 8 (the infinitesimal jackknife of a mean is exact); batches of two would be only
  // four, so batch 1 alone counts, scaled by t(0.975, 7) / 1.96.
  const std::vector<double> mu{-0.3, 0.1, 0.25, -0.05, 0.4, -0.2, 0.0, 0.15};
  double mean = 0.0;
  for (double m : mu) mean += m / 8.0;
  double var = 0.0;
  for (double m : mu) var += (m - mean) * (m - mean) / 7.0;
  // Centred at the sum's peak, as calibrate's estimate is.
  std::vector<double> centred;
  for (double m : mu) centred.push_back(m - mean);
  const ParabolaSweeps p = parabolas(centred, 40.0, 0.2);
  const Uncertainty u = fit_uncertainty({2}, p.offsets, p.values, {}, p.shares);
  ASSERT_EQ(u.data_sigma.size(), 1u);
  EXPECT_EQ(u.sweeps, 8);
  EXPECT_NEAR(u.data_sigma[0], student_t975(7) / 1.959964 * std::sqrt(var / 8.0), 1e-9);
  // Sweeps that agree leave nothing to resample.
  const ParabolaSweeps same = parabolas(std::vector<double>(8, 0.0), 40.0, 0.2);
  EXPECT_NEAR(fit_uncertainty({2}, same.offsets, same.values, {}, same.shares).data_sigma[0], 0.0, 1e-9);
}

TEST(ResamplingSigma, AFlatDirectionStaysUnbounded) {
  std::vector<Eigen::VectorXd> offsets;
  std::vector<double> values;
  Eigen::MatrixXd shares(9, 3);
  int row = 0;
  for (double x : {-1.0, 0.0, 1.0})
    for (double y : {-1.0, 0.0, 1.0}) {
      Eigen::VectorXd d(2);
      d << x, y;
      offsets.push_back(d);
      double total = 0.0;
      for (int s = 0; s < 3; ++s) {
        shares(row, s) = -(x - 0.1 * s) * (x - 0.1 * s);  // y: no information at all
        total += shares(row, s);
      }
      values.push_back(total);
      ++row;
    }
  const Uncertainty u = fit_uncertainty({2, 3}, offsets, values, {}, shares);
  EXPECT_TRUE(std::isfinite(u.data_sigma[0]));
  EXPECT_TRUE(std::isinf(u.data_sigma[1]));
}

TEST(ReportedSigma, CombinesResamplingModelAndStartSpread) {
  CalibrationResult result;
  result.objective = 100.0;
  LocalResult best;
  best.objective = 100.0;
  result.starts = {best};
  Uncertainty u;
  u.parameters = {0, 3};
  u.sigma = {5.0, 5.0};  // the curvature's: reported beside sigma, not in it
  u.data_sigma = {0.3, 0.01};
  u.sweeps = 28;
  std::array<double, 6> model{0.4, 0, 0, 0.0, 0, 0};
  const ReportedUncertainty r = report_uncertainty(result, u, nullptr, &model);
  EXPECT_NEAR(r.sigma[0], 0.5, 1e-12);
  EXPECT_TRUE(r.poorly_constrained[0]);
  EXPECT_NEAR(r.sigma[3], 0.01, 1e-12);
  EXPECT_FALSE(r.poorly_constrained[3]);
  EXPECT_DOUBLE_EQ(r.curvature_sigma[3], 5.0);
  // What sets each sigma: roll's model term (0.4) outweighs its resampling (0.3); x has no model term.
  EXPECT_EQ(r.limited_by[0], SigmaSource::kSensorModel);
  EXPECT_EQ(r.limited_by[3], SigmaSource::kData);
  EXPECT_EQ(r.limited_by[1], SigmaSource::kLocked);
  // A flat ridge along x: the profile's half-width counts only with few sweeps, and then only
  // where the resampling leaves another free parameter unbounded.
  ProfileResult profile;
  profile.interval[3].lower_offset = -0.2;
  profile.interval[3].upper_offset = 0.2;
  EXPECT_NEAR(report_uncertainty(result, u, &profile, &model).sigma[3], 0.01, 1e-12);
  u.sweeps = 6;
  EXPECT_FALSE(profile_joins_sigma(u));
  EXPECT_NEAR(report_uncertainty(result, u, &profile, &model).sigma[3], 0.01, 1e-12);
  u.data_sigma[0] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(profile_joins_sigma(u));
  EXPECT_NEAR(report_uncertainty(result, u, &profile, &model).sigma[3], 0.2, 1e-12);
  EXPECT_EQ(report_uncertainty(result, u, &profile, &model).limited_by[3], SigmaSource::kFlatObjective);
  u.sweeps = 28;
  EXPECT_NEAR(report_uncertainty(result, u, &profile, &model).sigma[3], 0.01, 1e-12) << "many sweeps: never";
  u.sweeps = 6;
  // Two near-equal optima 0.6 m apart in x: the starts' spread sets it.
  LocalResult other = best;
  other.xi[3] = 0.6;
  CalibrationResult two = result;
  two.starts.push_back(other);
  EXPECT_EQ(report_uncertainty(two, u, &profile, &model).limited_by[3], SigmaSource::kDistinctOptima);
  EXPECT_NEAR(report_uncertainty(two, u, &profile, &model).sigma[3], 0.3, 1e-12);
  EXPECT_NEAR(report_uncertainty(result, u, &profile, &model).profile_half_width[3], 0.2, 1e-12);
  // One sweep: no resampling, the curvature sigma stands in.
  u.data_sigma.clear();
  EXPECT_DOUBLE_EQ(report_uncertainty(result, u).sigma[3], 5.0);
}

TEST(Prior, TheMapIsTheProductOfGaussians) {
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(6, 6);
  const GaussianPrior prior = parse_prior("z=3:1");
  Xi data{}, sigma{0.1, 0.1, 0.1, 0.1, 0.1, 1.0};
  data[5] = 1.0;
  const PriorFusion f = fuse_prior(data, sigma, identity, {}, prior);
  EXPECT_NEAR(f.map_xi[5], 2.0, 1e-12);
  EXPECT_NEAR(f.map_sigma[5], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(f.moved_by_prior[5], 1.0, 1e-12);
  EXPECT_NEAR(f.map_xi[0], 0.0, 1e-12);  // uncorrelated: untouched
  EXPECT_NEAR(f.map_sigma[0], 0.1, 1e-12);
}

TEST(Prior, AnUnboundedParameterTakesThePriorAndACorrelatedOneFollows) {
  Eigen::MatrixXd correlation = Eigen::MatrixXd::Identity(6, 6);
  correlation(0, 5) = correlation(5, 0) = 0.8;
  Xi data{}, sigma{0.5, 0.1, 0.1, 0.1, 0.1, 0.2};
  sigma[1] = kInf;
  data[1] = 7.0;
  const PriorFusion f = fuse_prior(data, sigma, correlation, {}, parse_prior("pitch=0.5:0.3,roll=1:0.5"));
  EXPECT_NEAR(f.map_xi[1], 0.5, 1e-12);
  EXPECT_NEAR(f.map_sigma[1], 0.3, 1e-12);
  // Roll's data and prior are equally sure: the conditional Gaussian's textbook answer.
  const double var_x = 0.25, var_prior = 0.25, cov_xz = 0.8 * 0.5 * 0.2;
  const double x_map = (0.0 / var_x * 0 + 1.0 / var_prior) / (1.0 / var_x + 1.0 / var_prior);
  EXPECT_NEAR(f.map_xi[0], x_map, 1e-9);
  EXPECT_NEAR(f.map_xi[5], cov_xz / var_x * x_map, 1e-9);
  // Neither data nor prior: unbounded, unmoved.
  sigma[2] = kInf;
  data[2] = 4.0;
  const PriorFusion g = fuse_prior(data, sigma, correlation, {}, parse_prior("z=0:1"));
  EXPECT_TRUE(std::isinf(g.map_sigma[2]));
  EXPECT_DOUBLE_EQ(g.map_xi[2], 4.0);
  // Locked parameters stay.
  std::array<bool, 6> locked{};
  locked[5] = true;
  EXPECT_DOUBLE_EQ(fuse_prior(data, sigma, correlation, locked, parse_prior("z=3:0.01")).map_xi[5], 0.0);
}

TEST(Prior, BadTextIsOneLineNamingTheEntry) {
  for (const char* bad : {"", "roll", "roll=1", "foo=1:1", "z=1:0", "z=1:-1", "z=nan:1", "z=1:inf", "z=1e9:1",
                          "z=1:1,z=2:1", "z=1x:1"}) {
    try {
      parse_prior(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--prior: ", 0), 0u) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
  const GaussianPrior p = parse_prior("roll=0:1,pitch_deg=-0.5:2,tz=0.21:0.05");
  EXPECT_TRUE(p.given[0] && p.given[1] && p.given[5] && !p.given[2]);
  EXPECT_DOUBLE_EQ(p.mean[1], -0.5);
  EXPECT_DOUBLE_EQ(p.sigma[5], 0.05);
}

TEST(CostFrames, PerFrameValuesSumToTheTotalAndSweepsAreNumbered) {
  const Xi truth{0.3, -0.2, -2.0, 0.05, -0.04, 0.2};
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kBoreas, 3, 32, 12, truth);
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  for (Objective objective : {Objective::kPhi, Objective::kNormalised, Objective::kCoverage}) {
    CostOptions options;
    options.objective = objective;
    const CostFunction cost(prepare_frames(dataset.frames, PrepareOptions{}, dataset.radar_min_range_m), options);
    const Eigen::Isometry3d T = T_from_xi(truth, dataset.mount);
    const std::vector<CostValue> per_frame = cost.evaluate_frames(T);
    ASSERT_EQ(per_frame.size(), 3u);
    CostValue sum;
    for (const CostValue& v : per_frame) sum.add(v);
    const CostValue total = cost.evaluate(T);
    EXPECT_NEAR(sum.phi, total.phi, 1e-9 * std::abs(total.phi));
    EXPECT_EQ(sum.contained_points, total.contained_points);
    // The shares add up to the objective (exactly so for the sums; the normalised cost's
    // linearised shares add up to 0 at the reference, its gradient's value).
    double shares = 0.0;
    for (double s : frame_shares(per_frame, total, options)) shares += s;
    EXPECT_NEAR(shares, objective == Objective::kNormalised ? 0.0 : total.objective(options),
                1e-9 * std::max(1.0, std::abs(total.objective(options))));
    EXPECT_EQ(cost.sweep_of_frame(), (std::vector<std::size_t>{0, 1, 2}));
  }
}

TEST(ModelSpread, VariantsAreRefinedFromTheEstimateAndTheirSpreadIsTheLargestMove) {
  const Xi truth{0.3, -0.2, -2.0, 0.05, -0.04, 0.2};
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kBoreas, 3, 32, 12, truth);
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  EngineSettings engine;
  const std::vector<std::pair<std::string, EngineSettings>> settings = model_variant_settings(engine);
  ASSERT_EQ(settings.size(), 5u);
  EXPECT_NEAR(settings[0].second.prepare.occupancy.vertical_beamwidth_deg, 1.8 * 0.78, 1e-12);
  EXPECT_NEAR(settings[1].second.prepare.occupancy.vertical_beamwidth_deg, 1.8 * 1.33, 1e-12);
  EXPECT_EQ(settings[2].second.cost.restrainer, Restrainer::kBox);
  EXPECT_TRUE(settings[3].second.prepare.lidar.beam_density_weighting);
  EXPECT_EQ(settings[4].second.cost.objective, Objective::kCoverage);
  const ModelVariants variants = model_variants_of(dataset, engine);
  CalibrationOptions calibration;
  calibration.locked = parse_locked_parameters("roll,pitch,z");
  const CostFunction cost = build_cost_function(dataset, engine);
  // The restrainer and objective variants score the estimate's own prepared frames; the others
  // prepare their own.
  for (std::size_t v = 0; v < variants.names.size(); ++v) {
    const CostFunction variant = variants.build(v, cost);
    EXPECT_EQ(&variant.frames() == &cost.frames(), v == 2 || v == 4) << variants.names[v];
    EXPECT_EQ(variant.options().restrainer, settings[v].second.cost.restrainer);
    EXPECT_EQ(variant.options().objective, settings[v].second.cost.objective);
  }
  const ModelSpread spread = fit_model_variants(cost, variants, dataset.mount, truth, calibration, kAntennaTiltSigmaDeg, 120);
  ASSERT_EQ(spread.fits.size(), 5u);
  for (int k : {0, 1, 5}) EXPECT_DOUBLE_EQ(spread.sigma[k], 0.0);  // locked
  for (int k : {2, 3, 4}) {
    double largest = 0.0;
    for (const ModelVariantFit& fit : spread.fits)
      largest = std::max({largest, std::abs(fit.xi[k] - truth[k]), std::abs(fit.climbed_xi[k] - truth[k])});
    EXPECT_DOUBLE_EQ(spread.sigma[k], largest);
    EXPECT_LT(spread.sigma[k], xi_param_is_angle(k) ? 0.3 : 0.05);  // yaw, x, y do not lean on the model
  }
  for (const ModelVariantFit& fit : spread.fits) {
    EXPECT_DOUBLE_EQ(fit.xi[0], truth[0]);
    EXPECT_DOUBLE_EQ(fit.climbed_xi[0], truth[0]);
    EXPECT_GT(fit.evaluations, 0);
  }
  // The scoring range: a brute force over every contained point.
  double sum = 0.0, weight = 0.0;
  const Eigen::Isometry3d T = T_from_xi(truth, dataset.mount);
  for (const PreparedFrame& frame : cost.frames()) {
    const std::vector<Containment> found = locate_points(frame, T);
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const Containment c = found[i];
      if (c.weight <= 0.0f) continue;
      sum += c.weight * frame.radar_point(i, T).head<2>().norm();
      weight += c.weight;
    }
  }
  ASSERT_GT(weight, 0.0);
  EXPECT_NEAR(spread.scoring_range_m, sum / weight, 1e-9 * sum / weight);
  EXPECT_NEAR(spread.tilt_tz_sigma, spread.scoring_range_m * std::tan(kAntennaTiltSigmaDeg * M_PI / 180.0), 1e-12);
  EXPECT_DOUBLE_EQ(spread.sigma[5], 0.0);  // t_z locked: no tilt term either
  EXPECT_DOUBLE_EQ(spread.ring_spacing_deg, lidar_ring_spacing_deg(cost, T));
  EXPECT_NEAR(spread.ring_tz_sigma, spread.scoring_range_m * std::tan(spread.ring_sigma_deg * M_PI / 180.0), 1e-12);
  for (int k : {0, 1}) EXPECT_DOUBLE_EQ(spread.sigma[k], 0.0);  // roll and pitch locked: no ring term
}

TEST(RingSpacing, IsTheLidarsBeamSpacingWhereItScoresAndZeroWhenDense) {
  const Xi truth{0.3, -0.2, -2.0, 0.05, -0.04, 0.2};
  const auto spacing_of = [&](int beams, bool uniform) {
    SyntheticDatasetOptions sim;
    sim.layout = DatasetLayout::kBoreas;
    sim.frames = 2;
    sim.lidar_beams = beams;
    sim.lidar_uniform_beams = uniform;
    sim.seed = 7;
    sim.truth_xi = truth;
    const std::string dir = test::scratch_dir("rings");
    write_synthetic_dataset(dir, sim);
    const Dataset dataset = load_dataset(dir, DatasetOptions{});
    EngineSettings engine;
    const CostFunction cost = build_cost_function(dataset, engine);
    return lidar_ring_spacing_deg(cost, T_from_xi(truth, dataset.mount));
  };
  // The Alpha Prime's span, -25..+15 deg, in 128 even beams 0.3125 deg apart; every fourth of
  // them kept: 32 beams 1.25 deg apart.
  EXPECT_NEAR(spacing_of(32, true), 1.25, 0.03);
  // 128 beams twice as dense near the horizon: a tenth of a degree or so where the band cuts.
  EXPECT_LT(spacing_of(128, false), 0.2);
  EXPECT_NEAR(ring_sampling_sigma_deg(1.2), 1.2 / std::sqrt(12.0), 1e-12);
}
