#pragma once
// The echo objective: how well the radar image is predicted from the LiDAR's surfaces seen
// through a smooth elevation beam (docs/design.md, "Height refinement").
//
// Each LiDAR point stands for the surface patch it samples (its range squared times its ring's
// elevation spacing), and returns radar power in proportion to that area times the beam's power
// pattern at its elevation in the radar frame. Per radar cell (a row by `bins_per_cell` range
// bins) the predicted power is the sum over the points in it; the objective is the Pearson
// correlation between log(1 + predicted / a point's median area at that range) and the image's pixels (mean
// over the cell's bins), formed per unit (azimuth sector x range band, pooled over sweeps) so that the
// receiver's range-dependent gain, its log compression and the scene's overall reflectivity do not enter, and
// averaged over the units weighted by their predicted signal (the sum of that logarithm).
//
// The hard band of phi / coverage counts what lies within +-0.9 deg and nothing beyond, so the
// radar's real elevation tails pull their height parameters towards object tops; here every
// point contributes as the beam weighs it, and the objective is smooth in roll, pitch and t_z.
// A constant tilt of the antenna in its housing (a cone, not a plane) still moves t_z by the
// scoring range times the tilt: no stationary scene separates the two. A sweep with ego-motion
// is scored with each point moved, by the sweep's constant twist, from its firing time to the
// time of the row that sees it.
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "liraco/cost/prepared_frame.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/motion/planar_motion.hpp"

namespace liraco {

struct EchoBeam {
  double fwhm_deg = 1.8;  // the elevation pattern's 3 dB width (real Navtech units: 1.4-2.4 deg)
  double tilt_deg = 0.0;  // its centre above the radar's plane (elevation up is -z in the radar frame)
  bool flat = false;      // a box of that width instead of a Gaussian
  std::string name() const;
};

struct EchoOptions {
  static constexpr int kMaxBinsPerCell = 64;
  EchoBeam beam;
  int bins_per_cell = 8;      // range bins merged per cell: the radar's range spread, the LiDAR's sampling
  double max_range_m = 60.0;  // cells beyond are left out
  double band_m = 10.0;       // range bands: the receiver's gain changes with range
  int sectors = 16;           // azimuth sectors: the units the uncertainty resamples
  int num_threads = 0;        // 0: OpenMP's default
  void validate() const;      // throws std::invalid_argument naming the option
};

// One stationary sweep's image in cells and its LiDAR points with their surface weights.
struct EchoFrame {
  std::vector<float> x_m, y_m, z_m, area;  // LiDAR frame; area: range^2 x the ring's spacing
  int rows = 0, cells = 0;
  double first_azimuth_rad = 0.0, azimuth_step_rad = 0.0;
  RangeReading range;
  double inverse_resolution = 0.0;  // 1 / range.resolution_m
  int bins_per_cell = 1;
  // The cells scored: past the dataset's minimum range, within max_range_m.
  int first_cell = 0, last_cell = -1;
  std::vector<int> band_of_cell;  // per scored cell, from first_cell
  int bands = 0;
  std::vector<double> band_scale;  // per band: the median area of its points
  std::vector<float> observed;     // rows x cells, mean pixel
  // A moving sweep: its planar twist, each point's firing time and each row's, from the first
  // row [s]. A point is scored where the radar was when the row that looks at it fired.
  bool moving = false;
  PlanarTwist twist;
  std::vector<float> time_s, row_time_s;
};

// Sums for a Pearson correlation; they add over sweeps.
struct EchoMoments {
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  void add(double x, double y);
  void add(const EchoMoments& other);
  double correlation() const;  // 0 when either side is constant
};

// Per azimuth sector: the units' correlations times their weights, and the weights.
struct EchoSums {
  std::vector<double> weighted, weight;
  double objective() const;  // sum of weighted / sum of weight
  // Each sector's share linearised about `reference` (the ratio's numerator less the objective
  // there times its denominator, over that denominator): the shares' gradients there sum to
  // the objective's, as the normalised cost's frame shares do (cost_value.hpp).
  std::vector<double> linearised_shares(const EchoSums& reference) const;
};

class EchoCorrelation {
 public:
  // The dataset's frames, each sweep with its LiDAR scans cropped and ground-removed as `lidar`
  // says. Sweeps whose rows are not a regular azimuth grid are left out (`skipped`).
  static EchoCorrelation build(const Dataset& dataset, const LidarPreprocessOptions& lidar,
                               const EchoOptions& options);

  // The objective at T_radar_lidar: the signal-weighted mean of the units' correlations.
  double evaluate(const Eigen::Isometry3d& T_radar_lidar) const;
  // Per azimuth sector (pooled over frames and bands): the units the uncertainty resamples.
  EchoSums sums(const Eigen::Isometry3d& T_radar_lidar) const;
  EchoCorrelation with_beam(const EchoBeam& beam) const;

  const EchoOptions& options() const { return options_; }
  std::size_t frames() const { return frames_ ? frames_->size() : 0; }
  std::size_t skipped() const { return skipped_; }
  std::size_t point_count() const;

 private:
  // The frame's cells' moments per unit (sector x band, sector-major).
  std::vector<EchoMoments> unit_moments(const EchoFrame& frame, const Eigen::Isometry3d& T_radar_lidar) const;

  EchoOptions options_;
  std::shared_ptr<const std::vector<EchoFrame>> frames_;
  std::size_t skipped_ = 0;
  int bands_ = 0;  // the most any frame has
};

}  // namespace liraco
