#include "evaluate/objectives.hpp"

#include <stdexcept>
#include <string>

#include "parse/order.hpp"

namespace pipegrasp::evaluate {

ObjectiveVector weights_of(const parse::ObjectiveSettings& settings) {
  ObjectiveVector weights;
  if (settings.ahp) {
    // The schema fixes the matrix's order to the number of objectives.
    if (settings.ahp_weights.size() != kObjectiveCount) {
      throw std::invalid_argument("an AHP matrix of order " + std::to_string(settings.ahp_weights.size()) +
                                  " for " + std::to_string(kObjectiveCount) + " objectives");
    }
    for (std::size_t k = 0; k < kObjectiveCount; ++k) weights[k] = settings.ahp_weights[k];
    return weights;
  }
  // The schema requires a weight for every objective and allows no other key.
  std::array<bool, kObjectiveCount> given{};
  for (const auto& [key, value] : settings.named_weights) {
    std::size_t k = 0;
    while (k < kObjectiveCount && kObjectives[k].weight_key != key) ++k;
    if (k == kObjectiveCount) throw std::invalid_argument("objective.weights." + key + " names no objective");
    weights[k] = value;
    given[k] = true;
  }
  for (std::size_t k = 0; k < kObjectiveCount; ++k) {
    if (!given[k]) throw std::invalid_argument("objective.weights has no " + std::string(kObjectives[k].weight_key));
  }
  return weights;
}

}  // namespace pipegrasp::evaluate
