// Landscapes, their analysis and the curvature-based uncertainty: analytic cases, a round trip
// through HDF5 on simulated data with truth, and an interrupted sweep resumed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <vector>

#include "liraco/cost/cost_function.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/hdf5_file.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/search/landscape.hpp"
#include "liraco/search/global_search.hpp"
#include "liraco/search/landscape_analysis.hpp"
#include "liraco/cost/occupancy_pyramid.hpp"
#include "liraco/search/profile_uncertainty.hpp"
#include "liraco/pipeline/trials.hpp"
#include "liraco/search/uncertainty.hpp"
#include "liraco/util/seeded_random.hpp"
#include "test_support.hpp"

using namespace liraco;

namespace {

const Xi kTruth{0.3, -0.2, -2.0, 0.05, -0.04, 0.2};

CostFunction small_cost() {
  const std::string dir = test::small_synthetic_dataset(DatasetLayout::kBoreas, 4, 32, 12, kTruth);
  const Dataset dataset = load_dataset(dir, DatasetOptions{});
  return CostFunction(prepare_frames(dataset.frames, PrepareOptions{}, dataset.radar_min_range_m), {});
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

LandscapeSpec small_spec() {
  LandscapeSpec spec;
  spec.centre = kTruth;
  spec.mount = mount_from_name("rx180");
  add_curves(spec, {2, 3, 4}, 1.0, 0.1, 0.3, 0.02);
  add_slices(spec, {{2, 3}}, 1.0, 0.3, 7);
  add_grid(spec, {2, 3, 4}, 0.5, 0.1, 3);
  return spec;
}

// A few quick trials over yaw, x and y (roll, pitch and z locked), within +-1 deg / +-0.2 m.
TrialsOptions small_trials(int trials, int max_evaluations) {
  TrialsOptions options;
  options.trials = trials;
  options.spread_deg = 1.0;
  options.spread_m = 0.2;
  options.calibration.random_starts = 0;
  options.calibration.max_evaluations = max_evaluations;
  options.calibration.locked = parse_locked_parameters("roll,pitch,z");
  return options;
}

const LandscapeMetadata kMetadata{{{"dataset", "small"}, {"restrainer", "parabolic"}}, {{"seed", 12.0}}};

}  // namespace

TEST(Uncertainty, RecoversAnAnalyticHessian) {
  Eigen::MatrixXd A(3, 3);
  A << 4.0, 1.0, 0.0, 1.0, 2.0, 0.5, 0.0, 0.5, 0.25;  // positive definite
  std::vector<Eigen::VectorXd> offsets;
  std::vector<double> values;
  SeededRandom random(1);
  for (int s = 0; s < 200; ++s) {
    Eigen::VectorXd d(3);
    for (int k = 0; k < 3; ++k) d(k) = random.uniform(-1.0, 1.0);
    offsets.push_back(d);
    values.push_back(10.0 - 0.5 * d.dot(A * d) + 0.001 * random.normal());
  }
  const Uncertainty u = fit_uncertainty({2, 3, 5}, offsets, values);
  EXPECT_LT((u.hessian + A).norm(), 0.01);
  EXPECT_NEAR(u.peak, 10.0, 0.001);
  EXPECT_NEAR(u.roughness, 0.001, 0.0003);
  const Eigen::MatrixXd covariance = A.inverse();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(u.sigma[k], std::sqrt(2.0 * u.roughness * covariance(k, k)), 1e-3);
  EXPECT_LE(u.eigenvalues(0), u.eigenvalues(2));  // weakest first
}

TEST(Uncertainty, AFlatDirectionIsUnconstrained) {
  std::vector<Eigen::VectorXd> offsets;
  std::vector<double> values;
  SeededRandom random(2);
  for (int s = 0; s < 100; ++s) {
    Eigen::VectorXd d(2);
    d << random.uniform(-1, 1), random.uniform(-1, 1);
    offsets.push_back(d);
    values.push_back(5.0 - 3.0 * d(0) * d(0) + 0.01 * random.normal());  // nothing depends on d(1)
  }
  const Uncertainty u = fit_uncertainty({2, 5}, offsets, values);
  EXPECT_FALSE(u.poorly_constrained[0]);
  EXPECT_TRUE(u.poorly_constrained[1]);
  EXPECT_GT(u.sigma[1], 10.0 * u.sigma[0]);
}

TEST(LandscapeAnalysis, CurvesCountMaximaAndMeasureTheBasin) {
  std::vector<double> axis, one_peak, two_peaks;
  for (int i = -50; i <= 50; ++i) {
    const double x = 0.1 * i;
    axis.push_back(x);
    one_peak.push_back(100.0 - 4.0 * (x - 1.0) * (x - 1.0));
    two_peaks.push_back(std::exp(-(x + 2) * (x + 2)) + 0.6 * std::exp(-4 * (x - 2) * (x - 2)));
  }
  const CurveAnalysis a = analyse_curve(axis, one_peak);
  EXPECT_NEAR(axis[a.peak_index], 1.0, 1e-9);
  EXPECT_EQ(a.local_maxima, 1);
  EXPECT_NEAR(a.basin_width, 10.0, 1e-9);
  EXPECT_NEAR(a.sharpness, 8.0 / 100.0, 1e-9);  // -f''/f
  const CurveAnalysis b = analyse_curve(axis, two_peaks);
  EXPECT_EQ(b.local_maxima, 2);
  EXPECT_NEAR(axis[b.peak_index], -2.0, 1e-9);
  double valley = 0.0, lowest = 1e9;  // the basin ends at the valley between the peaks
  for (std::size_t i = 0; i < axis.size(); ++i)
    if (axis[i] > -2.0 && axis[i] < 2.0 && two_peaks[i] < lowest) lowest = two_peaks[i], valley = axis[i];
  EXPECT_NEAR(b.basin_width, valley - axis.front(), 1e-9);
}

TEST(LandscapeAnalysis, SlicesCountMaximaAndTheirBasins) {
  std::vector<double> axis;
  for (int i = 0; i < 41; ++i) axis.push_back(-2.0 + 0.1 * i);
  std::vector<double> values;
  for (double u : axis)
    for (double v : axis)
      values.push_back(std::exp(-((u + 1) * (u + 1) + v * v)) + 0.5 * std::exp(-4 * ((u - 1.2) * (u - 1.2) + (v - 1) * (v - 1))));
  const SliceAnalysis a = analyse_slice(axis, axis, values);
  EXPECT_EQ(a.local_maxima, 2);
  EXPECT_NEAR(axis[a.peak_row], -1.0, 1e-9);
  EXPECT_NEAR(axis[a.peak_column], 0.0, 1e-9);
  EXPECT_GT(a.basin_fraction, 0.5);
  EXPECT_LT(a.basin_fraction, 0.95);
}

TEST(Landscape, CurvesPeakAtTheTruthAndReadBack) {
  const CostFunction cost = small_cost();
  const std::string dir = test::scratch_dir("landscape");
  const LandscapeSpec spec = small_spec();
  const LandscapeRunInfo info = run_landscape(cost, spec, kMetadata, dir + "/l.h5");
  EXPECT_EQ(info.rows_resumed, 0u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/l.h5.partial"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/l.h5.progress"));
  const Hdf5File file = Hdf5File::open_read_only(dir + "/l.h5");
  EXPECT_EQ(file.children("/curves"), (std::vector<std::string>{"tx_m", "ty_m", "yaw_deg"}));
  EXPECT_EQ(file.dims("/slices/yaw_deg__tx_m/phi"), (std::vector<hsize_t>{7, 7}));
  EXPECT_EQ(file.dims("/grids/yaw_deg__tx_m__ty_m/contained_points"), (std::vector<hsize_t>{3, 3, 3}));
  EXPECT_EQ(file.string_attribute("/", "restrainer"), "parabolic");
  EXPECT_EQ(file.string_attribute("/curves/yaw_deg/axis0", "unit"), "deg");
  for (const auto& [name, parameter, step] : {std::tuple{"yaw_deg", 2, 0.1}, {"tx_m", 3, 0.02}, {"ty_m", 4, 0.02}}) {
    const auto axis = file.read_doubles(std::string("/curves/") + name + "/axis0");
    const auto phi = file.read_doubles(std::string("/curves/") + name + "/phi");
    const std::size_t peak = static_cast<std::size_t>(std::max_element(phi.begin(), phi.end()) - phi.begin());
    EXPECT_LE(std::abs(axis[peak] - kTruth[parameter]), step + 1e-9) << name;
  }
  // The slice's centre sample is the cost at the centre.
  const auto slice = file.read_doubles("/slices/yaw_deg__tx_m/phi");
  EXPECT_DOUBLE_EQ(slice[3 * 7 + 3], cost.evaluate(T_from_xi(kTruth, spec.mount)).phi);
}

TEST(Landscape, AnInterruptedSweepResumesToTheSameFile) {
  const CostFunction cost = small_cost();
  const std::string dir = test::scratch_dir("resume");
  const LandscapeSpec spec = small_spec();
  run_landscape(cost, spec, kMetadata, dir + "/whole.h5");
  const LandscapeRunInfo first = run_landscape(cost, spec, kMetadata, dir + "/resumed.h5", {}, 6);
  EXPECT_FALSE(std::filesystem::exists(dir + "/resumed.h5"));  // never half-written under its name
  EXPECT_TRUE(std::filesystem::exists(dir + "/resumed.h5.partial"));
  const LandscapeRunInfo second = run_landscape(cost, spec, kMetadata, dir + "/resumed.h5");
  EXPECT_EQ(second.rows_resumed, 6u);
  EXPECT_LT(second.evaluations, first.rows_total * 11);
  const Hdf5File whole = Hdf5File::open_read_only(dir + "/whole.h5"), resumed = Hdf5File::open_read_only(dir + "/resumed.h5");
  for (const std::string group : {"curves", "slices", "grids"})
    for (const std::string& name : whole.children("/" + group))
      for (const std::string dataset : {"phi", "normalised", "objective", "contained_points", "axis0"}) {
        const std::string path = "/" + group + "/" + name + "/" + dataset;
        EXPECT_EQ(whole.read_doubles(path), resumed.read_doubles(path)) << path;
      }
  // Byte for byte the same file but for the three /timing values (8 bytes each).
  const std::string a = file_bytes(dir + "/whole.h5"), b = file_bytes(dir + "/resumed.h5");
  ASSERT_EQ(a.size(), b.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differing += a[i] != b[i] ? 1 : 0;
  EXPECT_LE(differing, 24u);
  // Stopped inside the grid (3 curves and 7 slice rows come first): its resumed rows feed the
  // reductions too, byte for byte.
  run_landscape(cost, spec, kMetadata, dir + "/into-grid.h5", {}, 13);
  EXPECT_EQ(run_landscape(cost, spec, kMetadata, dir + "/into-grid.h5").rows_resumed, 13u);
  const std::string c = file_bytes(dir + "/into-grid.h5");
  ASSERT_EQ(a.size(), c.size());
  differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differing += a[i] != c[i] ? 1 : 0;
  EXPECT_LE(differing, 24u);
  // Changed arguments do not resume a stale partial file.
  LandscapeSpec other = spec;
  other.centre[2] += 0.5;
  run_landscape(cost, other, kMetadata, dir + "/other.h5", {}, 2);
  EXPECT_EQ(run_landscape(cost, spec, kMetadata, dir + "/other.h5").rows_resumed, 0u);
  // Nor does the same spec and metadata over data that changed (here one frame fewer, which
  // the caller's metadata does not say): the cost at the centre keys the checkpoint too.
  run_landscape(cost, spec, kMetadata, dir + "/changed.h5", {}, 2);
  std::vector<PreparedFrame> fewer = cost.frames();
  fewer.pop_back();
  const CostFunction changed(std::move(fewer), cost.options());
  EXPECT_EQ(run_landscape(changed, spec, kMetadata, dir + "/changed.h5").rows_resumed, 0u);
}

TEST(Landscape, ACheckpointIsTrustedOnlyForTheRowsItReallyHolds) {
  const CostFunction cost = small_cost();
  const std::string dir = test::scratch_dir("tampered");
  const LandscapeSpec spec = small_spec();
  run_landscape(cost, spec, kMetadata, dir + "/whole.h5");
  run_landscape(cost, spec, kMetadata, dir + "/cut.h5", {}, 6);
  const std::string partial = dir + "/cut.h5.partial";
  std::filesystem::resize_file(partial, std::filesystem::file_size(partial) - 7);  // the sixth row cut mid-write
  std::ofstream(partial, std::ios::binary | std::ios::app) << std::string(4000, '\x7f');  // and claims of more
  const LandscapeRunInfo info = run_landscape(cost, spec, kMetadata, dir + "/cut.h5");
  EXPECT_EQ(info.rows_resumed, 5u);
  const Hdf5File whole = Hdf5File::open_read_only(dir + "/whole.h5"), cut = Hdf5File::open_read_only(dir + "/cut.h5");
  for (const std::string group : {"curves", "slices", "grids"})
    for (const std::string& name : whole.children("/" + group))
      for (const std::string dataset : {"phi", "normalised", "objective", "contained_points"}) {
        const std::string path = "/" + group + "/" + name + "/" + dataset;
        EXPECT_EQ(whole.read_doubles(path), cut.read_doubles(path)) << path;
      }
  EXPECT_FALSE(std::filesystem::exists(partial));
}

TEST(Landscape, APlantedLinkAtTheCheckpointOrTheOutputIsNotWrittenThrough) {
  const CostFunction cost = small_cost();
  const std::string dir = test::scratch_dir("planted-landscape");
  const std::string victim = dir + "/victim.txt";
  std::ofstream(victim) << "precious";
  std::filesystem::create_symlink(victim, dir + "/l.h5.partial");
  EXPECT_THROW(run_landscape(cost, small_spec(), kMetadata, dir + "/l.h5"), InputError);
  EXPECT_EQ(file_bytes(victim), "precious");
  EXPECT_FALSE(std::filesystem::exists(dir + "/l.h5"));
  std::filesystem::remove(dir + "/l.h5.partial");
  std::filesystem::create_symlink(victim, dir + "/l.h5");
  run_landscape(cost, small_spec(), kMetadata, dir + "/l.h5");
  EXPECT_EQ(file_bytes(victim), "precious");
  EXPECT_FALSE(std::filesystem::is_symlink(dir + "/l.h5"));
}

TEST(Landscape, AxesHaveTheSamplesAskedForOrAreRefused) {
  EXPECT_EQ(evenly_spaced_offsets(1.5, 4), (std::vector<double>{-1.5, -0.5, 0.5, 1.5}));
  EXPECT_EQ(evenly_spaced_offsets(2.0, 5), symmetric_offsets(2.0, 1.0));
  EXPECT_EQ(evenly_spaced_offsets(5.0, 41), symmetric_offsets(5.0, 0.25));  // odd counts as before, bit for bit
  EXPECT_THROW(symmetric_offsets(1e9, 1e-9), std::invalid_argument);         // no integer overflow
  EXPECT_THROW(symmetric_offsets(std::numeric_limits<double>::infinity(), 1.0), std::invalid_argument);
  EXPECT_THROW(evenly_spaced_offsets(1.0, 1), std::invalid_argument);
  EXPECT_THROW(evenly_spaced_offsets(1.0, 2000000), std::invalid_argument);
  LandscapeSpec spec;
  add_grid(spec, {2, 3, 4}, 1.0, 1.0, 100000);
  EXPECT_DOUBLE_EQ(landscape_evaluations(spec), 1e15);
  EXPECT_THROW(run_landscape(small_cost(), spec, kMetadata, test::scratch_dir("huge") + "/h.h5"), std::invalid_argument);
}

TEST(Trials, SeededGuessesStatisticsAndSuccess) {
  const CostFunction cost = small_cost();
  TrialsOptions options = small_trials(3, 200);
  const MountRotation mount = mount_from_name("rx180");
  const TrialsResult a = run_trials(cost, mount, kTruth, options), b = run_trials(cost, mount, kTruth, options);
  ASSERT_EQ(a.ends.size(), 3u);
  EXPECT_EQ(a.starts, b.starts);  // seeded
  EXPECT_EQ(a.ends, b.ends);
  for (int k = 0; k < 6; ++k) {
    double mean = 0.0;
    for (const Xi& end : a.ends) mean += (end[k] - kTruth[k]) / 3.0;
    EXPECT_NEAR(a.mean_error[k], mean, 1e-12);
  }
  for (std::size_t t = 0; t < 3; ++t) {
    EXPECT_EQ(a.starts[t][0], kTruth[0]);  // locked parameters stay at the reference
    EXPECT_GE(a.objective_end[t], a.objective_start[t]);
    EXPECT_NEAR(a.ends[t][2], kTruth[2], 0.15);
  }
  options.seed = 2;
  EXPECT_NE(run_trials(cost, mount, kTruth, options).starts, a.starts);
}

TEST(Trials, AKilledRunResumesFromItsCheckpointToTheSameResult) {
  const CostFunction cost = small_cost();
  const TrialsOptions options = small_trials(3, 200);
  const MountRotation mount = mount_from_name("rx180");
  const std::string path = test::scratch_dir("trials-resume") + "/t.h5.partial";
  TrialsResult whole;
  {
    TaskCheckpoint checkpoint(path, 9);
    whole = run_trials(cost, mount, kTruth, options, {}, serial_task_farm(), {&checkpoint, 4});
  }
  // Killed after two trials, the third record half-written.
  const TaskCheckpointContents written = parse_task_checkpoint(read_file_bytes(path), 9);
  ASSERT_EQ(written.results.size(), 3u);
  std::filesystem::resize_file(path, written.good_bytes - 5);
  std::vector<int> done;
  TaskCheckpoint checkpoint(path, 9);
  EXPECT_EQ(checkpoint.resumed_count(), 2u);
  const TrialsResult resumed =
      run_trials(cost, mount, kTruth, options, [&](int d, int) { done.push_back(d); }, serial_task_farm(), {&checkpoint, 4});
  EXPECT_EQ(done, (std::vector<int>{2, 3}));  // two resumed, one run
  EXPECT_EQ(resumed.starts, whole.starts);
  EXPECT_EQ(resumed.ends, whole.ends);
  EXPECT_EQ(resumed.objective_end, whole.objective_end);
  EXPECT_EQ(resumed.evaluations, whole.evaluations);
  EXPECT_EQ(resumed.reported_sigma, whole.reported_sigma);
  EXPECT_EQ(resumed.seeds, whole.seeds);
  // Another section of the same file (a study's next world) resumes nothing.
  std::vector<int> fresh;
  run_trials(cost, mount, kTruth, options, [&](int d, int) { fresh.push_back(d); }, serial_task_farm(), {&checkpoint, 5});
  EXPECT_EQ(fresh, (std::vector<int>{1, 2, 3}));
}

TEST(OccupancyPyramid, CoarseCellsCoverTheFineOnesWithTheLargestWeight) {
  const CostFunction cost = small_cost();
  const PreparedFrame& frame = cost.frames().front();
  const OccupancyGrid& fine = *frame.grid;
  for (int factor : {2, 4, 8}) {
    const OccupancyGrid coarse = coarsen_grid(fine, factor);
    EXPECT_EQ(coarse.num_rows, fine.num_rows / factor);
    EXPECT_NEAR(coarse.range.resolution_m, fine.range.resolution_m * factor, 1e-12);
    SeededRandom random(static_cast<std::uint64_t>(factor));
    int contained = 0;
    for (int i = 0; i < 20000; ++i) {
      const double r = random.uniform(3.0, 90.0), a = random.uniform(-kPi, kPi);
      const double x = r * std::cos(a), y = r * std::sin(a), z = random.uniform(-1.0, 1.0) * r * fine.tan_half_vertical;
      const BandSample s = band_sample(fine, x, y, z);
      if (!s.in_band) continue;
      const int row = regular_row_of(fine, x, y);
      if (row < 0 || fine.weight_at(row, s.bin) == 0.0f) continue;
      ++contained;
      const BandSample cs = band_sample(coarse, x, y, z);
      ASSERT_TRUE(cs.in_band);
      ASSERT_EQ(cs.bin, s.bin / factor) << "factor " << factor << " r " << r;
      const int coarse_row = regular_row_of(coarse, x, y);
      ASSERT_EQ(coarse_row, row / factor);
      ASSERT_GE(coarse.weight_at(coarse_row, cs.bin), fine.weight_at(row, s.bin));
    }
    EXPECT_GT(contained, 50);
  }
  EXPECT_THROW(coarsen_grid(fine, 3), std::invalid_argument);
}

TEST(GlobalSearch, FindsTheTrueBasinFromTheWorstCornerOfTheBox) {
  const CostFunction cost = small_cost();
  const MountRotation mount = mount_from_name("rx180");
  Xi corner = kTruth;
  for (int k = 0; k < 6; ++k) corner[k] += xi_param_is_angle(k) ? 9.5 : 1.9;
  GlobalSearchOptions options;
  options.refinement.max_evaluations = 300;
  const GlobalSearchResult result = global_search(cost, mount, corner, options);
  EXPECT_NEAR(result.xi[2], kTruth[2], 0.3);
  EXPECT_NEAR(result.xi[3], kTruth[3], 0.1);
  EXPECT_NEAR(result.xi[4], kTruth[4], 0.1);
  EXPECT_GE(result.optima.size(), 2u);  // it reports the other local optima too
  for (std::size_t k = 1; k < result.optima.size(); ++k) EXPECT_LE(result.optima[k].objective, result.optima[0].objective);
  EXPECT_EQ(result.coarse_evaluations, 15625);
}

TEST(Trials, ReportedSigmasAreSummarisedAgainstTheSpread) {
  // Yaw errors -1, 0, +1 (mean 0) with sigmas 0.25, 1, inf: rms over the finite ones is
  // sqrt((0.0625 + 1) / 2); within 2 sigma: the second (0 <= 2) and third (inf), not the first.
  TrialsResult r;
  for (int t = 0; t < 3; ++t) {
    Xi end{};
    end[2] = t - 1.0;
    r.ends.push_back(end);
    r.truths.push_back(Xi{});
  }
  const double inf = std::numeric_limits<double>::infinity();
  r.reported_sigma = {Xi{0, 0, 0.25, 0, 0, 0}, Xi{0, 0, 1.0, 0, 0, 0}, Xi{0, 0, inf, 0, 0, 0}};
  summarise_trials(r, TrialsOptions{});
  EXPECT_NEAR(r.mean_error[2], 0.0, 1e-15);
  EXPECT_NEAR(r.std_error[2], std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(r.median_reported_sigma[2], 1.0);
  EXPECT_NEAR(r.rms_reported_sigma[2], std::sqrt((0.0625 + 1.0) / 2.0), 1e-12);
  EXPECT_EQ(r.within_two_sigma[2], 2);
}

TEST(Trials, TheNoiseExperimentMovesTheTruthWithTheCloud) {
  const CostFunction cost = small_cost();
  TrialsOptions options = small_trials(2, 250);
  const MountRotation mount = mount_from_name("rx180");
  const TrialsResult r = run_noise_trials(cost, mount, kTruth, options);
  ASSERT_EQ(r.truths.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    EXPECT_EQ(r.starts[t], kTruth);      // every calibration starts at the reference
    EXPECT_NE(r.truths[t], kTruth);      // but the cloud, and so the truth, moved
    EXPECT_NEAR(r.ends[t][2], r.truths[t][2], 0.15);
    EXPECT_NEAR(r.ends[t][3], r.truths[t][3], 0.05);
  }
}

TEST(ProfileInterval, EndsWhereAnAnalyticProfileLeavesTheTolerance) {
  // best(d) = 100 - 2 d^2: within a floor of 99 for |d| <= 1/sqrt(2). Steps 0.25, 0.5, 1, 2, 4,
  // 8: 0.5 is the last within, 1 the first beyond; the crossing, interpolated in the square root
  // of the drop, is exact for a quadratic (halfway between the steps would say 0.75).
  const auto quadratic = [](double d) { return 100.0 - 2.0 * d * d; };
  const ProfileInterval q = profile_interval(quadratic, 0.25, 100.0, 99.0, 6, 2.0);
  EXPECT_NEAR(q.lower_offset, -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q.upper_offset, std::sqrt(0.5), 1e-12);
  EXPECT_FALSE(q.open_lower || q.open_upper);
  // Steeper than the first step: 100 - 100 d^2 leaves the floor at 0.1, inside the first step
  // (0.25), and the interval says so (halfway between 0 and the first step would say 0.125).
  const ProfileInterval steep = profile_interval([](double d) { return 100.0 - 100.0 * d * d; }, 0.25, 100.0, 99.0, 6, 2.0);
  EXPECT_NEAR(steep.upper_offset, 0.1, 1e-12);
  EXPECT_NEAR(steep.lower_offset, -0.1, 1e-12);
  // A second basin as good at +8 (the farthest step) widens the upper side to reach it.
  const auto two_basins = [](double d) { return std::max(100.0 - 2.0 * d * d, 100.0 - (d - 8.0) * (d - 8.0)); };
  const ProfileInterval b = profile_interval(two_basins, 0.25, 100.0, 99.0, 6, 2.0);
  EXPECT_DOUBLE_EQ(b.upper_offset, 8.0);
  EXPECT_NEAR(b.lower_offset, -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(b.half_width(), 0.5 * (8.0 + std::sqrt(0.5)), 1e-12);
  // Flat: open on both sides at the last step.
  const ProfileInterval f = profile_interval([](double) { return 100.0; }, 0.25, 100.0, 99.0, 6, 2.0);
  EXPECT_TRUE(f.open_lower && f.open_upper);
  EXPECT_DOUBLE_EQ(f.upper_offset, 8.0);
}

TEST(ProfileInterval, SquareRootTwoStepsProbeEveryOtherStepPastTheFirstFailure) {
  // Steps 0.25 sqrt(2)^i, i < 11 (0.25 .. 8). Floor 98.5: |d| <= sqrt(1.5) is within, so 1 is
  // the last step within and sqrt(2) the first beyond; the interval ends at the crossing.
  const double root2 = std::sqrt(2.0);
  const auto quadratic = [](double d) { return 100.0 - d * d; };
  const ProfileInterval q = profile_interval(quadratic, 0.25, 100.0, 98.5, 11, root2);
  EXPECT_NEAR(q.upper_offset, std::sqrt(1.5), 1e-12);
  EXPECT_NEAR(q.lower_offset, -std::sqrt(1.5), 1e-12);
  // A second basin around -4 sqrt(2) (step 9): the probes after the failure at step 5 are steps
  // 7, 9 and 10; step 9 lands in it, step 10 (8) does not.
  const double basin = -0.25 * std::pow(root2, 9);
  std::vector<double> asked;
  const auto two_basins = [&](double d) {
    asked.push_back(d);
    return std::max(100.0 - d * d, 100.0 - 4.0 * (d - basin) * (d - basin));
  };
  const ProfileInterval b = profile_interval(two_basins, 0.25, 100.0, 98.5, 11, root2);
  EXPECT_NEAR(b.lower_offset, basin, 1e-12);
  EXPECT_NEAR(b.upper_offset, std::sqrt(1.5), 1e-12);
  const std::vector<double> lower_side(asked.begin(), asked.begin() + 9);  // steps 0..5, then 7, 9, 10
  ASSERT_EQ(lower_side.size(), 9u);
  EXPECT_NEAR(lower_side[6], -0.25 * std::pow(root2, 7), 1e-12);
  EXPECT_NEAR(lower_side[7], basin, 1e-12);
  EXPECT_NEAR(lower_side[8], -8.0, 1e-12);
}
