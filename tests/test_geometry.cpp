// Conventions pinned: T_a_b meaning, xi <-> 4x4 with a mount, Euler order, dataset values.
#include <gtest/gtest.h>

#include "liraco/geometry/extrinsic.hpp"
#include "liraco/geometry/rotation.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/util/seeded_random.hpp"
#include "test_support.hpp"

using namespace liraco;

TEST(Rotation, RpyIsZyxAndRoundTrips) {
  SeededRandom random(3);
  for (int i = 0; i < 200; ++i) {
    const double roll = random.uniform(-3.0, 3.0), pitch = random.uniform(-1.5, 1.5), yaw = random.uniform(-3.0, 3.0);
    const Eigen::Matrix3d R = rotation_from_rpy(roll, pitch, yaw);
    EXPECT_LT((R - rot_z(yaw) * rot_y(pitch) * rot_x(roll)).norm(), 1e-12);
    const RollPitchYaw back = rpy_from_rotation(R);
    EXPECT_LT((rotation_from_rpy(back.roll_rad, back.pitch_rad, back.yaw_rad) - R).norm(), 1e-9);
  }
}

TEST(Rotation, ElementaryRotationsAreRightHanded) {
  const Eigen::Vector3d x_to = rot_z(kPi / 2) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_to.y(), 1.0, 1e-12);  // +x turns into +y about +z
  EXPECT_NEAR((rot_x(kPi / 2) * Eigen::Vector3d::UnitY()).z(), 1.0, 1e-12);
  EXPECT_NEAR((rot_y(kPi / 2) * Eigen::Vector3d::UnitZ()).x(), 1.0, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(-0.5), -0.5, 1e-15);
}

TEST(Extrinsic, MapsLidarPointsIntoTheRadarFrame) {
  // p_radar = R p_lidar + t with R = Rz(90 deg): the LiDAR x axis is the radar y axis.
  const Eigen::Isometry3d T = T_from_xi({0, 0, 90, 1, 2, 3}, mount_from_name("identity"));
  const Eigen::Vector3d p = T * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
  EXPECT_NEAR(p.z(), 3.0, 1e-12);
}

TEST(Extrinsic, XiRoundTripsForEveryMount) {
  SeededRandom random(5);
  for (const char* name : {"identity", "rx180", "rz180"}) {
    const MountRotation mount = mount_from_name(name);
    for (int i = 0; i < 100; ++i) {
      Xi xi{};
      for (int k = 0; k < 6; ++k) xi[k] = random.uniform(-10.0, 10.0);
      const Xi back = xi_from_T(T_from_xi(xi, mount), mount);
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(back[k], xi[k], 1e-9) << name << " parameter " << k;
    }
  }
}

TEST(Extrinsic, MountAppliesBeforeXi) {
  // R = R_mount * Rz(theta_z) Ry(theta_y) Rx(theta_x)
  const Xi xi{1.0, 2.0, 3.0, 0, 0, 0};
  const Eigen::Matrix3d expected =
      rot_x(kPi) * rot_z(deg_to_rad(3.0)) * rot_y(deg_to_rad(2.0)) * rot_x(deg_to_rad(1.0));
  EXPECT_LT((T_from_xi(xi, mount_from_name("rx180")).linear() - expected).norm(), 1e-12);
}

TEST(Extrinsic, BoreasPublishedValuesAreReproduced) {
  // Boreas: T_radar_lidar = Rx(180) * Rz(-2.25 deg), t = (0, 0, 0.21): xi = (0, 0, -2.25, 0, 0, 0.21).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rot_x(kPi) * rot_z(deg_to_rad(-2.25));
  T.translation() = Eigen::Vector3d(0, 0, 0.21);
  const Xi xi = xi_from_T(parse_boreas_transform(format_boreas_transform(T), "memory"), mount_from_name("rx180"));
  const Xi expected{0, 0, -2.25, 0, 0, 0.21};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(xi[k], expected[k], 1e-9);
}

TEST(Extrinsic, BoreasCalibrationFileOnDisk) {
  LIRACO_REQUIRE_SHARED(dir, "boreas-calib/boreas-objects-v1");
  const Xi xi = xi_from_T(load_boreas_transform(dir + "/T_radar_lidar.txt"), mount_from_name("rx180"));
  EXPECT_NEAR(xi[0], 0.0, 1e-6);
  EXPECT_NEAR(xi[1], 0.0, 1e-6);
  EXPECT_NEAR(xi[2], -2.25, 0.01);
  EXPECT_NEAR(xi[5], 0.21, 1e-9);
}

TEST(Extrinsic, OrrGroundTruthFromTheSdkExtrinsics) {
  LIRACO_REQUIRE_SHARED(dir, "orr-2019-01-10-14-36-48");
  const Eigen::Isometry3d T = load_orr_extrinsic(dir + "/extrinsics/radar.txt").inverse() *
                              load_orr_extrinsic(dir + "/extrinsics/velodyne_left.txt");
  EXPECT_NEAR(rad_to_deg(rpy_from_rotation(T.linear()).yaw_rad), -179.55, 0.01);
  EXPECT_NEAR(T.translation().x(), 0.103, 1e-3);
  EXPECT_NEAR(T.translation().y(), -0.461, 1e-3);
  EXPECT_NEAR(T.translation().z(), 0.282, 1e-3);
  // Around ORR's Rz(180) mount the residual yaw is small.
  EXPECT_NEAR(xi_from_T(T, mount_from_name("rz180"))[2], 0.45, 0.01);
}

TEST(Extrinsic, ParseXiRejectsBadText) {
  EXPECT_NO_THROW(parse_xi("1,2,3,0.1,0.2,0.3"));
  EXPECT_THROW(parse_xi("1,2,3"), std::invalid_argument);
  EXPECT_THROW(parse_xi("1,2,3,4,5,6,7"), std::invalid_argument);
  EXPECT_THROW(parse_xi("1,2,x,4,5,6"), std::invalid_argument);
  EXPECT_THROW(parse_xi("1,2,nan,4,5,6"), std::invalid_argument);
  EXPECT_THROW(mount_from_name("rx45"), std::invalid_argument);  // quarter turns only
}
