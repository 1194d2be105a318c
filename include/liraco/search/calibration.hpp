#pragma once
// Bounded local refinement of xi with NLopt, and the paper's multi-start (the guess plus N
// seeded random starts; the best kept). Any subset of the six parameters can be locked.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "liraco/cost/extrinsic_objective.hpp"
#include "liraco/geometry/extrinsic.hpp"
#include "liraco/util/seeded_random.hpp"

namespace liraco {

struct CalibrationOptions {
  std::string algorithm = "bobyqa";  // bobyqa, sbplx, neldermead, cobyla
  double bound_deg = 10.0;           // bounds: guess +- these
  double bound_m = 2.0;
  double initial_step_deg = 2.0;  // ORR trials: 1 deg / 0.1 m stalled in local optima (docs/accuracy.md)
  double initial_step_m = 0.3;
  double xtol_deg = 1e-3;
  double xtol_m = 1e-4;
  int max_evaluations = 1500;  // per start
  int refinement_rounds = 4;   // reruns from the incumbent with halved initial steps
  // Objectives other than phi: each start climbs phi first (smooth and never rewarding an empty
  // band, so robust far from the optimum), then the configured objective from there.
  bool phi_stage = true;
  // Objectives other than phi, after the starts: rounds of climbs from the best moved +- one
  // polish step along each free parameter, while one of them ends higher (0: none).
  int polish_rounds = 3;
  double polish_step_deg = 0.5;
  double polish_step_m = 0.05;
  int random_starts = 4;       // besides the guess (the paper: 2; 4 on evidence, docs/accuracy.md)
  double start_spread_deg = 5.0;  // random starts: uniform within guess +- these
  double start_spread_m = 1.0;
  std::uint64_t seed = 1;
  std::array<bool, 6> locked{};  // true: held at the guess

  // Throws std::invalid_argument with one line naming the bad option.
  void validate() const;
};

// A seeded uniform offset within +-spread_deg (angles) / +-spread_m (translations); locked
// parameters get 0 (the draw is made for every parameter, so locks do not shift the stream).
Xi random_offset(SeededRandom& random, double spread_deg, double spread_m, const std::array<bool, 6>& locked);

// Parses "roll,pitch,z" style lists (names: roll pitch yaw x y z, or tx ty tz).
std::array<bool, 6> parse_locked_parameters(const std::string& text);

struct LocalResult {
  Xi start{};
  Xi xi{};
  double objective_start = 0.0;
  double objective = 0.0;
  int evaluations = 0;
  std::string nlopt_status;
};

struct CalibrationResult {
  Xi initial_xi{};
  Xi xi{};
  double objective_initial = 0.0;
  double objective = 0.0;
  int evaluations = 0;
  std::size_t best_start = 0;
  std::vector<LocalResult> starts;
};

// The search box around a centre: +- options.bound_deg on angles, +- options.bound_m on translations.
struct XiBox {
  Xi lower{}, upper{};
  Xi centre() const {
    Xi c{};
    for (int k = 0; k < 6; ++k) c[k] = 0.5 * (lower[k] + upper[k]);
    return c;
  }
  Xi half_width() const {
    Xi w{};
    for (int k = 0; k < 6; ++k) w[k] = 0.5 * (upper[k] - lower[k]);
    return w;
  }
};
XiBox bounds_around(const Xi& centre, const CalibrationOptions& options);

// Maximises the cost's objective from `start` within the box [lower, upper] (through phi's
// optimum first when options.phi_stage and the objective is not phi; evaluations count both).
LocalResult refine_locally(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& start,
                           const Xi& lower, const Xi& upper, const CalibrationOptions& options);

CalibrationResult calibrate(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& initial_xi,
                            const CalibrationOptions& options);

}  // namespace liraco
