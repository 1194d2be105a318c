#include "liraco/baseline/icp.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>
#include <nanoflann.hpp>

namespace liraco {
namespace {

// nanoflann's dataset adaptor over a scan's structure-of-arrays.
struct ScanCloud {
  const LidarScan& scan;
  std::size_t kdtree_get_point_count() const { return scan.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return dim == 0 ? scan.x_m[i] : dim == 1 ? scan.y_m[i] : scan.z_m[i];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, ScanCloud>, ScanCloud, 3>;

struct FrameCloud {
  const LidarScan* scan;
  std::unique_ptr<ScanCloud> cloud;
  std::unique_ptr<KdTree> tree;
  std::vector<Eigen::Vector3d> normals;  // point-to-plane only
  std::vector<Eigen::Vector3d> radar;
};

Eigen::Vector3d point_of(const LidarScan& scan, std::size_t i) {
  return {scan.x_m[i], scan.y_m[i], scan.z_m[i]};
}

std::vector<Eigen::Vector3d> local_normals(const LidarScan& scan, const KdTree& tree, int neighbours) {
  std::vector<Eigen::Vector3d> normals(scan.size(), Eigen::Vector3d::UnitZ());
  std::vector<std::uint32_t> index(static_cast<std::size_t>(neighbours));
  std::vector<float> distance(static_cast<std::size_t>(neighbours));
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float query[3] = {scan.x_m[i], scan.y_m[i], scan.z_m[i]};
    const std::size_t found =
        tree.knnSearch(query, static_cast<std::size_t>(neighbours), index.data(), distance.data());
    if (found < 3) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < found; ++k) mean += point_of(scan, index[k]);
    mean /= static_cast<double>(found);
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < found; ++k) {
      const Eigen::Vector3d d = point_of(scan, index[k]) - mean;
      covariance += d * d.transpose();
    }
    normals[i] = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors().col(0);
  }
  return normals;
}

struct Pair {
  Eigen::Vector3d lidar, radar, normal;  // lidar point and normal in the LiDAR frame
};

std::vector<Pair> correspondences(const std::vector<FrameCloud>& clouds, const Eigen::Isometry3d& T,
                                  double max_distance_m) {
  std::vector<Pair> pairs;
  const Eigen::Isometry3d T_lidar_radar = T.inverse();
  const float max_sq = static_cast<float>(max_distance_m * max_distance_m);
  for (const FrameCloud& frame : clouds) {
    for (const Eigen::Vector3d& q : frame.radar) {
      const Eigen::Vector3f query = (T_lidar_radar * q).cast<float>();
      std::uint32_t index = 0;
      float distance_sq = 0.0f;
      if (frame.tree->knnSearch(query.data(), 1, &index, &distance_sq) == 0 || distance_sq > max_sq) continue;
      pairs.push_back({point_of(*frame.scan, index), q,
                       frame.normals.empty() ? Eigen::Vector3d::Zero() : frame.normals[index]});
    }
  }
  return pairs;
}

Eigen::Isometry3d point_to_point_step(const std::vector<Pair>& pairs) {
  Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(pairs.size())),
      to(3, static_cast<Eigen::Index>(pairs.size()));
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    from.col(static_cast<Eigen::Index>(k)) = pairs[k].lidar;
    to.col(static_cast<Eigen::Index>(k)) = pairs[k].radar;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = Eigen::umeyama(from, to, false);
  return T;
}

// One Gauss-Newton step of sum (n' . (T p - q))^2 with T <- exp(w, v) T.
Eigen::Isometry3d point_to_plane_step(const std::vector<Pair>& pairs, const Eigen::Isometry3d& T) {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
  for (const Pair& pair : pairs) {
    const Eigen::Vector3d p = T * pair.lidar, n = T.linear() * pair.normal;
    Eigen::Matrix<double, 6, 1> J;
    J << p.cross(n), n;
    const double r = n.dot(p - pair.radar);
    H += J * J.transpose();
    g += J * r;
  }
  const Eigen::Matrix<double, 6, 1> step =
      -(H + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(g);
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = step.head<3>();
  if (w.norm() > 0.0) delta.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  delta.translation() = step.tail<3>();
  return delta * T;
}

}  // namespace

std::vector<Eigen::Vector3d> radar_cell_points(const RadarSweep& sweep, const IcpOptions& options) {
  std::vector<Eigen::Vector3d> points;
  for (int row = 0; row < sweep.num_rows; ++row) {
    if (!sweep.row_valid[row]) continue;
    const double azimuth = sweep.row_centre_azimuth_rad(row);
    for (int bin = 0; bin < sweep.num_bins; ++bin) {
      if (sweep.power_at(row, bin) <= options.v_threshold) continue;
      const double range = sweep.range.range_of_bin_m(bin);
      if (range < options.min_range_m || range > options.max_range_m) continue;
      points.emplace_back(range * std::cos(azimuth), range * std::sin(azimuth), 0.0);
    }
  }
  if (static_cast<int>(points.size()) > options.max_radar_points_per_frame) {
    const std::size_t stride =
        (points.size() + options.max_radar_points_per_frame - 1) / options.max_radar_points_per_frame;
    std::vector<Eigen::Vector3d> kept;
    for (std::size_t i = 0; i < points.size(); i += stride) kept.push_back(points[i]);
    points = std::move(kept);
  }
  return points;
}

IcpResult icp_radar_to_lidar(const std::vector<Frame>& frames, const Eigen::Isometry3d& T_initial,
                             const IcpOptions& options) {
  std::vector<FrameCloud> clouds;
  for (const Frame& frame : frames)
    for (const LidarScan& scan : frame.lidar_scans) {
      FrameCloud cloud{&scan,
                       std::make_unique<ScanCloud>(ScanCloud{scan}),
                       nullptr,
                       {},
                       radar_cell_points(frame.radar, options)};
      cloud.tree = std::make_unique<KdTree>(3, *cloud.cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
      cloud.tree->buildIndex();
      if (options.point_to_plane) cloud.normals = local_normals(scan, *cloud.tree, options.normal_neighbours);
      clouds.push_back(std::move(cloud));
    }
  IcpResult result;
  result.T_radar_lidar = T_initial;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    const double share =
        options.iterations > 1 ? static_cast<double>(iteration) / (options.iterations - 1) : 1.0;
    const double max_distance =
        options.max_distance_m + share * (options.final_distance_m - options.max_distance_m);
    const std::vector<Pair> pairs = correspondences(clouds, result.T_radar_lidar, max_distance);
    result.iterations = iteration + 1;
    result.correspondences = static_cast<int>(pairs.size());
    if (pairs.size() < 6) break;
    result.T_radar_lidar = options.point_to_plane ? point_to_plane_step(pairs, result.T_radar_lidar)
                                                  : point_to_point_step(pairs);
    double sum_sq = 0.0;
    for (const Pair& pair : pairs) sum_sq += (result.T_radar_lidar * pair.lidar - pair.radar).squaredNorm();
    result.rms_m = std::sqrt(sum_sq / static_cast<double>(pairs.size()));
  }
  return result;
}

}  // namespace liraco
