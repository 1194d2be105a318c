#include "liraco/lidar/ground_removal.hpp"

#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "liraco/geometry/rotation.hpp"
#include "liraco/util/seeded_random.hpp"

namespace liraco {
namespace {

std::vector<Eigen::Vector3d> fit_candidates(const LidarScan& scan, const GroundRemovalOptions& options) {
  std::vector<std::size_t> eligible;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double r = std::hypot(scan.x_m[i], scan.y_m[i]);
    if (r >= options.fit_min_range_m && r <= options.fit_max_range_m) eligible.push_back(i);
  }
  const std::size_t stride = std::max<std::size_t>(1, eligible.size() / static_cast<std::size_t>(options.max_fit_points));
  std::vector<Eigen::Vector3d> points;
  for (std::size_t k = 0; k < eligible.size(); k += stride) {
    const std::size_t i = eligible[k];
    points.emplace_back(scan.x_m[i], scan.y_m[i], scan.z_m[i]);
  }
  return points;
}

// Plane through three points with its normal turned towards the sensor (origin).
// Planes nearer the sensor than min_height_m are rejected: a dense ring of beams near 0 deg
// elevation is itself a flat disc of points through the sensor.
std::optional<GroundPlane> plane_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const Eigen::Vector3d& c, double min_cos_tilt, double min_height_m) {
  Eigen::Vector3d normal = (b - a).cross(c - a);
  const double norm = normal.norm();
  if (norm < 1e-9) return std::nullopt;
  normal /= norm;
  if (std::abs(normal.z()) < min_cos_tilt) return std::nullopt;
  GroundPlane plane;
  plane.offset_m = -normal.dot(a);
  if (plane.offset_m < 0.0) {
    normal = -normal;
    plane.offset_m = -plane.offset_m;
  }
  if (plane.offset_m < min_height_m) return std::nullopt;
  plane.normal = normal;
  return plane;
}

std::size_t count_inliers(const GroundPlane& plane, const std::vector<Eigen::Vector3d>& points, double band) {
  std::size_t count = 0;
  for (const auto& p : points) count += std::abs(plane.normal.dot(p) + plane.offset_m) < band ? 1 : 0;
  return count;
}

GroundPlane refine(const GroundPlane& plane, const std::vector<Eigen::Vector3d>& points, double band) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<const Eigen::Vector3d*> inliers;
  for (const auto& p : points)
    if (std::abs(plane.normal.dot(p) + plane.offset_m) < band) inliers.push_back(&p);
  if (inliers.size() < 3) return plane;
  for (const auto* p : inliers) mean += *p;
  mean /= static_cast<double>(inliers.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto* p : inliers) scatter += (*p - mean) * (*p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  GroundPlane refined = plane;
  refined.normal = solver.eigenvectors().col(0);
  if (refined.normal.dot(plane.normal) < 0.0) refined.normal = -refined.normal;
  refined.offset_m = -refined.normal.dot(mean);
  refined.inliers = inliers.size();
  return refined;
}

}  // namespace

std::optional<GroundPlane> fit_ground_plane(const LidarScan& scan, const GroundRemovalOptions& options) {
  const std::vector<Eigen::Vector3d> points = fit_candidates(scan, options);
  if (points.size() < 3) return std::nullopt;
  const double min_cos_tilt = std::cos(deg_to_rad(options.max_tilt_deg));
  SeededRandom random(options.seed);
  std::optional<GroundPlane> best;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    const auto& a = points[random.below(points.size())];
    const auto& b = points[random.below(points.size())];
    const auto& c = points[random.below(points.size())];
    auto plane = plane_through(a, b, c, min_cos_tilt, options.min_sensor_height_m);
    if (!plane) continue;
    plane->inliers = count_inliers(*plane, points, options.inlier_distance_m);
    if (!best || plane->inliers > best->inliers) best = plane;
  }
  if (!best) return std::nullopt;
  return refine(*best, points, options.inlier_distance_m);
}

std::size_t remove_ground(LidarScan& scan, const GroundRemovalOptions& options) {
  if (!options.enabled || scan.empty()) return 0;
  const auto plane = fit_ground_plane(scan, options);
  if (!plane) return 0;
  // Two axes in the plane, for the cells.
  const Eigen::Vector3d n = plane->normal;
  const Eigen::Vector3d u = (std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(n).normalized();
  const Eigen::Vector3d v = n.cross(u);
  const auto cell_of = [&](const Eigen::Vector3d& p) {
    const auto a = static_cast<std::int64_t>(std::floor(u.dot(p) / options.local_cell_m));
    const auto b = static_cast<std::int64_t>(std::floor(v.dot(p) / options.local_cell_m));
    return (a << 32) ^ (b & 0xffffffffLL);
  };
  std::vector<double> height(scan.size());
  std::vector<std::int64_t> cell(scan.size());
  std::unordered_map<std::int64_t, double> floor_m;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d p(scan.x_m[i], scan.y_m[i], scan.z_m[i]);
    height[i] = n.dot(p) + plane->offset_m;
    cell[i] = cell_of(p);
    const auto [it, inserted] = floor_m.try_emplace(cell[i], height[i]);
    if (!inserted) it->second = std::min(it->second, height[i]);
  }
  std::vector<bool> keep(scan.size());
  std::size_t removed = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double local = floor_m[cell[i]];
    const double ground = std::abs(local) <= options.max_local_step_m ? local : 0.0;
    keep[i] = height[i] >= ground + options.clearance_m;
    removed += keep[i] ? 0 : 1;
  }
  scan.keep_if(keep);
  return removed;
}

}  // namespace liraco
