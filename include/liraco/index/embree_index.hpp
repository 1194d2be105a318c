#pragma once
// Embree user geometry: one primitive per tile of occupied frusta (a few rows by a range
// interval, frustum_tiles.hpp) with exact bounds; the exact containment test runs in the
// point-query callback. One committed scene per sweep, reused by every evaluation (queries are
// thread-safe).
#include <embree3/rtcore.h>

#include <vector>

#include "liraco/index/containment_index.hpp"
#include "liraco/index/embree_user_scene.hpp"
#include "liraco/index/frustum_tiles.hpp"

namespace liraco {

class EmbreeIndex final : public ContainmentIndex {
 public:
  explicit EmbreeIndex(const OccupancyGrid& grid);
  EmbreeIndex(const EmbreeIndex&) = delete;
  EmbreeIndex& operator=(const EmbreeIndex&) = delete;

  Containment locate(double x, double y, double z, const BandSample& sample) const override;
  void locate_weights(const double* x, const double* y, const double* z, const std::int32_t* bin,
                      const std::int32_t* regular_row, std::size_t n, float* weight) const override;
  const char* name() const override { return "embree"; }

 private:
  static void bounds_callback(const RTCBoundsFunctionArguments* args);
  static bool query_callback(RTCPointQueryFunctionArguments* args);
  // locate_weights for one chunk (at most 1024 points): on a regular sweep of exclusive rows, or
  // on frusta that may overlap.
  void weigh_chunk_in_rows(const double* x, const double* y, const double* z, const std::int32_t* bin,
                           const std::int32_t* regular_row, std::size_t n, float* weight) const;
  void weigh_chunk_overlapping(const double* x, const double* y, const double* z, const std::int32_t* bin,
                               std::size_t n, float* weight) const;

  const OccupancyGrid& grid_;
  std::vector<FrustumTile> tiles_;
  bool exclusive_rows_;
  EmbreeUserScene scene_;  // last: its build calls back into the members above
};

}  // namespace liraco
