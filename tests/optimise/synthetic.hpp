#pragma once
// A synthetic grasp problem on the paper's real Pipe1 frame, with a known optimum, for testing
// the optimisers without the (expensive) real evaluator.
//
// Pipe1 on a 1 mm × 1° grid: 1256 len positions × 360 φ × 2 θ = 904 320 grasps.
//  - Main basin, around the hidden optimum O = S4:79:-155:180 (cost 10): every grasp whose
//    point lies within 150 mm of O's point (on S3 near N4, S4, S5 near N4) and whose φ is
//    within 60° of −155° is feasible, with total 10 + 0.008·(distance mm + |Δφ°|) + 0.5 if
//    θ ≠ 180°. It crosses the T-junction at N4, where Str3 can follow it and Str2 cannot.
//  - Deceptive basin on S1 and S2 (larger, so more scouts land in it), φ within 90° of 30°:
//    total 10.5 + 0.008·(distance mm to S2:100 + |Δφ − 30°|) + 0.5 if θ ≠ 0°. Its best,
//    S2:100:30:0, is 5% worse than O.
//  - Everything else is infeasible; the constraint cost grows with the distance from the
//    nearer basin (in φ inside a basin's span, in mm outside), like more waypoints failing.
// 28% of the grid is feasible, in two disconnected regions. The ±0.1% band around the optimum
// (total ≤ 10.01) holds O (10) and its four grid neighbours (len ± 1 mm, φ ± 1°: 10.008),
// clear of the band's edge (the next ring costs 10.016): like the real problem's, a small
// neighbourhood. Finding the exact O is tested separately.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "evaluate/evaluator.hpp"
#include "frame/pipe_frame.hpp"
#include "support/paper_pipes.hpp"
#include "optimise/optimiser.hpp"
#include "parse/order.hpp"

namespace pipegrasp::optimise::test {

inline frame::PipeSpec pipe1_spec() { return pipegrasp::test::paper_pipe1_spec(); }

// Section indices of Pipe1.
inline constexpr int S1 = 0, S2 = 1, S3 = 2, S4 = 3, S5 = 4, S6 = 5;

struct Synthetic {
  frame::PipeFrame frame = frame::PipeFrame::build(pipe1_spec());
  frame::GraspGrid grid{frame, 1.0, 1.0};
  frame::GridGrasp optimum{S4, 79, 25, 1};      // S4:79:-155:180
  frame::GridGrasp decoy{S2, 100, 210, 0};      // S2:100:30:0
  static constexpr double kOptimalCost = 10.0;
  double slope = 0.008; ///< cost per mm and per degree away from a basin's best
  /// The main basin's feasible part: within this many mm and degrees of O (a needle when small);
  /// the rest of its span (150 mm) violates constraints, more the farther out.
  double feasible_mm = 150, feasible_deg = 60;

  Eigen::Vector3d point(const frame::GridGrasp& g) const {
    return frame.point_on(g.section, grid.len_mm(g) / 1000.0) * 1000.0;
  }
  static double phi_gap(double a, double b) {
    const double d = std::fmod(std::abs(a - b), 360.0);
    return std::min(d, 360.0 - d);
  }

  evaluate::GraspScore score(const frame::GridGrasp& g) const {
    evaluate::GraspScore s;
    const double phi = grid.phi_deg(g);
    const double main_mm = (point(g) - point(optimum)).norm();
    const double main_phi = phi_gap(phi, grid.phi_deg(optimum));
    const bool decoy_span = g.section == S1 || g.section == S2;
    const double decoy_mm = (point(g) - point(decoy)).norm();
    const double decoy_phi = phi_gap(phi, grid.phi_deg(decoy));
    if (main_mm <= feasible_mm && main_phi <= feasible_deg) {
      s.constraint_cost = 0;
      s.total = 10.0 + slope * (main_mm + main_phi) + (g.theta_index == 1 ? 0.0 : 0.5);
    } else if (decoy_span && decoy_phi <= 90) {
      s.constraint_cost = 0;
      s.total = 10.5 + slope * (decoy_mm + decoy_phi) + (g.theta_index == 0 ? 0.0 : 0.5);
    } else {
      int cc = 0;
      if (main_mm <= 150) {
        cc = 1 + static_cast<int>((std::max(main_mm - feasible_mm, 0.0) + std::max(main_phi - feasible_deg, 0.0)) / 30);
      } else if (decoy_span) {
        cc = 1 + static_cast<int>((decoy_phi - 90) / 30);
      } else {
        cc = 4 + static_cast<int>((main_mm - 150) / 50);
      }
      s.constraint_cost = std::min(cc, 22);
    }
    return s;
  }

  /// A lower bound in the manner of evaluate::lower_bound: a basin's cost formula wherever the
  /// grasp lies within the basin's span (as the IK-only path cost, collision-free or not) — the
  /// lower of the two where both apply — less a slack of 0 to 0.016 that varies from grasp to
  /// grasp; kInfinityCost elsewhere (out of reach). Never above a feasible grasp's total.
  double bound(const frame::GridGrasp& g) const {
    const double phi = grid.phi_deg(g);
    const double main_mm = (point(g) - point(optimum)).norm();
    double b = evaluate::GraspScore::kInfinityCost;
    if (main_mm <= 150) {
      b = 10.0 + slope * (main_mm + phi_gap(phi, grid.phi_deg(optimum))) + (g.theta_index == 1 ? 0.0 : 0.5);
    }
    if (g.section == S1 || g.section == S2) {
      b = std::min(b, 10.5 + slope * ((point(g) - point(decoy)).norm() + phi_gap(phi, grid.phi_deg(decoy))) +
                          (g.theta_index == 0 ? 0.0 : 0.5));
    }
    return b < evaluate::GraspScore::kInfinityCost ? b - 0.004 * static_cast<double>(grid.index_of(g) % 5) : b;
  }

  /// A BatchBounder of bound(); counts the grasps it bounds in `bounded`.
  BatchBounder bounder(std::uint64_t* bounded = nullptr) const {
    return [this, bounded](std::span<const frame::GridGrasp> grasps, std::span<double> bounds) {
      for (std::size_t i = 0; i < grasps.size(); ++i) bounds[i] = bound(grasps[i]);
      if (bounded) *bounded += grasps.size();
    };
  }

  /// A BatchEvaluator that records every grasp it is sent.
  BatchEvaluator evaluator(std::vector<std::uint64_t>* sent = nullptr, int* calls = nullptr) const {
    return [this, sent, calls](std::span<const frame::GridGrasp> grasps, std::span<const double>,
                               std::span<evaluate::GraspScore> scores) {
      if (calls) ++*calls;
      for (std::size_t i = 0; i < grasps.size(); ++i) {
        scores[i] = score(grasps[i]);
        if (sent) sent->push_back(grid.index_of(grasps[i]));
      }
    };
  }

  /// Evaluates a batch back to front, split between two threads: a caller that partitions
  /// the work differently must not change the run.
  BatchEvaluator reversed_two_threads() const {
    return [this](std::span<const frame::GridGrasp> grasps, std::span<const double>,
                  std::span<evaluate::GraspScore> scores) {
      const std::size_t n = grasps.size();
      auto part = [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = end; k-- > begin;) scores[k] = score(grasps[k]);
      };
      std::thread other(part, n / 2, n);
      part(0, n / 2);
      other.join();
    };
  }

  /// Returns a bounded score, at exactly the cutoff, for every grasp that cannot beat its
  /// cutoff — infeasible ones included — as the harshest evaluator the contract allows.
  /// Counts them in `bounded`.
  BatchEvaluator bounding(int* bounded) const {
    return [this, bounded](std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
                           std::span<evaluate::GraspScore> scores) {
      for (std::size_t i = 0; i < grasps.size(); ++i) {
        scores[i] = score(grasps[i]);
        if (cutoffs[i] < evaluate::GraspScore::kInfinityCost && !(scores[i].feasible() && scores[i].total < cutoffs[i])) {
          scores[i] = evaluate::GraspScore{};
          scores[i].total = cutoffs[i];
          scores[i].bounded = true;
          ++*bounded;
        }
      }
    };
  }
};

/// The paper's Table 5 set No. 7: ne 1, nre 10, nb 4, nrb 3, ns 34, 45 iterations.
inline parse::OptimiserSettings bees_set7(const std::string& strategy, std::uint32_t seed) {
  parse::OptimiserSettings s;
  s.algorithm = "bees";
  s.strategy = strategy;
  s.seed = seed;
  s.max_iterations = 45;
  s.bees = {34, 1, 4, 10, 3, 10, 0.1, 0.8};
  return s;
}

/// Bit-identical results: same best grasp and score, counts and trace.
inline void expect_same_result(const OptimiserResult& a, const OptimiserResult& b) {
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.score.constraint_cost, b.score.constraint_cost);
  EXPECT_EQ(a.score.total, b.score.total);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.generated, b.generated);
  EXPECT_EQ(a.reached_target, b.reached_target);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    EXPECT_EQ(a.trace[i].iteration, b.trace[i].iteration);
    EXPECT_EQ(a.trace[i].evaluations, b.trace[i].evaluations);
    EXPECT_EQ(a.trace[i].generated, b.trace[i].generated);
    EXPECT_EQ(a.trace[i].best_total, b.trace[i].best_total);
    EXPECT_EQ(a.trace[i].best_constraint_cost, b.trace[i].best_constraint_cost);
    EXPECT_EQ(a.trace[i].best, b.trace[i].best);
  }
}

}  // namespace pipegrasp::optimise::test
