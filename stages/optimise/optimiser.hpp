#pragma once
// The metaheuristic optimisers of the paper (§5, §6.1): the Bees Algorithm with the local
// search strategies Str1, Str2 and Str3 (and pipegrasp's Str4, steered by lower bounds), a
// genetic algorithm and particle swarm optimisation.
// They search the discrete grasp grid (frame::GraspGrid) and compare grasps by Deb's rules
// (evaluate::better). The exhaustive search lives elsewhere.
//
// Evaluation contract. An optimiser never evaluates a grasp itself. Each iteration it generates
// its grasps (BA: exactly ns; GA: population; PSO: population), looks each up in a run-local
// memo keyed by grid index, and passes the grasps it has not seen before in this run, each
// once, as ONE call of the BatchEvaluator. The caller may evaluate that batch in any order, on
// any number of threads and through any cache; it must only write scores[i] for grasps[i].
// Because the optimiser reads the scores by position only after the call returns, the run does
// not depend on how the caller partitions the work.
//
// Cutoffs. With each grasp goes a cutoff: the total below which the optimiser needs its exact
// score. A BA recruit can only matter if it beats its site, a PSO particle's new position only
// if it beats the particle's personal best, so when that incumbent is feasible the evaluator's
// cutoff is the next double above its total (a grasp at exactly that total could still become
// the run's best by its lower grid index); kInfinityCost otherwise, and for BA scouts and the
// GA. The caller may return a `bounded` score for a grasp whose total cannot be below its
// cutoff (evaluate::EvaluationOptions::cutoff), which skips most of its collision checks, or
// the exact score; the run is the same either way, bit for bit. A bounded score is never the
// run's best, and a grasp whose memo entry is bounded below a later cutoff is sent again (it
// still counts as one distinct grasp).
//
// Determinism. All random choices come from one generator (optimise::Random, std::mt19937_64
// seeded with settings.seed, with this library's own distributions). The same frame, grid,
// settings and scores give the same result and trace, bit for bit, on any standard library.
// Ties between equally good grasps are broken by the lower grid index.
//
// Iterations. Iteration 1 is the random initial population (BA: ns scouts), and every later
// iteration generates as many grasps again; so max_iterations·ns is the BA's budget of
// generated grasps, as in the paper's Table 5 (ns × iteration = 1530).
//
// Stopping. A run stops after max_iterations iterations, or after the first iteration at whose
// end the best grasp reaches the target (see reaches_target).

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "evaluate/evaluator.hpp"
#include "frame/pipe_frame.hpp"
#include "parse/order.hpp"

namespace pipegrasp::optimise {

/// Scores grasps[i] into scores[i] for every i (the spans have the same size, never zero); may
/// return a bounded score where the grasp's score is not below cutoffs[i] (see Cutoffs above).
/// Called once per iteration at most, from the thread that called optimise().
using BatchEvaluator = std::function<void(std::span<const frame::GridGrasp> grasps,
                                          std::span<const double> cutoffs,
                                          std::span<evaluate::GraspScore> scores)>;

/// Fills bounds[i] with a lower bound on the total of grasps[i] (the spans have the same size,
/// never zero): no feasible grasp's total is below it, and kInfinityCost may say the grasp is
/// infeasible. The bound must depend on the grasp alone — not on the order, the thread or what
/// was bounded before — so the caller may compute the batch in any order on any number of
/// threads (evaluate::lower_bound, ParallelEvaluator::lower_bounds). A bound is not an
/// evaluation: it does not count in OptimiserResult::evaluations nor in the generated-grasp
/// budget. Only Str4 asks for bounds; called from the thread that called optimise().
using BatchBounder = std::function<void(std::span<const frame::GridGrasp> grasps, std::span<double> bounds)>;

/// One generated grasp, as shown to a GenerationObserver.
struct Candidate {
  frame::GridGrasp grasp;
  /// For a Bees Algorithm recruit, the site it was recruited around; empty for random scouts
  /// and for GA and PSO individuals.
  std::optional<frame::GridGrasp> site;
};

/// Sees every grasp an iteration generates, before the memo removes those seen before, in the
/// order they were generated (BA: the recruits site by site, best site first, then the random
/// scouts). For tests and diagnostics; it cannot change the run.
using GenerationObserver = std::function<void(int iteration, std::span<const Candidate>)>;

/// The state of the search at the end of one iteration, for convergence plots.
struct TraceEntry {
  int iteration = 0;                ///< 1-based; 1 is the initial population
  std::uint64_t evaluations = 0;    ///< distinct grasps evaluated so far in this run
  std::uint64_t generated = 0;      ///< grasps generated so far, repeats included
  double best_total = evaluate::GraspScore::kInfinityCost;  ///< total of the best grasp so far
  int best_constraint_cost = 0;     ///< Cost(C) of the best grasp so far
  frame::GridGrasp best;            ///< the best grasp so far
};

struct OptimiserResult {
  frame::GridGrasp best;            ///< best grasp found (Deb's rules, then lower grid index)
  evaluate::GraspScore score;       ///< its score as the BatchEvaluator returned it
  int iterations = 0;               ///< iterations run (≤ max_iterations)
  std::uint64_t evaluations = 0;    ///< distinct grasps sent to the BatchEvaluator
  std::uint64_t generated = 0;      ///< grasps generated, repeats included
  std::uint64_t bounds = 0;         ///< distinct grasps sent to the BatchBounder (Str4)
  bool reached_target = false;      ///< stopped because the target cost was reached
  std::vector<TraceEntry> trace;    ///< one entry per iteration
};

/// The paper's success test, "within ±0.1% of the known optimal cost", as a stopping rule:
/// true when `score` is feasible and score.total ≤ target + 0.001·|target|. A total below the
/// lower edge target − 0.1% also counts: the search has found a grasp better than the target,
/// and searching on cannot bring it back inside the band. (An infeasible grasp never reaches a
/// target.)
bool reaches_target(const evaluate::GraspScore& score, double target) noexcept;

/// Runs the optimiser settings.algorithm names ("bees", with settings.strategy; "ga"; "pso")
/// on the grid of `frame`. Throws std::invalid_argument for "exhaustive" or an unknown name,
/// and for settings no run can use (max_iterations < 1; BA: ns < 1, nb > ns, ne > nb,
/// ne·nre + (nb − ne)·nrb > ns, stlim < 1, neighbourhood or shrink outside (0, 1]; GA and PSO:
/// population < 2, mutation rate outside [0, 1], connectivity outside (0, 1]). Exceptions
/// from `evaluate` propagate unchanged. `bound` is required by the Bees Algorithm with Str4
/// (std::invalid_argument without it) and ignored otherwise.
OptimiserResult optimise(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                         const parse::OptimiserSettings& settings, const BatchEvaluator& evaluate,
                         const GenerationObserver& observer = {}, const BatchBounder& bound = {});

// The algorithms on their own (optimise() dispatches to them). Each documents in its source
// where the paper leaves a choice open.

/// Bees Algorithm, paper §5.1 (Algorithm 1, Table 2) with the §5.2 local search strategy.
///  - Iteration 1: ns random scouts. Later iterations: the population (surviving sites and
///    the last iteration's scouts, repeats of a grasp removed) is ranked by Deb's rules and
///    grid index; the best nb are sites, the first ne of them elite. An elite site recruits
///    nre bees, another best site nrb; the remaining ns − ne·nre − (nb − ne)·nrb bees are
///    random scouts (global search), so every iteration generates exactly ns grasps. When
///    fewer than nb sites exist, the recruits they cannot use become scouts as well.
///  - A site moves to its best recruit when that recruit is better by Deb's rules; otherwise
///    its neighbourhood shrinks by the factor `shrink` and its stagnation count grows. At
///    stlim non-improving iterations the site is abandoned: dropped from the population, its
///    place taken by random scouts. A new site starts with neighbourhood `neighbourhood`.
///  - Neighbourhoods: see neighbourhood_size and apply_move in optimise/neighbourhood.hpp.
///  - Str4 (pipegrasp's, not the paper's) keeps all of this and Str3's moves, but generates only
///    grasps new to the run whose lower bound (`bound`) says they may matter: a recruit must be
///    able to beat its site, a scout the best grasp so far (before a feasible one is found: reach
///    every waypoint). A slot is drawn again while it cannot, a bounded number of times (bees.cpp).
///    The best site fills up to half its recruits from its grid neighbours one step away, lowest
///    bound first, so that it ends on a local optimum of the grid. Recruit slots left empty become scouts, and scout slots
///    left empty take random grasps, so that every iteration still generates ns grasps.
OptimiserResult run_bees(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                         const parse::OptimiserSettings& settings, const BatchEvaluator& evaluate,
                         const GenerationObserver& observer = {}, const BatchBounder& bound = {});

/// Genetic algorithm, paper §6.1: real-value (grid index) encoding of (S, len, φ, θ); binary
/// tournament selection; single-point crossover with rate 1; each gene mutates with
/// probability mutation_rate: θ flips, S is drawn uniformly from all sections, len and φ
/// uniformly from [a − 100, a + 100] (mm and degrees, in grid steps) — len within its
/// section's limits, φ wrapping round the circle. len is clamped whenever a crossover or a
/// mutation changes its section. Generational replacement with one elite: the offspring
/// replace the parents, except that the best parent replaces the worst offspring unless the
/// same grasp is already among the offspring.
OptimiserResult run_ga(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                       const parse::OptimiserSettings& settings, const BatchEvaluator& evaluate,
                       const GenerationObserver& observer = {});

/// Particle swarm optimisation, paper §6.1: inertia 0.7, c1 = c2 = 2; a velocity for len and φ
/// only (φ differences taken the short way round the circle), continuous positions rounded to
/// the nearest grid grasp; S and θ each set to the personal best's, the neighbourhood best's
/// or kept, with probabilities 0.3, 0.4, 0.3. Each particle's neighbourhood is itself and the
/// floor(connectivity·N) particles (at most N − 1) whose grasp points on the pipe are closest
/// in Cartesian distance (ties: lower particle index), recomputed every iteration; at 100% it
/// is the whole swarm. Velocities start at zero and are limited to the variable's range (the
/// longest section; half the circle). A particle clamped at a section's end loses its len
/// velocity.
OptimiserResult run_pso(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                        const parse::OptimiserSettings& settings, const BatchEvaluator& evaluate,
                        const GenerationObserver& observer = {});

}  // namespace pipegrasp::optimise
