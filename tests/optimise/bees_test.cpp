#include <gtest/gtest.h>

#include <map>
#include <set>

#include "optimise/neighbourhood.hpp"
#include "synthetic.hpp"

namespace pipegrasp::optimise {
namespace {

using test::bees_set7;
using test::Synthetic;

// Seeds out of 50 on which BA with the paper's set No. 7 reaches the ±0.1% band of the
// synthetic optimum within its 45 iterations (1530 generated grasps). Measured: see the report
// printed by the test; the thresholds leave a margin for legitimate changes.
struct RateCase {
  const char* strategy;
  int at_least;
};

class BeesRate : public ::testing::TestWithParam<RateCase> {};

TEST_P(BeesRate, ReachesTheOptimumOnMostSeeds) {
  const Synthetic problem;
  int reached = 0;
  double evaluations = 0;
  for (std::uint32_t seed = 1; seed <= 50; ++seed) {
    parse::OptimiserSettings s = bees_set7(GetParam().strategy, seed);
    s.target_cost = Synthetic::kOptimalCost;
    const OptimiserResult r = optimise(problem.frame, problem.grid, s, problem.evaluator(), {}, problem.bounder());
    reached += r.reached_target;
    evaluations += static_cast<double>(r.evaluations);
    if (r.reached_target) {
      EXPECT_LE(r.score.total, 10.01);
    }
  }
  std::printf("[ rate     ] BA %s: %d/50 reached, mean %.0f distinct evaluations\n",
              GetParam().strategy, reached, evaluations / 50);
  EXPECT_GE(reached, GetParam().at_least);
}

INSTANTIATE_TEST_SUITE_P(BeesAlgorithm, BeesRate,
                         ::testing::Values(RateCase{"str1", 40}, RateCase{"str2", 45},
                                           RateCase{"str3", 45}, RateCase{"str4", 50}),
                         [](const auto& p) { return std::string(p.param.strategy); });

TEST(BeesAlgorithm, Str3FindsTheExactOptimumWithoutATarget) {
  const Synthetic problem;
  int exact = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const OptimiserResult r =
        optimise(problem.frame, problem.grid, bees_set7("str3", seed), problem.evaluator());
    EXPECT_EQ(r.iterations, 45);
    exact += r.best == problem.optimum;
  }
  EXPECT_GE(exact, 18);
}

// Every iteration generates exactly ns grasps, before repeats are removed: the nb sites'
// recruits (nre for the ne elite, nrb for the others), then the random scouts. Also when
// sites are abandoned often (stlim 1) and when fewer sites than nb exist.
TEST(BeesAlgorithm, GeneratesExactlyNsGraspsPerIteration) {
  const Synthetic problem;
  for (const char* strategy : {"str1", "str2", "str3"}) {
    for (int stlim : {1, 3, 10}) {
      parse::OptimiserSettings s = bees_set7(strategy, 11);
      s.bees.stlim = stlim;
      s.bees.nb = 7;
      s.bees.ne = 2;  // recruits 2·10 + 5·3 = 35 > 34 is refused, so:
      s.bees.nre = 8;  // 2·8 + 5·3 = 31, 3 scouts
      std::vector<int> per_iteration;
      std::vector<int> scouts;
      const OptimiserResult r = optimise(
          problem.frame, problem.grid, s, problem.evaluator(),
          [&](int iteration, std::span<const Candidate> c) {
            EXPECT_EQ(iteration, static_cast<int>(per_iteration.size()) + 1);
            per_iteration.push_back(static_cast<int>(c.size()));
            int n = 0;
            for (const Candidate& x : c) n += !x.site.has_value();
            scouts.push_back(n);
            if (iteration == 1) return;
            // Recruits come in blocks per site: 8, 8, then 3 each.
            std::size_t i = 0;
            for (int site = 0; i < c.size() && c[i].site; ++site) {
              const std::size_t size = site < 2 ? 8 : 3;
              for (std::size_t k = 0; k < size; ++k) ASSERT_EQ(c[i + k].site, c[i].site);
              i += size;
            }
            for (; i < c.size(); ++i) ASSERT_FALSE(c[i].site.has_value());
          });
      ASSERT_EQ(per_iteration.size(), 45u);
      for (int n : per_iteration) EXPECT_EQ(n, 34);
      EXPECT_EQ(scouts[0], 34);
      for (std::size_t i = 1; i < scouts.size(); ++i) EXPECT_GE(scouts[i], 3);
      EXPECT_EQ(r.generated, 45u * 34u);
      EXPECT_LE(r.evaluations, r.generated);
    }
  }
}

// A run in which the recruits of every site keep to the site's section (Str2), may change to
// any section within the neighbourhood (Str1), or change only to a section connected at one of
// the site's ends, and then only from near that end (Str3).
TEST(BeesAlgorithm, RecruitsFollowTheirStrategyInARun) {
  const Synthetic problem;
  const frame::PipeFrame& f = problem.frame;
  auto connected = [&](const frame::GridGrasp& site, const frame::GridGrasp& g) {
    for (bool at_start : {true, false}) {
      for (const frame::SectionEnd& e : f.neighbours(site.section, at_start)) {
        if (e.section == g.section) return true;
      }
    }
    return false;
  };
  std::map<std::string, int> crossings;
  for (const char* strategy : {"str1", "str2", "str3"}) {
    for (std::uint32_t seed = 1; seed <= 10; ++seed) {
      parse::OptimiserSettings s = bees_set7(strategy, seed);
      s.bees.neighbourhood = 0.5;
      optimise(f, problem.grid, s, problem.evaluator(), [&](int, std::span<const Candidate> c) {
        for (const Candidate& x : c) {
          if (!x.site) continue;
          ASSERT_LE(x.grasp.len_index, last_len_index(problem.grid, x.grasp.section));
          if (x.grasp.section == x.site->section) continue;
          ++crossings[strategy];
          ASSERT_NE(std::string(strategy), "str2");
          if (std::string(strategy) == "str3") {
            ASSERT_TRUE(connected(*x.site, x.grasp));
            const double gap = (grasp_point_mm(f, problem.grid, x.grasp) -
                                grasp_point_mm(f, problem.grid, *x.site)).norm();
            ASSERT_LE(gap, 0.25 * 400 + 1);  // the half-width on the longest section
          }
        }
      });
    }
  }
  EXPECT_EQ(crossings["str2"], 0);
  EXPECT_GT(crossings["str1"], 1000);
  EXPECT_GT(crossings["str3"], 10);
  EXPECT_LT(crossings["str3"], crossings["str1"]);
}

// Str4 evaluates a recruit only when its bound says it may beat its site: every grasp sent with a
// finite cutoff (the site's total, made the next double up) has a bound below it. Scouts go
// without a cutoff; they are the only grasps of an iteration that can repeat one scored before.
TEST(BeesAlgorithm, Str4EvaluatesOnlyRecruitsWhoseBoundMayBeatTheirSite) {
  const Synthetic problem;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    std::size_t sent = 0, with_cutoff = 0;
    std::uint64_t bounded = 0;
    const BatchEvaluator evaluator = [&](std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
                                         std::span<evaluate::GraspScore> scores) {
      for (std::size_t i = 0; i < grasps.size(); ++i) {
        scores[i] = problem.score(grasps[i]);
        ++sent;
        if (cutoffs[i] < evaluate::GraspScore::kInfinityCost) {
          ++with_cutoff;
          EXPECT_LT(problem.bound(grasps[i]), cutoffs[i]) << problem.grid.label(problem.frame, grasps[i]);
        }
      }
    };
    const OptimiserResult r = optimise(problem.frame, problem.grid, bees_set7("str4", seed), evaluator, {},
                                       problem.bounder(&bounded));
    EXPECT_EQ(r.iterations, 45);
    EXPECT_EQ(r.evaluations, sent);
    EXPECT_EQ(r.bounds, bounded);  // each distinct grasp bounded once
    EXPECT_GT(with_cutoff, 100u);
    EXPECT_GT(r.bounds, r.evaluations);
    EXPECT_EQ(r.best, problem.optimum);
  }
}

// The same run whether evaluations and bounds are computed in order or back to front on two
// threads.
TEST(BeesAlgorithm, Str4IsTheSameRunHoweverTheCallerSplitsTheWork) {
  const Synthetic problem;
  const BatchBounder two_threads = [&](std::span<const frame::GridGrasp> grasps, std::span<double> bounds) {
    auto part = [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = end; k-- > begin;) bounds[k] = problem.bound(grasps[k]);
    };
    std::thread other(part, grasps.size() / 2, grasps.size());
    part(0, grasps.size() / 2);
    other.join();
  };
  for (std::uint32_t seed : {3u, 4u}) {
    const parse::OptimiserSettings s = bees_set7("str4", seed);
    test::expect_same_result(optimise(problem.frame, problem.grid, s, problem.evaluator(), {}, problem.bounder()),
                             optimise(problem.frame, problem.grid, s, problem.reversed_two_threads(), {}, two_threads));
  }
}

TEST(BeesAlgorithm, RefusesUnusableSettings) {
  const Synthetic problem;
  auto refused = [&](auto change) {
    parse::OptimiserSettings s = bees_set7("str3", 1);
    change(s);
    EXPECT_THROW(optimise(problem.frame, problem.grid, s, problem.evaluator()), std::invalid_argument);
  };
  refused([](auto& s) { s.bees.ns = 0; });
  refused([](auto& s) { s.bees.nb = 35; });
  refused([](auto& s) { s.bees.ne = 5; });
  refused([](auto& s) { s.bees.nre = 30; });
  refused([](auto& s) { s.bees.stlim = 0; });
  refused([](auto& s) { s.bees.shrink = 0; });
  refused([](auto& s) { s.bees.neighbourhood = 1.5; });
  refused([](auto& s) { s.max_iterations = 0; });
  refused([](auto& s) { s.strategy = "str5"; });
  parse::OptimiserSettings str4 = bees_set7("str4", 1);
  EXPECT_THROW(optimise(problem.frame, problem.grid, str4, problem.evaluator()), std::invalid_argument);
}

// A needle: the main basin feasible only within 10 mm and 5° of O, and so steep that the ±0.1%
// band holds O alone, beside the larger decoy basin. Random scouts rarely land in the needle and
// Str3's recruits rarely hit O exactly; Str4's scouts and recruits skip what their bounds rule
// out and its best site searches its grid neighbours exactly. (Measured on seeds 101–150: Str3
// 5 of 50, Str4 49 — the miss ends on the decoy's best, the needle's bounds below it being too
// few for the scouts to find.)
TEST(BeesAlgorithm, Str4FindsANeedleOptimumStr3Misses) {
  Synthetic problem;
  problem.slope = 0.05;
  problem.feasible_mm = 10;
  problem.feasible_deg = 5;
  std::map<std::string, int> reached;
  std::map<std::string, double> evaluations;
  for (const char* strategy : {"str3", "str4"}) {
    for (std::uint32_t seed = 101; seed <= 150; ++seed) {
      parse::OptimiserSettings s = bees_set7(strategy, seed);
      s.target_cost = Synthetic::kOptimalCost;
      const OptimiserResult r = optimise(problem.frame, problem.grid, s, problem.evaluator(), {}, problem.bounder());
      if (r.reached_target) {
        EXPECT_EQ(r.best, problem.optimum);
      }
      reached[strategy] += r.reached_target;
      evaluations[strategy] += static_cast<double>(r.evaluations);
    }
    std::printf("[ needle   ] BA %s: %d/50 reached, mean %.0f distinct evaluations\n", strategy, reached[strategy],
                evaluations[strategy] / 50);
  }
  EXPECT_GE(reached["str4"], 48);
  EXPECT_LE(reached["str3"], 25);
  EXPECT_LT(evaluations["str4"], evaluations["str3"]);
}

}  // namespace
}  // namespace pipegrasp::optimise
