#include "optimise/optimiser.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>


namespace pipegrasp::optimise {

bool reaches_target(const evaluate::GraspScore& score, double target) noexcept {
  return score.feasible() && score.total <= target + 0.001 * std::abs(target);
}

OptimiserResult optimise(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                         const parse::OptimiserSettings& settings, const BatchEvaluator& evaluate,
                         const GenerationObserver& observer, const BatchBounder& bound) {
  if (settings.algorithm == "bees") return run_bees(frame, grid, settings, evaluate, observer, bound);
  if (settings.algorithm == "ga") return run_ga(frame, grid, settings, evaluate, observer);
  if (settings.algorithm == "pso") return run_pso(frame, grid, settings, evaluate, observer);
  if (settings.algorithm == "exhaustive") {
    throw std::invalid_argument("the exhaustive search is not an optimise() algorithm");
  }
  throw std::invalid_argument("unknown optimiser algorithm '" + settings.algorithm +
                              "' (expected bees, ga or pso)");
}

}  // namespace pipegrasp::optimise
