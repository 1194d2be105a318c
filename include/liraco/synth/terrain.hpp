#pragma once
// The simulated ground (world frame: z up, the street along +x): a gentle longitudinal grade,
// a crowned road and raised pavements behind curbs. Everything in the scene stands on it, and
// the simulated vehicle drives on it.
#include <Eigen/Geometry>

namespace liraco {

struct TerrainOptions {
  double grade_max = 0.01;         // the largest longitudinal slope (1%), reached twice per period
  double grade_period_m = 1000.0;  // the grade varies as a sine of x: long, so the road ahead stays out of the radar beam
  double crown_slope = 0.02;       // the road falls 2% from its centre line to each curb
  double road_half_width_m = 4.5;  // the curbs' distance from the centre line
  double curb_height_m = 0.12;     // 0: no curbs (a verge at the road's level)
  double pavement_slope = 0.02;    // behind the curbs the pavement rises away from the road ...
  double pavement_width_m = 3.0;   // ... over this width; beyond it the ground is level across
};

class Terrain {
 public:
  explicit Terrain(const TerrainOptions& options) : options_(options) {}
  const TerrainOptions& options() const { return options_; }

  // Ground height [m] at (x, y); a point exactly at a curb is on the pavement.
  double height_m(double x_m, double y_m) const;
  // The road's height on a curb's road side: the foot of the curb at y = +-road_half_width.
  double road_edge_height_m(double x_m) const;

  // A pose of the vehicle standing on the road at (x, y) heading `heading_rad` (about z):
  // x forward along the ground, z up along the ground's normal there.
  Eigen::Isometry3d vehicle_pose(double x_m, double y_m, double heading_rad) const;

 private:
  double longitudinal_m(double x_m) const;
  TerrainOptions options_;
};

}  // namespace liraco
