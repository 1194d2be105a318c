#include "liraco/search/ring_spacing.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace liraco {
namespace {

constexpr double kMinRangeM = 5.0;       // nearer, the lasers' offsets from the centre blur the rings
constexpr double kMarginDeg = 3.0;       // the neighbours of the scoring rings are sought this far out
constexpr double kBinDeg = 0.02;
constexpr double kOccupiedShare = 0.1;   // of the 90th-percentile bin: a bin on a ring

double elevation_deg(float x, float y, float z) {
  return std::atan2(static_cast<double>(z), std::hypot(static_cast<double>(x), static_cast<double>(y))) * 57.29577951308232;
}

double percentile(std::vector<double> values, double share) {
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(share * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

// The count-weighted centres of the runs of occupied bins.
std::vector<double> ring_centres_deg(const std::vector<double>& counts, double low_deg) {
  std::vector<double> nonzero;
  for (double c : counts)
    if (c > 0.0) nonzero.push_back(c);
  if (nonzero.empty()) return {};
  const double occupied = kOccupiedShare * percentile(nonzero, 0.9);
  std::vector<double> centres;
  double sum = 0.0, weighted = 0.0;
  for (std::size_t b = 0; b <= counts.size(); ++b) {
    if (b < counts.size() && counts[b] >= occupied) {
      sum += counts[b];
      weighted += counts[b] * (low_deg + (static_cast<double>(b) + 0.5) * kBinDeg);
    } else if (sum > 0.0) {
      centres.push_back(weighted / sum);
      sum = weighted = 0.0;
    }
  }
  return centres;
}

}  // namespace

ScoringPoints scoring_points(const CostFunction& cost, const Eigen::Isometry3d& T_radar_lidar) {
  ScoringPoints out;
  for (const PreparedFrame& frame : cost.frames()) {
    const std::vector<Containment> found = locate_points(frame, T_radar_lidar);
    for (std::size_t i = 0; i < found.size(); ++i) {
      if (!(found[i].weight > 0.0f)) continue;
      const Eigen::Vector3d p = frame.radar_point(i, T_radar_lidar);
      out.weighted_range_m += found[i].weight * std::hypot(p.x(), p.y());
      out.weight += found[i].weight;
      if (std::hypot(frame.x_m[i], frame.y_m[i]) >= kMinRangeM)
        out.elevation_deg.push_back(elevation_deg(frame.x_m[i], frame.y_m[i], frame.z_m[i]));
    }
  }
  return out;
}

double lidar_ring_spacing_deg(const CostFunction& cost, const Eigen::Isometry3d& T_radar_lidar) {
  return lidar_ring_spacing_deg(cost, scoring_points(cost, T_radar_lidar));
}

double lidar_ring_spacing_deg(const CostFunction& cost, const ScoringPoints& points) {
  const std::vector<double>& scoring = points.elevation_deg;
  if (scoring.size() < 2) return 0.0;
  const double scoring_low = percentile(scoring, 0.05) - kBinDeg, scoring_high = percentile(scoring, 0.95) + kBinDeg;
  const double low = scoring_low - kMarginDeg, high = scoring_high + kMarginDeg;
  std::vector<double> counts(static_cast<std::size_t>(std::ceil((high - low) / kBinDeg)), 0.0);
  for (const PreparedFrame& frame : cost.frames())
    for (std::size_t i = 0; i < frame.size(); ++i) {
      if (std::hypot(frame.x_m[i], frame.y_m[i]) < kMinRangeM) continue;
      const double e = elevation_deg(frame.x_m[i], frame.y_m[i], frame.z_m[i]);
      if (e >= low && e < high) counts[std::min(counts.size() - 1, static_cast<std::size_t>((e - low) / kBinDeg))] += 1.0;
    }
  const std::vector<double> centres = ring_centres_deg(counts, low);
  if (centres.size() < 2) return 0.0;
  // The gaps beside the rings that score: a LiDAR dense near the horizon is sparse further out.
  const auto scores = [&](double centre) { return centre >= scoring_low && centre <= scoring_high; };
  std::vector<double> gaps;
  for (std::size_t r = 1; r < centres.size(); ++r)
    if (scores(centres[r - 1]) || scores(centres[r])) gaps.push_back(centres[r] - centres[r - 1]);
  return gaps.empty() ? 0.0 : percentile(gaps, 0.5);
}

}  // namespace liraco
