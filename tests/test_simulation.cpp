// The simulator's parts against independent references: analytic ray-box and ray-ground
// intersections, the terrain's slope, the radar's bin of a known range, thread-count
// independence, ghosts, and every compiled-in preset.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "liraco/geometry/rotation.hpp"
#include "liraco/synth/embedded_presets.hpp"
#include "liraco/synth/procedural_scene.hpp"
#include "liraco/synth/scene_preset.hpp"
#include "liraco/synth/scene_ray_caster.hpp"
#include "liraco/synth/sensor_models.hpp"
#include "liraco/synth/sensor_simulation.hpp"
#include "liraco/synth/sensor_variants.hpp"
#include "test_support.hpp"

namespace liraco {
namespace {

// Slab-method distance to an axis-aligned box, written independently of Embree.
double slab_distance(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  double t_near = -1e300, t_far = 1e300;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (o[a] < lo[a] || o[a] > hi[a]) return -1.0;
      continue;
    }
    double t0 = (lo[a] - o[a]) / d[a], t1 = (hi[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  return t_near <= t_far && t_near > 0.0 ? t_near : -1.0;
}

SurfaceMaterial material(double radar_reflectivity, double roughness) {
  return {"test", 0.5, radar_reflectivity, roughness};
}

TEST(SceneRayCaster, BoxHitsMatchTheSlabMethod) {
  SceneMesh mesh;
  const std::uint32_t m = mesh.add_material(material(0.8, 0.3));
  mesh.add_box(10.0, 2.0, 0.0, {1.5, 0.5}, -1.0, 3.0, m);
  const SceneRayCaster caster(mesh);
  const Eigen::Vector3d lo(8.5, 1.5, -1.0), hi(11.5, 2.5, 3.0), origin(0.0, 0.0, 1.0);
  int hits = 0;
  for (int i = 0; i < 400; ++i) {
    const double azimuth = deg_to_rad(-10.0 + 0.1 * i), elevation = deg_to_rad(-8.0 + 0.04 * i);
    const Eigen::Vector3d d(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                            std::sin(elevation));
    const double expected = slab_distance(origin, d, lo, hi);
    RayHit hit;
    const bool found = caster.cast(origin, d, 100.0, hit);
    if (expected < 0.0) {
      EXPECT_FALSE(found) << i;
      continue;
    }
    ASSERT_TRUE(found) << i;
    ++hits;
    EXPECT_NEAR(hit.range_m, expected, 1e-4) << i;
    EXPECT_NEAR(hit.cos_incidence, -hit.normal.dot(d), 1e-9);
    EXPECT_GT(hit.cos_incidence, 0.0);
    EXPECT_EQ(hit.material->radar_reflectivity, 0.8);
  }
  EXPECT_GT(hits, 50);
  RayHit hit;
  EXPECT_FALSE(caster.cast(origin, Eigen::Vector3d(-1.0, 0.0, 0.0), 100.0, hit));
  EXPECT_FALSE(
      caster.cast(origin, Eigen::Vector3d(1.0, 0.2, 0.0).normalized(), 5.0, hit));  // beyond max range
}

TEST(Terrain, HeightsCurbsAndTheVehicleOnASlope) {
  TerrainOptions options;
  options.grade_max = 0.01;
  options.grade_period_m = 1000.0;
  const Terrain terrain(options);
  // The curb: the pavement stands curb_height above the road's edge.
  EXPECT_NEAR(terrain.height_m(100.0, options.road_half_width_m) -
                  terrain.height_m(100.0, options.road_half_width_m - 1e-9),
              options.curb_height_m, 1e-6);
  EXPECT_NEAR(terrain.height_m(0.0, 1.0) - terrain.height_m(0.0, 0.0), -options.crown_slope, 1e-12);
  // Where the grade is largest (x = period / 4) the vehicle on the centre line pitches by it.
  const Eigen::Isometry3d T = terrain.vehicle_pose(250.0, 0.0, 0.0);
  EXPECT_NEAR(T.linear().col(0).z(), std::sin(std::atan(0.01)), 1e-6);
  EXPECT_NEAR(T.linear().col(1).z(), 0.0, 1e-9);  // the crown is symmetric: no roll on the centre line
  EXPECT_NEAR((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(T.translation().z(), terrain.height_m(250.0, 0.0), 1e-12);
}

TEST(Terrain, MeshFollowsTheHeightFunction) {
  const Terrain terrain{TerrainOptions{}};
  SceneMesh mesh;
  const std::uint32_t road = mesh.add_material(material(0.05, 0.8)),
                      verge = mesh.add_material(material(0.1, 0.8));
  mesh.add_terrain(terrain, -20.0, 40.0, 20.0, 2.0, road, verge);
  const SceneRayCaster caster(mesh);
  for (double y : {-12.0, -4.6, -4.4, -1.0, 0.0, 0.5, 3.0, 4.49, 4.51, 9.0}) {
    for (double x : {-5.0, 0.0, 1.3, 17.0}) {
      RayHit hit;
      ASSERT_TRUE(caster.cast({x, y, 10.0}, {0.0, 0.0, -1.0}, 50.0, hit)) << x << ' ' << y;
      // Straight down: the mesh interpolates the height linearly between samples 2 m apart, so
      // it matches the (smooth, gently curved) height to millimetres.
      EXPECT_NEAR(10.0 - hit.range_m, terrain.height_m(x, y), 2e-3) << x << ' ' << y;
      EXPECT_EQ(hit.material->radar_reflectivity, std::abs(y) < 4.5 ? 0.05 : 0.1) << y;
    }
  }
}

TEST(Presets, EveryCompiledInPresetLoadsAndBuildsItsWorld) {
  int scenes = 0, lidars = 0, radars = 0;
  for (const auto& [path, text] : embedded_presets()) {
    const std::string stem = std::filesystem::path(path).stem().string();
    if (path.rfind("scenes/", 0) == 0) {
      const ScenePreset preset = load_scene_preset(stem);
      EXPECT_EQ(preset.name, stem);
      const SimulatedWorld world = make_world(preset, 100.0, 3);
      EXPECT_GT(world.mesh.triangles().size(), 1000u) << stem;
      ++scenes;
    } else if (text.find("\"type\": \"lidar\"") != std::string::npos) {
      EXPECT_GE(load_lidar_model(stem).elevations_deg.size(), 16u) << stem;
      ++lidars;
    } else {
      EXPECT_GE(load_radar_model(stem).bins, 500) << stem;  // RADIATE's CTS350-X: 576
      ++radars;
    }
  }
  EXPECT_EQ(scenes, 4);
  EXPECT_EQ(lidars, 2);
  EXPECT_EQ(radars, 3);
  EXPECT_EQ(load_lidar_model("velodyne-hdl32e", 8).elevations_deg.size(), 8u);
}

TEST(Presets, BadFilesGiveOneLineNamingTheFileAndTheProblem) {
  const std::string dir = test::scratch_dir("presets");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string truncated = write("truncated.json", "{\"name\": \"x\", \"layout\": \"street\", \"mater");
  EXPECT_NE(message([&] { load_scene_preset(truncated); }).find("truncated.json"), std::string::npos);
  const std::string layout =
      write("layout.json", R"({"name": "x", "layout": "moon", "materials": {}, "ranges": {}})");
  EXPECT_NE(message([&] { load_scene_preset(layout); }).find("unknown layout 'moon'"), std::string::npos);
  const std::string sparse =
      write("sparse.json",
            R"({"name": "x", "layout": "street", "materials": {"road": {}, "verge": {}}, "ranges": {}})");
  const std::string missing = message([&] { make_world(load_scene_preset(sparse), 50.0, 1); });
  EXPECT_NE(missing.find("sparse.json"), std::string::npos) << missing;
  EXPECT_NE(missing.find("no range"), std::string::npos) << missing;
  const std::string radar_as_lidar =
      write("radar.json", embedded_presets().at("sensors/navtech-cts350x.json"));
  EXPECT_NE(message([&] { load_lidar_model(radar_as_lidar); }).find("not a lidar model"), std::string::npos);
  EXPECT_NE(message([&] { load_scene_preset("mars"); }).find("unknown scene 'mars'"), std::string::npos);
  EXPECT_NE(
      message([&] { load_radar_model(dir + "/absent.json"); }).find("absent.json: no such radar model file"),
      std::string::npos);
  const std::string bad_shape = write(
      "shape.json",
      R"({"type": "radar", "name": "r", "rows": 400, "bins": 100, "resolution_m": 0.05, "beam": {"elevation_shape": "cone"}})");
  EXPECT_NE(
      message([&] { load_radar_model(bad_shape); }).find("elevation_shape must be gaussian, flat or sinc2"),
      std::string::npos);
  const std::string bad_tilt = write(
      "tilt.json",
      R"({"type": "radar", "name": "r", "rows": 400, "bins": 100, "resolution_m": 0.05, "beam": {"tilt_deg": 9}})");
  EXPECT_NE(message([&] { load_radar_model(bad_tilt); }).find("tilt_deg"), std::string::npos);
  const std::string bad_rows =
      write("rows.json", R"({"type": "radar", "name": "r", "rows": 399, "bins": 100, "resolution_m": 0.05})");
  EXPECT_NE(message([&] { load_radar_model(bad_rows); }).find("rows must divide"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(RadarBeam, EveryLobeShapeIsHalfPowerAtItsHalfWidth) {
  RadarBeam beam;
  beam.elevation_fwhm_deg = 2.0;
  beam.elevation_shape = ElevationShape::kGaussian;
  EXPECT_NEAR(elevation_lobe(beam, 1.0), 0.5, 1e-12);
  EXPECT_NEAR(elevation_lobe(beam, 0.0), 1.0, 1e-12);
  beam.elevation_shape = ElevationShape::kSinc2;
  EXPECT_NEAR(elevation_lobe(beam, 1.0), 0.5, 1e-4);
  EXPECT_NEAR(elevation_lobe(beam, -1.0), 0.5, 1e-4);
  EXPECT_NEAR(elevation_lobe(beam, 2.0 * 3.14159265 / (2.0 * 1.39156)), 0.0, 1e-9);  // the first null
  beam.elevation_shape = ElevationShape::kFlat;
  EXPECT_EQ(elevation_lobe(beam, 0.99), 1.0);
  EXPECT_EQ(elevation_lobe(beam, 1.01), 0.0);
}

TEST(RadarBeam, VariantsAreSeededAndStayInTheFamily) {
  const RadarModel base = load_radar_model("navtech-cir304h");
  const RadarVariantRanges ranges;
  int shapes[3] = {0, 0, 0};
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const RadarModel m = radar_variant(base, seed, ranges);
    const RadarModel again = radar_variant(base, seed, ranges);
    EXPECT_EQ(describe_radar_beam(m), describe_radar_beam(again));
    ++shapes[static_cast<int>(m.beam.elevation_shape)];
    EXPECT_GE(m.beam.elevation_fwhm_deg, ranges.fwhm_min_deg);
    EXPECT_LE(m.beam.elevation_fwhm_deg, ranges.fwhm_max_deg);
    EXPECT_LE(std::abs(m.beam.tilt_deg), ranges.tilt_max_deg);
    ASSERT_EQ(m.beam.elevation_sidelobe_offsets_deg.size(), 1u);
    EXPECT_GE(m.beam.elevation_sidelobe_offsets_deg[0], ranges.sidelobe_min_deg);
    EXPECT_LE(m.beam.elevation_sidelobe_level_db, ranges.sidelobe_max_db);
    EXPECT_GE(m.beam.elevation_sidelobe_level_db, ranges.sidelobe_min_db);
    // The lobe is sampled out past its 3 dB points.
    EXPECT_GE(m.beam.elevation_offsets_deg.back(), m.beam.elevation_fwhm_deg);
    EXPECT_EQ(m.rows, base.rows);
    EXPECT_EQ(m.range.resolution_m, base.range.resolution_m);
  }
  for (int count : shapes) EXPECT_GT(count, 5);
  EXPECT_NE(describe_radar_beam(radar_variant(base, 1)), describe_radar_beam(radar_variant(base, 2)));
}

RadarModel quiet_radar() {
  RadarModel model = load_radar_model("navtech-cts350x");
  model.power.speckle = false;
  return model;
}

PoseAtTime fixed_pose(const Eigen::Isometry3d& T) {
  return [T](std::int64_t) { return T; };
}

// The radar frame of the simulator: x forward, z down, 1.9 m above the ground.
Eigen::Isometry3d radar_at_height() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rot_x(kPi);
  T.translation() = Eigen::Vector3d(0.0, 0.0, 1.9);
  return T;
}

int brightest_bin(const RadarSweep& sweep, int row) {
  const std::uint8_t* p = sweep.power.data() + static_cast<std::size_t>(row) * sweep.num_bins;
  return static_cast<int>(std::max_element(p, p + sweep.num_bins) - p);
}

TEST(RadarSimulation, AWallAppearsAtItsRangeBinAndNoiseStaysBelowTheThreshold) {
  SceneMesh mesh;
  const std::uint32_t wall = mesh.add_material(material(0.9, 0.3));
  mesh.add_box(30.0, 0.0, 0.0, {0.1, 20.0}, 0.0, 10.0, wall);  // its face at x = 29.9 m
  const SceneRayCaster caster(mesh);
  const RadarModel model = quiet_radar();
  const RadarSweep sweep = simulate_radar_sweep(caster, fixed_pose(radar_at_height()), model, 1'000'000, 7);
  // The row looking along +x: encoder angle near 0 (the start reading centres it half a row on).
  int facing = 0;
  for (int row = 0; row < sweep.num_rows; ++row)
    if (std::abs(std::remainder(sweep.encoder_angle_rad[row] + kPi / model.rows, 2.0 * kPi)) <
        std::abs(std::remainder(sweep.encoder_angle_rad[facing] + kPi / model.rows, 2.0 * kPi)))
      facing = row;
  const double range_of_brightest = model.range.range_of_bin_m(brightest_bin(sweep, facing));
  EXPECT_NEAR(range_of_brightest, 29.9, model.range.resolution_m);
  EXPECT_GT(sweep.power[static_cast<std::size_t>(facing) * sweep.num_bins + brightest_bin(sweep, facing)],
            80);
  // Looking away from the wall only noise: the 8-bit noise floor stays below V_th = 50.
  const int away = (facing + sweep.num_rows / 2) % sweep.num_rows;
  const std::uint8_t* p = sweep.power.data() + static_cast<std::size_t>(away) * sweep.num_bins;
  EXPECT_LT(*std::max_element(p, p + sweep.num_bins), 50);
  // Rows 0.9 deg apart, timestamps as the sensor writes them.
  EXPECT_EQ(sweep.row_time_us[1] - sweep.row_time_us[0], 625);
}

TEST(RadarSimulation, SameSweepWhateverTheThreadCount) {
  const ScenePreset preset = load_scene_preset("urban");
  const SimulatedWorld world = make_world(preset, 40.0, 11);
  const SceneRayCaster caster(world.mesh);
  RadarModel model = load_radar_model("navtech-cir304h");
  model.power.multipath = true;
  Eigen::Isometry3d T = radar_at_height();
  T.translation().x() = 10.0;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const RadarSweep one = simulate_radar_sweep(caster, fixed_pose(T), model, 5'000'000, 3);
  const LidarScan scan_one =
      simulate_lidar_scan(caster, fixed_pose(T), load_lidar_model("velodyne-hdl32e"), 5'000'000, 3);
  omp_set_num_threads(2);
  const RadarSweep two = simulate_radar_sweep(caster, fixed_pose(T), model, 5'000'000, 3);
  const LidarScan scan_two =
      simulate_lidar_scan(caster, fixed_pose(T), load_lidar_model("velodyne-hdl32e"), 5'000'000, 3);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.power, two.power);
  EXPECT_EQ(scan_one.x_m, scan_two.x_m);
  EXPECT_EQ(scan_one.intensity, scan_two.intensity);
  EXPECT_GT(scan_one.x_m.size(), 10000u);
}

TEST(RadarSimulation, MultipathPutsAGhostBehindASmoothWall) {
  // A smooth wall at 45 deg ahead bounces the beam sideways onto a second wall 15 m away: the
  // ghost appears in the same row at the path's length, 20 + 15 m, only with multipath on.
  SceneMesh mesh;
  const std::uint32_t mirror = mesh.add_material(material(1.0, 0.0)),
                      target = mesh.add_material(material(1.0, 1.0));
  mesh.add_box(20.0, 0.0, kPi / 4, {0.05, 3.0}, 0.0, 10.0, mirror);
  mesh.add_box(20.0, -15.1, 0.0, {10.0, 0.1}, 0.0, 10.0, target);  // the bounce turns to -y
  const SceneRayCaster caster(mesh);
  RadarModel model = quiet_radar();
  model.max_range_m = 60.0;
  const RadarSweep plain = simulate_radar_sweep(caster, fixed_pose(radar_at_height()), model, 1'000'000, 7);
  model.power.multipath = true;
  const RadarSweep ghosted = simulate_radar_sweep(caster, fixed_pose(radar_at_height()), model, 1'000'000, 7);
  // The row along +x is row 0 (encoder 13 of 5600, read as its start).
  const int ghost_bin = static_cast<int>(
      std::lround((20.0 - 0.05 + 15.0 - model.range.offset_m) / model.range.resolution_m - 0.5));
  const auto at = [&](const RadarSweep& s, int bin) { return s.power[static_cast<std::size_t>(bin)]; };
  std::uint8_t plain_max = 0, ghost_max = 0;
  for (int bin = ghost_bin - 5; bin <= ghost_bin + 5; ++bin) {
    plain_max = std::max(plain_max, at(plain, bin));
    ghost_max = std::max(ghost_max, at(ghosted, bin));
  }
  EXPECT_LT(plain_max, 50);
  EXPECT_GT(ghost_max, 50);
}

TEST(LidarSimulation, PointsLieOnTheSurfacesTheyHit) {
  SceneMesh mesh;
  const std::uint32_t m = mesh.add_material(material(0.8, 0.3));
  mesh.add_box(0.0, 8.0, 0.0, {30.0, 0.2}, -2.0, 6.0, m);  // a wall along x, its face at y = 7.8
  const SceneRayCaster caster(mesh);
  LidarModel model = load_lidar_model("velodyne-hdl32e");
  model.range_noise_m = 0.0;
  model.dropout_probability = 0.0;
  model.grazing_dropout = 0.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rot_x(kPi);  // z down, as the HDL-32E's frame in ORR
  T.translation() = Eigen::Vector3d(0.0, 0.0, 2.0);
  const LidarScan scan = simulate_lidar_scan(caster, fixed_pose(T), model, 1'000'000, 1);
  ASSERT_GT(scan.x_m.size(), 1000u);
  for (std::size_t i = 0; i < scan.x_m.size(); ++i) {
    const Eigen::Vector3d world = T * Eigen::Vector3d(scan.x_m[i], scan.y_m[i], scan.z_m[i]);
    ASSERT_NEAR(world.y(), 7.8, 2e-3) << i;
    ASSERT_LE(std::abs(scan.point_time_s[i]), 0.5 / model.rate_hz + 1e-6);
  }
}

}  // namespace
}  // namespace liraco
