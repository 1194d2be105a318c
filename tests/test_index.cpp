// Both containment indexes against a brute-force reference and each other: random sweeps,
// points and poses, plus points on cell edges, at the azimuth wrap-around and the range limits.
#include <gtest/gtest.h>

#include <cmath>

#include "liraco/cost/cost_function.hpp"
#include "liraco/index/embree_index.hpp"
#include "liraco/index/frustum_tiles.hpp"
#include "liraco/index/polar_index.hpp"
#include "liraco/index/posed_frusta_index.hpp"
#include "liraco/util/embree_scene_owner.hpp"
#include "liraco/util/parallel_for_each.hpp"
#include "liraco/util/seeded_random.hpp"
#include "test_support.hpp"

using namespace liraco;

namespace {

RadarSweep random_sweep(std::uint64_t seed, int rows, int bins, double resolution_m, bool irregular) {
  SeededRandom random(seed);
  RadarSweep sweep;
  sweep.num_rows = rows;
  sweep.num_bins = bins;
  sweep.range = {resolution_m, random.uniform(-0.4, 0.0), random.uniform01() < 0.5 ? 0.5 : 0.0};
  const int step = 5600 / rows;
  const int first = static_cast<int>(random.below(static_cast<std::uint64_t>(step)));
  for (int r = 0; r < rows; ++r) {
    int count = first + r * step;
    if (irregular && r > rows / 2) count = std::min(5599, count + step / 3);  // a glitch in the encoder
    sweep.encoder_count.push_back(static_cast<std::uint16_t>(count));
    sweep.encoder_angle_rad.push_back(count * 2.0 * kPi / 5600);
    sweep.row_time_us.push_back(1000000 + 625 * r);
    sweep.row_flag.push_back(255);
    sweep.row_valid.push_back(r % 50 != 7);
  }
  for (int i = 0; i < rows * bins; ++i) {
    const double u = random.uniform01();
    sweep.power.push_back(static_cast<std::uint8_t>(u < 0.9 ? random.below(50) : 50 + random.below(206)));
  }
  return sweep;
}

Containment locate(const ContainmentIndex& index, const OccupancyGrid& grid, double x, double y, double z) {
  const BandSample sample = band_sample(grid, x, y, z);
  return sample.in_band ? index.locate(x, y, z, sample) : Containment{};
}

struct Point {
  double x, y, z;
};

std::vector<Point> random_points(std::uint64_t seed, const OccupancyGrid& grid, int n) {
  SeededRandom random(seed);
  std::vector<Point> points;
  for (int i = 0; i < n; ++i) {
    const double r = random.uniform(0.0, grid.max_range_edge_m() + 3.0);
    const double a = random.uniform(-kPi, kPi);
    const double z = random.uniform(-1.2, 1.2) * r * grid.tan_half_vertical;
    points.push_back({r * std::cos(a), r * std::sin(a), z});
  }
  return points;
}

// Arcs of points in azimuth order at a few ranges, 3 or 15 cm apart, as a LiDAR ring in the
// kernel's direction order: Embree answers them with balls of up to 64 points spanning many rows.
std::vector<Point> ring_points(std::uint64_t seed, const OccupancyGrid& grid) {
  SeededRandom random(seed);
  std::vector<Point> points;
  for (int ring = 0; ring < 12; ++ring) {
    const double r = random.uniform(grid.min_range_edge_m(), grid.max_range_edge_m());
    const double step_m = ring % 2 == 0 ? 0.03 : 0.15;
    const double start = random.uniform(-kPi, kPi);
    for (double arc = 0.0; arc < std::min(0.5 * kPi * r, 150.0); arc += step_m) {
      const double a = start + arc / r;
      points.push_back({r * std::cos(a), r * std::sin(a), random.uniform(-1.1, 1.1) * r * grid.tan_half_vertical});
    }
  }
  return points;
}

// Points exactly on range edges, azimuth edges, the wrap-around and the band faces.
std::vector<Point> edge_points(const OccupancyGrid& grid) {
  std::vector<Point> points;
  for (const OccupiedCell& cell : grid.cells) {
    if (points.size() > 6000) break;
    const double lower_r = grid.bin_lower_m(cell.bin), upper_r = grid.bin_upper_m(cell.bin);
    const double lower_a = grid.row_centre_rad[cell.row] - grid.half_horizontal_rad;
    for (double r : {lower_r, upper_r, 0.5 * (lower_r + upper_r)})
      for (double a : {lower_a, lower_a + 2 * grid.half_horizontal_rad, grid.row_centre_rad[cell.row]})
        for (double zf : {0.0, 1.0, -1.0, 0.999999})
          points.push_back({r * std::cos(a), r * std::sin(a), zf * r * grid.tan_half_vertical});
  }
  for (double a : {kPi, -kPi, std::nextafter(kPi, 0.0), 0.0})
    for (double r : {grid.min_range_edge_m(), grid.max_range_edge_m(), std::nextafter(grid.max_range_edge_m(), 0.0), 20.0})
      points.push_back({r * std::cos(a), r * std::sin(a), 0.0});
  return points;
}

struct SweepCase {
  friend void PrintTo(const SweepCase& c, std::ostream* out) { *out << c.name; }
  const char* name;
  int rows, bins;
  double resolution_m, beamwidth_deg;
  bool irregular;
};

class IndexAgreement : public ::testing::TestWithParam<SweepCase> {};

}  // namespace

TEST_P(IndexAgreement, MatchesTheBruteForceReferenceOnRandomPoints) {
  const SweepCase c = GetParam();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    OccupancyOptions options;
    options.horizontal_beamwidth_deg = c.beamwidth_deg;
    options.max_range_m = c.bins * c.resolution_m * 0.9;
    options.min_range_m = 2.0;
    const OccupancyGrid grid = build_occupancy_grid(random_sweep(seed, c.rows, c.bins, c.resolution_m, c.irregular), options, 0.0);
    std::vector<std::unique_ptr<ContainmentIndex>> indexes;
    indexes.push_back(std::make_unique<EmbreeIndex>(grid));
    if (polar_index_applies(grid)) indexes.push_back(std::make_unique<PolarIndex>(grid));
    // The motion-compensated frusta with every row at the identity: the sweep as recorded.
    indexes.push_back(std::make_unique<PosedFrustaIndex>(grid, std::vector<RowPose>(static_cast<std::size_t>(grid.num_rows))));
    EXPECT_EQ(polar_index_applies(grid), !c.irregular && c.beamwidth_deg <= 360.0 / c.rows + 1e-9);
    int contained = 0;
    for (const Point& p : random_points(seed * 7, grid, 20000)) {
      const Containment expected = test::reference_locate(grid, p.x, p.y, p.z);
      contained += expected.weight > 0 ? 1 : 0;
      for (const auto& index : indexes) {
        const Containment got = locate(*index, grid, p.x, p.y, p.z);
        ASSERT_EQ(got.weight, expected.weight) << index->name() << " at " << p.x << "," << p.y << "," << p.z;
        if (expected.weight > 0 && c.beamwidth_deg <= 360.0 / c.rows) {
          ASSERT_EQ(got.row, expected.row);
        }
        if (expected.weight > 0) {
          ASSERT_EQ(got.bin, expected.bin);
        }
      }
    }
    EXPECT_GT(contained, 100) << "the test must exercise containment";
    // The batch form (the cost kernel's) gives the same weights, the row left to the index or
    // given; a point marked out of band (bin -1) weighs 0. Embree answers a batch with one ball
    // query per group of neighbouring points, so the batch also holds clusters of neighbours
    // (within 0.4 m, as consecutive scan points are).
    std::vector<Point> batch_points = random_points(seed * 7, grid, 20000);
    SeededRandom jitter(seed * 13);
    for (const Point& p : random_points(seed * 11, grid, 3000))
      for (int k = 0; k < 6; ++k)
        batch_points.push_back({p.x + jitter.uniform(-0.4, 0.4), p.y + jitter.uniform(-0.4, 0.4), p.z + jitter.uniform(-0.05, 0.05)});
    for (const Point& p : ring_points(seed * 17, grid)) batch_points.push_back(p);
    std::vector<double> xs{1.0}, ys{1.0}, zs{0.0};
    std::vector<std::int32_t> bins{-1}, unknown_rows{BandSample::kRowUnknown}, given_rows{0};
    std::vector<float> expected{0.0f};
    for (const Point& p : batch_points) {
      const BandSample sample = band_sample(grid, p.x, p.y, p.z);
      if (!sample.in_band) continue;
      xs.push_back(p.x), ys.push_back(p.y), zs.push_back(p.z), bins.push_back(sample.bin);
      unknown_rows.push_back(BandSample::kRowUnknown);
      given_rows.push_back(polar_index_applies(grid) ? regular_row_of(grid, p.x, p.y) : BandSample::kRowUnknown);
      expected.push_back(test::reference_locate(grid, p.x, p.y, p.z).weight);
    }
    for (const auto& index : indexes)
      for (const auto* rows : {&unknown_rows, &given_rows}) {
        std::vector<float> weight(xs.size(), -1.0f);
        index->locate_weights(xs.data(), ys.data(), zs.data(), bins.data(), rows->data(), xs.size(), weight.data());
        ASSERT_EQ(weight, expected) << index->name();
      }
  }
}

TEST_P(IndexAgreement, EveryIndexAgreesOnEdges) {
  const SweepCase c = GetParam();
  OccupancyOptions options;
  options.horizontal_beamwidth_deg = c.beamwidth_deg;
  options.max_range_m = c.bins * c.resolution_m * 0.9;
  const OccupancyGrid grid = build_occupancy_grid(random_sweep(11, c.rows, c.bins, c.resolution_m, c.irregular), options, 0.0);
  if (!polar_index_applies(grid)) GTEST_SKIP() << "the polar index does not apply to this sweep";
  const PolarIndex polar(grid);
  const EmbreeIndex embree(grid);
  const PosedFrustaIndex unmoved(grid, std::vector<RowPose>(static_cast<std::size_t>(grid.num_rows)));
  int inside = 0;
  for (const Point& p : edge_points(grid)) {
    const Containment a = locate(polar, grid, p.x, p.y, p.z), b = locate(embree, grid, p.x, p.y, p.z),
                      posed = locate(unmoved, grid, p.x, p.y, p.z);
    ASSERT_EQ(a.weight, b.weight);
    ASSERT_EQ(a.row, b.row);
    ASSERT_EQ(a.bin, b.bin);
    ASSERT_EQ(a.weight, posed.weight);
    ASSERT_EQ(a.row, posed.row);
    ASSERT_EQ(a.bin, posed.bin);
    inside += a.weight > 0 ? 1 : 0;
  }
  EXPECT_GT(inside, 100);
  // The same points as one batch, in which Embree groups neighbouring edge points into one ball
  // query (a cell's edge points lie within centimetres of each other).
  std::vector<double> xs, ys, zs;
  std::vector<std::int32_t> bins, rows;
  for (const Point& p : edge_points(grid)) {
    const BandSample sample = band_sample(grid, p.x, p.y, p.z);
    xs.push_back(p.x), ys.push_back(p.y), zs.push_back(p.z);
    bins.push_back(sample.in_band ? sample.bin : -1);
    rows.push_back(sample.in_band ? sample.regular_row : BandSample::kRowUnknown);
  }
  std::vector<float> polar_weight(xs.size()), embree_weight(xs.size()), posed_weight(xs.size());
  polar.locate_weights(xs.data(), ys.data(), zs.data(), bins.data(), rows.data(), xs.size(), polar_weight.data());
  embree.locate_weights(xs.data(), ys.data(), zs.data(), bins.data(), rows.data(), xs.size(), embree_weight.data());
  unmoved.locate_weights(xs.data(), ys.data(), zs.data(), bins.data(), rows.data(), xs.size(), posed_weight.data());
  ASSERT_EQ(polar_weight, embree_weight);
  ASSERT_EQ(polar_weight, posed_weight);
}

TEST_P(IndexAgreement, CostsAndContainedSetsAreIdenticalAtRandomPoses) {
  const SweepCase c = GetParam();
  OccupancyOptions options;
  options.horizontal_beamwidth_deg = c.beamwidth_deg;
  options.max_range_m = c.bins * c.resolution_m * 0.9;
  auto grid = std::make_shared<OccupancyGrid>(build_occupancy_grid(random_sweep(21, c.rows, c.bins, c.resolution_m, c.irregular), options, 0.0));
  if (!polar_index_applies(*grid)) GTEST_SKIP() << "the polar index does not apply to this sweep";
  PreparedFrame polar_frame, embree_frame, posed_frame;
  polar_frame.grid = embree_frame.grid = posed_frame.grid = grid;
  polar_frame.index = std::make_shared<PolarIndex>(*grid);
  embree_frame.index = std::make_shared<EmbreeIndex>(*grid);
  // Motion-compensated frusta of a sweep that did not move, scans without motion to deskew.
  posed_frame.posed = std::make_shared<PosedFrustaIndex>(*grid, std::vector<RowPose>(static_cast<std::size_t>(grid->num_rows)));
  posed_frame.index = posed_frame.posed;
  for (const Point& p : random_points(5, *grid, 30000)) {
    for (PreparedFrame* f : {&polar_frame, &embree_frame, &posed_frame}) {
      f->x_m.push_back(static_cast<float>(p.x));
      f->y_m.push_back(static_cast<float>(p.y));
      f->z_m.push_back(static_cast<float>(p.z));
    }
    posed_frame.deskew_times.ticks.push_back(0);
  }
  SeededRandom random(9);
  for (Restrainer restrainer : {Restrainer::kParabolic, Restrainer::kPaper, Restrainer::kBox, Restrainer::kAuthors}) {
    const CostFunction polar_cost({polar_frame}, {restrainer, Objective::kPhi, {}, 2});
    const CostFunction embree_cost({embree_frame}, {restrainer, Objective::kPhi, {}, 2});
    const CostFunction posed_cost({posed_frame}, {restrainer, Objective::kPhi, {}, 2});
    for (int trial = 0; trial < 5; ++trial) {
      const Xi xi{random.uniform(-2, 2), random.uniform(-2, 2), random.uniform(-5, 5),
                  random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-0.3, 0.3)};
      const Eigen::Isometry3d T = T_from_xi(xi, mount_from_name("identity"));
      const CostValue a = polar_cost.evaluate(T), b = embree_cost.evaluate(T), on_posed = posed_cost.evaluate(T);
      EXPECT_EQ(a.phi, b.phi);
      EXPECT_EQ(a.contained_points, b.contained_points);
      EXPECT_GT(a.contained_points, 0);
      // The posed sums multiply H * I by the point's weight in another order: equal to rounding.
      EXPECT_NEAR(on_posed.phi, a.phi, 1e-12 * a.phi) << restrainer_name(restrainer);
      EXPECT_EQ(on_posed.band_weight, a.band_weight);
      EXPECT_EQ(on_posed.contained_points, a.contained_points);
      const auto set_a = locate_points(polar_frame, T), set_b = locate_points(embree_frame, T),
                 set_c = locate_points(posed_frame, T);
      for (std::size_t i = 0; i < set_a.size(); ++i) {
        ASSERT_EQ(set_a[i].row, set_b[i].row);
        ASSERT_EQ(set_a[i].bin, set_b[i].bin);
        ASSERT_EQ(set_a[i].row, set_c[i].row);
        ASSERT_EQ(set_a[i].bin, set_c[i].bin);
        ASSERT_EQ(set_a[i].weight, set_c[i].weight);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sweeps, IndexAgreement,
                         ::testing::Values(SweepCase{"navtech", 400, 400, 0.25, 0.9, false},
                                           SweepCase{"narrow_beam", 400, 300, 0.3, 0.6, false},
                                           SweepCase{"wide_beam", 400, 300, 0.3, 1.3, false},
                                           SweepCase{"irregular", 400, 300, 0.3, 0.9, true},
                                           SweepCase{"coarse", 100, 120, 0.8, 3.6, false}),
                         [](const ::testing::TestParamInfo<SweepCase>& sweep) { return std::string(sweep.param.name); });

// The Embree index's primitives: every occupied cell in exactly one tile, the tiles disjoint,
// each within its row limit, and each box holding its frusta (corners and mid-edges at the
// band's faces).
TEST(FrustumTiles, PartitionTheOccupiedCellsAndBoundTheirFrusta) {
  for (const bool irregular : {false, true}) {
    OccupancyOptions options;
    options.max_range_m = 85.0;
    const OccupancyGrid grid = build_occupancy_grid(random_sweep(31, 400, 400, 0.25, irregular), options, 0.0);
    const int max_rows = 32;
    const std::vector<FrustumTile> tiles = make_frustum_tiles(grid, 5.0, max_rows);
    std::vector<int> owner(static_cast<std::size_t>(grid.num_rows) * grid.num_bins, -1);
    for (std::size_t i = 0; i < tiles.size(); ++i) {
      const FrustumTile& tile = tiles[i];
      ASSERT_LT(tile.row_begin, tile.row_end);
      ASSERT_LE(tile.row_end - tile.row_begin, max_rows);
      ASSERT_LT(tile.bin_begin, tile.bin_end);
      for (int row = tile.row_begin; row < tile.row_end; ++row)
        for (int bin = tile.bin_begin; bin < tile.bin_end; ++bin) {
          int& cell_owner = owner[grid.cell_of(row, bin)];
          ASSERT_EQ(cell_owner, -1) << "tiles overlap at row " << row << ", bin " << bin;
          cell_owner = static_cast<int>(i);
        }
      const RTCBounds box = frustum_tile_bounds(grid, tile);
      for (int row = tile.row_begin; row < tile.row_end; ++row) {
        const double lower_a = grid.row_centre_rad[row] - grid.half_horizontal_rad;
        for (double r : {grid.bin_lower_m(tile.bin_begin), grid.bin_upper_m(tile.bin_end - 1)})
          for (double a : {lower_a, grid.row_centre_rad[row], lower_a + 2.0 * grid.half_horizontal_rad})
            for (double side : {-1.0, 1.0}) {
              const double x = r * std::cos(a), y = r * std::sin(a), z = side * r * grid.tan_half_vertical;
              ASSERT_TRUE(x >= box.lower_x && x <= box.upper_x && y >= box.lower_y && y <= box.upper_y &&
                          z >= box.lower_z && z <= box.upper_z);
            }
      }
    }
    int occupied = 0;
    for (const OccupiedCell& cell : grid.cells) {
      if (cell.bin < grid.min_bin || cell.bin > grid.max_bin) continue;
      ++occupied;
      EXPECT_GE(owner[grid.cell_of(cell.row, cell.bin)], 0) << "cell " << cell.row << ", " << cell.bin << " in no tile";
    }
    EXPECT_GT(occupied, 1000);
    EXPECT_LT(tiles.size(), static_cast<std::size_t>(occupied) / 10) << "tiles should group many cells";
  }
}

TEST(PolarPoint, FastAtan2IsWithinItsBound) {
  SeededRandom random(17);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = random.uniform(-100, 100), y = random.uniform(-100, 100);
    worst = std::max(worst, std::abs(fast_atan2(y, x) - std::atan2(y, x)));
  }
  for (double a : {0.0, kPi / 4, kPi / 2, kPi, -kPi / 2, -3 * kPi / 4})
    worst = std::max(worst, std::abs(fast_atan2(std::sin(a), std::cos(a)) - std::atan2(std::sin(a), std::cos(a))));
  EXPECT_LT(worst, 2e-10);
  EXPECT_EQ(fast_atan2(0.0, 0.0), std::atan2(0.0, 0.0));
}

// The cost kernel's row guess: single precision, from double inputs rounded to float, over every
// octant, near the octant and pi/8 boundaries, and over the magnitudes it is used for.
TEST(PolarPoint, SinglePrecisionAtan2IsWithinItsBound) {
  SeededRandom random(29);
  double worst = 0.0;
  const auto check = [&](double y, double x) {
    worst = std::max(worst, std::abs(static_cast<double>(fast_atan2f(static_cast<float>(y), static_cast<float>(x))) -
                                     std::atan2(y, x)));
  };
  for (int i = 0; i < 400000; ++i) {
    const double a = random.uniform(-kPi, kPi), r = std::pow(10.0, random.uniform(-19.5, 29.5));
    check(r * std::sin(a), r * std::cos(a));
  }
  for (int octant = -8; octant <= 8; ++octant)
    for (double offset : {-1e-7, -1e-12, 0.0, 1e-12, 1e-7}) {
      const double a = octant * kPi / 8 + offset;
      check(std::sin(a), std::cos(a));
      check(50 * std::sin(a), 50 * std::cos(a));
    }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(1e-6, kFastAngleFloatSafeRad / 5) << "the kernel's edge margin must stay well above the error";
  EXPECT_EQ(fast_atan2f(0.0f, 0.0f), 0.0f);
}

TEST(PolarPoint, FastRowLookupEqualsTheExactOne) {
  for (double beamwidth_deg : {0.9, 0.6}) {
    OccupancyOptions options;
    options.horizontal_beamwidth_deg = beamwidth_deg;
    const OccupancyGrid grid = build_occupancy_grid(random_sweep(3, 400, 100, 0.5, false), options, 0.0);
    SeededRandom random(23);
    for (int i = 0; i < 300000; ++i) {
      double a = random.uniform(-kPi, kPi);
      if (i % 3 == 0) {  // on and within a few ulps of row edges
        const int row = static_cast<int>(random.below(400));
        const double edge = grid.row_centre_rad[row] - grid.half_horizontal_rad + (i % 2) * 2 * grid.half_horizontal_rad;
        a = wrap_angle_rad(edge) + static_cast<double>(static_cast<int>(random.below(9)) - 4) * 1e-15;
      }
      const double r = random.uniform(1.0, 50.0), x = r * std::cos(a), y = r * std::sin(a);
      ASSERT_EQ(regular_row_of(grid, x, y), regular_row_from_angle(grid, std::atan2(y, x))) << "azimuth " << a;
    }
  }
}

// A 1000-sweep drive's posed frusta and a model variant's are ~2000 Embree scenes alive at once;
// a device per scene ran out (Embree gives each device a thread-local-storage key).
TEST(EmbreeScenes, ThousandsLiveAtOnceBuiltFromSeveralThreads) {
  constexpr std::size_t kScenes = 2500;
  std::vector<std::unique_ptr<EmbreeSceneOwner>> owners(kScenes);
  parallel_for_each(kScenes, 2, [&](std::size_t i) { owners[i] = std::make_unique<EmbreeSceneOwner>(); });
  for (const auto& owner : owners) EXPECT_NE(owner->scene(), nullptr);
}
