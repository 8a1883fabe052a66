// Bees Algorithm (paper §5). The contract and the choices made where the paper is silent are
// documented at run_bees in optimiser.hpp and in neighbourhood.hpp.

#include <algorithm>
#include <stdexcept>
#include <string>

#include "optimise/neighbourhood.hpp"
#include "optimise/optimiser.hpp"
#include "optimise/detail/run.hpp"

namespace pipegrasp::optimise {
namespace {

struct Site {
  frame::GridGrasp grasp;
  std::uint64_t index = 0;
  evaluate::GraspScore score;
  double ngh = 0;      ///< relative neighbourhood size, shrinking
  int stagnation = 0;  ///< consecutive iterations without improvement
};

void validate(const parse::OptimiserSettings& s) {
  const parse::BeesSettings& b = s.bees;
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("Bees Algorithm settings: " + what);
  };
  if (s.max_iterations < 1) fail("max_iterations must be at least 1");
  if (b.ns < 1) fail("ns must be at least 1");
  if (b.ne < 0 || b.nb < 0 || b.nre < 0 || b.nrb < 0) fail("ne, nb, nre and nrb must be >= 0");
  if (b.nb > b.ns) fail("nb must not exceed ns");
  if (b.ne > b.nb) fail("ne must not exceed nb");
  if (static_cast<long long>(b.ne) * b.nre + static_cast<long long>(b.nb - b.ne) * b.nrb > b.ns) {
    fail("ne*nre + (nb-ne)*nrb must not exceed ns");
  }
  if (b.stlim < 1) fail("stlim must be at least 1");
  if (!(b.neighbourhood > 0 && b.neighbourhood <= 1)) fail("neighbourhood must lie in (0, 1]");
  if (!(b.shrink > 0 && b.shrink <= 1)) fail("shrink must lie in (0, 1]");
}

bool site_before(const Site& a, const Site& b) {
  return detail::ranks_before(a.score, a.index, b.score, b.index);
}

}  // namespace

OptimiserResult run_bees(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                         const parse::OptimiserSettings& settings, const BatchEvaluator& evaluate,
                         const GenerationObserver& observer) {
  validate(settings);
  const Strategy strategy = parse_strategy(settings.strategy);
  const parse::BeesSettings& b = settings.bees;
  Random random(settings.seed);
  detail::Run run(grid, settings, evaluate, observer);

  std::vector<Candidate> candidates;
  std::vector<double> cutoffs;   // parallel to candidates: a recruit matters only if it beats its site
  std::vector<Site> population;  // the sites and scouts the next iteration ranks

  // The new scouts of an iteration are the last entries of `candidates`, from `first` on.
  auto add_scouts = [&](std::size_t first, const std::vector<evaluate::GraspScore>& scores) {
    for (std::size_t i = first; i < candidates.size(); ++i) {
      population.push_back(Site{candidates[i].grasp, grid.index_of(candidates[i].grasp),
                                scores[i], b.neighbourhood, 0});
    }
  };

  candidates.reserve(static_cast<std::size_t>(b.ns));
  for (int i = 0; i < b.ns; ++i) candidates.push_back({random_grasp(grid, random), std::nullopt});
  add_scouts(0, run.evaluate_iteration(candidates));

  while (!run.done()) {
    // Rank; a grasp held twice (a scout landing on a site, two sites converging) keeps only
    // its first holder — surviving sites come before scouts, so the site keeps its state.
    std::stable_sort(population.begin(), population.end(), site_before);
    population.erase(std::unique(population.begin(), population.end(),
                                 [](const Site& x, const Site& y) { return x.index == y.index; }),
                     population.end());
    std::vector<Site> sites(population.begin(),
                            population.begin() + std::min<std::ptrdiff_t>(
                                                     b.nb, static_cast<std::ptrdiff_t>(population.size())));
    population.clear();

    candidates.clear();
    cutoffs.clear();
    std::vector<std::size_t> recruits_begin;  // per site, its first recruit in `candidates`
    for (std::size_t s = 0; s < sites.size(); ++s) {
      recruits_begin.push_back(candidates.size());
      const int recruits = static_cast<int>(s) < b.ne ? b.nre : b.nrb;
      const double cutoff = detail::cutoff_beating(sites[s].score);
      for (int r = 0; r < recruits; ++r) {
        candidates.push_back(
            {local_search_grasp(frame, grid, sites[s].grasp, sites[s].ngh, strategy, random),
             sites[s].grasp});
        cutoffs.push_back(cutoff);
      }
    }
    recruits_begin.push_back(candidates.size());
    const std::size_t scouts_begin = candidates.size();
    while (candidates.size() < static_cast<std::size_t>(b.ns)) {
      candidates.push_back({random_grasp(grid, random), std::nullopt});
      cutoffs.push_back(evaluate::GraspScore::kInfinityCost);
    }

    const std::vector<evaluate::GraspScore> scores = run.evaluate_iteration(candidates, cutoffs);

    for (std::size_t s = 0; s < sites.size(); ++s) {
      Site& site = sites[s];
      std::size_t best = recruits_begin[s];
      for (std::size_t i = recruits_begin[s] + 1; i < recruits_begin[s + 1]; ++i) {
        if (detail::ranks_before(scores[i], grid.index_of(candidates[i].grasp), scores[best],
                                 grid.index_of(candidates[best].grasp))) {
          best = i;
        }
      }
      if (best < recruits_begin[s + 1] && evaluate::better(scores[best], site.score)) {
        site.grasp = candidates[best].grasp;
        site.index = grid.index_of(site.grasp);
        site.score = scores[best];
        site.stagnation = 0;
      } else {
        site.ngh *= b.shrink;
        ++site.stagnation;
      }
      if (site.stagnation < b.stlim) population.push_back(site);  // else abandoned
    }
    add_scouts(scouts_begin, scores);
  }
  return std::move(run).result();
}

}  // namespace pipegrasp::optimise
