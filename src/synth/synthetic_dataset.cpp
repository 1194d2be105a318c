#include "liraco/synth/synthetic_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "liraco/geometry/rotation.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/pending_output.hpp"
#include "liraco/io/bare_polar_image.hpp"
#include "liraco/io/lidar_file.hpp"
#include "liraco/io/stamp_files.hpp"
#include "liraco/io/radar_png.hpp"
#include "liraco/motion/planar_motion.hpp"
#include "liraco/synth/procedural_scene.hpp"
#include "liraco/synth/scene_ray_caster.hpp"
#include "liraco/synth/sensor_simulation.hpp"
#include "liraco/synth/sensor_variants.hpp"
#include "liraco/util/seeded_random.hpp"

namespace fs = std::filesystem;

namespace liraco {
namespace {

constexpr std::int64_t kBoreasEpochUs = 1606400000LL * 1000000LL;  // 2020-11-26: CIR304-H era
constexpr std::int64_t kOrrEpochUs = 1547131046LL * 1000000LL;

Eigen::Isometry3d vehicle_to_radar() {
  Eigen::Isometry3d T_vehicle_radar = Eigen::Isometry3d::Identity();
  T_vehicle_radar.linear() = rot_x(kPi);  // x forward, y right, z down, 1.9 m up
  T_vehicle_radar.translation() = Eigen::Vector3d(0.0, 0.0, 1.9);
  return T_vehicle_radar;
}

Eigen::Isometry3d planar_pose(double x, double y, double heading_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rot_z(heading_rad);
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

// The drive weaves along the street: constant speed, the yaw rate +-yaw_rate_degps switching
// sign every kWeaveHalfPeriodS (a whole number of sweeps, so each sweep's twist is constant),
// from a heading of -yaw_rate * kWeaveHalfPeriodS / 2, so the heading swings symmetrically about
// +x and the path stays in its lane (a constant 5 deg/s turn at 10 m/s leaves a street of
// facades 7 m off within 4 s).
constexpr double kWeaveHalfPeriodS = 2.0;

double driving_yaw_rate_radps(const SyntheticDatasetOptions& o, double t_s) {
  const auto segment = static_cast<long long>(std::floor(t_s / kWeaveHalfPeriodS));
  return (segment % 2 == 0 ? 1.0 : -1.0) * deg_to_rad(o.yaw_rate_degps);
}

Eigen::Isometry3d driving_vehicle_pose(const SyntheticDatasetOptions& o, std::int64_t start_us, std::int64_t time_us) {
  const double t = static_cast<double>(time_us - start_us) * 1e-6;
  const auto twist = [&](double t_s) {  // the vehicle's (x forward, z up) constant twist in force at t_s
    EgoMotion motion;
    motion.vx_mps = motion.speed_mps = o.speed_mps;
    motion.yaw_rate_radps = driving_yaw_rate_radps(o, t_s);
    return motion;
  };
  Eigen::Isometry3d T = planar_pose(0.0, 0.0, -0.5 * deg_to_rad(o.yaw_rate_degps) * kWeaveHalfPeriodS);
  if (t < 0.0) T = T * radar_pose_after(twist(0.0), t);  // before the start: the first arc backwards
  for (double done = 0.0; done < t;) {
    const double duration = std::min(kWeaveHalfPeriodS, t - done);
    T = T * radar_pose_after(twist(done), duration);
    done += duration;
  }
  return T;
}

struct Stop {
  Eigen::Isometry3d T_world_vehicle;
  std::int64_t first_row_time_us;
};

std::vector<Stop> stationary_stops(const SyntheticDatasetOptions& options, const Terrain& terrain, std::int64_t epoch_us) {
  SeededRandom random(options.seed ^ 0x5eedULL);
  std::vector<Stop> stops;
  for (int k = 0; k < options.frames; ++k) {
    const double heading = deg_to_rad(random.uniform(-4.0, 4.0));
    stops.push_back({terrain.vehicle_pose(k * options.frame_spacing_m, random.uniform(-0.8, 0.8), heading),
                     epoch_us + static_cast<std::int64_t>(k) * 10'000'000LL});
  }
  return stops;
}

// The planar path's pose put on the ground: the wheels follow the terrain's height and slope.
Eigen::Isometry3d on_terrain(const Terrain& terrain, const Eigen::Isometry3d& T_planar) {
  const Eigen::Vector3d p = T_planar.translation();
  return terrain.vehicle_pose(p.x(), p.y(), rpy_from_rotation(T_planar.linear()).yaw_rad);
}

void write_text(const fs::path& path, const std::string& text) { write_file_atomically(path.string(), text); }

constexpr std::int64_t kSweepPeriodUs = 250000;  // 4 Hz

// Time between the starts of kept driving sweeps: a whole number of sweep periods.
std::int64_t kept_sweep_interval_us(const SyntheticDatasetOptions& o) {
  if (!(o.drive_sweep_spacing_m > 0.0)) return kSweepPeriodUs;
  const double sweeps = std::round(o.drive_sweep_spacing_m / o.speed_mps / (1e-6 * kSweepPeriodUs));
  return kSweepPeriodUs * std::max<std::int64_t>(1, static_cast<std::int64_t>(sweeps));
}

}  // namespace

namespace {

// Writes sweeps and scans as the layout's loader reads them, every file where the description
// says it lies.
struct Writer {
  LayoutDescription layout;
  double lidar_spin_s;
  fs::path root, radar_dir, lidar_dir;
  std::ostringstream radar_stamps, lidar_stamps, motion;  // ORR .timestamps; frame stamp files
  int radar_frames = 0, lidar_frames = 0;

  Writer(LayoutDescription layout_, const fs::path& root_, double lidar_rate_hz)
      : layout(std::move(layout_)), lidar_spin_s(1.0 / lidar_rate_hz), root(root_), radar_dir(root_ / layout.radar.folder),
        lidar_dir(root_ / layout.lidar.folder) {}

  bool orr() const { return layout.name == "orr"; }
  bool has_ego_motion() const { return layout.ego_motion != EgoMotionFormat::kNone; }

  std::string file_name(std::int64_t time_us, FileTime time, int& frame, std::ostringstream& stamps,
                        const std::string& extension) const {
    if (time == FileTime::kStampFile) {
      ++frame;
      stamps << format_frame_stamp(frame, time_us);
      std::string number = std::to_string(frame);
      return std::string(number.size() < 6 ? 6 - number.size() : 0, '0') + number + extension;
    }
    if (orr()) stamps << time_us << " 1\n";
    return std::to_string(time == FileTime::kNameNanoseconds ? time_us * 1000 : time_us) + extension;
  }

  // The time a file's name states: ORR the first row, other Oxford images the middle, bare
  // images where the layout says the stamp lies.
  std::int64_t radar_name_us(const RadarSweep& sweep) const {
    const std::int64_t first = sweep.row_time_us.front(), last = sweep.row_time_us.back();
    if (orr()) return first;
    if (layout.radar.form == RadarImageForm::kOxford) return (first + last) / 2;
    return layout.radar.stamp_in_sweep == StampInSweep::kStart ? first
           : layout.radar.stamp_in_sweep == StampInSweep::kEnd ? last
                                                               : (first + last) / 2;
  }

  std::int64_t radar(const RadarSweep& sweep) {
    const std::int64_t name_us = radar_name_us(sweep);
    const fs::path path = radar_dir / file_name(name_us, layout.radar.time, radar_frames, radar_stamps, layout.radar.extension);
    if (layout.radar.form == RadarImageForm::kOxford) {
      write_oxford_radar_png(path.string(), sweep);
    } else {
      const GrayImage image = bare_image_from_sweep(sweep, layout.radar.azimuths_in_columns);
      const std::vector<std::uint8_t> bytes =
          layout.radar.extension == ".png" ? encode_gray_png(image, path.string()) : encode_gray_jpeg(image, 95, path.string());
      write_file_atomically(path.string(), std::string(bytes.begin(), bytes.end()));
    }
    return name_us;
  }

  // A simulated scan is stamped at the middle of its spin; a format without per-point times is
  // stamped where the layout says its stamps lie.
  void lidar(const LidarScan& scan) {
    const bool timed = layout.lidar.format == LidarFileFormat::kBoreas6;
    const double shift_s = timed || layout.lidar.stamp_in_spin == SpinStamp::kMiddle ? 0.0
                           : layout.lidar.stamp_in_spin == SpinStamp::kEnd           ? 0.5 * lidar_spin_s
                                                                                     : -0.5 * lidar_spin_s;
    const std::int64_t stamp_us = scan.time_us + static_cast<std::int64_t>(std::llround(shift_s * 1e6));
    const fs::path path = lidar_dir / file_name(stamp_us, layout.lidar.time, lidar_frames, lidar_stamps, layout.lidar.extension);
    write_lidar_file(path.string(), scan, layout.lidar.format);
  }

  void motion_header() {
    if (layout.ego_motion == EgoMotionFormat::kOrrRadarOdometry)
      motion << "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,destination_radar_timestamp\n";
    else if (layout.ego_motion == EgoMotionFormat::kBoreasRadarPoses)
      motion << "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,angvel_z,angvel_y,angvel_x\n";
  }

  // The sweep's motion: ORR, its pose in the previous sweep's radar frame; Boreas, the ENU
  // pose and velocity of the vehicle at the sweep's file time, with angvel_z the body rate about
  // the radar's own z axis, which points down (a left turn is negative).
  void ego_motion(std::int64_t name_us, std::int64_t middle_us, const Eigen::Isometry3d& T_world_vehicle,
                  const Eigen::Isometry3d& T_previous_now_radar, double speed_mps, double yaw_rate_radps) {
    if (layout.ego_motion == EgoMotionFormat::kOrrRadarOdometry) {
      const RollPitchYaw rpy = rpy_from_rotation(T_previous_now_radar.linear());
      const Eigen::Vector3d t = T_previous_now_radar.translation();
      motion << middle_us << ',' << middle_us - 250000 << ',' << t.x() << ',' << t.y() << ',' << t.z() << ','
             << rpy.roll_rad << ',' << rpy.pitch_rad << ',' << rpy.yaw_rad << ',' << name_us << ',' << name_us - 250000 << '\n';
    } else if (layout.ego_motion == EgoMotionFormat::kBoreasRadarPoses) {
      const RollPitchYaw rpy = rpy_from_rotation(T_world_vehicle.linear());
      const Eigen::Vector3d p = T_world_vehicle.translation();
      motion << name_us << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << speed_mps * std::cos(rpy.yaw_rad) << ','
             << speed_mps * std::sin(rpy.yaw_rad) << ",0," << rpy.roll_rad << ',' << rpy.pitch_rad << ',' << rpy.yaw_rad << ','
             << -yaw_rate_radps << ",0,0\n";
    }
  }

  void text_file(const std::string& relative, const std::string& text) const {
    const fs::path path = root / relative;
    if (path.has_parent_path()) create_output_folder(path.parent_path().string());
    write_text(path, text);
  }

  void truth_files(const Eigen::Isometry3d& T_radar_lidar, const Xi& truth_xi) const {
    if (layout.truth == TruthFormat::kOrrExtrinsics) {
      text_file(layout.truth_files[0], "0 0 0 0 0 0\n");
      text_file(layout.truth_files[1], format_orr_extrinsic(T_radar_lidar));
    } else if (layout.truth == TruthFormat::kBoreas4x4) {
      text_file(layout.truth_files[0], format_boreas_transform(T_radar_lidar));
    } else if (layout.truth == TruthFormat::kRadiateYaml) {
      text_file(layout.truth_files[0], format_radiate_calib_yaml({{truth_xi[3], truth_xi[4], truth_xi[5]},
                                                                  {truth_xi[0], truth_xi[1], truth_xi[2]}}));
    }
  }

  void finish(const Eigen::Isometry3d& T_radar_lidar, const Xi& truth_xi) {
    if (orr()) {
      write_text(root / "radar.timestamps", radar_stamps.str());
      write_text(root / (layout.lidar.folder + ".timestamps"), lidar_stamps.str());
    }
    if (layout.radar.time == FileTime::kStampFile) text_file(layout.radar.stamp_file, radar_stamps.str());
    if (layout.lidar.time == FileTime::kStampFile) text_file(layout.lidar.stamp_file, lidar_stamps.str());
    if (has_ego_motion()) text_file(layout.ego_motion_file, motion.str());
    truth_files(T_radar_lidar, truth_xi);
    if (layout.name == "described") write_text(root / "liraco.yaml", layout_yaml(layout));
  }
};

std::string simulation_record(const SyntheticDatasetOptions& options, const LidarModel& lidar, const RadarModel& radar) {
  const RadarBeam& b = radar.beam;
  nlohmann::json j;
  j["truth_xi"] = options.truth_xi;
  j["seed"] = options.seed;
  j["scene"] = options.scene;
  j["frames"] = options.frames;
  j["driving"] = options.driving;
  j["lidar"] = {{"name", lidar.name}, {"beams", lidar.elevations_deg.size()}, {"elevations_deg", lidar.elevations_deg}};
  j["radar"] = {{"name", radar.name},
                {"variant_seed", options.radar_variant_seed},
                {"description", describe_radar_beam(radar)},
                {"elevation_fwhm_deg", b.elevation_fwhm_deg},
                {"elevation_offsets_deg", b.elevation_offsets_deg},
                {"elevation_sidelobe_offsets_deg", b.elevation_sidelobe_offsets_deg},
                {"elevation_sidelobe_level_db", b.elevation_sidelobe_level_db},
                {"azimuth_fwhm_deg", b.azimuth_fwhm_deg},
                {"sidelobe_offsets_deg", b.sidelobe_offsets_deg},
                {"sidelobe_level_db", b.sidelobe_level_db},
                {"tilt_deg", b.tilt_deg},
                {"noise_pixel", radar.power.noise_pixel},
                {"range_spread", radar.power.range_spread},
                {"speckle", radar.power.speckle},
                {"multipath", radar.power.multipath}};
  return j.dump(2) + "\n";
}

// The radar model a layout's loader reads back: bare images carry no range or angle reading, so
// the model is made to follow the layout's.
RadarModel radar_model_for(const SyntheticDatasetOptions& options, const LayoutDescription& layout) {
  const bool orr = options.layout == DatasetLayout::kOrr;
  const char* own = orr ? "navtech-cts350x" : options.layout == DatasetLayout::kRadiate ? "navtech-cts350x-radiate" : "navtech-cir304h";
  RadarModel radar = load_radar_model(!options.radar_model.empty() ? options.radar_model : own);
  if (layout.radar.form == RadarImageForm::kBare) {
    if (layout.radar.resolution_m) radar.range.resolution_m = *layout.radar.resolution_m;
    radar.range.offset_m = layout.radar.range_offset_m;
    radar.range.bin_centre_fraction = layout.radar.bin_centre_fraction;
    radar.azimuth_reading = layout.radar.azimuth_reading;
    radar.first_encoder_count = static_cast<int>(std::llround(layout.radar.first_azimuth_deg / 360.0 * 5600.0)) % 5600;
    radar.rate_hz = 1.0 / layout.radar.sweep_period_s;
  }
  return radar;
}

}  // namespace

Xi default_truth_xi(DatasetLayout layout) {
  switch (layout) {
    case DatasetLayout::kOrr: return {-0.2865, 0.4584, 0.4518, 0.1034, -0.4608, 0.2819};  // the ORR SDK's
    case DatasetLayout::kRadiate: return {0.0001655, 0.000213, 0.000934, 0.6003, -0.120102, 0.250012};  // default-calib.yaml
    case DatasetLayout::kMulran: return {0.0001, 0.0003, -1.2346, 0.20447, -0.01579, 0.1653};  // its published poses
    default: return {0.0, 0.0, -2.25, 0.0, 0.0, 0.21};  // Boreas' published values
  }
}

Eigen::Isometry3d write_synthetic_dataset(const std::string& out_dir, const SyntheticDatasetOptions& options) {
  const bool orr = options.layout == DatasetLayout::kOrr;
  LidarModel lidar = load_lidar_model(
      !options.lidar_model.empty() ? options.lidar_model
      : orr || options.layout == DatasetLayout::kRadiate ? "velodyne-hdl32e" : "velodyne-alpha-prime",
      options.lidar_beams, options.lidar_uniform_beams);
  if (options.lidar_azimuth_step_deg > 0.0) lidar.azimuth_step_deg = options.lidar_azimuth_step_deg;
  Writer out(options.described ? *options.described : builtin_layout(dataset_layout_name(options.layout)),
             fs::path(out_dir), lidar.rate_hz);
  if (options.driving && !out.has_ego_motion())
    throw std::invalid_argument("a driving simulation needs a layout with ego-motion (orr, boreas, or a described one "
                                "with ego_motion); " + out.layout.name + " has none");
  const MountRotation mount = mount_from_name(out.layout.mount);
  const Eigen::Isometry3d T_radar_lidar = T_from_xi(options.truth_xi, mount);
  const std::int64_t sweep_interval_us = kept_sweep_interval_us(options);
  const double route_m = options.driving ? options.speed_mps * options.frames * 1e-6 * static_cast<double>(sweep_interval_us) + 20.0
                                         : options.frames * options.frame_spacing_m;
  RadarModel radar = radar_model_for(options, out.layout);
  if (options.driving && std::abs(radar.rate_hz * 1e-6 * kSweepPeriodUs - 1.0) > 1e-9)
    throw std::invalid_argument("a driving simulation sweeps at 4 Hz; the layout's sweep_period_s is not 0.25");
  if (options.radar_variant_seed != 0) radar = radar_variant(radar, options.radar_variant_seed);
  if (options.radar_multipath) radar.power.multipath = true;
  const SimulatedWorld world = make_world(load_scene_preset(options.scene), route_m, options.seed);
  const SceneRayCaster scene(world.mesh);
  create_output_folder(out.radar_dir.string());
  create_output_folder(out.lidar_dir.string());
  out.motion_header();
  const std::int64_t epoch_us = orr ? kOrrEpochUs : kBoreasEpochUs;
  const Eigen::Isometry3d T_vehicle_radar = vehicle_to_radar();
  if (!options.driving) {
    const std::vector<Stop> stops = stationary_stops(options, world.terrain, epoch_us);
    for (std::size_t k = 0; k < stops.size(); ++k) {
      const Eigen::Isometry3d T_world_radar = stops[k].T_world_vehicle * T_vehicle_radar;
      const PoseAtTime radar_at = [&](std::int64_t) { return T_world_radar; };
      const PoseAtTime lidar_at = [&](std::int64_t) { return T_world_radar * T_radar_lidar; };
      const RadarSweep sweep = simulate_radar_sweep(scene, radar_at, radar, stops[k].first_row_time_us, options.seed + 17 * k);
      const std::int64_t middle_us = (sweep.row_time_us.front() + sweep.row_time_us.back()) / 2;
      const std::int64_t name_us = out.radar(sweep);
      out.lidar(simulate_lidar_scan(scene, lidar_at, lidar, middle_us, options.seed + 31 * k));
      out.ego_motion(name_us, middle_us, stops[k].T_world_vehicle, Eigen::Isometry3d::Identity(), 0.0, 0.0);
    }
  } else {
    const auto vehicle_at = [&](std::int64_t t) { return on_terrain(world.terrain, driving_vehicle_pose(options, epoch_us, t)); };
    const PoseAtTime radar_at = [&](std::int64_t t) { return vehicle_at(t) * T_vehicle_radar; };
    const PoseAtTime lidar_at = [&](std::int64_t t) { return radar_at(t) * T_radar_lidar; };
    for (int k = 0; k < options.frames; ++k) {
      const RadarSweep sweep = simulate_radar_sweep(scene, radar_at, radar, epoch_us + k * sweep_interval_us,
                                                    options.seed + 17 * static_cast<std::uint64_t>(k));
      const std::int64_t middle_us = (sweep.row_time_us.front() + sweep.row_time_us.back()) / 2;
      const std::int64_t name_us = out.radar(sweep);
      out.ego_motion(name_us, middle_us, vehicle_at(middle_us),
                     radar_at(middle_us - kSweepPeriodUs).inverse() * radar_at(middle_us), options.speed_mps,
                     driving_yaw_rate_radps(options, static_cast<double>(middle_us - epoch_us) * 1e-6));
    }
    // The scans of the continuous log that overlap a kept sweep (all of them when none is dropped).
    const std::int64_t scan_period_us = static_cast<std::int64_t>(std::llround(1e6 / lidar.rate_hz));
    for (std::int64_t t = epoch_us; t <= epoch_us + (options.frames - 1) * sweep_interval_us + kSweepPeriodUs; t += scan_period_us) {
      const std::int64_t into_interval_us = (t - epoch_us) % sweep_interval_us;
      const bool near_kept_sweep = into_interval_us <= kSweepPeriodUs + scan_period_us || into_interval_us >= sweep_interval_us - scan_period_us;
      if (near_kept_sweep)
        out.lidar(simulate_lidar_scan(scene, lidar_at, lidar, t, options.seed + 31 * static_cast<std::uint64_t>(t / scan_period_us)));
    }
  }
  write_text(out.root / "simulation.json", simulation_record(options, lidar, radar));
  out.finish(T_radar_lidar, options.truth_xi);
  return T_radar_lidar;
}

}  // namespace liraco
