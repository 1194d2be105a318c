#pragma once
// A simulated rig (radar and LiDAR placed by a ground-truth extrinsic) in a procedural scene,
// stationary or driving, written in a real on-disk layout (ORR, Boreas, RADIATE, MulRan, bare
// polar images) so that the very same loaders read it.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "liraco/geometry/extrinsic.hpp"
#include "liraco/io/dataset.hpp"

namespace liraco {

struct SyntheticDatasetOptions {
  DatasetLayout layout = DatasetLayout::kBoreas;  // the rig: its sensors, and its layout unless described
  std::optional<LayoutDescription> described;  // written in this layout instead (with its liraco.yaml)
  std::string scene = "urban";  // a preset of data/scenes or a .json file
  std::string lidar_model;  // a preset of data/sensors or a .json file; empty: the rig's own
  std::string radar_model;  // (ORR: velodyne-hdl32e, navtech-cts350x; Boreas: velodyne-alpha-prime, navtech-cir304h)
  bool radar_multipath = false;  // ghosts behind smooth surfaces, whatever the model says
  std::uint64_t radar_variant_seed = 0;  // not 0: the radar model's beam and power drawn by radar_variant()
  int frames = 8;
  Xi truth_xi{0.0, 0.0, -2.25, 0.0, 0.0, 0.21};  // around the layout's mount (default_truth_xi)
  double frame_spacing_m = 12.0;  // stationary frames along the route
  int lidar_beams = 0;  // 0: the model's own
  bool lidar_uniform_beams = false;  // the model's beams evenly spaced over its span
  double lidar_azimuth_step_deg = 0.0;  // 0: the model's own
  std::uint64_t seed = 1;
  // Continuous driving (back-to-back sweeps at 4 Hz, LiDAR scans at its rate) when set;
  // otherwise stationary frames at distinct places along the route.
  bool driving = false;
  double speed_mps = 10.0;
  double yaw_rate_degps = 0.0;  // its magnitude: the sign switches every 2 s, weaving along the street
  // Driving: keep one sweep (and the LiDAR scans around it) per this much of the route, rounded
  // to a whole number of sweep periods -- a long log thinned so that a few sweeps cover as much
  // street as stationary frames do. 0: every sweep.
  double drive_sweep_spacing_m = 0.0;
};

// The published extrinsic of each layout's rig, as xi around its mount (the simulator's default).
Xi default_truth_xi(DatasetLayout layout);

// Driving needs a layout with ego-motion (ORR, Boreas). Writes the dataset with ego-motion in the layout's own files, and simulation.json: the truth,
// the seed and the sensor models as simulated (a study reads what each variant was). Returns the ground-truth
// T_radar_lidar. Throws std::invalid_argument naming a preset file that cannot be used.
Eigen::Isometry3d write_synthetic_dataset(const std::string& out_dir, const SyntheticDatasetOptions& options);

}  // namespace liraco
