#include "liraco/baseline/baseline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "liraco/baseline/image_registration.hpp"
#include "liraco/geometry/rotation.hpp"

namespace liraco {
namespace {

BevImage frame_lidar_bev(const Frame& frame, const Eigen::Isometry3d& T, const BaselineOptions& options) {
  BevImage sum = lidar_bev(frame.lidar_scans.front(), T, options.grid, options.band_m);
  for (std::size_t s = 1; s < frame.lidar_scans.size(); ++s) {
    const BevImage more = lidar_bev(frame.lidar_scans[s], T, options.grid, options.band_m);
    for (std::size_t i = 0; i < sum.pixels.size(); ++i) sum.pixels[i] += more.pixels[i];
  }
  return sum;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// [Rz(angle) | (dx, dy, 0)] * T: the image methods' correction, in the radar frame.
Eigen::Isometry3d corrected(const Eigen::Isometry3d& T, double angle_rad, double dx_m, double dy_m) {
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
  correction.linear() = rot_z(angle_rad);
  correction.translation() = Eigen::Vector3d(dx_m, dy_m, 0.0);
  return correction * T;
}

Eigen::Isometry3d image_method(BaselineMethod method, const std::vector<Frame>& frames,
                               const Eigen::Isometry3d& T, const BaselineOptions& options, double& score) {
  std::vector<BevImage> radar, lidar;
  for (const Frame& frame : frames) {
    radar.push_back(radar_bev(frame.radar, options.grid, options.v_threshold, options.min_range_m));
    lidar.push_back(frame_lidar_bev(frame, T, options));
  }
  const double res = options.grid.resolution_m;
  if (method == BaselineMethod::kTemplateMatching) {
    const ImageShift shift =
        template_matching_shift(radar, lidar, static_cast<int>(std::ceil(options.max_shift_m / res)));
    score = shift.score;
    return corrected(T, 0.0, shift.rows * res, shift.columns * res);
  }
  // Fourier-Mellin per frame, the median of the frames' answers.
  std::vector<double> angles, dx, dy, scores;
  for (std::size_t k = 0; k < radar.size(); ++k) {
    const ImageRotation found = fourier_mellin(radar[k], lidar[k]);
    angles.push_back(found.angle_rad);
    scores.push_back(found.shift.score);
    // The image turns about its centre, the radar's origin: the shift is the translation's.
    dx.push_back(found.shift.rows * res);
    dy.push_back(found.shift.columns * res);
  }
  score = median(scores);
  return corrected(T, median(angles), median(dx), median(dy));
}

}  // namespace

BaselineMethod baseline_method_from_name(const std::string& name) {
  if (name == "icp") return BaselineMethod::kIcp;
  if (name == "icp-plane") return BaselineMethod::kIcpPlane;
  if (name == "tm") return BaselineMethod::kTemplateMatching;
  if (name == "fmt") return BaselineMethod::kFourierMellin;
  throw std::invalid_argument("unknown baseline '" + name + "' (expected icp, icp-plane, tm or fmt)");
}

const char* baseline_method_name(BaselineMethod method) {
  switch (method) {
    case BaselineMethod::kIcp:
      return "icp";
    case BaselineMethod::kIcpPlane:
      return "icp-plane";
    case BaselineMethod::kTemplateMatching:
      return "tm";
    case BaselineMethod::kFourierMellin:
      return "fmt";
  }
  return "?";
}

std::array<bool, 6> baseline_estimates(BaselineMethod method) {
  switch (method) {
    case BaselineMethod::kTemplateMatching:
      return {false, false, false, true, true, false};
    case BaselineMethod::kFourierMellin:
      return {false, false, true, true, true, false};
    default:
      return {true, true, true, true, true, true};
  }
}

BaselineResult run_baseline(BaselineMethod method, const std::vector<Frame>& frames,
                            const MountRotation& mount, const Xi& initial, const BaselineOptions& options) {
  if (frames.empty()) throw std::invalid_argument("a baseline needs at least one frame");
  const auto started = std::chrono::steady_clock::now();
  BaselineResult result;
  result.method = method;
  result.initial = initial;
  result.estimated = baseline_estimates(method);
  const Eigen::Isometry3d T0 = T_from_xi(initial, mount);
  Eigen::Isometry3d T = T0;
  if (method == BaselineMethod::kIcp || method == BaselineMethod::kIcpPlane) {
    IcpOptions icp = options.icp;
    icp.point_to_plane = method == BaselineMethod::kIcpPlane;
    icp.v_threshold = options.v_threshold;
    icp.min_range_m = options.min_range_m;
    const IcpResult found = icp_radar_to_lidar(frames, T0, icp);
    T = found.T_radar_lidar;
    result.score = found.rms_m;
    result.iterations = found.iterations;
  } else {
    T = image_method(method, frames, T0, options, result.score);
    result.iterations = 1;
  }
  result.xi = xi_from_T(T, mount);
  for (int k = 0; k < 6; ++k)
    if (!result.estimated[k]) result.xi[k] = initial[k];
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace liraco
