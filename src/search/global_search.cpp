#include "liraco/search/global_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>


namespace liraco {
namespace {

struct GridSample {
  Xi xi{};
  double objective = 0.0;
  std::vector<int> index;  // lattice index per free parameter
};

double half_box(int parameter, const GlobalSearchOptions& o) {
  return xi_param_is_angle(parameter) ? o.refinement.bound_deg : o.refinement.bound_m;
}

// Coarse-grid samples per task: enough to outweigh a message, few enough to balance.
constexpr std::size_t kGridBlock = 256;

GridSample grid_sample(std::size_t flat, const Xi& centre, const std::vector<int>& free, const GlobalSearchOptions& o) {
  GridSample s;
  s.xi = centre;
  std::size_t rest = flat;
  for (int p : free) {
    const int k = static_cast<int>(rest % static_cast<std::size_t>(o.grid_steps));
    rest /= static_cast<std::size_t>(o.grid_steps);
    s.index.push_back(k);
    const double h = half_box(p, o);
    s.xi[p] = centre[p] - h + 2.0 * h * k / (o.grid_steps - 1);
  }
  return s;
}

std::vector<GridSample> evaluate_grid(const ExtrinsicObjective& coarse, const MountRotation& mount, const Xi& centre,
                                      const std::vector<int>& free, const GlobalSearchOptions& o, const TaskFarm& farm) {
  std::size_t total = 1;
  for (std::size_t k = 0; k < free.size(); ++k) total *= static_cast<std::size_t>(o.grid_steps);
  std::vector<GridSample> samples(total);
  for (std::size_t flat = 0; flat < total; ++flat) samples[flat] = grid_sample(flat, centre, free, o);
  const std::size_t blocks = (total + kGridBlock - 1) / kGridBlock;
  const std::size_t progress_total = total + static_cast<std::size_t>(o.candidates);
  const auto values = map_tasks(
      farm, blocks,
      [&](std::size_t block) {
        std::vector<double> objectives;
        for (std::size_t flat = block * kGridBlock; flat < std::min(total, (block + 1) * kGridBlock); ++flat)
          objectives.push_back(coarse.objective(T_from_xi(samples[flat].xi, mount)));
        return objectives;
      },
      [&](std::size_t done) {
        if (o.progress) o.progress(std::min(total, done * kGridBlock), progress_total);
      });
  for (std::size_t block = 0; block < blocks; ++block)
    for (std::size_t k = 0; k < values[block].size(); ++k) samples[block * kGridBlock + k].objective = values[block][k];
  return samples;
}

// Grid samples no lower than any lattice neighbour along each axis, best first, at most K, and
// at least two lattice steps apart (non-maximum suppression).
std::vector<GridSample> distinct_maxima(const std::vector<GridSample>& samples, int steps, int k_max) {
  auto flat_of = [&](const std::vector<int>& index) {
    std::size_t flat = 0, scale = 1;
    for (int k : index) {
      flat += static_cast<std::size_t>(k) * scale;
      scale *= static_cast<std::size_t>(steps);
    }
    return flat;
  };
  std::vector<GridSample> maxima;
  for (const GridSample& s : samples) {
    bool is_max = true;
    for (std::size_t a = 0; a < s.index.size() && is_max; ++a)
      for (int d : {-1, 1}) {
        std::vector<int> n = s.index;
        n[a] += d;
        if (n[a] < 0 || n[a] >= steps) continue;
        if (samples[flat_of(n)].objective > s.objective) is_max = false;
      }
    if (is_max) maxima.push_back(s);
  }
  std::sort(maxima.begin(), maxima.end(), [](const GridSample& a, const GridSample& b) { return a.objective > b.objective; });
  std::vector<GridSample> kept;
  for (const GridSample& m : maxima) {
    const bool far = std::all_of(kept.begin(), kept.end(), [&](const GridSample& k) {
      for (std::size_t a = 0; a < m.index.size(); ++a)
        if (std::abs(m.index[a] - k.index[a]) >= 2) return true;
      return false;
    });
    if (far) kept.push_back(m);
    if (static_cast<int>(kept.size()) >= k_max) break;
  }
  return kept;
}

bool same_optimum(const Xi& a, const Xi& b) {
  for (int i = 0; i < 6; ++i)
    if (std::abs(a[i] - b[i]) > (xi_param_is_angle(i) ? 0.3 : 0.06)) return false;
  return true;
}

LocalResult refine_at(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& start, double bound_deg,
                      double bound_m, int evaluations, const CalibrationOptions& base) {
  CalibrationOptions o = base;
  o.max_evaluations = evaluations;
  Xi lower = start, upper = start;
  for (int i = 0; i < 6; ++i) {
    const double b = xi_param_is_angle(i) ? bound_deg : bound_m;
    lower[i] -= b;
    upper[i] += b;
  }
  return refine_locally(cost, mount, start, lower, upper, o);
}

}  // namespace

GlobalSearchResult global_search(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& centre,
                                 const GlobalSearchOptions& options) {
  if (options.grid_steps < 2 || options.candidates < 1) throw std::invalid_argument("global search: grid steps >= 2, candidates >= 1");
  const std::vector<int> free = free_parameters(options.refinement.locked);
  if (free.empty()) throw std::invalid_argument("global search: every parameter is locked");
  const std::unique_ptr<ExtrinsicObjective> coarse = cost.coarsened(options.coarse_factor, options.coarse_point_stride);
  const std::unique_ptr<ExtrinsicObjective> middle = cost.coarsened(options.middle_factor, options.middle_point_stride);
  const TaskFarm& farm = options.farm ? *options.farm : serial_task_farm();
  GlobalSearchResult result;
  const std::vector<GridSample> grid = evaluate_grid(*coarse, mount, centre, free, options, farm);
  result.coarse_evaluations = static_cast<int>(grid.size());
  const double step_deg = 2.0 * options.refinement.bound_deg / (options.grid_steps - 1);
  const double step_m = 2.0 * options.refinement.bound_m / (options.grid_steps - 1);
  const CalibrationOptions& refinement = options.refinement;
  const std::vector<GridSample> candidates = distinct_maxima(grid, options.grid_steps, options.candidates);
  // Each candidate's refinement: the middle level's evaluations, then the fine end's xi, objective, evaluations.
  const auto refined = map_tasks(
      farm, candidates.size(),
      [&](std::size_t c) {
        const LocalResult mid = refine_at(*middle, mount, candidates[c].xi, step_deg, step_m, options.middle_evaluations, refinement);
        const LocalResult fine = refine_at(cost, mount, mid.xi, 0.5 * step_deg, 0.5 * step_m, refinement.max_evaluations, refinement);
        std::vector<double> out{static_cast<double>(mid.evaluations)};
        out.insert(out.end(), fine.xi.begin(), fine.xi.end());
        out.push_back(fine.objective);
        out.push_back(fine.evaluations);
        return out;
      },
      [&](std::size_t done) {
        if (options.progress) options.progress(grid.size() + done, grid.size() + static_cast<std::size_t>(options.candidates));
      });
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const std::vector<double>& r = refined[c];
    if (r.size() != 9) throw std::runtime_error("global search: a candidate's refinement came back with the wrong length");
    Xi fine_xi;
    std::copy(r.begin() + 1, r.begin() + 7, fine_xi.begin());
    const double fine_objective = r[7];
    result.middle_evaluations += static_cast<int>(r[0]);
    result.fine_evaluations += static_cast<int>(r[8]);
    auto same = std::find_if(result.optima.begin(), result.optima.end(),
                             [&](const LocalOptimum& o) { return same_optimum(o.xi, fine_xi); });
    if (same == result.optima.end()) {
      result.optima.push_back({fine_xi, fine_objective, 1, candidates[c].xi});
    } else {
      ++same->candidates_converged;
      if (fine_objective > same->objective) {
        same->xi = fine_xi;
        same->objective = fine_objective;
      }
    }
  }
  std::sort(result.optima.begin(), result.optima.end(),
            [](const LocalOptimum& a, const LocalOptimum& b) { return a.objective > b.objective; });
  result.xi = result.optima.front().xi;
  result.objective = result.optima.front().objective;
  return result;
}

}  // namespace liraco
