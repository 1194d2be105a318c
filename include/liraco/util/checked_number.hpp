#pragma once
// The one parser of the numbers liraco reads from files and option lists: the whole token must
// be a finite decimal number ("nan", "inf", "1e999", "12abc" and "" are not).
#include <optional>
#include <string_view>

namespace liraco {

std::optional<double> parse_finite_number(std::string_view token);

// As above, and within [min, max].
std::optional<double> parse_number_in(std::string_view token, double min, double max);

}  // namespace liraco
