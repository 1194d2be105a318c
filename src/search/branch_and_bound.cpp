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

// Regions are joined among at most this many boxes (the highest bounds): the join is quadratic.
constexpr std::size_t kMaxRegionBoxes = 5000;
// Small boxes are refined only where their centre is within this share of the best.
constexpr double kRefineShare = 0.05;

Xi centre_of(const SearchBox& box) {
  Xi c{};
  for (int k = 0; k < 6; ++k) c[k] = 0.5 * (box.lower[k] + box.upper[k]);
  return c;
}

Xi half_width_of(const SearchBox& box) {
  Xi w{};
  for (int k = 0; k < 6; ++k) w[k] = 0.5 * (box.upper[k] - box.lower[k]);
  return w;
}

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
  if (!(max_seconds >= 0.0 && std::isfinite(max_seconds)))
    throw std::invalid_argument("--certify-max-seconds must be a non-negative number");
  if (!(refine_width_m >= 0.0 && std::isfinite(refine_width_m)) || !(min_width_m > 0.0 && std::isfinite(min_width_m)))
    throw std::invalid_argument("the certify box widths must be positive numbers");
}

Certificate branch_and_bound(const BranchAndBoundProblem& problem, const XiBox& box, const std::array<bool, 6>& locked,
                             const Xi& incumbent, const CertifyOptions& options,
                             const std::function<void(const GapStep&)>& progress) {
  options.validate();
  if (options.characteristic_range_m <= 0.0) throw std::invalid_argument("the characteristic range must be positive");
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  Certificate out;
  out.target_gap = options.gap;
  out.box = box;
  out.locked = locked;
  out.characteristic_range_m = options.characteristic_range_m;
  std::vector<SearchBox>& tree = out.tree;
  // A point found inside a box: the box's best and perhaps the best of all.
  const auto found = [&](SearchBox& b, const Xi& xi, double value) {
    if (value > b.best_value) b.best_value = value, b.best_xi = xi;
    if (value > out.best) out.best = value, out.optimum = xi;
  };
  // `from`: the box split (its bound caps this one's); `inherit`: take its best point if inside.
  const auto add_box = [&](const Xi& lower, const Xi& upper, std::int64_t parent, int depth, bool refined,
                           const SearchBox* from, bool inherit) {
    SearchBox b;
    b.lower = lower, b.upper = upper, b.parent = parent, b.depth = depth, b.refined = refined;
    // A part of a box is bounded by the whole's bound too.
    b.bound = problem.upper_bound(centre_of(b), half_width_of(b));
    if (from) b.bound = std::min(b.bound, from->bound);
    // The centre cannot score above the bound: below the best less the gap it cannot improve
    // the best or mark a near-optimal region, and is not evaluated (NaN in the record).
    const bool worth = out.boxes == 0 || b.bound >= out.best - options.gap * std::abs(out.best);
    b.centre_value = worth ? problem.evaluate(centre_of(b)) : NAN;
    b.best_xi = centre_of(b), b.best_value = worth ? b.centre_value : -INFINITY;
    out.evaluations += worth ? 1 : 0;
    ++out.boxes;
    if (out.boxes == 1) out.best = b.centre_value, out.optimum = b.best_xi;
    found(b, b.best_xi, b.best_value);
    if (from && inherit && inside(from->best_xi, {lower, upper})) found(b, from->best_xi, from->best_value);
    tree.push_back(b);
    return tree.size() - 1;
  };
  add_box(box.lower, box.upper, -1, 0, false, nullptr, false);
  Xi seed = incumbent;
  for (int k = 0; k < 6; ++k) seed[k] = std::clamp(seed[k], box.lower[k], box.upper[k]);
  found(tree[0], seed, problem.evaluate(seed));
  ++out.evaluations;

  const auto within_gap = [&](double bound) { return bound - out.best <= options.gap * std::abs(out.best); };
  double settled_max = -INFINITY;  // the largest bound of the boxes pruned or left as leaves
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry> open;
  open.push({tree[0].bound, 0});
  const auto record = [&] {
    GapStep step;
    step.seconds = elapsed(), step.boxes = out.boxes, step.best = out.best;
    step.upper_bound = std::max({out.best, settled_max, open.empty() ? -INFINITY : open.top().first});
    out.trace.push_back(step);
    if (progress) progress(step);
  };
  record();
  out.stop_reason = "no box left";
  while (!open.empty()) {
    const auto [bound, id] = open.top();
    if (within_gap(bound)) {
      out.stop_reason = "gap reached";
      break;
    }
    if (out.boxes + 2 > options.max_boxes) {
      out.stop_reason = "box budget";
      break;
    }
    if (options.max_seconds > 0.0 && elapsed() > options.max_seconds) {
      out.stop_reason = "time budget";
      break;
    }
    open.pop();
    double width = 0.0;
    const int k = widest_parameter(tree[id], locked, options.characteristic_range_m, width);
    // A local search where a small box's centre already scores near the best (within 5%).
    if (problem.refine && !tree[id].refined && width <= options.refine_width_m &&
        tree[id].best_value >= out.best - kRefineShare * std::abs(out.best)) {
      tree[id].refined = true;
      Xi lower{}, upper{};
      for (int j = 0; j < 6; ++j) {
        const double w = tree[id].upper[j] - tree[id].lower[j];
        lower[j] = std::max(box.lower[j], tree[id].lower[j] - w);
        upper[j] = std::min(box.upper[j], tree[id].upper[j] + w);
      }
      const LocalResult local = problem.refine(centre_of(tree[id]), lower, upper);
      out.evaluations += local.evaluations;
      ++out.refinements;
      if (inside(local.xi, {tree[id].lower, tree[id].upper}))
        found(tree[id], local.xi, local.objective);
      else if (local.objective > out.best)
        out.best = local.objective, out.optimum = local.xi;
      if (within_gap(bound)) {
        tree[id].fate = BoxFate::kPruned;
        settled_max = std::max(settled_max, bound);
        record();
        continue;
      }
    }
    if (k < 0 || width <= options.min_width_m) {
      tree[id].fate = BoxFate::kLeaf;
      settled_max = std::max(settled_max, bound);
      continue;
    }
    tree[id].fate = BoxFate::kSplit;
    const double middle = 0.5 * (tree[id].lower[k] + tree[id].upper[k]);
    const SearchBox parent = tree[id];
    Xi upper_of_low = parent.upper, lower_of_high = parent.lower;
    upper_of_low[k] = middle, lower_of_high[k] = middle;
    const std::size_t low = add_box(parent.lower, upper_of_low, static_cast<std::int64_t>(id), parent.depth + 1,
                                    parent.refined, &parent, true);
    const bool in_low = inside(parent.best_xi, {parent.lower, upper_of_low});
    const std::size_t high = add_box(lower_of_high, parent.upper, static_cast<std::int64_t>(id), parent.depth + 1,
                                     parent.refined, &parent, !in_low);
    const std::size_t children[2] = {low, high};
    for (std::size_t child : children) {
      if (within_gap(tree[child].bound)) {
        tree[child].fate = BoxFate::kPruned;
        settled_max = std::max(settled_max, tree[child].bound);
      } else {
        open.push({tree[child].bound, child});
      }
    }
    record();
  }
  out.upper_bound = std::max({out.best, settled_max, open.empty() ? -INFINITY : open.top().first});
  out.gap = out.best != 0.0 ? (out.upper_bound - out.best) / std::abs(out.best) : (out.upper_bound > 0.0 ? INFINITY : 0.0);
  out.certified = out.gap <= options.gap;
  if (out.certified) out.stop_reason = "gap reached";
  out.seconds = elapsed();
  // The optimum may have come from a local search that left its box: give it to the box holding it.
  for (SearchBox& b : tree)
    if (b.fate != BoxFate::kSplit && inside(out.optimum, {b.lower, b.upper})) {
      found(b, out.optimum, out.best);
      break;
    }
  out.regions = near_optimal_regions(tree, out);
  if (out.trace.empty() || out.trace.back().boxes != out.boxes) record();
  return out;
}

Certificate certify_phi(const CostFunction& cost, const MountRotation& mount, const XiBox& box,
                        const std::array<bool, 6>& locked, const Xi& incumbent, const CalibrationOptions& refinement,
                        const CertifyOptions& options, const std::function<void(const GapStep&)>& progress) {
  PhiUpperBound bound(cost);
  {
    Xi centre{}, half_width{};
    for (int k = 0; k < 6; ++k) centre[k] = 0.5 * (box.lower[k] + box.upper[k]), half_width[k] = 0.5 * (box.upper[k] - box.lower[k]);
    bound.restrict_to(centre, half_width, mount);
  }
  CertifyOptions used = options;
  if (used.characteristic_range_m == 0.0) used.characteristic_range_m = std::max(bound.mean_active_range_m(), 1.0);
  BranchAndBoundProblem problem;
  problem.upper_bound = [&](const Xi& centre, const Xi& half_width) { return bound.over_box(centre, half_width, mount); };
  problem.evaluate = [&](const Xi& xi) { return cost.objective(T_from_xi(xi, mount)); };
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
    return refine_locally(cost, mount, start, lower, upper, step);
  };
  return branch_and_bound(problem, box, locked, incumbent, used, progress);
}

}  // namespace liraco
