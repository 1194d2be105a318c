#pragma once
// --certify and its options, shared by calibrate and trials.
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

#include "liraco/search/branch_and_bound.hpp"

namespace liraco::app {

struct CertifyCli {
  bool certify = false;
  std::string gap = "0.5%";  // a share of the best: "0.5%" or 0.005
  CertifyOptions options;
  void add_to(CLI::App& command);
  // The options when --certify is given (validated), else nothing; throws std::invalid_argument.
  std::optional<CertifyOptions> resolve() const;
};

// "0.5%" or "0.005": a share; throws std::invalid_argument naming --certify-gap.
double parse_certify_gap(const std::string& text);

// The gap closing, on stderr, at most every two seconds.
std::function<void(const GapStep&)> certify_progress();

}  // namespace liraco::app
