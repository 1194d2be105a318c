#include "liraco/occupancy/restrainer.hpp"

#include <stdexcept>

namespace liraco {

Restrainer restrainer_from_name(const std::string& name) {
  if (name == "parabolic") return Restrainer::kParabolic;
  if (name == "paper") return Restrainer::kPaper;
  if (name == "box") return Restrainer::kBox;
  if (name == "authors") return Restrainer::kAuthors;
  throw std::invalid_argument("unknown restrainer '" + name + "' (expected parabolic, paper, box or authors)");
}

const char* restrainer_name(Restrainer restrainer) {
  switch (restrainer) {
    case Restrainer::kParabolic: return "parabolic";
    case Restrainer::kPaper: return "paper";
    case Restrainer::kBox: return "box";
    case Restrainer::kAuthors: return "authors";
  }
  return "?";
}

}  // namespace liraco
