#include "liraco/cost/cost_function.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>

#include "liraco/index/polar_index.hpp"

namespace liraco {
namespace {

constexpr std::size_t kBlockPoints = 4096;

constexpr std::size_t kChunkPoints = 256;

struct PrefilterTransform {
  float r[9];
  float t[3];
  float tan2_widened;
};

// Conservative float pre-test of the height band |z| <= r tan(dB_V/2): it keeps every point
// the exact double test keeps (the band is widened well beyond float rounding) and lets the
// compiler vectorise the 95% of points that are far from the radar plane.
__attribute__((target_clones("avx2", "default"))) void prefilter_band(
    const float* x, const float* y, const float* z, std::size_t n, const PrefilterTransform& T,
    std::uint8_t* maybe_in_band) {
  for (std::size_t i = 0; i < n; ++i) {
    const float px = T.r[0] * x[i] + T.r[1] * y[i] + T.r[2] * z[i] + T.t[0];
    const float py = T.r[3] * x[i] + T.r[4] * y[i] + T.r[5] * z[i] + T.t[1];
    const float pz = T.r[6] * x[i] + T.r[7] * y[i] + T.r[8] * z[i] + T.t[2];
    maybe_in_band[i] = pz * pz <= (px * px + py * py) * T.tan2_widened + 1e-4f;
  }
}

PrefilterTransform prefilter_transform(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double tan_half) {
  PrefilterTransform T{};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) T.r[3 * row + col] = static_cast<float>(R(row, col));
    T.t[row] = static_cast<float>(t[row]);
  }
  T.tan2_widened = static_cast<float>(tan_half * tan_half * 1.01);
  return T;
}

template <typename Index>
CostValue accumulate(const PreparedFrame& frame, const Index& index, std::size_t begin, std::size_t end,
                     const Eigen::Matrix3d& R, const Eigen::Vector3d& t, Restrainer restrainer) {
  const OccupancyGrid& grid = *frame.grid;
  const PrefilterTransform T = prefilter_transform(R, t, grid.tan_half_vertical);
  CostValue sum;
  std::uint8_t maybe_in_band[kChunkPoints];
  for (std::size_t chunk = begin; chunk < end; chunk += kChunkPoints) {
    const std::size_t n = std::min(kChunkPoints, end - chunk);
    prefilter_band(&frame.x_m[chunk], &frame.y_m[chunk], &frame.z_m[chunk], n, T, maybe_in_band);
    for (std::size_t j = 0; j < n; ++j) {
      if (!maybe_in_band[j]) continue;
      const std::size_t i = chunk + j;
      const double px = frame.x_m[i], py = frame.y_m[i], pz = frame.z_m[i];
      const double x = R(0, 0) * px + R(0, 1) * py + R(0, 2) * pz + t.x();
      const double y = R(1, 0) * px + R(1, 1) * py + R(1, 2) * pz + t.y();
      const double z = R(2, 0) * px + R(2, 1) * py + R(2, 2) * pz + t.z();
      const BandSample sample = band_sample(grid, x, y, z);
      if (!sample.in_band) continue;
      const double h = restrainer_value(restrainer, sample.z_m, sample.half_height_m);
      sum.band_weight += h;
      ++sum.band_points;
      const Containment contained = index.locate(x, y, z, sample);
      if (contained.weight == 0.0f) continue;
      sum.phi += h * contained.weight;
      ++sum.contained_points;
    }
  }
  return sum;
}

}  // namespace

void CostValue::add(const CostValue& other) {
  phi += other.phi;
  band_weight += other.band_weight;
  contained_points += other.contained_points;
  band_points += other.band_points;
}

CostFunction::CostFunction(std::vector<PreparedFrame> frames, CostOptions options)
    : frames_(std::move(frames)), options_(options) {
  for (std::size_t f = 0; f < frames_.size(); ++f)
    for (std::size_t begin = 0; begin < frames_[f].size(); begin += kBlockPoints)
      blocks_.push_back({f, begin, std::min(frames_[f].size(), begin + kBlockPoints)});
}

std::size_t CostFunction::point_count() const {
  std::size_t n = 0;
  for (const auto& frame : frames_) n += frame.size();
  return n;
}

CostValue CostFunction::evaluate_block(const Block& block, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) const {
  const PreparedFrame& frame = frames_[block.frame];
  if (const auto* polar = dynamic_cast<const PolarIndex*>(frame.index.get()))
    return accumulate(frame, *polar, block.begin, block.end, R, t, options_.restrainer);
  return accumulate(frame, *frame.index, block.begin, block.end, R, t, options_.restrainer);
}

CostValue CostFunction::evaluate(const Eigen::Isometry3d& T_radar_lidar) const {
  ++evaluations_;
  const Eigen::Matrix3d R = T_radar_lidar.linear();
  const Eigen::Vector3d t = T_radar_lidar.translation();
  std::vector<CostValue> partial(blocks_.size());
  const int threads = options_.num_threads > 0 ? options_.num_threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(blocks_.size()); ++b)
    partial[b] = evaluate_block(blocks_[b], R, t);
  CostValue total;
  for (const CostValue& value : partial) total.add(value);
  return total;
}

std::vector<Containment> locate_points(const PreparedFrame& frame, const Eigen::Isometry3d& T_radar_lidar) {
  std::vector<Containment> out(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const Eigen::Vector3d p = T_radar_lidar * Eigen::Vector3d(frame.x_m[i], frame.y_m[i], frame.z_m[i]);
    const BandSample sample = band_sample(*frame.grid, p.x(), p.y(), p.z());
    if (sample.in_band) out[i] = frame.index->locate(p.x(), p.y(), p.z(), sample);
  }
  return out;
}

}  // namespace liraco
