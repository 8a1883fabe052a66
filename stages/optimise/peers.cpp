// pagmo2 algorithms on the grasp grid; the contract is documented in peers.hpp.

#include "optimise/peers.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/bee_colony.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/threading.hpp>
#include <pagmo/types.hpp>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include "optimise/detail/run.hpp"

namespace pipegrasp::optimise {
namespace {

// Thrown out of a fitness call to end pagmo's evolve() when the run is over (budget spent or
// target reached). Deliberately not a std::exception, so that nothing in between catches it.
struct RunOver {};

double clamped(double value, double lo, double hi) noexcept {
  if (!(value >= lo)) return lo;  // also NaN
  return value > hi ? hi : value;
}

// Everything one run accumulates. pagmo copies its problem freely, so the problem holds only a
// pointer to this; a run is single-threaded, so no locking is needed.
class PeerRun {
 public:
  PeerRun(const frame::PipeFrame& frame, const frame::GraspGrid& grid, const PeerSettings& settings,
          const BatchEvaluator& evaluate)
      : frame_(frame),
        grid_(grid),
        settings_(settings),
        evaluate_(evaluate),
        per_generation_(peer_calls_per_generation(settings.algorithm, settings.population)),
        generation_end_(static_cast<std::uint64_t>(settings.population)) {}

  double fitness(std::span<const double> x) {
    if (calls_ >= settings_.budget || reached_target_) throw RunOver{};
    ++calls_;
    const frame::GridGrasp grasp = nearest_grid_grasp(frame_, grid_, x);
    const std::uint64_t index = grid_.index_of(grasp);
    auto it = memo_.find(index);
    if (it == memo_.end()) {
      // pagmo's algorithms read every fitness exactly: no cutoff.
      evaluate::GraspScore score;
      const double no_cutoff = evaluate::GraspScore::kInfinityCost;
      evaluate_(std::span<const frame::GridGrasp>(&grasp, 1), std::span<const double>(&no_cutoff, 1),
                std::span<evaluate::GraspScore>(&score, 1));
      it = memo_.emplace(index, score).first;
      best_.offer(grasp, index, score);
      if (best_.reaches(settings_.target_cost)) reached_target_ = true;
    }
    if (calls_ == generation_end_) {
      record_generation();
      generation_end_ += per_generation_;
    }
    return deb_fitness(it->second);
  }

  OptimiserResult result() && {
    if (trace_.empty() || trace_.back().generated != calls_) record_generation();
    const int iterations = static_cast<int>(trace_.size());
    return best_.result(iterations, memo_.size(), calls_, reached_target_, std::move(trace_));
  }

 private:
  void record_generation() {
    trace_.push_back(best_.trace_entry(static_cast<int>(trace_.size()) + 1, memo_.size(), calls_));
  }

  const frame::PipeFrame& frame_;
  const frame::GraspGrid& grid_;
  const PeerSettings& settings_;
  const BatchEvaluator& evaluate_;
  std::uint64_t per_generation_;
  std::uint64_t generation_end_;  ///< fitness calls at which the current generation ends
  std::unordered_map<std::uint64_t, evaluate::GraspScore> memo_;
  std::uint64_t calls_ = 0;
  bool reached_target_ = false;
  detail::BestGrasp best_;
  std::vector<TraceEntry> trace_;
};

// The pagmo user-defined problem: the relaxed grasp box, fitness through PeerRun.
class GraspBoxProblem {
 public:
  GraspBoxProblem() = default;  // pagmo requires it; never evaluated
  GraspBoxProblem(PeerRun* run, DecisionBounds bounds) : run_(run), bounds_(bounds) {}

  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return {run_->fitness(x)}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(bounds_.lower.begin(), bounds_.lower.end()),
            pagmo::vector_double(bounds_.upper.begin(), bounds_.upper.end())};
  }
  // Keeps pagmo from evaluating this problem on several threads.
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }
  std::string get_name() const { return "pipegrasp grasp grid (continuous relaxation)"; }

 private:
  PeerRun* run_ = nullptr;
  DecisionBounds bounds_{{0, 0, 0, 0}, {1, 1, 1, 1}};
};

pagmo::algorithm make_algorithm(const PeerSettings& settings) {
  const unsigned generations = peer_generations(settings);
  const unsigned seed = settings.seed;
  switch (settings.algorithm) {
    case PeerAlgorithm::pso:
      return pagmo::algorithm(pagmo::pso(generations, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed));
    case PeerAlgorithm::sga:
      return pagmo::algorithm(
          pagmo::sga(generations, .90, 1., 0.02, 1., 2u, "exponential", "polynomial", "tournament", seed));
    case PeerAlgorithm::bee_colony:
      return pagmo::algorithm(pagmo::bee_colony(generations, 20u, seed));
    case PeerAlgorithm::de:
      // ftol = xtol = 0: de's "population has become flat" stops never fire (see peers.hpp).
      return pagmo::algorithm(pagmo::de(generations, 0.8, 0.9, 2u, 0.0, 0.0, seed));
  }
  throw std::invalid_argument("unknown peer algorithm");
}

}  // namespace

std::optional<PeerAlgorithm> parse_peer_algorithm(std::string_view name) noexcept {
  if (name == "pagmo-pso") return PeerAlgorithm::pso;
  if (name == "pagmo-sga") return PeerAlgorithm::sga;
  if (name == "pagmo-abc") return PeerAlgorithm::bee_colony;
  if (name == "pagmo-de") return PeerAlgorithm::de;
  return std::nullopt;
}

std::string peer_name(PeerAlgorithm algorithm) {
  switch (algorithm) {
    case PeerAlgorithm::pso:
      return "pagmo-pso";
    case PeerAlgorithm::sga:
      return "pagmo-sga";
    case PeerAlgorithm::bee_colony:
      return "pagmo-abc";
    case PeerAlgorithm::de:
      return "pagmo-de";
  }
  return "pagmo-unknown";
}

std::uint64_t peer_calls_per_generation(PeerAlgorithm algorithm, int population) noexcept {
  const auto n = static_cast<std::uint64_t>(std::max(population, 1));
  return algorithm == PeerAlgorithm::bee_colony ? 2 * n : n;
}

unsigned peer_generations(const PeerSettings& settings) noexcept {
  const auto population = static_cast<std::uint64_t>(std::max(settings.population, 1));
  if (settings.budget <= population) return 1;
  const std::uint64_t per = peer_calls_per_generation(settings.algorithm, settings.population);
  return static_cast<unsigned>((settings.budget - population + per - 1) / per);
}

DecisionBounds decision_bounds(const frame::PipeFrame& frame) {
  const double sections = static_cast<double>(frame.sections().size());
  return DecisionBounds{{-0.5, 0.0, -180.0, 0.0}, {sections - 0.5, 1.0, 180.0, 1.0}};
}

frame::GridGrasp nearest_grid_grasp(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                                    std::span<const double> x) {
  if (x.size() != 4) throw std::invalid_argument("nearest_grid_grasp: expected 4 decision variables");
  const DecisionBounds box = decision_bounds(frame);
  const int sections = static_cast<int>(frame.sections().size());
  frame::GridGrasp g;
  g.section = std::clamp(static_cast<int>(std::lround(clamped(x[0], box.lower[0], box.upper[0]))), 0, sections - 1);
  const double len_mm = clamped(x[1], 0.0, 1.0) * frame.section(g.section).length_m * 1000.0;
  g.len_index =
      std::clamp(static_cast<int>(std::lround(len_mm / grid.len_step_mm())), 0, grid.len_count(g.section) - 1);
  const double phi_steps = (clamped(x[2], -180.0, 180.0) + 180.0) / grid.phi_step_deg();
  g.phi_index = static_cast<int>(std::lround(phi_steps)) % grid.phi_count();  // +180° wraps to −180°
  g.theta_index = clamped(x[3], 0.0, 1.0) >= 0.5 ? 1 : 0;
  return g;
}

double deb_fitness(const evaluate::GraspScore& score) {
  if (!score.feasible()) return kInfeasibleFitness + score.constraint_cost;
  if (!(score.total < kInfeasibleFitness)) {
    throw std::domain_error("deb_fitness: a feasible total of " + std::to_string(score.total) +
                            " is not below the infeasible offset");
  }
  return score.total;
}

OptimiserResult run_peer(const frame::PipeFrame& frame, const frame::GraspGrid& grid, const PeerSettings& settings,
                         const BatchEvaluator& evaluate) {
  const int minimum = settings.algorithm == PeerAlgorithm::de ? 5 : 2;
  if (settings.population < minimum) {
    throw std::invalid_argument(peer_name(settings.algorithm) + ": population must be at least " +
                                std::to_string(minimum));
  }
  if (settings.budget == 0) throw std::invalid_argument(peer_name(settings.algorithm) + ": budget must be positive");
  PeerRun run(frame, grid, settings, evaluate);
  pagmo::problem problem{GraspBoxProblem(&run, decision_bounds(frame))};
  const pagmo::algorithm algorithm = make_algorithm(settings);
  try {
    pagmo::population population(problem, static_cast<pagmo::population::size_type>(settings.population),
                                 settings.seed);
    algorithm.evolve(population);
  } catch (const RunOver&) {
    // The budget is spent or the target reached; the run's state is in `run`.
  }
  return std::move(run).result();
}

}  // namespace pipegrasp::optimise
