#pragma once
// How coarsely the LiDAR samples elevation where the radar's band cuts it. A spinning LiDAR's
// points lie on rings of fixed elevation; when the rings are further apart than the band is
// fine, the objective moves in steps as rings enter and leave the band, and its optimum in
// roll, pitch and t_z can sit anywhere within about half a ring spacing of the truth -- a bias
// no resampling reveals (32-beam rigs: 0.3 deg of roll with the other terms at 0.13).
#include <Eigen/Geometry>
#include <vector>

#include "liraco/cost/cost_function.hpp"

namespace liraco {

// The median spacing [deg] between the rings the points that score at T (inside a frustum with
// a positive weight) lie on and their neighbours (elevation in the LiDAR frame, points beyond
// 5 m); 0 when those elevations do not fall into distinct rings (dense sampling) or no point
// scores.
double lidar_ring_spacing_deg(const CostFunction& cost, const Eigen::Isometry3d& T_radar_lidar);

// What one pass over the points that score at T gives both the ring spacing and the model
// spread's scoring range (each point located once, frame by frame).
struct ScoringPoints {
  std::vector<double> elevation_deg;  // LiDAR-frame elevation of the scoring points beyond 5 m
  double weighted_range_m = 0.0;      // sum of I * horizontal range in the radar frame
  double weight = 0.0;                // sum of I
  double mean_range_m() const { return weight > 0.0 ? weighted_range_m / weight : 0.0; }
};
ScoringPoints scoring_points(const CostFunction& cost, const Eigen::Isometry3d& T_radar_lidar);
double lidar_ring_spacing_deg(const CostFunction& cost, const ScoringPoints& scoring);

// The standard deviation of an error uniform over +-spacing / 2.
inline double ring_sampling_sigma_deg(double spacing_deg) { return spacing_deg / 3.4641016151377544; }

}  // namespace liraco
