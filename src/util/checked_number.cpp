#include "liraco/util/checked_number.hpp"

#include <charconv>
#include <cmath>

namespace liraco {

std::optional<double> parse_finite_number(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty() || token.front() == '+')
    return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<double> parse_number_in(std::string_view token, double min, double max) {
  const std::optional<double> value = parse_finite_number(token);
  if (!value || !(*value >= min && *value <= max)) return std::nullopt;
  return value;
}

}  // namespace liraco
