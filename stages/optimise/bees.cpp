// Bees Algorithm (paper §5). The contract and the choices made where the paper is silent are
// documented at run_bees in optimiser.hpp and in neighbourhood.hpp.

#include <algorithm>
#include <stdexcept>
#include <string>
#include <unordered_set>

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

// Str4: how many times an empty recruit slot and an empty scout slot are drawn for, at most.
constexpr int kRecruitDraws = 8;
constexpr int kScoutDraws = 16;

// Whether a grasp whose total is at least `bound` can matter against `cutoff` (a cutoff_beating
// value): a feasible incumbent is beaten only below its total, or at it by a lower grid index;
// without a feasible incumbent only a grasp that reaches every waypoint is worth evaluating.
bool may_beat(double bound, double cutoff) noexcept {
  return cutoff < evaluate::GraspScore::kInfinityCost ? bound <= cutoff
                                                      : bound < evaluate::GraspScore::kInfinityCost;
}

// One Str4 iteration's grasps, appended to `candidates` (recruits_begin as run_bees keeps it;
// the scouts follow the last site's recruits). Every grasp is new to the run and to the
// iteration, and its lower bound says it may beat its incumbent: a recruit its site, a scout
// the best grasp so far.
//  - The best site, when elite and feasible, fills up to half its slots from its 17 grid
//    neighbours one step away in len and φ, either θ (Str3's moves, so across a node too),
//    lowest bound first: every one that may beat it is evaluated within a few iterations, so a
//    site that stops moving sits on a local optimum of the grid, not a step beside it. The other
//    half keeps drawing farther afield, so that a long descent is not taken one step at a time.
//  - The other recruit slots draw Str3 recruits, each slot again while its draw cannot matter,
//    at most kRecruitDraws times; a slot still empty goes to the scouts.
//  - Scouts are random grasps, each slot drawn again likewise at most kScoutDraws times; any
//    slot still empty takes a random grasp as it comes, so that the iteration has ns grasps.
// The draws of one round are bounded in one call.
void bounded_iteration(const frame::PipeFrame& frame, const frame::GraspGrid& grid, const parse::BeesSettings& b,
                       const std::vector<Site>& sites, Random& random, detail::Run& run,
                       std::vector<Candidate>& candidates, std::vector<double>& cutoffs,
                       std::vector<std::size_t>& recruits_begin) {
  // Slot groups: one per site, then the scouts.
  const std::size_t scouts = sites.size();
  std::vector<std::vector<frame::GridGrasp>> chosen(sites.size() + 1);
  std::vector<std::size_t> wanted(sites.size() + 1, 0);
  std::vector<double> cutoff(sites.size() + 1, run.best().cutoff());
  for (std::size_t s = 0; s < sites.size(); ++s) {
    wanted[s] = static_cast<std::size_t>(static_cast<int>(s) < b.ne ? b.nre : b.nrb);
    cutoff[s] = detail::cutoff_beating(sites[s].score);
  }
  std::unordered_set<std::uint64_t> taken;  // generated in this iteration
  // Group s takes g while it has fewer than `room` grasps, if g may matter and is new.
  auto take = [&](std::size_t s, const frame::GridGrasp& g, double bound, std::size_t room) {
    const std::uint64_t index = grid.index_of(g);
    if (chosen[s].size() == room || !may_beat(bound, cutoff[s]) || run.scored(index) || taken.contains(index)) return;
    taken.insert(index);
    chosen[s].push_back(g);
  };

  if (!sites.empty() && b.ne > 0 && sites[0].score.feasible()) {
    std::vector<frame::GridGrasp> ring;
    for (int d_len = -1; d_len <= 1; ++d_len) {
      for (int d_phi = -1; d_phi <= 1; ++d_phi) {
        for (const bool flip : {false, true}) {
          if (d_len == 0 && d_phi == 0 && !flip) continue;
          ring.push_back(apply_move(frame, grid, sites[0].grasp, LocalMove{0, d_len, d_phi, flip}, Strategy::str4, random));
        }
      }
    }
    const std::vector<double> bounds = run.bounds(ring);
    std::vector<std::size_t> order(ring.size());
    for (std::size_t i = 0; i < ring.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      if (bounds[x] != bounds[y]) return bounds[x] < bounds[y];
      return grid.index_of(ring[x]) < grid.index_of(ring[y]);
    });
    const std::size_t ring_slots = (wanted[0] + 1) / 2;
    for (std::size_t i : order) take(0, ring[i], bounds[i], ring_slots);
  }

  // Rounds of one draw per empty slot of the groups in [first, last).
  auto draw_rounds = [&](std::size_t first, std::size_t last, int rounds) {
    for (int round = 0; round < rounds; ++round) {
      std::vector<frame::GridGrasp> pool;
      std::vector<std::size_t> owner;
      for (std::size_t s = first; s < last; ++s) {
        for (std::size_t k = chosen[s].size(); k < wanted[s]; ++k) {
          pool.push_back(s == scouts ? random_grasp(grid, random)
                                     : local_search_grasp(frame, grid, sites[s].grasp, sites[s].ngh, Strategy::str4, random));
          owner.push_back(s);
        }
      }
      if (pool.empty()) return;
      const std::vector<double> bounds = run.bounds(pool);
      for (std::size_t i = 0; i < pool.size(); ++i) take(owner[i], pool[i], bounds[i], wanted[owner[i]]);
    }
  };
  draw_rounds(0, scouts, kRecruitDraws);
  std::size_t recruits = 0;
  for (std::size_t s = 0; s < scouts; ++s) recruits += chosen[s].size();
  wanted[scouts] = static_cast<std::size_t>(b.ns) - recruits;
  draw_rounds(scouts, scouts + 1, kScoutDraws);
  while (chosen[scouts].size() < wanted[scouts]) chosen[scouts].push_back(random_grasp(grid, random));

  for (std::size_t s = 0; s <= scouts; ++s) {
    recruits_begin.push_back(candidates.size());
    for (const frame::GridGrasp& g : chosen[s]) {
      candidates.push_back({g, s == scouts ? std::nullopt : std::optional<frame::GridGrasp>(sites[s].grasp)});
      cutoffs.push_back(s == scouts ? evaluate::GraspScore::kInfinityCost : cutoff[s]);
    }
  }
}

}  // namespace

OptimiserResult run_bees(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                         const parse::OptimiserSettings& settings, const BatchEvaluator& evaluate,
                         const GenerationObserver& observer, const BatchBounder& bound) {
  validate(settings);
  const Strategy strategy = parse_strategy(settings.strategy);
  const bool bounded = strategy == Strategy::str4;
  if (bounded && !bound) throw std::invalid_argument("the Bees Algorithm's Str4 needs a BatchBounder");
  const parse::BeesSettings& b = settings.bees;
  Random random(settings.seed);
  detail::Run run(grid, settings, evaluate, observer, bound);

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
  if (bounded) {
    std::vector<std::size_t> scouts_begin;
    bounded_iteration(frame, grid, b, {}, random, run, candidates, cutoffs, scouts_begin);
  } else {
    for (int i = 0; i < b.ns; ++i) candidates.push_back({random_grasp(grid, random), std::nullopt});
  }
  add_scouts(0, run.evaluate_iteration(candidates, cutoffs));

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
    if (bounded) {
      bounded_iteration(frame, grid, b, sites, random, run, candidates, cutoffs, recruits_begin);
    } else {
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
      while (candidates.size() < static_cast<std::size_t>(b.ns)) {
        candidates.push_back({random_grasp(grid, random), std::nullopt});
        cutoffs.push_back(evaluate::GraspScore::kInfinityCost);
      }
    }
    const std::size_t scouts_begin = recruits_begin.back();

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
