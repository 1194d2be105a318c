#pragma once
// The paper's baselines behind one call: ICP (all six parameters), template matching (t_x,
// t_y) and Fourier-Mellin (yaw, t_x, t_y). Each starts from the same guess as LiRaCo and keeps
// the parameters it cannot estimate at the guess, saying which those are.
#include <array>
#include <string>
#include <vector>

#include "liraco/baseline/bev_image.hpp"
#include "liraco/baseline/icp.hpp"
#include "liraco/data/frame.hpp"
#include "liraco/geometry/extrinsic.hpp"

namespace liraco {

enum class BaselineMethod { kIcp, kIcpPlane, kTemplateMatching, kFourierMellin };
BaselineMethod baseline_method_from_name(
    const std::string& name);  // icp, icp-plane, tm, fmt; throws std::invalid_argument
const char* baseline_method_name(BaselineMethod method);
// The parameters a method estimates (the rest stay at the guess).
std::array<bool, 6> baseline_estimates(BaselineMethod method);

struct BaselineOptions {
  IcpOptions icp;
  BevGrid grid{0.3, 60.0};   // the image methods' bird's-eye grid (0.2-0.4 m in the paper)
  double band_m = 1.5;       // LiDAR points within this of the radar's plane make its image
  double max_shift_m = 4.0;  // template matching searches +-this
  double v_threshold = 50.0;
  double min_range_m = 0.0;
};

struct BaselineResult {
  BaselineMethod method = BaselineMethod::kIcp;
  Xi initial{}, xi{};
  std::array<bool, 6> estimated{};
  double score = 0.0;  // ICP: rms of the last correspondences [m]; images: the peak's correlation
  int iterations = 0;
  double seconds = 0.0;
};

BaselineResult run_baseline(BaselineMethod method, const std::vector<Frame>& frames,
                            const MountRotation& mount, const Xi& initial, const BaselineOptions& options);

}  // namespace liraco
