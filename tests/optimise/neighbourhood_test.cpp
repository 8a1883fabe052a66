#include "optimise/neighbourhood.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "synthetic.hpp"

namespace pipegrasp::optimise {
namespace {

using test::S1;
using test::S2;
using test::S3;
using test::S4;
using test::S5;
using test::S6;

class BeesNeighbourhood : public ::testing::Test {
 protected:
  frame::PipeFrame frame = frame::PipeFrame::build(test::pipe1_spec());
  frame::GraspGrid grid{frame, 1.0, 1.0};
  Random random{1};

  frame::GridGrasp move(Strategy strategy, frame::GridGrasp site, int d_len, int d_section = 0) {
    return apply_move(frame, grid, site, LocalMove{d_section, d_len, 0, false}, strategy, random);
  }
  // Every outcome of a Str3 move over many draws of the neighbour choice.
  std::set<std::pair<int, int>> str3_outcomes(frame::GridGrasp site, int d_len) {
    std::set<std::pair<int, int>> seen;
    for (int i = 0; i < 200; ++i) {
      const frame::GridGrasp g = move(Strategy::str3, site, d_len);
      seen.insert({g.section, g.len_index});
    }
    return seen;
  }
};

TEST_F(BeesNeighbourhood, SizesAreProportionsOfEachRange) {
  // S4 is 200 mm: ngh 0.1 gives a 20-step wide neighbourhood, ±10; φ: 36° wide, ±18.
  const frame::GridGrasp site{S4, 79, 25, 1};
  NeighbourhoodSize n = neighbourhood_size(frame, grid, site, 0.1, Strategy::str1);
  EXPECT_EQ(n.len, 10);
  EXPECT_EQ(n.phi, 18);
  EXPECT_EQ(n.section, 1);  // 0.1·5/2 rounds to 0; Str1 keeps at least one section
  EXPECT_DOUBLE_EQ(n.flip_probability, 0.1);
  n = neighbourhood_size(frame, grid, site, 0.8, Strategy::str1);
  EXPECT_EQ(n.section, 2);  // the paper's example: S-size 4 around S3 spans S1…S5
  EXPECT_DOUBLE_EQ(n.flip_probability, 0.5);
  EXPECT_EQ(neighbourhood_size(frame, grid, site, 0.8, Strategy::str2).section, 0);
  EXPECT_EQ(neighbourhood_size(frame, grid, site, 0.8, Strategy::str3).section, 0);
  // A shrunken neighbourhood still reaches the adjacent grid positions.
  n = neighbourhood_size(frame, grid, site, 1e-6, Strategy::str3);
  EXPECT_EQ(n.len, 1);
  EXPECT_EQ(n.phi, 1);
}

TEST_F(BeesNeighbourhood, Str1ChangesSectionAndClampsLen) {
  EXPECT_EQ(move(Strategy::str1, {S1, 190, 0, 0}, 30), (frame::GridGrasp{S1, 200, 0, 0}));
  EXPECT_EQ(move(Strategy::str1, {S1, 5, 0, 0}, -30), (frame::GridGrasp{S1, 0, 0, 0}));
  // S4 → S6 (100 mm): len 190 is clamped to the new section's limit.
  EXPECT_EQ(move(Strategy::str1, {S4, 190, 0, 0}, 0, 2), (frame::GridGrasp{S6, 100, 0, 0}));
  // Sections are clamped to the pipe's.
  EXPECT_EQ(move(Strategy::str1, {S5, 10, 0, 0}, 0, 4).section, S6);
  EXPECT_EQ(move(Strategy::str1, {S2, 10, 0, 0}, 0, -4).section, S1);

  // Sampled: the section moves independently of len, len always within its section.
  std::set<int> sections;
  int at_limit = 0;
  for (int i = 0; i < 5000; ++i) {
    const frame::GridGrasp g = local_search_grasp(frame, grid, {S3, 148, 100, 0}, 0.8, Strategy::str1, random);
    sections.insert(g.section);
    ASSERT_GE(g.len_index, 0);
    ASSERT_LE(g.len_index, last_len_index(grid, g.section));
    at_limit += g.len_index == last_len_index(grid, g.section);
  }
  EXPECT_EQ(sections, (std::set<int>{S1, S2, S3, S4, S5}));  // S3 ± 2: never S6
  EXPECT_GT(at_limit, 400);  // clamping piles the recruits that run off on the section's end
}

TEST_F(BeesNeighbourhood, Str2NeverLeavesTheSection) {
  EXPECT_EQ(move(Strategy::str2, {S3, 145, 0, 0}, 10), (frame::GridGrasp{S3, 150, 0, 0}));
  EXPECT_EQ(move(Strategy::str2, {S3, 3, 0, 0}, -10, 3), (frame::GridGrasp{S3, 0, 0, 0}));
  for (int s = 0; s < 6; ++s) {
    for (int len : {0, last_len_index(grid, s) / 2, last_len_index(grid, s)}) {
      for (int i = 0; i < 500; ++i) {
        const frame::GridGrasp g = local_search_grasp(frame, grid, {s, len, 7, 1}, 1.0, Strategy::str2, random);
        ASSERT_EQ(g.section, s);
        ASSERT_GE(g.len_index, 0);
        ASSERT_LE(g.len_index, last_len_index(grid, s));
      }
    }
  }
}

TEST_F(BeesNeighbourhood, Str3ContinuesOnTheConnectedSection) {
  // The paper's example: −10 on S3 (N3 → N4) continues on S2 (N2 → N3), from S2's end.
  EXPECT_EQ(str3_outcomes({S3, 0, 0, 0}, -10), (std::set<std::pair<int, int>>{{S2, 190}}));
  // S2's end node N3 is S3's start: +10 past it is 10 mm into S3.
  EXPECT_EQ(str3_outcomes({S2, 195, 0, 0}, 15), (std::set<std::pair<int, int>>{{S3, 10}}));
  // Within the section nothing crosses.
  EXPECT_EQ(str3_outcomes({S3, 50, 0, 0}, 10), (std::set<std::pair<int, int>>{{S3, 60}}));
  EXPECT_EQ(str3_outcomes({S3, 140, 0, 0}, 10), (std::set<std::pair<int, int>>{{S3, 150}}));
}

TEST_F(BeesNeighbourhood, Str3AtTheTJunctionN4) {
  // S3 ends at N4, where S4 and S5 start: 5 mm past N4 is len 5 on either, chosen at random.
  EXPECT_EQ(str3_outcomes({S3, 145, 0, 0}, 10), (std::set<std::pair<int, int>>{{S4, 5}, {S5, 5}}));
  // 7 mm before S4's start: on S3 (which ends at N4) 150 − 7, or on S5 (starts there) 7.
  EXPECT_EQ(str3_outcomes({S4, 3, 0, 0}, -10), (std::set<std::pair<int, int>>{{S3, 143}, {S5, 7}}));
  EXPECT_EQ(str3_outcomes({S5, 0, 0, 0}, -4), (std::set<std::pair<int, int>>{{S3, 146}, {S4, 4}}));
  // S5 ends at N6 where S6 starts; S6 starts at N6 where S5 ends.
  EXPECT_EQ(str3_outcomes({S5, 395, 0, 0}, 10), (std::set<std::pair<int, int>>{{S6, 5}}));
  EXPECT_EQ(str3_outcomes({S6, 2, 0, 0}, -10), (std::set<std::pair<int, int>>{{S5, 392}}));
  // One move crosses one node: an overshoot longer than the neighbour is clamped on it.
  EXPECT_EQ(str3_outcomes({S5, 395, 0, 0}, 150), (std::set<std::pair<int, int>>{{S6, 100}}));
}

TEST_F(BeesNeighbourhood, Str3ClampsAtAFreeEnd) {
  EXPECT_EQ(str3_outcomes({S1, 5, 0, 0}, -10), (std::set<std::pair<int, int>>{{S1, 0}}));
  EXPECT_EQ(str3_outcomes({S4, 195, 0, 0}, 10), (std::set<std::pair<int, int>>{{S4, 200}}));
  EXPECT_EQ(str3_outcomes({S6, 95, 0, 0}, 10), (std::set<std::pair<int, int>>{{S6, 100}}));
}

TEST_F(BeesNeighbourhood, Str3SampledMovesStayNearTheSite) {
  std::map<int, int> sections;
  for (int i = 0; i < 5000; ++i) {
    const frame::GridGrasp g = local_search_grasp(frame, grid, {S3, 148, 0, 0}, 0.5, Strategy::str3, random);
    ++sections[g.section];
    // Every recruit lies within the neighbourhood's reach (±38 mm) of the site, along the pipe.
    const double gap = (grasp_point_mm(frame, grid, g) - grasp_point_mm(frame, grid, {S3, 148, 0, 0})).norm();
    ASSERT_LE(gap, 38.0 + 1e-9);
  }
  EXPECT_EQ(sections.size(), 3u);  // S3, S4, S5 — never S2 or beyond
  EXPECT_GT(sections[S4], 300);
  EXPECT_GT(sections[S5], 300);
  EXPECT_EQ(sections.count(S2), 0u);
}

TEST_F(BeesNeighbourhood, PhiWrapsAndThetaFlips) {
  const frame::GridGrasp site{S4, 79, 355, 0};
  for (Strategy s : {Strategy::str1, Strategy::str2, Strategy::str3}) {
    EXPECT_EQ(apply_move(frame, grid, site, {0, 0, 10, false}, s, random).phi_index, 5);
    EXPECT_EQ(apply_move(frame, grid, {S4, 79, 3, 0}, {0, 0, -10, false}, s, random).phi_index, 353);
    EXPECT_EQ(apply_move(frame, grid, site, {0, 0, 0, true}, s, random).theta_index, 1);
  }
  EXPECT_EQ(wrap_phi(grid, -360), 0);
  EXPECT_EQ(wrap_phi(grid, 721), 1);
}

TEST_F(BeesNeighbourhood, ParsesStrategies) {
  EXPECT_EQ(parse_strategy("str1"), Strategy::str1);
  EXPECT_EQ(parse_strategy("str3"), Strategy::str3);
  EXPECT_EQ(parse_strategy("str4"), Strategy::str4);
  EXPECT_THROW(parse_strategy("str5"), std::invalid_argument);
}

TEST_F(BeesNeighbourhood, RandomGraspsCoverTheGridUniformly) {
  std::map<int, int> sections;
  for (int i = 0; i < 12560; ++i) ++sections[random_grasp(grid, random).section];
  // In proportion to the len positions: S5 (401) four times S6 (101).
  EXPECT_NEAR(sections[S5], 4010, 250);
  EXPECT_NEAR(sections[S6], 1010, 150);
}

}  // namespace
}  // namespace pipegrasp::optimise
