// Direction groups: the direction order keeps every point with its own weight and deskew, the
// groups tile each block, and a group the band test drops holds no point of the (widened) band,
// checked point by point against the exact band test at random and extreme poses; nor does a
// dropped block.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <vector>

#include "liraco/cost/direction_groups.hpp"
#include "liraco/cost/prepared_frame.hpp"
#include "liraco/geometry/extrinsic.hpp"
#include "liraco/geometry/rotation.hpp"
#include "liraco/util/seeded_random.hpp"

using namespace liraco;

namespace {

constexpr double kTanHalf = 0.015708;  // tan(0.9 deg)

// Rings of a spinning LiDAR in firing order, plus scattered points and points near and at the
// origin.
PreparedFrame test_frame(std::uint64_t seed, bool deskewed) {
  PreparedFrame frame;
  SeededRandom random(seed);
  std::vector<float> times_s;
  const auto add = [&](double x, double y, double z) {
    frame.x_m.push_back(static_cast<float>(x));
    frame.y_m.push_back(static_cast<float>(y));
    frame.z_m.push_back(static_cast<float>(z));
    frame.weight.push_back(static_cast<float>(random.uniform(0.5, 1.5)));
    if (!deskewed) return;
    // Turns of up to 0.05 rad, shifts of up to 0.8 m along x and 0.3 m across.
    times_s.push_back(static_cast<float>(random.uniform(-0.1, 0.1)));
  };
  if (deskewed) frame.deskew_twist = {8.0, 3.0, 0.5};
  for (int step = 0; step < 600; ++step) {  // in firing order: a column of rings at a time
    const double azimuth = step * 2.0 * kPi / 600.0;
    for (int ring = 0; ring < 48; ++ring) {
      const double elevation = (-12.0 + 0.4 * ring) * kPi / 180.0;
      const double wall_m = 30.0 + 25.0 * std::sin(3.0 * azimuth + ring) + random.uniform(-0.1, 0.1);
      const double range = random.uniform01() < 0.05 ? random.uniform(0.3, 3.0) : wall_m;
      add(range * std::cos(elevation) * std::cos(azimuth), range * std::cos(elevation) * std::sin(azimuth),
          range * std::sin(elevation));
    }
  }
  for (int i = 0; i < 3000; ++i) add(random.uniform(-60, 60), random.uniform(-60, 60), random.uniform(-5, 5));
  for (int i = 0; i < 50; ++i)
    add(random.uniform(-1e-3, 1e-3), random.uniform(-1e-3, 1e-3), random.uniform(-1e-3, 1e-3));
  add(0.0, 0.0, 0.0);
  add(0.0, 0.0, 0.0);
  frame.deskew_times = pack_firing_times(times_s);
  return frame;
}

Eigen::Isometry3d random_pose(SeededRandom& random, double max_angle_deg, double max_shift_m) {
  Xi xi;
  for (int k = 0; k < 3; ++k) xi[k] = random.uniform(-max_angle_deg, max_angle_deg);
  for (int k = 3; k < 6; ++k) xi[k] = random.uniform(-max_shift_m, max_shift_m);
  return T_from_xi(xi, mount_from_name("identity"));
}

// The exact test the kernel applies, widened as the motion-compensated path widens it: the
// point (deskewed when the frame is) within (r + shift) tan of the radar plane.
bool in_widened_band(const PreparedFrame& frame, std::size_t i, const Eigen::Isometry3d& T, double shift_m) {
  const Eigen::Vector3d p = frame.radar_point(i, T);
  return std::abs(p.z()) <= (std::hypot(p.x(), p.y()) + shift_m) * kTanHalf;
}

// Each group's first point: groups tile their blocks in order.
std::vector<std::size_t> group_starts(const DirectionGroups& groups, std::size_t block_points) {
  std::vector<std::size_t> starts(groups.size() + 1);
  for (std::size_t b = 0; b + 1 < groups.block_first_group.size(); ++b) {
    std::size_t first = b * block_points;
    for (std::size_t g = groups.block_first_group[b]; g < groups.block_first_group[b + 1]; ++g) {
      starts[g] = first;
      first += groups.group[g].points;
    }
    starts[groups.block_first_group[b + 1]] = first;
  }
  return starts;
}

}  // namespace

TEST(DirectionGroups, SortingKeepsEveryPointWithItsWeightAndDeskew) {
  const PreparedFrame original = test_frame(1, true);
  PreparedFrame sorted = original;
  sort_points_by_direction(sorted);
  using Row = std::tuple<float, float, float, float, std::uint16_t>;
  const auto rows = [](const PreparedFrame& f) {
    std::multiset<Row> out;
    for (std::size_t i = 0; i < f.size(); ++i)
      out.insert({f.x_m[i], f.y_m[i], f.z_m[i], f.weight[i], f.deskew_times.ticks[i]});
    return out;
  };
  EXPECT_EQ(rows(sorted), rows(original));
  EXPECT_NE(sorted.x_m, original.x_m);  // the order did change
}

TEST(DirectionGroups, GroupsTileEachBlockInOrder) {
  PreparedFrame frame = test_frame(2, false);
  sort_points_by_direction(frame);
  const std::size_t block_points = 1000;
  const DirectionGroups groups = build_direction_groups(frame, block_points);
  const std::size_t blocks = (frame.size() + block_points - 1) / block_points;
  ASSERT_EQ(groups.block_first_group.size(), blocks + 1);
  ASSERT_EQ(groups.block_first_group.back(), groups.size());
  const std::vector<std::size_t> first_point = group_starts(groups, block_points);
  EXPECT_EQ(first_point.back(), frame.size());
  for (std::size_t b = 0; b < blocks; ++b) {
    ASSERT_LT(groups.block_first_group[b], groups.block_first_group[b + 1]);
    for (std::size_t g = groups.block_first_group[b]; g < groups.block_first_group[b + 1]; ++g) {
      EXPECT_GE(groups.group[g].points, 1);
      EXPECT_LE(groups.group[g].points, kGroupMaxPoints);
      EXPECT_LE(first_point[g + 1], std::min(frame.size(), (b + 1) * block_points));
    }
    EXPECT_EQ(first_point[groups.block_first_group[b + 1]], std::min(frame.size(), (b + 1) * block_points));
  }
  // Direction order makes far fewer, larger groups than the scan order.
  EXPECT_LT(2 * groups.size(), build_direction_groups(test_frame(2, false), block_points).size());
}

TEST(DirectionGroups, ADroppedGroupHoldsNoPointOfTheBand) {
  SeededRandom random(3);
  for (const bool deskewed : {false, true}) {
    for (const bool sorted : {true, false}) {  // any order is correct, only looser unsorted
      PreparedFrame frame = test_frame(deskewed ? 4 : 5, deskewed);
      if (sorted) sort_points_by_direction(frame);
      const DirectionGroups groups = build_direction_groups(frame, 1024);
      for (const PackedGroup& group : groups.group) ASSERT_EQ(group.deskew_shift > 0, deskewed);
      std::size_t dropped = 0, in_band = 0, blocks_dropped = 0;
      for (int trial = 0; trial < 40; ++trial) {
        const bool extreme = trial % 4 == 3;
        const Eigen::Isometry3d T = random_pose(random, extreme ? 60.0 : 5.0, extreme ? 5.0 : 1.0);
        const double shift_m = deskewed ? random.uniform(0.0, 0.5) : 0.0;
        // Points placed on the band's faces under this pose, so the test is tried at its limit.
        PreparedFrame probe = frame;
        const Eigen::Isometry3d inverse = T.inverse();
        for (int i = 0; i < 400; ++i) {
          const double azimuth = random.uniform(-kPi, kPi), r = random.uniform(0.2, 80.0);
          const double z = (random.uniform01() < 0.5 ? 1.0 : -1.0) * (r + shift_m) * kTanHalf * (1.0 - 1e-7);
          const Eigen::Vector3d p =
              inverse * Eigen::Vector3d(r * std::cos(azimuth), r * std::sin(azimuth), z);
          probe.x_m.push_back(static_cast<float>(p.x()));
          probe.y_m.push_back(static_cast<float>(p.y()));
          probe.z_m.push_back(static_cast<float>(p.z()));
          probe.weight.push_back(1.0f);
          if (!deskewed) continue;
          probe.deskew_times.ticks.push_back(0);  // fired first
        }
        const DirectionGroups probe_groups = build_direction_groups(probe, 1024);
        const std::vector<std::size_t> first_point = group_starts(probe_groups, 1024);
        const BandReach reach = band_reach(T.linear(), T.translation(), kTanHalf, shift_m);
        for (std::size_t b = 0; b + 1 < probe_groups.block_first_group.size(); ++b) {
          const bool block_kept = may_reach_band(probe_groups.block, b, reach);
          blocks_dropped += !block_kept;
          for (std::size_t g = probe_groups.block_first_group[b]; g < probe_groups.block_first_group[b + 1];
               ++g) {
            const bool kept = may_reach_band(probe_groups.group[g], reach);
            for (std::size_t i = first_point[g]; i < first_point[g + 1]; ++i) {
              const bool inside = in_widened_band(probe, i, T, shift_m);
              in_band += inside;
              dropped += !kept;
              ASSERT_FALSE(inside && !kept) << "point " << i << " of group " << g << ", trial " << trial
                                            << (deskewed ? ", deskewed" : "") << (sorted ? ", sorted" : "");
              ASSERT_FALSE(inside && !block_kept)
                  << "point " << i << " of block " << b << ", trial " << trial
                  << (deskewed ? ", deskewed" : "") << (sorted ? ", sorted" : "");
            }
          }
        }
      }
      EXPECT_GT(in_band, 10000u);
      if (sorted && !deskewed) {
        EXPECT_GT(dropped, 40u * frame.size() / 2);  // the test does drop most groups
        EXPECT_GT(blocks_dropped, 40u);              // and whole blocks
      }
    }
  }
}
