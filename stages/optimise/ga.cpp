// Genetic algorithm (paper §6.1). Contract and choices: run_ga in optimiser.hpp.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "optimise/neighbourhood.hpp"
#include "optimise/optimiser.hpp"
#include "optimise/detail/run.hpp"

namespace pipegrasp::optimise {
namespace {

struct Individual {
  frame::GridGrasp grasp;
  std::uint64_t index = 0;
  evaluate::GraspScore score;
};

bool before(const Individual& a, const Individual& b) {
  return detail::ranks_before(a.score, a.index, b.score, b.index);
}

// The gene vector (S, len, φ, θ) by position, for single-point crossover.
int& gene(frame::GridGrasp& g, int k) {
  switch (k) {
    case 0: return g.section;
    case 1: return g.len_index;
    case 2: return g.phi_index;
    default: return g.theta_index;
  }
}

// Uniform in [a − r, a + r] ∩ [0, last]: sampled within the intersection rather than clamped,
// so that the limits are not favoured.
int mutate_bounded(int a, int r, int last, Random& random) {
  return random.between(std::max(0, a - r), std::min(last, a + r));
}

}  // namespace

OptimiserResult run_ga(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                       const parse::OptimiserSettings& settings, const BatchEvaluator& evaluate,
                       const GenerationObserver& observer) {
  const parse::GaSettings& ga = settings.ga;
  if (settings.max_iterations < 1) throw std::invalid_argument("GA settings: max_iterations must be at least 1");
  if (ga.population < 2) throw std::invalid_argument("GA settings: population must be at least 2");
  if (!(ga.mutation_rate >= 0 && ga.mutation_rate <= 1)) {
    throw std::invalid_argument("GA settings: mutation_rate must lie in [0, 1]");
  }
  const auto size = static_cast<std::size_t>(ga.population);
  const int sections = static_cast<int>(frame.sections().size());
  // The paper's ±100 mm and ±100° mutation ranges, in grid steps.
  const int len_range = std::max(1, static_cast<int>(std::lround(100.0 / grid.len_step_mm())));
  const int phi_range = std::max(1, static_cast<int>(std::lround(100.0 / grid.phi_step_deg())));

  Random random(settings.seed);
  detail::Run run(grid, settings, evaluate, observer);
  std::vector<Candidate> candidates;
  std::vector<Individual> population;

  auto score_all = [&](std::vector<Individual>& into) {
    const std::vector<evaluate::GraspScore> scores = run.evaluate_iteration(candidates);
    into.clear();
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      into.push_back({candidates[i].grasp, grid.index_of(candidates[i].grasp), scores[i]});
    }
  };
  auto tournament = [&]() -> const Individual& {
    const Individual& a = population[random.below(size)];
    const Individual& b = population[random.below(size)];
    return before(b, a) ? b : a;
  };
  auto mutate = [&](frame::GridGrasp& g) {
    if (random.chance(ga.mutation_rate)) {
      g.section = random.between(0, sections - 1);
      g.len_index = clamp_len(grid, g.section, g.len_index);
    }
    if (random.chance(ga.mutation_rate)) {
      g.len_index = mutate_bounded(g.len_index, len_range, last_len_index(grid, g.section), random);
    }
    if (random.chance(ga.mutation_rate)) {
      // φ is periodic: its limits are no barrier, the range wraps round the circle.
      g.phi_index = 2 * phi_range + 1 >= grid.phi_count()
                        ? random.between(0, grid.phi_count() - 1)
                        : wrap_phi(grid, static_cast<long long>(g.phi_index) +
                                             random.between(-phi_range, phi_range));
    }
    if (random.chance(ga.mutation_rate)) g.theta_index = 1 - g.theta_index;
  };

  for (std::size_t i = 0; i < size; ++i) candidates.push_back({random_grasp(grid, random), std::nullopt});
  score_all(population);

  std::vector<Individual> offspring;
  while (!run.done()) {
    candidates.clear();
    while (candidates.size() < size) {
      frame::GridGrasp a = tournament().grasp;
      frame::GridGrasp b = tournament().grasp;
      // Single-point crossover, rate 1: the cut falls between two of the four genes.
      const int cut = random.between(1, 3);
      for (int k = cut; k < 4; ++k) std::swap(gene(a, k), gene(b, k));
      a.len_index = clamp_len(grid, a.section, a.len_index);
      b.len_index = clamp_len(grid, b.section, b.len_index);
      mutate(a);
      mutate(b);
      candidates.push_back({a, std::nullopt});
      if (candidates.size() < size) candidates.push_back({b, std::nullopt});
    }
    score_all(offspring);

    const Individual& elite = *std::min_element(population.begin(), population.end(), before);
    const bool kept = std::any_of(offspring.begin(), offspring.end(),
                                  [&](const Individual& o) { return o.index == elite.index; });
    if (!kept) *std::max_element(offspring.begin(), offspring.end(), before) = elite;
    population.swap(offspring);
  }
  return std::move(run).result();
}

}  // namespace pipegrasp::optimise
