#include <gtest/gtest.h>

#include <set>

#include "synthetic.hpp"

namespace pipegrasp::optimise {
namespace {

using test::Synthetic;

parse::OptimiserSettings ga(int population, double mutation_rate, int iterations, std::uint32_t seed) {
  parse::OptimiserSettings s;
  s.algorithm = "ga";
  s.seed = seed;
  s.max_iterations = iterations;
  s.ga = {population, mutation_rate};
  return s;
}

parse::OptimiserSettings pso(int population, double connectivity, int iterations, std::uint32_t seed) {
  parse::OptimiserSettings s;
  s.algorithm = "pso";
  s.seed = seed;
  s.max_iterations = iterations;
  s.pso = {population, connectivity};
  return s;
}

// Seeds out of `seeds` that reach the ±0.1% band of the synthetic optimum.
int reached(const Synthetic& problem, parse::OptimiserSettings s, int seeds, const char* label) {
  int n = 0;
  double evaluations = 0;
  s.target_cost = Synthetic::kOptimalCost;
  for (int seed = 1; seed <= seeds; ++seed) {
    s.seed = static_cast<std::uint32_t>(seed);
    const OptimiserResult r = optimise(problem.frame, problem.grid, s, problem.evaluator());
    n += r.reached_target;
    evaluations += static_cast<double>(r.evaluations);
  }
  std::printf("[ rate     ] %s: %d/%d reached, mean %.0f distinct evaluations\n", label, n, seeds,
              evaluations / seeds);
  return n;
}

// The paper's GA needs more evaluations than BA (Table 7: 2172 against 832–1100 over three
// pipes); with BA's budget of 1530 it reaches this problem's optimum on about a third of the
// seeds, with three times that budget (135 generations of 34) on most.
TEST(GaRate, ReachesTheOptimumOnMostSeedsWithATripleBudget) {
  const Synthetic problem;
  EXPECT_GE(reached(problem, ga(34, 0.2, 135, 1), 40, "GA 34/0.2, 135 generations"), 30);
}

TEST(GaRate, EveryPaperSettingRuns) {
  const Synthetic problem;
  int total = 0;
  for (int population : {34, 51, 102}) {
    for (double rate : {0.2, 0.3, 0.4}) {
      const int generations = 3 * 1530 / population;
      total += reached(problem, ga(population, rate, generations, 1), 10,
                       ("GA " + std::to_string(population) + "/" + std::to_string(rate)).c_str());
    }
  }
  EXPECT_GE(total, 45);  // of 90
}

TEST(Ga, GeneratesOnePopulationPerIterationAndKeepsItsBest) {
  const Synthetic problem;
  for (int population : {34, 51}) {  // 51: an odd population takes one child of the last pair
    std::vector<std::size_t> sizes;
    const OptimiserResult r = optimise(problem.frame, problem.grid, ga(population, 0.3, 20, 5),
                                       problem.evaluator(),
                                       [&](int, std::span<const Candidate> c) {
                                         sizes.push_back(c.size());
                                         for (const Candidate& x : c) {
                                           ASSERT_FALSE(x.site.has_value());
                                           ASSERT_LE(x.grasp.len_index, problem.grid.len_count(x.grasp.section) - 1);
                                           ASSERT_LT(x.grasp.phi_index, problem.grid.phi_count());
                                         }
                                       });
    EXPECT_EQ(sizes, std::vector<std::size_t>(20, static_cast<std::size_t>(population)));
    EXPECT_EQ(r.generated, 20u * static_cast<unsigned>(population));
  }
}

TEST(Ga, RefusesUnusableSettings) {
  const Synthetic problem;
  EXPECT_THROW(optimise(problem.frame, problem.grid, ga(1, 0.2, 10, 1), problem.evaluator()), std::invalid_argument);
  EXPECT_THROW(optimise(problem.frame, problem.grid, ga(34, 1.2, 10, 1), problem.evaluator()), std::invalid_argument);
}

// The paper's 45 iterations of a swarm of 34 (1530 grasps).
TEST(PsoRate, ReachesTheOptimumOnMostSeeds) {
  const Synthetic problem;
  EXPECT_GE(reached(problem, pso(34, 0.5, 45, 1), 40, "PSO 34/50%, 45 iterations"), 26);
}

TEST(PsoRate, EveryPaperSettingRuns) {
  const Synthetic problem;
  int total = 0;
  for (int population : {34, 51, 102}) {
    for (double connectivity : {0.1, 0.5, 1.0}) {
      total += reached(problem, pso(population, connectivity, 1530 / population, 1), 10,
                       ("PSO " + std::to_string(population) + "/" + std::to_string(connectivity)).c_str());
    }
  }
  EXPECT_GE(total, 45);  // of 90
}

TEST(Pso, GeneratesOneSwarmPerIteration) {
  const Synthetic problem;
  std::vector<std::size_t> sizes;
  const OptimiserResult r = optimise(problem.frame, problem.grid, pso(51, 0.1, 30, 3), problem.evaluator(),
                                     [&](int, std::span<const Candidate> c) {
                                       sizes.push_back(c.size());
                                       for (const Candidate& x : c) {
                                         ASSERT_LE(x.grasp.len_index, problem.grid.len_count(x.grasp.section) - 1);
                                         ASSERT_LT(x.grasp.phi_index, problem.grid.phi_count());
                                       }
                                     });
  EXPECT_EQ(sizes, std::vector<std::size_t>(30, 51u));
  EXPECT_EQ(r.generated, 30u * 51u);
  // A swarm converges: later iterations repeat grasps, so fewer are new.
  EXPECT_LT(r.evaluations, r.generated);
}

TEST(Pso, RefusesUnusableSettings) {
  const Synthetic problem;
  EXPECT_THROW(optimise(problem.frame, problem.grid, pso(1, 0.5, 10, 1), problem.evaluator()), std::invalid_argument);
  EXPECT_THROW(optimise(problem.frame, problem.grid, pso(34, 0.0, 10, 1), problem.evaluator()), std::invalid_argument);
}

}  // namespace
}  // namespace pipegrasp::optimise
