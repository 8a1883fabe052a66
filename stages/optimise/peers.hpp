#pragma once
// Peer optimisers: four algorithms of the pagmo2 library (particle swarm `pso`, the simple
// genetic algorithm `sga`, Karaboga's artificial bee colony `bee_colony` and differential
// evolution `de`) run on pipegrasp's grasp problem, so that the paper's optimisers can be
// benchmarked against independent, widely used implementations on the same evaluator and the
// same budget.
//
// The problem pagmo sees. pagmo's algorithms are continuous, unconstrained and single-objective,
// so the grasp grid is relaxed to a box of four continuous variables and every decision vector
// is rounded to the nearest grid grasp (nearest_grid_grasp):
//   x0  section index            in [−0.5, n − 0.5]  rounded to the nearest integer, clamped
//   x1  len as a fraction of that section's length, in [0, 1]
//   x2  φ in degrees             in [−180, 180]       rounded to the grid, 180° wrapping to −180°
//   x3  θ                        in [0, 1]            rounded: 0 → θ = 0°, 1 → θ = 180°
// The section bounds reach half a step beyond the first and last index so that every section
// gets the same width of the box. Constraints are handled by Deb's rules, as the paper's
// optimisers do (evaluate::better), mapped onto one fitness that preserves their order
// (deb_fitness): a feasible grasp scores its total cost, an infeasible one
// kInfeasibleFitness + Cost(C), above every feasible total.
//
// Budget. Like the paper's optimisers, a peer run is limited by the grasps it generates:
// `budget` fitness calls, repeats included (the paper's ns × iterations = 1530). pagmo is asked
// for the fewest generations that reach the budget (peer_generations) and the run is cut at
// exactly `budget` calls. A fitness call whose grasp the run has seen before is answered from a
// run-local memo keyed by grid index and is not sent to the evaluator again, so
// OptimiserResult::evaluations counts distinct grasps, as for the paper's optimisers.
//
// Stopping. A run stops after `budget` fitness calls, or as soon as the best grasp so far
// reaches settings.target_cost (reaches_target) — at that fitness call, not at the end of its
// generation: pagmo's generations are not visible from outside an evolve() call, and the
// difference is at most one generation's evaluations. The run's state lives outside pagmo, so
// stopping part way through a generation loses nothing.
//
// Parallelism. None inside pagmo: the problem declares itself not thread-safe and no batch
// fitness evaluator or island is used, so a run is single-threaded and its time comparable with
// the paper's optimisers' runs. Determinism: pagmo's algorithms and populations take the run
// seed; the same frame, grid, settings and scores give the same result.
//
// Hyperparameters are pagmo's defaults, except that de's flatness stopping tests (ftol, xtol)
// are disabled so that, like every other algorithm here, it only stops at the budget or the
// target. The BatchEvaluator is called with one grasp per call.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "evaluate/evaluator.hpp"
#include "frame/pipe_frame.hpp"
#include "optimise/optimiser.hpp"

namespace pipegrasp::optimise {

enum class PeerAlgorithm { pso, sga, bee_colony, de };

/// "pagmo-pso", "pagmo-sga", "pagmo-abc" or "pagmo-de"; empty for any other name.
std::optional<PeerAlgorithm> parse_peer_algorithm(std::string_view name) noexcept;
/// The name parse_peer_algorithm accepts for `algorithm`.
std::string peer_name(PeerAlgorithm algorithm);

struct PeerSettings {
  PeerAlgorithm algorithm = PeerAlgorithm::pso;
  int population = 34;          ///< pagmo population size (de needs ≥ 5, the others ≥ 2)
  std::uint64_t budget = 1530;  ///< fitness calls, repeats included
  std::uint32_t seed = 1;
  std::optional<double> target_cost;  ///< stop once the best reaches it (reaches_target)
};

/// Fitness calls of one pagmo generation after the initial population: the population size;
/// for bee_colony twice that (employed and onlooker bees), plus at most one scout.
std::uint64_t peer_calls_per_generation(PeerAlgorithm algorithm, int population) noexcept;

/// Generations pagmo is asked for: the fewest with population + generations ·
/// peer_calls_per_generation ≥ budget (at least 1). The run is cut at `budget` calls.
unsigned peer_generations(const PeerSettings& settings) noexcept;

/// The box of the continuous relaxation, lower and upper bounds of x0 … x3 (see above).
struct DecisionBounds {
  std::array<double, 4> lower{};
  std::array<double, 4> upper{};
};
DecisionBounds decision_bounds(const frame::PipeFrame& frame);

/// The grid grasp nearest to decision vector x (4 values; values outside the box are clamped
/// into it, φ wraps round the circle). Always a valid grasp of `grid`.
frame::GridGrasp nearest_grid_grasp(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                                    std::span<const double> x);

/// Added to Cost(C) for an infeasible grasp's fitness: far above any feasible total of the
/// paper's problems (single digits to tens), so feasible always beats infeasible.
inline constexpr double kInfeasibleFitness = 1e6;

/// The single fitness that orders grasps as Deb's rules do: feasible → total; infeasible →
/// kInfeasibleFitness + Cost(C). Throws std::domain_error for a feasible total that is not
/// below kInfeasibleFitness (the mapping would no longer preserve the order).
double deb_fitness(const evaluate::GraspScore& score);

/// Runs the pagmo algorithm `settings` names on the grid of `frame`. The result's `generated`
/// is the number of fitness calls, `evaluations` the distinct grasps sent to `evaluate`,
/// `iterations` the generations begun (the initial population is iteration 1, as for the
/// paper's optimisers; a bee_colony generation counted as 2·population calls, its scouts
/// ignored), and `trace` has one entry at the end of each such generation and one where the
/// run stopped. The best grasp is the best by Deb's rules, then the lower grid index. Throws
/// std::invalid_argument for a population pagmo cannot use or a zero budget; exceptions from
/// `evaluate` propagate unchanged.
OptimiserResult run_peer(const frame::PipeFrame& frame, const frame::GraspGrid& grid, const PeerSettings& settings,
                         const BatchEvaluator& evaluate);

}  // namespace pipegrasp::optimise
