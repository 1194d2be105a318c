#include "liraco/cost/echo_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "liraco/cost/cost_value.hpp"
#include "liraco/geometry/rotation.hpp"
#include "liraco/util/parallel_for_each.hpp"

namespace liraco {
namespace {

// A unit with fewer cells than this is left out.
constexpr int kMinUnitCells = 20;
// Points the beam weighs less than this are not worth a cell update.
constexpr double kMinBeamGain = 1e-4;

double range_of_cell_centre_m(const RadarSweep& sweep, int cell, int bins_per_cell) {
  const double bin = cell * bins_per_cell + 0.5 * (bins_per_cell - 1);
  return sweep.range.range_of_bin_m(0) + bin * sweep.range.resolution_m;
}

std::vector<float> observed_cells(const RadarSweep& sweep, int cells, int bins_per_cell) {
  std::vector<float> observed(static_cast<std::size_t>(sweep.num_rows) * cells, 0.0f);
  for (int row = 0; row < sweep.num_rows; ++row)
    for (int cell = 0; cell < cells; ++cell) {
      const int first = cell * bins_per_cell, last = std::min(sweep.num_bins, first + bins_per_cell);
      double sum = 0.0;
      for (int bin = first; bin < last; ++bin) sum += sweep.power_at(row, bin);
      observed[static_cast<std::size_t>(row) * cells + cell] =
          static_cast<float>(sum / std::max(1, last - first));
    }
  return observed;
}

// The scans' points after cropping and ground removal, each weighing the surface it samples
// (and, on a moving sweep, with its firing time from the first row).
void append_points(const Frame& frame, const LidarPreprocessOptions& lidar, EchoFrame& out) {
  std::size_t ground_removed = 0;
  const std::int64_t first_row_us = frame.radar.row_time_us.empty() ? 0 : frame.radar.row_time_us.front();
  for (const LidarScan& source : frame.lidar_scans) {
    const LidarScan scan = preprocessed_scan(source, lidar, true, ground_removed);
    const double stamp_s = static_cast<double>(scan.time_us - first_row_us) * 1e-6;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (out.moving)
        out.time_s.push_back(
            static_cast<float>(stamp_s + (scan.point_time_s.empty() ? 0.0 : scan.point_time_s[i])));
      const double r2 = double(scan.x_m[i]) * scan.x_m[i] + double(scan.y_m[i]) * scan.y_m[i] +
                        double(scan.z_m[i]) * scan.z_m[i];
      out.x_m.push_back(scan.x_m[i]);
      out.y_m.push_back(scan.y_m[i]);
      out.z_m.push_back(scan.z_m[i]);
      out.area.push_back(static_cast<float>(r2 * scan.point_weight[i]));
    }
  }
}

// Per band, the median area of the points at those ranges (from the LiDAR, so it does not
// change with the extrinsic): the scale at which log(1 + predicted / scale) bends. A band
// without points takes the nearest band's.
std::vector<double> band_scales(const EchoFrame& frame, double band_m) {
  std::vector<std::vector<float>> areas(static_cast<std::size_t>(frame.bands));
  for (std::size_t i = 0; i < frame.x_m.size(); ++i) {
    const int band = static_cast<int>(std::hypot(frame.x_m[i], frame.y_m[i]) / band_m);
    if (band < frame.bands) areas[static_cast<std::size_t>(band)].push_back(frame.area[i]);
  }
  std::vector<double> scales(areas.size(), 0.0);
  for (std::size_t b = 0; b < areas.size(); ++b) {
    if (areas[b].empty()) continue;
    auto middle = areas[b].begin() + static_cast<long>(areas[b].size() / 2);
    std::nth_element(areas[b].begin(), middle, areas[b].end());
    scales[b] = std::max(1e-6, double(*middle));
  }
  for (std::size_t b = 0; b < scales.size(); ++b) {
    for (std::size_t d = 1; scales[b] == 0.0 && d < scales.size(); ++d) {
      if (b >= d && areas[b - d].size() > 0)
        scales[b] = scales[b - d];
      else if (b + d < scales.size() && areas[b + d].size() > 0)
        scales[b] = scales[b + d];
    }
    if (scales[b] == 0.0) scales[b] = 1.0;
  }
  return scales;
}

bool echo_frame_of(const Frame& frame, const LidarPreprocessOptions& lidar, const EchoOptions& options,
                   double min_range_m, EchoFrame& out) {
  const RadarSweep& sweep = frame.radar;
  if (sweep.num_rows < options.sectors || sweep.num_bins < options.bins_per_cell ||
      !sweep.has_regular_azimuths())
    return false;
  out.rows = sweep.num_rows;
  out.bins_per_cell = options.bins_per_cell;
  out.cells = (sweep.num_bins + options.bins_per_cell - 1) / options.bins_per_cell;
  out.first_azimuth_rad = sweep.row_centre_azimuth_rad(0);
  out.azimuth_step_rad = sweep.azimuth_spacing_rad();
  out.range = sweep.range;
  out.inverse_resolution = 1.0 / sweep.range.resolution_m;
  out.first_cell = out.cells;
  for (int cell = 0; cell < out.cells; ++cell) {
    const double r = range_of_cell_centre_m(sweep, cell, options.bins_per_cell);
    if (r < min_range_m + 0.5 || r > options.max_range_m) continue;
    out.first_cell = std::min(out.first_cell, cell);
    out.last_cell = cell;
  }
  if (out.last_cell < out.first_cell) return false;
  for (int cell = out.first_cell; cell <= out.last_cell; ++cell) {
    const int band =
        static_cast<int>(range_of_cell_centre_m(sweep, cell, options.bins_per_cell) / options.band_m);
    out.band_of_cell.push_back(band);
    out.bands = std::max(out.bands, band + 1);
  }
  out.observed = observed_cells(sweep, out.cells, options.bins_per_cell);
  const EgoMotion* motion = frame.ego_motion ? &*frame.ego_motion : nullptr;
  out.moving = motion && (motion->vx_mps != 0.0 || motion->vy_mps != 0.0 || motion->yaw_rate_radps != 0.0) &&
               sweep.row_time_us.size() == static_cast<std::size_t>(sweep.num_rows);
  if (out.moving) {
    out.twist = {motion->vx_mps, motion->vy_mps, motion->yaw_rate_radps};
    for (std::int64_t t : sweep.row_time_us)
      out.row_time_s.push_back(static_cast<float>(double(t - sweep.row_time_us.front()) * 1e-6));
  }
  append_points(frame, lidar, out);
  if (out.x_m.empty()) return false;
  out.band_scale = band_scales(out, options.band_m);
  return true;
}

double beam_gain(const EchoBeam& beam, double elevation_deg) {
  const double e = elevation_deg - beam.tilt_deg;
  if (beam.flat) return std::abs(e) <= 0.5 * beam.fwhm_deg ? 1.0 : 0.0;
  return std::exp(-4.0 * std::log(2.0) * e * e / (beam.fwhm_deg * beam.fwhm_deg));
}

int nearest_row(const EchoFrame& frame, const Eigen::Vector3d& p) {
  const double turns = (std::atan2(p.y(), p.x()) - frame.first_azimuth_rad) / frame.azimuth_step_rad;
  const int row = static_cast<int>(std::lround(turns)) % frame.rows;
  return row < 0 ? row + frame.rows : row;
}

// Point i, in the radar frame at its firing time, moved into the radar frame at the time of the
// row that looks at it (found from its direction, then once more from where it lands: the radar
// moves centimetres within a row). False for a turn beyond the twist's series.
bool seen_by_its_row(const EchoFrame& frame, std::size_t i, Eigen::Vector3d& p) {
  const Eigen::Vector3d fired = p;
  int row = nearest_row(frame, fired);
  for (int pass = 0; pass < 2; ++pass) {
    const double dt_s = double(frame.row_time_s[static_cast<std::size_t>(row)]) - frame.time_s[i];
    if (!(std::abs(frame.twist.yaw_rate_radps * dt_s) <= kMaxSeriesTurnRad)) return false;
    // p_fired = S p_row + t (S: [c -s; s c]), so p_row = S^T (p_fired - t).
    const PlanarStep step = planar_step(frame.twist, dt_s);
    const double x = fired.x() - step.tx_m, y = fired.y() - step.ty_m;
    p = Eigen::Vector3d(step.c * x + step.s * y, -step.s * x + step.c * y, fired.z());
    row = nearest_row(frame, p);
  }
  return true;
}

// The predicted power of every cell (rows x cells) at T.
std::vector<double> predicted_cells(const EchoFrame& frame, const EchoBeam& beam,
                                    const Eigen::Isometry3d& T) {
  std::vector<double> predicted(static_cast<std::size_t>(frame.rows) * frame.cells, 0.0);
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  for (std::size_t i = 0; i < frame.x_m.size(); ++i) {
    Eigen::Vector3d p = R * Eigen::Vector3d(frame.x_m[i], frame.y_m[i], frame.z_m[i]) + t;
    if (frame.moving && !seen_by_its_row(frame, i, p)) continue;
    const double r = std::hypot(p.x(), p.y());
    // The bin whose interval holds r, as the occupancy's band_sample finds it.
    const double bin = std::floor((r - frame.range.offset_m) * frame.inverse_resolution -
                                  frame.range.bin_centre_fraction + 0.5);
    if (!(bin >= 0.0)) continue;
    const int cell = static_cast<int>(bin) / frame.bins_per_cell;
    if (cell < frame.first_cell || cell > frame.last_cell) continue;
    const double gain = beam_gain(beam, rad_to_deg(std::atan2(-p.z(), r)));
    if (gain < kMinBeamGain) continue;
    const int row = nearest_row(frame, p);
    predicted[static_cast<std::size_t>(row) * frame.cells + cell] += frame.area[i] * gain;
  }
  return predicted;
}

}  // namespace

void EchoMoments::add(double x, double y) {
  n += 1;
  sx += x;
  sy += y;
  sxx += x * x;
  syy += y * y;
  sxy += x * y;
}

void EchoMoments::add(const EchoMoments& o) {
  n += o.n;
  sx += o.sx;
  sy += o.sy;
  sxx += o.sxx;
  syy += o.syy;
  sxy += o.sxy;
}

double EchoMoments::correlation() const {
  if (n < 2) return 0.0;
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n;
  return vx > 0.0 && vy > 0.0 ? (sxy - sx * sy / n) / std::sqrt(vx * vy) : 0.0;
}

std::string EchoBeam::name() const {
  std::ostringstream out;
  out << (flat ? "flat " : "Gaussian ") << fwhm_deg << " deg";
  if (tilt_deg != 0.0) out << ", tilt " << tilt_deg << " deg";
  return out.str();
}

void EchoOptions::validate() const {
  if (!(beam.fwhm_deg > 0.05 && beam.fwhm_deg <= 20.0))
    throw std::invalid_argument("echo beam width must be 0.05 to 20 deg");
  if (!(std::abs(beam.tilt_deg) <= 5.0)) throw std::invalid_argument("echo beam tilt must be within +-5 deg");
  if (bins_per_cell < 1 || bins_per_cell > kMaxBinsPerCell)
    throw std::invalid_argument("echo bins per cell must be 1 to " + std::to_string(kMaxBinsPerCell));
  if (!(max_range_m > 1.0 && max_range_m <= 1000.0))
    throw std::invalid_argument("echo maximum range must be 1 to 1000 m");
  if (!(band_m >= 1.0 && band_m <= 1000.0))
    throw std::invalid_argument("echo range band must be 1 to 1000 m");
  if (sectors < 2 || sectors > 64) throw std::invalid_argument("echo sectors must be 2 to 64");
  if (num_threads < 0 || num_threads > kMaxThreads) throw std::invalid_argument("echo threads out of range");
}

EchoCorrelation EchoCorrelation::build(const Dataset& dataset, const LidarPreprocessOptions& lidar,
                                       const EchoOptions& options) {
  options.validate();
  EchoCorrelation out;
  out.options_ = options;
  std::vector<EchoFrame> frames(dataset.frames.size());
  std::vector<char> kept(dataset.frames.size(), 0);
  parallel_for_each(dataset.frames.size(), options.num_threads, [&](std::size_t k) {
    const Frame frame = dataset.frames_deferred ? read_frame(dataset, k) : dataset.frames[k];
    kept[k] = echo_frame_of(frame, lidar, options, dataset.radar_min_range_m, frames[k]) ? 1 : 0;
  });
  auto held = std::make_shared<std::vector<EchoFrame>>();
  for (std::size_t k = 0; k < frames.size(); ++k)
    if (kept[k])
      held->push_back(std::move(frames[k]));
    else
      ++out.skipped_;
  for (const EchoFrame& frame : *held) out.bands_ = std::max(out.bands_, frame.bands);
  out.frames_ = std::move(held);
  return out;
}

std::vector<EchoMoments> EchoCorrelation::unit_moments(const EchoFrame& frame,
                                                       const Eigen::Isometry3d& T) const {
  const std::vector<double> predicted = predicted_cells(frame, options_.beam, T);
  const std::vector<double>& scales = frame.band_scale;
  const int sectors = options_.sectors;
  std::vector<EchoMoments> units(static_cast<std::size_t>(sectors * bands_));
  for (int row = 0; row < frame.rows; ++row) {
    const int sector = row * sectors / frame.rows;
    for (int cell = frame.first_cell; cell <= frame.last_cell; ++cell) {
      const int band = frame.band_of_cell[cell - frame.first_cell];
      const double scale = scales[static_cast<std::size_t>(band)];
      const std::size_t at = static_cast<std::size_t>(row) * frame.cells + cell;
      units[static_cast<std::size_t>(sector * bands_ + band)].add(std::log1p(predicted[at] / scale),
                                                                  frame.observed[at]);
    }
  }
  return units;
}

EchoSums EchoCorrelation::sums(const Eigen::Isometry3d& T) const {
  const std::vector<EchoFrame>& frames = *frames_;
  std::vector<std::vector<EchoMoments>> per_frame(frames.size());
  parallel_for_each(frames.size(), options_.num_threads,
                    [&](std::size_t k) { per_frame[k] = unit_moments(frames[k], T); });
  // Moments add over sweeps: each unit pools every sweep's cells (in frame order, so any
  // number of threads gives the same sums).
  std::vector<EchoMoments> units(static_cast<std::size_t>(options_.sectors * bands_));
  for (const std::vector<EchoMoments>& frame_units : per_frame)
    for (std::size_t u = 0; u < units.size(); ++u) units[u].add(frame_units[u]);
  // A unit weighs its predicted signal (the sum of its cells' log(1 + predicted / scale)), which
  // grows from 0 as points enter the beam: a unit the LiDAR puts nothing into says nothing, and
  // none enters or leaves the mean with a jump.
  EchoSums out;
  out.weighted.assign(static_cast<std::size_t>(options_.sectors), 0.0);
  out.weight.assign(static_cast<std::size_t>(options_.sectors), 0.0);
  for (std::size_t u = 0; u < units.size(); ++u) {
    if (units[u].n < kMinUnitCells) continue;
    const std::size_t sector = u / static_cast<std::size_t>(bands_);
    out.weighted[sector] += units[u].correlation() * units[u].sx;
    out.weight[sector] += units[u].sx;
  }
  return out;
}

double EchoSums::objective() const {
  double n = 0.0, d = 0.0;
  for (std::size_t s = 0; s < weighted.size(); ++s) {
    n += weighted[s];
    d += weight[s];
  }
  return d > 0.0 ? n / d : 0.0;
}

std::vector<double> EchoSums::linearised_shares(const EchoSums& reference) const {
  const double objective = reference.objective();
  double d = 0.0;
  for (double w : reference.weight) d += w;
  std::vector<double> shares(weighted.size(), 0.0);
  if (d <= 0.0) return shares;
  for (std::size_t s = 0; s < shares.size(); ++s) shares[s] = (weighted[s] - objective * weight[s]) / d;
  return shares;
}

double EchoCorrelation::evaluate(const Eigen::Isometry3d& T) const { return sums(T).objective(); }

EchoCorrelation EchoCorrelation::with_beam(const EchoBeam& beam) const {
  EchoCorrelation copy = *this;
  copy.options_.beam = beam;
  copy.options_.validate();
  return copy;
}

std::size_t EchoCorrelation::point_count() const {
  std::size_t n = 0;
  for (const EchoFrame& frame : *frames_) n += frame.x_m.size();
  return n;
}

}  // namespace liraco
