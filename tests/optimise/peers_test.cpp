// The pagmo2 peer algorithms: the continuous relaxation rounds every decision vector to a valid
// grid grasp, the single fitness orders grasps as Deb's rules do, runs are deterministic per
// seed and keep to their budget, and each peer finds the optimum of a small synthetic problem.
#include "optimise/peers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "optimise/random.hpp"
#include "synthetic.hpp"

namespace pipegrasp::optimise {
namespace {

const PeerAlgorithm kPeers[] = {PeerAlgorithm::pso, PeerAlgorithm::sga, PeerAlgorithm::bee_colony, PeerAlgorithm::de};

frame::PipeFrame pipe1() { return frame::PipeFrame::build(test::pipe1_spec()); }

void expect_valid(const frame::GraspGrid& grid, const frame::GridGrasp& g, int sections) {
  ASSERT_GE(g.section, 0);
  ASSERT_LT(g.section, sections);
  ASSERT_GE(g.len_index, 0);
  ASSERT_LT(g.len_index, grid.len_count(g.section));
  ASSERT_GE(g.phi_index, 0);
  ASSERT_LT(g.phi_index, grid.phi_count());
  ASSERT_TRUE(g.theta_index == 0 || g.theta_index == 1);
  ASSERT_EQ(grid.at(grid.index_of(g)), g);
}

TEST(PeerRounding, EveryDecisionVectorIsAValidGridGrasp) {
  const frame::PipeFrame frame = pipe1();
  const int sections = static_cast<int>(frame.sections().size());
  // 1 mm × 1° (every Pipe1 length a multiple of the step) and 30 mm × 7° (the 100 mm section
  // ends between grid points, 360° is not a multiple of the step).
  for (const auto& [len_step, phi_step] : {std::pair{1.0, 1.0}, std::pair{30.0, 7.0}}) {
    const frame::GraspGrid grid(frame, len_step, phi_step);
    const DecisionBounds box = decision_bounds(frame);
    Random random(7);
    for (int i = 0; i < 20000; ++i) {
      // Inside the box and up to half its width outside on either side.
      std::vector<double> x(4);
      for (std::size_t k = 0; k < 4; ++k) {
        const double width = box.upper[k] - box.lower[k];
        x[k] = box.lower[k] - 0.5 * width + 2 * width * random.unit();
      }
      expect_valid(grid, nearest_grid_grasp(frame, grid, x), sections);
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    expect_valid(grid, nearest_grid_grasp(frame, grid, std::vector<double>{nan, nan, nan, nan}), sections);
  }
}

TEST(PeerRounding, EdgesOfTheBox) {
  const frame::PipeFrame frame = pipe1();
  const frame::GraspGrid grid(frame, 1.0, 1.0);
  const int last = static_cast<int>(frame.sections().size()) - 1;
  const DecisionBounds box = decision_bounds(frame);
  EXPECT_EQ(box.lower[0], -0.5);
  EXPECT_EQ(box.upper[0], last + 0.5);
  auto at = [&](double s, double f, double phi, double theta) {
    return nearest_grid_grasp(frame, grid, std::vector<double>{s, f, phi, theta});
  };
  // Section index: the box's ends belong to the first and last section; halves round to the
  // nearest index, each section owning a width of 1.
  EXPECT_EQ(at(-0.5, 0, 0, 0).section, 0);
  EXPECT_EQ(at(last + 0.5, 0, 0, 0).section, last);
  EXPECT_EQ(at(0.49, 0, 0, 0).section, 0);
  EXPECT_EQ(at(0.51, 0, 0, 0).section, 1);
  EXPECT_EQ(at(2.0, 0, 0, 0).section, 2);
  // len fraction 0 is the section's start, 1 its end (S5 is 400 mm long: 401 positions).
  EXPECT_EQ(at(4, 0.0, 0, 0).len_index, 0);
  EXPECT_EQ(at(4, 1.0, 0, 0).len_index, 400);
  EXPECT_EQ(at(4, 0.5, 0, 0).len_index, 200);
  EXPECT_EQ(at(5, 1.0, 0, 0).len_index, 100);  // S6, 100 mm
  // φ: −180° is index 0, +180° wraps onto it, 179.4° rounds to 179°, 179.6° wraps too.
  EXPECT_EQ(at(0, 0, -180, 0).phi_index, 0);
  EXPECT_EQ(at(0, 0, 180, 0).phi_index, 0);
  EXPECT_EQ(at(0, 0, 179.4, 0).phi_index, 359);
  EXPECT_EQ(at(0, 0, 179.6, 0).phi_index, 0);
  EXPECT_EQ(at(0, 0, 0, 0).phi_index, 180);
  // θ: below one half is 0°, from one half on 180°.
  EXPECT_EQ(at(0, 0, 0, 0.0).theta_index, 0);
  EXPECT_EQ(at(0, 0, 0, 0.49).theta_index, 0);
  EXPECT_EQ(at(0, 0, 0, 0.5).theta_index, 1);
  EXPECT_EQ(at(0, 0, 0, 1.0).theta_index, 1);
  // On a 30 mm grid the 100 mm section S6 ends at the 90 mm point (index 3).
  const frame::GraspGrid coarse(frame, 30.0, 7.0);
  EXPECT_EQ(nearest_grid_grasp(frame, coarse, std::vector<double>{5, 1.0, 0, 0}).len_index, 3);
  EXPECT_EQ(nearest_grid_grasp(frame, coarse, std::vector<double>{5, 0.5, 0, 0}).len_index, 2);  // 50 → 60
}

TEST(PeerFitness, OrdersScoresAsDebsRules) {
  std::vector<evaluate::GraspScore> scores;
  for (double total : {0.0, 4.76, 4.7638, 7.0, 120.0, 9.9e5}) {
    evaluate::GraspScore s;
    s.total = total;
    scores.push_back(s);
  }
  for (int cost : {1, 2, 3, 22, 1000}) {
    evaluate::GraspScore s;
    s.constraint_cost = cost;  // total stays kInfinityCost, as the evaluator leaves it
    scores.push_back(s);
  }
  for (const auto& a : scores) {
    for (const auto& b : scores) {
      EXPECT_EQ(evaluate::better(a, b), deb_fitness(a) < deb_fitness(b))
          << a.constraint_cost << "/" << a.total << " vs " << b.constraint_cost << "/" << b.total;
    }
  }
  evaluate::GraspScore huge;
  huge.total = kInfeasibleFitness;
  EXPECT_THROW(deb_fitness(huge), std::domain_error);
}

TEST(PeerBudget, GenerationsReachTheBudget) {
  for (PeerAlgorithm a : kPeers) {
    for (int population : {34, 51, 102}) {
      PeerSettings s;
      s.algorithm = a;
      s.population = population;
      const std::uint64_t calls =
          static_cast<std::uint64_t>(population) + peer_generations(s) * peer_calls_per_generation(a, population);
      EXPECT_GE(calls, 1530u);
      EXPECT_LT(calls - peer_calls_per_generation(a, population), 1530u) << peer_name(a) << " " << population;
    }
  }
  PeerSettings pso;
  EXPECT_EQ(peer_generations(pso), 44u);  // 34 × 45 = 1530
  PeerSettings abc;
  abc.algorithm = PeerAlgorithm::bee_colony;
  EXPECT_EQ(peer_generations(abc), 22u);  // 34 + 22 × 68 = 1530
}

TEST(PeerRun, DeterministicPerSeedAndWithinBudget) {
  const test::Synthetic problem;
  for (PeerAlgorithm a : kPeers) {
    SCOPED_TRACE(peer_name(a));
    PeerSettings s;
    s.algorithm = a;
    s.seed = 11;
    std::uint64_t sent = 0;
    const std::thread::id caller = std::this_thread::get_id();
    const BatchEvaluator counting = [&](std::span<const frame::GridGrasp> grasps, std::span<const double>,
                                        std::span<evaluate::GraspScore> scores) {
      ASSERT_EQ(std::this_thread::get_id(), caller);  // pagmo evaluates nothing on threads of its own
      ASSERT_EQ(grasps.size(), 1u);
      sent += grasps.size();
      scores[0] = problem.score(grasps[0]);
    };
    const OptimiserResult r1 = run_peer(problem.frame, problem.grid, s, counting);
    const OptimiserResult r2 = run_peer(problem.frame, problem.grid, s, problem.evaluator());
    test::expect_same_result(r1, r2);
    EXPECT_EQ(r1.generated, 1530u);  // no target: the whole budget
    EXPECT_EQ(r1.evaluations, sent);
    EXPECT_LE(r1.evaluations, r1.generated);
    ASSERT_FALSE(r1.trace.empty());
    EXPECT_EQ(r1.trace.back().generated, r1.generated);
    EXPECT_EQ(r1.iterations, static_cast<int>(r1.trace.size()));
    EXPECT_EQ(r1.trace.back().best, r1.best);
    EXPECT_EQ(r1.score.total, problem.score(r1.best).total);

    s.seed = 12;
    const OptimiserResult other = run_peer(problem.frame, problem.grid, s, problem.evaluator());
    EXPECT_FALSE(other.best == r1.best && other.evaluations == r1.evaluations);

    s.budget = 100;  // cut inside a generation (and, for 34, inside the third)
    const OptimiserResult cut = run_peer(problem.frame, problem.grid, s, problem.evaluator());
    EXPECT_EQ(cut.generated, 100u);
  }
}

// A smooth bowl on Pipe1's coarse grid (25 mm × 15°: 2592 grasps) around S4:75:-150:180, with
// the grasps more than 250 mm from it infeasible: the peers must find its exact optimum.
struct Bowl {
  frame::PipeFrame frame = pipe1();
  frame::GraspGrid grid{frame, 25.0, 15.0};
  frame::GridGrasp optimum{test::S4, 3, 2, 1};
  static constexpr double kOptimalCost = 5.0;

  evaluate::GraspScore score(const frame::GridGrasp& g) const {
    const auto point = [&](const frame::GridGrasp& x) -> Eigen::Vector3d {
      return frame.point_on(x.section, grid.len_mm(x) / 1000.0) * 1000.0;
    };
    const double mm = (point(g) - point(optimum)).norm();
    evaluate::GraspScore s;
    if (mm > 250) {
      s.constraint_cost = 1 + static_cast<int>((mm - 250) / 100);
      return s;
    }
    const double phi = test::Synthetic::phi_gap(grid.phi_deg(g), grid.phi_deg(optimum));
    s.total = kOptimalCost + 0.01 * mm + 0.02 * phi + (g.theta_index == optimum.theta_index ? 0 : 0.5);
    return s;
  }
};

TEST(PeerRun, FindsTheOptimumOfASmallProblem) {
  const Bowl bowl;
  const BatchEvaluator evaluator = [&](std::span<const frame::GridGrasp> grasps, std::span<const double>,
                                       std::span<evaluate::GraspScore> scores) {
    for (std::size_t i = 0; i < grasps.size(); ++i) scores[i] = bowl.score(grasps[i]);
  };
  for (PeerAlgorithm a : kPeers) {
    int found = 0;
    for (std::uint32_t seed = 1; seed <= 20; ++seed) {
      PeerSettings s;
      s.algorithm = a;
      s.seed = seed;
      s.target_cost = Bowl::kOptimalCost;
      const OptimiserResult r = run_peer(bowl.frame, bowl.grid, s, evaluator);
      if (r.reached_target) {
        ++found;
        EXPECT_EQ(r.best, bowl.optimum);
        EXPECT_LE(r.generated, 1530u);
        EXPECT_EQ(r.trace.back().generated, r.generated);
      }
    }
    std::printf("[ rate     ] %s: %d/20 seeds found the optimum\n", peer_name(a).c_str(), found);
    EXPECT_GE(found, 14) << peer_name(a);
  }
}

TEST(PeerRun, RejectsUnusableSettings) {
  const test::Synthetic problem;
  PeerSettings s;
  s.algorithm = PeerAlgorithm::de;
  s.population = 4;
  EXPECT_THROW(run_peer(problem.frame, problem.grid, s, problem.evaluator()), std::invalid_argument);
  s.algorithm = PeerAlgorithm::pso;
  s.population = 1;
  EXPECT_THROW(run_peer(problem.frame, problem.grid, s, problem.evaluator()), std::invalid_argument);
  s.population = 34;
  s.budget = 0;
  EXPECT_THROW(run_peer(problem.frame, problem.grid, s, problem.evaluator()), std::invalid_argument);
  EXPECT_EQ(parse_peer_algorithm("pagmo-abc"), PeerAlgorithm::bee_colony);
  EXPECT_FALSE(parse_peer_algorithm("abc").has_value());
  for (PeerAlgorithm a : kPeers) EXPECT_EQ(parse_peer_algorithm(peer_name(a)), a);
}

}  // namespace
}  // namespace pipegrasp::optimise
