#include "liraco/search/branch_and_bound.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <queue>
#include <stdexcept>

#include "liraco/cost/phi_bound.hpp"
#include "liraco/geometry/rotation.hpp"

namespace liraco {
namespace {

// The gap (upper bound minus best, as a share of the best) and whether it meets the target.
void set_gap(Certificate& c) {
  c.gap = c.best != 0.0 ? (c.upper_bound - c.best) / std::abs(c.best) : (c.upper_bound > 0.0 ? INFINITY : 0.0);
  c.certified = c.gap <= c.target_gap;
}

// Regions are joined among at most this many boxes (the highest bounds): the join is quadratic.
constexpr std::size_t kMaxRegionBoxes = 5000;
// Small boxes are refined only where their centre is within this share of the best.
constexpr double kRefineShare = 0.05;

Xi centre_of(const SearchBox& box) { return XiBox{box.lower, box.upper}.centre(); }

Xi half_width_of(const SearchBox& box) { return XiBox{box.lower, box.upper}.half_width(); }

double scaled_half_width(const SearchBox& box, int k, double range_m) {
  const double w = 0.5 * (box.upper[k] - box.lower[k]);
  return xi_param_is_angle(k) ? deg_to_rad(w) * range_m : w;
}

int widest_parameter(const SearchBox& box, const std::array<bool, 6>& locked, double range_m, double& width) {
  int widest = -1;
  width = 0.0;
  for (int k = 0; k < 6; ++k) {
    if (locked[k]) continue;
    const double w = scaled_half_width(box, k, range_m);
    if (widest < 0 || w > width) widest = k, width = w;
  }
  return widest;
}

bool inside(const Xi& xi, const XiBox& box) {
  for (int k = 0; k < 6; ++k)
    if (xi[k] < box.lower[k] || xi[k] > box.upper[k]) return false;
  return true;
}

bool touching(const SearchBox& a, const SearchBox& b) {
  for (int k = 0; k < 6; ++k) {
    const double eps = 1e-9 * (1.0 + std::abs(a.upper[k]) + std::abs(b.upper[k]));
    if (a.lower[k] > b.upper[k] + eps || b.lower[k] > a.upper[k] + eps) return false;
  }
  return true;
}

std::size_t find_root(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

std::vector<CertifiedRegion> near_optimal_regions(const std::vector<SearchBox>& tree, const Certificate& out) {
  const double floor = out.best - out.target_gap * std::abs(out.best);
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < tree.size(); ++i)
    if (tree[i].fate != BoxFate::kSplit && tree[i].best_value >= floor) chosen.push_back(i);
  std::stable_sort(chosen.begin(), chosen.end(), [&](std::size_t a, std::size_t b) { return tree[a].bound > tree[b].bound; });
  if (chosen.size() > kMaxRegionBoxes) chosen.resize(kMaxRegionBoxes);
  std::vector<std::size_t> parent(chosen.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t a = 0; a < chosen.size(); ++a)
    for (std::size_t b = a + 1; b < chosen.size(); ++b)
      if (touching(tree[chosen[a]], tree[chosen[b]])) parent[find_root(parent, a)] = find_root(parent, b);
  std::vector<CertifiedRegion> regions;
  std::vector<std::size_t> region_of_root(chosen.size(), SIZE_MAX);
  for (std::size_t a = 0; a < chosen.size(); ++a) {
    const SearchBox& box = tree[chosen[a]];
    std::size_t& r = region_of_root[find_root(parent, a)];
    if (r == SIZE_MAX) {
      r = regions.size();
      CertifiedRegion region;
      region.lower = box.lower, region.upper = box.upper;
      region.best_xi = box.best_xi, region.best_value = box.best_value;
      region.upper_bound = box.bound;
      regions.push_back(region);
    }
    CertifiedRegion& region = regions[r];
    for (int k = 0; k < 6; ++k) {
      region.lower[k] = std::min(region.lower[k], box.lower[k]);
      region.upper[k] = std::max(region.upper[k], box.upper[k]);
    }
    if (box.best_value > region.best_value) region.best_value = box.best_value, region.best_xi = box.best_xi;
    region.upper_bound = std::max(region.upper_bound, box.bound);
    ++region.boxes;
  }
  std::stable_sort(regions.begin(), regions.end(),
                   [](const CertifiedRegion& a, const CertifiedRegion& b) { return a.best_value > b.best_value; });
  return regions;
}

}  // namespace

const char* box_fate_name(BoxFate fate) {
  switch (fate) {
    case BoxFate::kOpen: return "open";
    case BoxFate::kSplit: return "split";
    case BoxFate::kPruned: return "pruned";
    case BoxFate::kLeaf: return "leaf";
  }
  return "?";
}

void CertifyOptions::validate() const {
  if (!(gap >= 0.0 && gap < 1.0)) throw std::invalid_argument("--certify-gap must be at least 0 and below 100%");
  if (!(characteristic_range_m >= 0.0 && std::isfinite(characteristic_range_m)))
    throw std::invalid_argument("--certify-range-m must be a non-negative number (0: the points' mean range)");
  if (max_boxes < 1) throw std::invalid_argument("--certify-max-boxes must be at least 1");
  if (batch < 1 || batch > kMaxCertifyBatch) throw std::invalid_argument("--certify-batch must be 1 to 4096");
  if (!(max_seconds >= 0.0 && std::isfinite(max_seconds)))
    throw std::invalid_argument("--certify-max-seconds must be a non-negative number");
  if (!(refine_width_m >= 0.0 && std::isfinite(refine_width_m)) || !(min_width_m > 0.0 && std::isfinite(min_width_m)))
    throw std::invalid_argument("the certify box widths must be positive numbers");
}

namespace {

// One branch-and-bound run: the tree, the queue of open boxes and the largest bound of the boxes
// settled (pruned or left as leaves) -- together what the certified upper bound is over.
class BranchAndBound {
 public:
  BranchAndBound(const BranchAndBoundProblem& problem, const XiBox& box, const std::array<bool, 6>& locked,
                 const CertifyOptions& options, const std::function<void(const GapStep&)>& progress, const TaskFarm& farm)
      : problem_(problem), box_(box), locked_(locked), options_(options), progress_(progress), farm_(farm),
        start_(std::chrono::steady_clock::now()) {
    out_.target_gap = options.gap;
    out_.box = box;
    out_.locked = locked;
    out_.characteristic_range_m = options.characteristic_range_m;
    out_.batch = options.batch;
  }

  // Every process runs the same search: the boxes' work is farmed and every result comes back to
  // all, and the root alone decides when to stop (its clock), so they stay in step.
  Certificate run(const Xi& incumbent) {
    add_root();
    Xi seed = incumbent;
    for (int k = 0; k < 6; ++k) seed[k] = std::clamp(seed[k], box_.lower[k], box_.upper[k]);
    found(out_.tree[0], seed, problem_.evaluate(seed));
    ++out_.evaluations;
    open_.push({out_.tree[0].bound, 0});
    record();
    out_.stop_reason = "no box left";
    while (!open_.empty() && !stop_agreed()) {
      const std::vector<std::size_t> batch = take_batch();
      refine_batch(batch);
      if (settle_or_split(batch)) record();
    }
    finish();
    return std::move(out_);
  }

 private:
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  bool within_gap(double bound) const { return bound - out_.best <= options_.gap * std::abs(out_.best); }
  double upper_bound() const {
    return std::max({out_.best, settled_max_, open_.empty() ? -INFINITY : open_.top().first});
  }

  // A point found inside a box: the box's best and perhaps the best of all.
  void found(SearchBox& b, const Xi& xi, double value) {
    if (value > b.best_value) b.best_value = value, b.best_xi = xi;
    if (value > out_.best) out_.best = value, out_.optimum = xi;
  }

  void add_root() {
    SearchBox b;
    b.lower = box_.lower, b.upper = box_.upper;
    b.bound = problem_.upper_bound(centre_of(b), half_width_of(b));
    b.centre_value = problem_.evaluate(centre_of(b));
    b.best_xi = centre_of(b), b.best_value = b.centre_value;
    ++out_.evaluations;
    ++out_.boxes;
    out_.best = b.centre_value, out_.optimum = b.best_xi;
    out_.tree.push_back(b);
  }

  // A half of a box being split; `inherit`: it takes the whole's best point when that lies inside.
  struct Half {
    Xi lower{}, upper{};
    std::size_t from = 0;
    bool inherit = false;
  };

  // A half's bound (a part is bounded by its whole's bound too) and its centre's value: NaN when
  // its bound is below `floor` (it cannot score within the gap of the best: not evaluated).
  std::vector<double> bound_half(const Half& half, double floor) const {
    const Xi centre = XiBox{half.lower, half.upper}.centre(), half_width = XiBox{half.lower, half.upper}.half_width();
    const double bound = std::min(problem_.upper_bound(centre, half_width), out_.tree[half.from].bound);
    return {bound, bound >= floor ? problem_.evaluate(centre) : NAN};
  }

  std::size_t add_half(const Half& half, const std::vector<double>& bound_and_value) {
    const SearchBox& from = out_.tree[half.from];
    SearchBox b;
    b.lower = half.lower, b.upper = half.upper;
    b.parent = from.self;
    b.depth = from.depth + 1;
    b.refined = from.refined;
    b.self = static_cast<std::int64_t>(out_.tree.size());
    b.bound = bound_and_value[0];
    b.centre_value = bound_and_value[1];
    const bool evaluated = !std::isnan(b.centre_value);
    b.best_xi = centre_of(b), b.best_value = evaluated ? b.centre_value : -INFINITY;
    out_.evaluations += evaluated ? 1 : 0;
    ++out_.boxes;
    found(b, b.best_xi, b.best_value);
    if (half.inherit && inside(from.best_xi, {half.lower, half.upper})) found(b, from.best_xi, from.best_value);
    out_.tree.push_back(b);
    return out_.tree.size() - 1;
  }

  bool should_stop() {
    if (within_gap(open_.top().first)) {
      out_.stop_reason = "gap reached";
      return true;
    }
    if (out_.boxes + 2 > options_.max_boxes) {
      out_.stop_reason = "box budget";
      return true;
    }
    if (options_.max_seconds > 0.0 && elapsed() > options_.max_seconds) {
      out_.stop_reason = "time budget";
      return true;
    }
    return false;
  }

  void settle(std::size_t id, BoxFate fate) {
    out_.tree[id].fate = fate;
    settled_max_ = std::max(settled_max_, out_.tree[id].bound);
  }

  // The root's stop decision (the gap, the budgets, its clock), told to every process.
  bool stop_agreed() {
    static const char* const kReasons[] = {"", "gap reached", "box budget", "time budget"};
    std::vector<double> decision{0.0};
    if (farm_.is_root() && should_stop())
      decision[0] = static_cast<double>(std::find(std::begin(kReasons), std::end(kReasons), out_.stop_reason) - std::begin(kReasons));
    farm_.broadcast(decision);
    if (decision[0] == 0.0) return false;
    out_.stop_reason = kReasons[static_cast<int>(decision[0])];
    return true;
  }

  // Up to `batch` boxes of the highest bounds: those that can still beat the best by more than
  // the gap, within the box budget (each is split in two).
  std::vector<std::size_t> take_batch() {
    std::vector<std::size_t> batch;
    do {
      batch.push_back(open_.top().second);
      open_.pop();
    } while (batch.size() < static_cast<std::size_t>(options_.batch) && !open_.empty() &&
             !within_gap(open_.top().first) && out_.boxes + 2 * (batch.size() + 1) <= options_.max_boxes);
    return batch;
  }

  bool wants_refinement(std::size_t id) const {
    double width = 0.0;
    widest_parameter(out_.tree[id], locked_, options_.characteristic_range_m, width);
    return problem_.refine && !out_.tree[id].refined && width <= options_.refine_width_m &&
           out_.tree[id].best_value >= out_.best - kRefineShare * std::abs(out_.best);
  }

  // One bounded local search from each small box's centre near the best, within the box
  // widened by its own width (the searches are the farm's tasks).
  void refine_batch(const std::vector<std::size_t>& batch) {
    std::vector<std::size_t> refined;
    for (std::size_t id : batch)
      if (wants_refinement(id)) refined.push_back(id);
    const auto results = map_tasks(farm_, refined.size(), [&](std::size_t task) {
      const SearchBox& b = out_.tree[refined[task]];
      Xi lower{}, upper{};
      for (int j = 0; j < 6; ++j) {
        const double w = b.upper[j] - b.lower[j];
        lower[j] = std::max(box_.lower[j], b.lower[j] - w);
        upper[j] = std::min(box_.upper[j], b.upper[j] + w);
      }
      const LocalResult local = problem_.refine(centre_of(b), lower, upper);
      std::vector<double> packed(local.xi.begin(), local.xi.end());
      packed.push_back(local.objective);
      packed.push_back(local.evaluations);
      return packed;
    });
    for (std::size_t task = 0; task < refined.size(); ++task) {
      SearchBox& b = out_.tree[refined[task]];
      b.refined = true;
      Xi xi{};
      std::copy(results[task].begin(), results[task].begin() + 6, xi.begin());
      const double objective = results[task][6];
      out_.evaluations += static_cast<int>(results[task][7]);
      ++out_.refinements;
      if (inside(xi, {b.lower, b.upper}))
        found(b, xi, objective);
      else if (objective > out_.best)
        out_.best = objective, out_.optimum = xi;
    }
  }

  // Each box of the batch: pruned when the refinements brought the best within the gap of its
  // bound, a leaf when too small to split, or split in two along its widest parameter (the
  // halves' bounds and centres are the farm's tasks). True when the tree changed but by leaves.
  bool settle_or_split(const std::vector<std::size_t>& batch) {
    bool changed = false;
    std::vector<Half> halves;
    for (std::size_t id : batch) {
      if (within_gap(out_.tree[id].bound)) {  // the batch's refinements raised the best
        settle(id, BoxFate::kPruned);
        changed = true;
        continue;
      }
      double width = 0.0;
      const int k = widest_parameter(out_.tree[id], locked_, options_.characteristic_range_m, width);
      if (k < 0 || width <= options_.min_width_m) {
        settle(id, BoxFate::kLeaf);
        continue;
      }
      SearchBox& whole = out_.tree[id];
      whole.fate = BoxFate::kSplit;
      const double middle = 0.5 * (whole.lower[k] + whole.upper[k]);
      Half low{whole.lower, whole.upper, id, true}, high{whole.lower, whole.upper, id, true};
      low.upper[k] = middle, high.lower[k] = middle;
      high.inherit = !inside(whole.best_xi, {low.lower, low.upper});
      halves.push_back(low);
      halves.push_back(high);
      changed = true;
    }
    const double floor = out_.best - options_.gap * std::abs(out_.best);
    const auto results = map_tasks(farm_, halves.size(), [&](std::size_t task) { return bound_half(halves[task], floor); });
    for (std::size_t task = 0; task < halves.size(); ++task) {
      const std::size_t part = add_half(halves[task], results[task]);
      if (within_gap(out_.tree[part].bound))
        settle(part, BoxFate::kPruned);
      else
        open_.push({out_.tree[part].bound, part});
    }
    return changed;
  }

  void record() {
    GapStep step;
    step.seconds = elapsed(), step.boxes = out_.boxes, step.best = out_.best;
    step.upper_bound = upper_bound();
    out_.trace.push_back(step);
    if (progress_) progress_(step);
  }

  void finish() {
    out_.upper_bound = upper_bound();
    set_gap(out_);
    if (out_.certified) out_.stop_reason = "gap reached";
    out_.seconds = elapsed();
    // The optimum may have come from a local search that left its box: give it to the box holding it.
    for (SearchBox& b : out_.tree)
      if (b.fate != BoxFate::kSplit && inside(out_.optimum, {b.lower, b.upper})) {
        found(b, out_.optimum, out_.best);
        break;
      }
    out_.regions = near_optimal_regions(out_.tree, out_);
    if (out_.trace.empty() || out_.trace.back().boxes != out_.boxes) record();
  }

  const BranchAndBoundProblem& problem_;
  const XiBox box_;
  const std::array<bool, 6> locked_;
  const CertifyOptions options_;
  const std::function<void(const GapStep&)>& progress_;
  const TaskFarm& farm_;
  const std::chrono::steady_clock::time_point start_;
  Certificate out_;
  std::priority_queue<std::pair<double, std::size_t>> open_;  // (bound, box)
  double settled_max_ = -INFINITY;
};

}  // namespace

Certificate branch_and_bound(const BranchAndBoundProblem& problem, const XiBox& box, const std::array<bool, 6>& locked,
                             const Xi& incumbent, const CertifyOptions& options,
                             const std::function<void(const GapStep&)>& progress, const TaskFarm& farm) {
  options.validate();
  if (options.characteristic_range_m <= 0.0) throw std::invalid_argument("the characteristic range must be positive");
  return BranchAndBound(problem, box, locked, options, progress, farm).run(incumbent);
}

Certificate certify_phi(const CostFunction& cost, const MountRotation& mount, const XiBox& box,
                        const std::array<bool, 6>& locked, const Xi& incumbent, const CalibrationOptions& refinement,
                        const CertifyOptions& options, const std::function<void(const GapStep&)>& progress,
                        const TaskFarm& farm) {
  PhiUpperBound bound(cost);
  bound.restrict_to(box.centre(), box.half_width(), mount);
  // The centres and local searches are scored on the points that can score in the box alone: phi
  // there, a lower bound of it outside (a local search may step past the box's faces).
  const CostFunction kept = bound.cost_of_kept_points();
  CertifyOptions used = options;
  if (used.characteristic_range_m == 0.0) used.characteristic_range_m = std::max(bound.mean_active_range_m(), 1.0);
  BranchAndBoundProblem problem;
  problem.upper_bound = [&](const Xi& centre, const Xi& half_width) { return bound.over_box(centre, half_width, mount); };
  problem.evaluate = [&](const Xi& xi) { return kept.objective(T_from_xi(xi, mount)); };
  CalibrationOptions local = refinement;
  local.locked = locked;
  local.refinement_rounds = 2;
  local.max_evaluations = std::min(refinement.max_evaluations, 400);
  problem.refine = [&, local](const Xi& start, const Xi& lower, const Xi& upper) {
    CalibrationOptions step = local;
    double widest_deg = 0.0, widest_m = 0.0;
    for (int k = 0; k < 6; ++k) {
      if (locked[k]) continue;
      (xi_param_is_angle(k) ? widest_deg : widest_m) = std::max(xi_param_is_angle(k) ? widest_deg : widest_m,
                                                                0.25 * (upper[k] - lower[k]));
    }
    step.initial_step_deg = std::max(widest_deg, 10.0 * step.xtol_deg);
    step.initial_step_m = std::max(widest_m, 10.0 * step.xtol_m);
    return refine_locally(kept, mount, start, lower, upper, step);
  };
  Certificate certificate = branch_and_bound(problem, box, locked, incumbent, used, progress, farm);
  // The best as the whole cost scores it (the same sum, but in the whole cost's order).
  certificate.best = cost.objective(T_from_xi(certificate.optimum, mount));
  certificate.upper_bound = std::max(certificate.upper_bound, certificate.best);
  set_gap(certificate);
  return certificate;
}

}  // namespace liraco
