#pragma once
// Best-first branch-and-bound over an axis-aligned box of xi (docs/design.md, "Certified
// optimum"): the boxes with the highest upper bounds (`batch` of them a step) are split in two
// along their widest free parameter (angles compared with translations as arcs at a
// characteristic range), each half's bound and centre value computed (a centre is evaluated when
// its half's bound reaches the best known before the step, less the gap); halves whose bound cannot beat the best found by more than the
// gap are pruned; small boxes are refined once with a bounded local search. It stops when no box
// left can beat the best by more than the gap (certified), or at a box or time budget (the gap
// reached is then what is certified).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "liraco/cost/cost_function.hpp"
#include "liraco/search/calibration.hpp"
#include "liraco/util/task_farm.hpp"

namespace liraco {

constexpr int kMaxCertifyBatch = 4096;

struct CertifyOptions {
  double gap = 0.005;                     // certified when (upper bound - best) <= gap * best
  // An angle half-width of a rad counts as a * this [m]; 0: certify_phi takes the mean distance of
  // the LiDAR points that can score (the branch-and-bound itself needs it positive).
  double characteristic_range_m = 0.0;
  std::size_t max_boxes = 200000;         // boxes bounded, the root included
  double max_seconds = 0.0;               // 0: no time limit
  double refine_width_m = 0.05;           // boxes no wider (scaled half-width) get one local search
  double min_width_m = 1e-4;              // boxes no wider are leaves: bounded, never split
  // Boxes of the highest bounds taken a step, their halves bounded as one farm's worth of tasks
  // (across MPI ranks). The search depends on it, never on the number of processes.
  int batch = 1;
  void validate() const;                  // throws std::invalid_argument naming the option
};

enum class BoxFate : std::uint8_t { kOpen = 0, kSplit = 1, kPruned = 2, kLeaf = 3 };
const char* box_fate_name(BoxFate fate);

struct SearchBox {
  Xi lower{}, upper{};
  double bound = 0.0;
  double centre_value = 0.0;
  Xi best_xi{};  // the best point known inside: the centre, or the guess or a local search's end
  double best_value = 0.0;
  std::int64_t self = 0;     // its index in the tree
  std::int64_t parent = -1;  // the box it was split from
  int depth = 0;
  BoxFate fate = BoxFate::kOpen;
  bool refined = false;  // this box or an ancestor had its local search
};

// A connected set of unsplit boxes holding a point that scores within the gap of the best: a distinct
// place where the objective is as good as the best to the gap (two regions: two optima the data
// cannot tell apart).
struct CertifiedRegion {
  Xi lower{}, upper{};
  Xi best_xi{};  // the best point evaluated in it
  double best_value = 0.0;
  double upper_bound = 0.0;  // the largest bound of its boxes
  std::size_t boxes = 0;
};

struct GapStep {
  double seconds = 0.0;
  std::size_t boxes = 0;
  double best = 0.0, upper_bound = 0.0;
};

struct Certificate {
  Xi optimum{};
  double best = 0.0;
  double upper_bound = 0.0;  // no xi in the box scores above this
  double gap = 0.0;          // (upper_bound - best) / best
  double target_gap = 0.0;
  bool certified = false;    // gap <= target_gap
  std::string stop_reason;   // "gap reached", "box budget", "time budget", "no box left"
  std::size_t boxes = 0;     // boxes bounded
  int evaluations = 0;       // objective evaluations (centres and local searches)
  int refinements = 0;       // local searches
  double seconds = 0.0;
  XiBox box;                 // the box certified over
  std::array<bool, 6> locked{};
  double characteristic_range_m = 0.0;
  int batch = 1;                // boxes split a step (CertifyOptions::batch)
  std::vector<SearchBox> tree;  // every box in order of creation (the root first)
  std::vector<CertifiedRegion> regions;  // best first
  std::vector<GapStep> trace;            // after the root and each split
};

struct BranchAndBoundProblem {
  std::function<double(const Xi& centre, const Xi& half_width)> upper_bound;
  std::function<double(const Xi& xi)> evaluate;
  // Optional: a local search from `start` within [lower, upper].
  std::function<LocalResult(const Xi& start, const Xi& lower, const Xi& upper)> refine;
};

// `incumbent` (inside the box) seeds the best; `progress(best, upper_bound, boxes)` is called
// after each step that split or pruned. Every process of `farm` calls it and gets the same
// certificate (its seconds aside).
Certificate branch_and_bound(const BranchAndBoundProblem& problem, const XiBox& box, const std::array<bool, 6>& locked,
                             const Xi& incumbent, const CertifyOptions& options,
                             const std::function<void(const GapStep&)>& progress = {},
                             const TaskFarm& farm = serial_task_farm());

// phi's branch-and-bound on a cost (PhiUpperBound; the refinement is refine_locally with
// `refinement`'s algorithm and tolerances). Throws std::invalid_argument when the cost cannot be
// bounded (another objective, posed frusta).
Certificate certify_phi(const CostFunction& cost, const MountRotation& mount, const XiBox& box,
                        const std::array<bool, 6>& locked, const Xi& incumbent, const CalibrationOptions& refinement,
                        const CertifyOptions& options, const std::function<void(const GapStep&)>& progress = {},
                        const TaskFarm& farm = serial_task_farm());

}  // namespace liraco
