#pragma once
// The overlay file calibrate writes beside its result (docs/hdf5-schema.md, "Overlay file"):
// one frame's radar sweep and preprocessed LiDAR points with the initial, estimated and true
// extrinsics, so analysis/overlay.py can draw them without reading the dataset again.
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "liraco/cost/prepared_frame.hpp"
#include "liraco/data/radar_sweep.hpp"

namespace liraco {

struct OverlayExtrinsics {
  Eigen::Isometry3d initial;
  Eigen::Isometry3d estimate;
  std::optional<Eigen::Isometry3d> truth;
};

void write_overlay_file(const std::string& path, const RadarSweep& sweep, const PreparedFrame& frame,
                        const OccupancyOptions& occupancy, const OverlayExtrinsics& extrinsics);

}  // namespace liraco
