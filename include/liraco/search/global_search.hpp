#pragma once
// Multi-resolution global search over a box around a centre xi: an exhaustive grid on the
// coarsest pyramid level, the best K distinct grid maxima (non-maximum suppression), NLopt
// refinement of each on a middle level, then at full resolution. Reports the global best and
// every distinct local optimum found.
#include <functional>
#include <vector>

#include "liraco/search/calibration.hpp"
#include "liraco/util/task_farm.hpp"

namespace liraco {

struct GlobalSearchOptions {
  int grid_steps = 5;       // per free parameter on the coarse grid
  int candidates = 6;       // kept after non-maximum suppression
  int coarse_factor = 8;    // radar cells merged f x f
  int coarse_point_stride = 16;
  int middle_factor = 2;
  int middle_point_stride = 4;
  int middle_evaluations = 250;
  // The box (centre +- its bounds), the locked parameters and the full-resolution refinement
  // (whose bounds also apply around each candidate).
  CalibrationOptions refinement;
  std::function<void(std::size_t done, std::size_t total)> progress;  // coarse grid and candidates
  // Where the coarse grid's blocks and the candidates' refinements run (null: here); every
  // process ends with the same result, the one a single process finds.
  const TaskFarm* farm = nullptr;
};

struct LocalOptimum {
  Xi xi{};
  double objective = 0.0;
  int candidates_converged = 0;  // how many coarse candidates ended here: its basin on the grid
  Xi coarse_start{};
};

struct GlobalSearchResult {
  Xi xi{};
  double objective = 0.0;
  std::vector<LocalOptimum> optima;  // distinct, best first
  int coarse_evaluations = 0, middle_evaluations = 0, fine_evaluations = 0;
};

GlobalSearchResult global_search(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& centre,
                                 const GlobalSearchOptions& options);

}  // namespace liraco
