// Particle swarm optimisation (paper §6.1). Contract and choices: run_pso in optimiser.hpp.

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "optimise/neighbourhood.hpp"
#include "optimise/optimiser.hpp"
#include "optimise/detail/run.hpp"

namespace pipegrasp::optimise {
namespace {

constexpr double kInertia = 0.7;
constexpr double kCognitive = 2.0;  // c1
constexpr double kSocial = 2.0;     // c2

struct Particle {
  int section = 0;
  int theta = 0;
  double len = 0;  ///< grid steps, in [0, last len index of `section`]
  double phi = 0;  ///< grid steps, in [0, phi_count)
  double v_len = 0, v_phi = 0;
  frame::GridGrasp at;  ///< the rounded position, evaluated
  frame::GridGrasp best;
  std::uint64_t best_index = 0;
  evaluate::GraspScore best_score;
};

}  // namespace

OptimiserResult run_pso(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                        const parse::OptimiserSettings& settings, const BatchEvaluator& evaluate,
                        const GenerationObserver& observer) {
  const parse::PsoSettings& pso = settings.pso;
  if (settings.max_iterations < 1) throw std::invalid_argument("PSO settings: max_iterations must be at least 1");
  if (pso.population < 2) throw std::invalid_argument("PSO settings: population must be at least 2");
  if (!(pso.connectivity > 0 && pso.connectivity <= 1)) {
    throw std::invalid_argument("PSO settings: connectivity must lie in (0, 1]");
  }
  const auto n = static_cast<std::size_t>(pso.population);
  // floor() as the paper's "fractional part is truncated"; the 1e-9 keeps 0.5·34 at 17.
  const auto connected = std::min<std::size_t>(
      n - 1, static_cast<std::size_t>(std::floor(pso.connectivity * static_cast<double>(n) + 1e-9)));
  const double phi_count = grid.phi_count();
  double v_len_max = 1;
  for (int s = 0; s < static_cast<int>(frame.sections().size()); ++s) {
    v_len_max = std::max(v_len_max, static_cast<double>(last_len_index(grid, s)));
  }
  const double v_phi_max = phi_count / 2.0;

  Random random(settings.seed);
  detail::Run run(grid, settings, evaluate, observer);
  std::vector<Particle> swarm(n);
  std::vector<Candidate> candidates(n);
  std::vector<double> cutoffs(n);

  auto round_position = [&](Particle& p) {
    p.at.section = p.section;
    p.at.theta_index = p.theta;
    p.at.len_index = clamp_len(grid, p.section, std::llround(p.len));
    p.at.phi_index = wrap_phi(grid, std::llround(p.phi));
  };
  // Signed shortest difference to − from on the φ circle, in steps.
  auto phi_towards = [&](double to, double from) {
    double d = std::fmod(to - from, phi_count);
    if (d >= phi_count / 2) d -= phi_count;
    if (d < -phi_count / 2) d += phi_count;
    return d;
  };

  for (std::size_t i = 0; i < n; ++i) {
    Particle& p = swarm[i];
    const frame::GridGrasp g = random_grasp(grid, random);
    p.section = g.section;
    p.theta = g.theta_index;
    p.len = g.len_index;
    p.phi = g.phi_index;
    round_position(p);
    candidates[i] = {p.at, std::nullopt};
  }
  {
    const std::vector<evaluate::GraspScore> scores = run.evaluate_iteration(candidates);
    for (std::size_t i = 0; i < n; ++i) {
      swarm[i].best = swarm[i].at;
      swarm[i].best_index = grid.index_of(swarm[i].at);
      swarm[i].best_score = scores[i];
    }
  }

  std::vector<Eigen::Vector3d> points(n);
  std::vector<std::size_t> order(n);
  std::vector<std::size_t> neighbourhood_best(n);
  while (!run.done()) {
    for (std::size_t i = 0; i < n; ++i) points[i] = grasp_point_mm(frame, grid, swarm[i].at);
    for (std::size_t i = 0; i < n; ++i) {
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::swap(order[0], order[i]);  // the particle itself always belongs
      std::vector<double> distance(n);
      for (std::size_t j = 0; j < n; ++j) distance[j] = (points[j] - points[i]).squaredNorm();
      std::partial_sort(order.begin() + 1, order.begin() + 1 + static_cast<std::ptrdiff_t>(connected),
                        order.end(), [&](std::size_t a, std::size_t b) {
                          return distance[a] != distance[b] ? distance[a] < distance[b] : a < b;
                        });
      std::size_t best = i;
      for (std::size_t k = 1; k <= connected; ++k) {
        const Particle& q = swarm[order[k]];
        if (detail::ranks_before(q.best_score, q.best_index, swarm[best].best_score,
                                 swarm[best].best_index)) {
          best = order[k];
        }
      }
      neighbourhood_best[i] = best;
    }

    for (std::size_t i = 0; i < n; ++i) {
      Particle& p = swarm[i];
      const frame::GridGrasp& own = p.best;
      const frame::GridGrasp& social = swarm[neighbourhood_best[i]].best;
      const double r1 = random.unit(), r2 = random.unit(), r3 = random.unit(), r4 = random.unit();
      p.v_len = kInertia * p.v_len + kCognitive * r1 * (own.len_index - p.len) +
                kSocial * r2 * (social.len_index - p.len);
      p.v_phi = kInertia * p.v_phi + kCognitive * r3 * phi_towards(own.phi_index, p.phi) +
                kSocial * r4 * phi_towards(social.phi_index, p.phi);
      p.v_len = std::clamp(p.v_len, -v_len_max, v_len_max);
      p.v_phi = std::clamp(p.v_phi, -v_phi_max, v_phi_max);
      p.len += p.v_len;
      p.phi = std::fmod(p.phi + p.v_phi, phi_count);
      if (p.phi < 0) p.phi += phi_count;

      // The discrete variables: 0.3 personal best, 0.4 neighbourhood best, 0.3 unchanged.
      auto pick = [&](int mine, int personal, int neighbours) {
        const double u = random.unit();
        return u < 0.3 ? personal : u < 0.7 ? neighbours : mine;
      };
      p.section = pick(p.section, own.section, social.section);
      p.theta = pick(p.theta, own.theta_index, social.theta_index);
      const double last = last_len_index(grid, p.section);
      if (p.len < 0 || p.len > last) {
        p.len = std::clamp(p.len, 0.0, last);
        p.v_len = 0;
      }
      round_position(p);
      candidates[i] = {p.at, std::nullopt};
      // The new position matters only if it beats the personal best.
      cutoffs[i] = detail::cutoff_beating(p.best_score);
    }

    const std::vector<evaluate::GraspScore> scores = run.evaluate_iteration(candidates, cutoffs);
    for (std::size_t i = 0; i < n; ++i) {
      Particle& p = swarm[i];
      if (evaluate::better(scores[i], p.best_score)) {
        p.best = p.at;
        p.best_index = grid.index_of(p.at);
        p.best_score = scores[i];
      }
    }
  }
  return std::move(run).result();
}

}  // namespace pipegrasp::optimise
