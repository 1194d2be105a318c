#include "liraco/synth/synthetic_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "liraco/geometry/rotation.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/lidar_bin.hpp"
#include "liraco/io/radar_png.hpp"
#include "liraco/motion/planar_motion.hpp"
#include "liraco/util/seeded_random.hpp"

namespace fs = std::filesystem;

namespace liraco {
namespace {

constexpr std::int64_t kBoreasEpochUs = 1606400000LL * 1000000LL;  // 2020-11-26: CIR304-H era
constexpr std::int64_t kOrrEpochUs = 1547131046LL * 1000000LL;

Eigen::Vector3d beam_direction(double elevation_rad, double azimuth_rad, bool z_down) {
  const double c = std::cos(elevation_rad);
  return {c * std::cos(azimuth_rad), c * std::sin(azimuth_rad), (z_down ? -1.0 : 1.0) * std::sin(elevation_rad)};
}

std::uint8_t radar_power(const RayHit& hit, double beam_weight) {
  const double power = 40.0 + 215.0 * hit.radar_reflectivity * std::sqrt(hit.cos_incidence) * beam_weight;
  return static_cast<std::uint8_t>(std::clamp(power, 0.0, 255.0));
}

void deposit(RadarSweep& sweep, int row, int bin, std::uint8_t power) {
  if (bin < 0 || bin >= sweep.num_bins) return;
  std::uint8_t& cell = sweep.power[static_cast<std::size_t>(row) * sweep.num_bins + bin];
  cell = std::max(cell, power);
}

}  // namespace

LidarModel hdl32e_model() {
  LidarModel model;
  model.name = "HDL-32E";
  for (int b = 0; b < 32; ++b) model.elevations_deg.push_back(-30.67 + b * (41.34 / 31.0));
  model.azimuth_step_deg = 0.33;  // ~1090 firings per turn at 20 Hz: the real sample has ~21k points
  model.rate_hz = 20.0;
  model.max_range_m = 100.0;
  model.z_down = true;
  return model;
}

LidarModel alpha_prime_model(int beams, bool uniform) {
  LidarModel model;
  model.name = uniform ? "Alpha-Prime-uniform" : "Alpha-Prime";
  // Dense near the horizon: a warped uniform s in (-1, 1), scaled by 25 below and 15 above.
  for (int b = 0; b < beams; ++b) {
    if (uniform) {
      model.elevations_deg.push_back(-25.0 + 40.0 * (b + 0.5) / beams);
      continue;
    }
    const double s = -1.0 + 2.0 * (b + 0.5) / beams;
    const double warped = 0.5 * s + 0.5 * s * s * s;  // slope 0.5 at 0: twice as dense there
    model.elevations_deg.push_back(warped >= 0.0 ? 15.0 * warped : 25.0 * warped);
  }
  model.azimuth_step_deg = 0.2;
  model.rate_hz = 10.0;
  return model;
}

RadarModel cir304h_model() { return RadarModel{}; }

RadarModel cts350x_model() {
  RadarModel model;
  model.bins = 3768;
  model.range = {0.0432, -0.31, 0.5};  // as the loader reads ORR by default (docs/accuracy.md)
  model.azimuth_reading = AzimuthReading::kStart;
  model.first_encoder_count = 13;
  model.flag = 255;
  return model;
}

LidarScan simulate_lidar_scan(const BoxScene& scene, const PoseAtTime& T_world_lidar_at, const LidarModel& model,
                              std::int64_t time_us, std::uint64_t seed) {
  const int columns = static_cast<int>(std::lround(360.0 / model.azimuth_step_deg));
  const int beams = static_cast<int>(model.elevations_deg.size());
  std::vector<LidarScan> per_column(columns);
#pragma omp parallel for schedule(static)
  for (int c = 0; c < columns; ++c) {
    SeededRandom random(seed * 1000003ULL + static_cast<std::uint64_t>(c));
    const double azimuth = deg_to_rad(c * model.azimuth_step_deg) - kPi;
    const float column_time_s = static_cast<float>((azimuth + kPi) / (2.0 * kPi * model.rate_hz) - 0.5 / model.rate_hz);
    const Eigen::Isometry3d T_world_lidar = T_world_lidar_at(time_us + static_cast<std::int64_t>(std::llround(column_time_s * 1e6)));
    LidarScan& out = per_column[c];
    for (int b = 0; b < beams; ++b) {
      const Eigen::Vector3d d_lidar = beam_direction(deg_to_rad(model.elevations_deg[b]), azimuth, model.z_down);
      RayHit hit;
      if (!cast_ray(scene, T_world_lidar.translation(), T_world_lidar.linear() * d_lidar, model.max_range_m, hit))
        continue;
      if (random.uniform01() < model.dropout_probability * (1.0 + hit.range_m / model.max_range_m)) continue;
      const double range = hit.range_m + model.range_noise_m * random.normal();
      out.x_m.push_back(static_cast<float>(range * d_lidar.x()));
      out.y_m.push_back(static_cast<float>(range * d_lidar.y()));
      out.z_m.push_back(static_cast<float>(range * d_lidar.z()));
      out.intensity.push_back(static_cast<float>(100.0 * hit.lidar_reflectivity * hit.cos_incidence));
      out.ring.push_back(static_cast<std::uint16_t>(b));
      out.point_time_s.push_back(column_time_s);
    }
  }
  LidarScan scan;
  scan.time_us = time_us;
  for (const LidarScan& column : per_column) {
    scan.x_m.insert(scan.x_m.end(), column.x_m.begin(), column.x_m.end());
    scan.y_m.insert(scan.y_m.end(), column.y_m.begin(), column.y_m.end());
    scan.z_m.insert(scan.z_m.end(), column.z_m.begin(), column.z_m.end());
    scan.intensity.insert(scan.intensity.end(), column.intensity.begin(), column.intensity.end());
    scan.ring.insert(scan.ring.end(), column.ring.begin(), column.ring.end());
    scan.point_time_s.insert(scan.point_time_s.end(), column.point_time_s.begin(), column.point_time_s.end());
  }
  return scan;
}

RadarSweep simulate_radar_sweep(const BoxScene& scene, const PoseAtTime& T_world_radar_at, const RadarModel& model,
                                std::int64_t first_row_time_us, std::uint64_t seed) {
  RadarSweep sweep;
  sweep.num_rows = model.rows;
  sweep.num_bins = model.bins;
  sweep.range = model.range;
  sweep.power.resize(static_cast<std::size_t>(model.rows) * model.bins);
  SeededRandom noise(seed);
  for (auto& p : sweep.power) p = static_cast<std::uint8_t>(noise.below(36));  // noise floor below V_th
  const int step = sweep.encoder_size / model.rows;
  const double row_period_us = 1e6 / (model.rate_hz * model.rows);
  for (int row = 0; row < model.rows; ++row) {
    const int count = (model.first_encoder_count + row * step) % sweep.encoder_size;
    sweep.encoder_count.push_back(static_cast<std::uint16_t>(count));
    sweep.encoder_angle_rad.push_back(count * 2.0 * kPi / sweep.encoder_size);
    sweep.row_time_us.push_back(first_row_time_us + static_cast<std::int64_t>(std::llround(row * row_period_us)));
    sweep.row_flag.push_back(model.flag);
    sweep.row_valid.push_back(true);
    const Eigen::Isometry3d T_world_radar = T_world_radar_at(sweep.row_time_us.back());
    const double centre_rad = sweep.encoder_angle_rad[row] +
                              (model.azimuth_reading == AzimuthReading::kStart ? kPi / model.rows : 0.0);
    for (double da : {-0.3, 0.0, 0.3}) {
      for (double el : {-0.75, -0.25, 0.25, 0.75}) {
        const double weight = (da == 0.0 ? 1.0 : 0.8) * (std::abs(el) < 0.5 ? 1.0 : 0.8);
        const Eigen::Vector3d d = beam_direction(deg_to_rad(el), centre_rad + deg_to_rad(da), false);
        RayHit hit;
        if (!cast_ray(scene, T_world_radar.translation(), T_world_radar.linear() * d, model.max_range_m, hit)) continue;
        const int bin = static_cast<int>(std::lround((hit.range_m - model.range.offset_m) / model.range.resolution_m -
                                                     model.range.bin_centre_fraction));
        const std::uint8_t power = radar_power(hit, weight);
        deposit(sweep, row, bin, power);
        deposit(sweep, row, bin - 1, static_cast<std::uint8_t>(power * 0.7));
        deposit(sweep, row, bin + 1, static_cast<std::uint8_t>(power * 0.7));
      }
    }
  }
  return sweep;
}

namespace {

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

std::vector<Stop> stationary_stops(const SyntheticDatasetOptions& options, std::int64_t epoch_us) {
  SeededRandom random(options.seed ^ 0x5eedULL);
  std::vector<Stop> stops;
  for (int k = 0; k < options.frames; ++k) {
    const double heading = deg_to_rad(random.uniform(-4.0, 4.0));
    stops.push_back({planar_pose(k * options.frame_spacing_m, random.uniform(-0.8, 0.8), heading),
                     epoch_us + static_cast<std::int64_t>(k) * 10'000'000LL});
  }
  return stops;
}

// `count` beams spread evenly over the model's, the top one always kept.
std::vector<double> every_nth_beam(const std::vector<double>& elevations_deg, int count) {
  if (count >= static_cast<int>(elevations_deg.size())) return elevations_deg;
  std::vector<double> kept;
  const double stride = static_cast<double>(elevations_deg.size()) / count;
  for (int k = 0; k < count; ++k)
    kept.push_back(elevations_deg[elevations_deg.size() - 1 - static_cast<std::size_t>(k * stride)]);
  std::reverse(kept.begin(), kept.end());
  return kept;
}

void write_text(const fs::path& path, const std::string& text) { write_file_atomically(path.string(), text); }

}  // namespace

namespace {

struct Writer {
  bool orr;
  fs::path root, radar_dir, lidar_dir;
  std::ostringstream radar_stamps, lidar_stamps, motion;

  void radar(const RadarSweep& sweep, std::int64_t name_us) {
    write_oxford_radar_png((radar_dir / (std::to_string(name_us) + ".png")).string(), sweep);
    radar_stamps << name_us << " 1\n";
  }
  void lidar(const LidarScan& scan) {
    write_lidar_bin((lidar_dir / (std::to_string(scan.time_us) + ".bin")).string(), scan,
                    orr ? LidarBinLayout::kOrrPlanar : LidarBinLayout::kBoreas6);
    lidar_stamps << scan.time_us << " 1\n";
  }
  // The sweep's motion: ORR, its pose in the previous sweep's radar frame; Boreas, the ENU
  // pose and velocity of the vehicle at the sweep's file time, with angvel_z the body rate about
  // the radar's own z axis, which points down (a left turn is negative).
  void ego_motion(std::int64_t name_us, std::int64_t middle_us, const Eigen::Isometry3d& T_world_vehicle,
                  const Eigen::Isometry3d& T_previous_now_radar, double speed_mps, double yaw_rate_radps) {
    if (orr) {
      const RollPitchYaw rpy = rpy_from_rotation(T_previous_now_radar.linear());
      const Eigen::Vector3d t = T_previous_now_radar.translation();
      motion << middle_us << ',' << middle_us - 250000 << ',' << t.x() << ',' << t.y() << ',' << t.z() << ','
             << rpy.roll_rad << ',' << rpy.pitch_rad << ',' << rpy.yaw_rad << ',' << name_us << ',' << name_us - 250000 << '\n';
    } else {
      const double heading = rpy_from_rotation(T_world_vehicle.linear()).yaw_rad;
      const Eigen::Vector3d p = T_world_vehicle.translation();
      motion << name_us << ',' << p.x() << ',' << p.y() << ",0," << speed_mps * std::cos(heading) << ','
             << speed_mps * std::sin(heading) << ",0,0,0," << heading << ',' << -yaw_rate_radps << ",0,0\n";
    }
  }
};

}  // namespace

Eigen::Isometry3d write_synthetic_dataset(const std::string& out_dir, const SyntheticDatasetOptions& options) {
  const bool orr = options.layout == DatasetLayout::kOrr;
  const MountRotation mount = mount_from_name(orr ? "rz180" : "rx180");
  const Eigen::Isometry3d T_radar_lidar = T_from_xi(options.truth_xi, mount);
  const double route_m = options.driving ? options.speed_mps * options.frames * 0.25 + 20.0 : options.frames * options.frame_spacing_m;
  const BoxScene scene = make_box_scene(options.scene, route_m, options.seed);
  LidarModel lidar = orr ? hdl32e_model() : alpha_prime_model(options.lidar_beams > 0 ? options.lidar_beams : 128,
                                                                   options.lidar_uniform_beams);
  if (orr && options.lidar_beams > 0) lidar.elevations_deg = every_nth_beam(lidar.elevations_deg, options.lidar_beams);
  if (options.lidar_azimuth_step_deg > 0.0) lidar.azimuth_step_deg = options.lidar_azimuth_step_deg;
  const RadarModel radar = orr ? cts350x_model() : cir304h_model();
  Writer out{orr, fs::path(out_dir), fs::path(out_dir) / "radar", fs::path(out_dir) / (orr ? "velodyne_left" : "lidar"), {}, {}, {}};
  fs::create_directories(out.radar_dir);
  fs::create_directories(out.lidar_dir);
  out.motion << (orr ? "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,destination_radar_timestamp\n"
                     : "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,angvel_z,angvel_y,angvel_x\n");
  const std::int64_t epoch_us = orr ? kOrrEpochUs : kBoreasEpochUs;
  const Eigen::Isometry3d T_vehicle_radar = vehicle_to_radar();
  if (!options.driving) {
    const std::vector<Stop> stops = stationary_stops(options, epoch_us);
    for (std::size_t k = 0; k < stops.size(); ++k) {
      const Eigen::Isometry3d T_world_radar = stops[k].T_world_vehicle * T_vehicle_radar;
      const PoseAtTime radar_at = [&](std::int64_t) { return T_world_radar; };
      const PoseAtTime lidar_at = [&](std::int64_t) { return T_world_radar * T_radar_lidar; };
      const RadarSweep sweep = simulate_radar_sweep(scene, radar_at, radar, stops[k].first_row_time_us, options.seed + 17 * k);
      const std::int64_t middle_us = (sweep.row_time_us.front() + sweep.row_time_us.back()) / 2;
      const std::int64_t name_us = orr ? sweep.row_time_us.front() : middle_us;
      out.radar(sweep, name_us);
      out.lidar(simulate_lidar_scan(scene, lidar_at, lidar, middle_us, options.seed + 31 * k));
      out.ego_motion(name_us, middle_us, stops[k].T_world_vehicle, Eigen::Isometry3d::Identity(), 0.0, 0.0);
    }
  } else {
    const PoseAtTime radar_at = [&](std::int64_t t) { return driving_vehicle_pose(options, epoch_us, t) * T_vehicle_radar; };
    const PoseAtTime lidar_at = [&](std::int64_t t) { return radar_at(t) * T_radar_lidar; };
    std::int64_t previous_middle_us = epoch_us - 125000;
    for (int k = 0; k < options.frames; ++k) {
      const RadarSweep sweep = simulate_radar_sweep(scene, radar_at, radar, epoch_us + k * 250000LL, options.seed + 17 * static_cast<std::uint64_t>(k));
      const std::int64_t middle_us = (sweep.row_time_us.front() + sweep.row_time_us.back()) / 2;
      const std::int64_t name_us = orr ? sweep.row_time_us.front() : middle_us;
      out.radar(sweep, name_us);
      out.ego_motion(name_us, middle_us, driving_vehicle_pose(options, epoch_us, middle_us),
                     radar_at(previous_middle_us).inverse() * radar_at(middle_us), options.speed_mps,
                     driving_yaw_rate_radps(options, static_cast<double>(middle_us - epoch_us) * 1e-6));
      previous_middle_us = middle_us;
    }
    const std::int64_t scan_period_us = static_cast<std::int64_t>(std::llround(1e6 / lidar.rate_hz));
    for (std::int64_t t = epoch_us; t <= epoch_us + options.frames * 250000LL; t += scan_period_us)
      out.lidar(simulate_lidar_scan(scene, lidar_at, lidar, t, options.seed + 31 * static_cast<std::uint64_t>(t / scan_period_us)));
  }
  const fs::path& root = out.root;
  if (orr) {
    fs::create_directories(root / "extrinsics");
    fs::create_directories(root / "gt");
    write_text(root / "radar.timestamps", out.radar_stamps.str());
    write_text(root / "velodyne_left.timestamps", out.lidar_stamps.str());
    write_text(root / "extrinsics" / "radar.txt", "0 0 0 0 0 0\n");
    write_text(root / "extrinsics" / "velodyne_left.txt", format_orr_extrinsic(T_radar_lidar));
    write_text(root / "gt" / "radar_odometry.csv", out.motion.str());
  } else {
    fs::create_directories(root / "calib");
    fs::create_directories(root / "applanix");
    write_boreas_transform((root / "calib" / "T_radar_lidar.txt").string(), T_radar_lidar);
    write_text(root / "applanix" / "radar_poses.csv", out.motion.str());
  }
  return T_radar_lidar;
}

}  // namespace liraco
