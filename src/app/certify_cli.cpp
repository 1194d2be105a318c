#include "certify_cli.hpp"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace liraco::app {

void CertifyCli::add_to(CLI::App& command) {
  command.add_flag("--certify", certify,
                   "certify the optimum: phi's branch-and-bound over the bounds box (--bound-deg / --bound-m around the "
                   "guess), seeded with the search's optimum; a better point it finds becomes the estimate");
  command.add_option("--certify-gap", gap,
                     "certified when no extrinsic in the box can beat the best by more than this share (0.5% or 0.005)")
      ->capture_default_str();
  command.add_option("--certify-max-boxes", options.max_boxes, "certify: boxes bounded at most")->capture_default_str();
  command.add_option("--certify-max-seconds", options.max_seconds,
                     "certify: stop after this long (0: no limit); the gap reached is then reported")
      ->capture_default_str();
  command.add_option("--certify-batch", options.batch,
                     "certify: boxes split a step, their halves bounded together (across MPI ranks: give at least "
                     "twice the ranks); the search depends on it, never on the ranks")
      ->capture_default_str();
  command.add_option("--certify-range-m", options.characteristic_range_m,
                     "certify: boxes split along their widest parameter, angles as arcs at this range [m] (0: the scoring "
                     "points' mean range)")
      ->capture_default_str();
}

std::optional<CertifyOptions> CertifyCli::resolve() const {
  if (!certify) return std::nullopt;
  CertifyOptions resolved = options;
  resolved.gap = parse_certify_gap(gap);
  resolved.validate();
  return resolved;
}

double parse_certify_gap(const std::string& text) {
  const bool percent = !text.empty() && text.back() == '%';
  const std::string number = percent ? text.substr(0, text.size() - 1) : text;
  std::size_t used = 0;
  double value = -1.0;
  try {
    value = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (number.empty() || used != number.size() || !std::isfinite(value))
    throw std::invalid_argument("--certify-gap '" + text + "': expected a share such as 0.5% or 0.005");
  return percent ? value / 100.0 : value;
}

std::function<void(const GapStep&)> certify_progress() {
  auto last = std::make_shared<double>(-10.0);
  return [last](const GapStep& step) {
    if (step.seconds - *last < 2.0) return;
    *last = step.seconds;
    const double gap = step.best != 0.0 ? (step.upper_bound - step.best) / std::abs(step.best) : INFINITY;
    std::cerr << "certify: best " << std::setprecision(8) << step.best << ", upper bound " << step.upper_bound << ", gap "
              << std::setprecision(3) << 100.0 * gap << "% after " << step.boxes << " boxes (" << std::fixed
              << std::setprecision(1) << step.seconds << " s)\n"
              << std::defaultfloat;
  };
}

}  // namespace liraco::app
