// The context key: stable for the same inputs, changed by the evaluator version, and the
// value encoding of a score is exact.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "cache/content_hash.hpp"
#include "cache_keys.hpp"
#include "order_context.hpp"

namespace {

using namespace pipegrasp;

const cli::OrderContext& pipe1() {
  static const cli::OrderContext context =
      cli::load_order_context(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "pipe1.yaml", {});
  return context;
}

TEST(ContextKey, IsADigestAndStable) {
  const auto& c = pipe1();
  const std::string key = cli::context_key(c.order, *c.robot, *c.cell, false);
  EXPECT_TRUE(cache::is_digest(key));
  EXPECT_EQ(key, cli::context_key(c.order, *c.robot, *c.cell, false));
}

TEST(ContextKey, EvaluatorVersionAndSingleIkChangeIt) {
  const auto& c = pipe1();
  const std::string key = cli::context_key(c.order, *c.robot, *c.cell, false);
  EXPECT_NE(key, cli::context_key(c.order, *c.robot, *c.cell, false, evaluate::kEvaluatorVersion + 1));
  EXPECT_NE(key, cli::context_key(c.order, *c.robot, *c.cell, true));
}

TEST(ContextKey, NightlyCopyHasTheSameKeyAsTheOriginal) {
  // Same robot, cell, pipe and settings, another file, comments and relative paths.
  const auto& c = pipe1();
  const cli::OrderContext copy =
      cli::load_order_context(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "nightly" / "pipe1-repeat.yaml", {});
  EXPECT_EQ(cli::context_key(c.order, *c.robot, *c.cell, false),
            cli::context_key(copy.order, *copy.robot, *copy.cell, false));
}

TEST(ScoreEncoding, RoundTripsBitForBit) {
  evaluate::GraspScore s;
  s.constraint_cost = 0;
  s.total = 0.1 + 0.2;
  s.joint_motion = std::nextafter(1.0, 2.0);
  s.deformation_mm = -0.0;
  s.manipulability = 1e-310;  // subnormal
  const std::string bytes = cli::encode_score(s);
  ASSERT_EQ(bytes.size(), cli::kEncodedScoreBytes);
  const auto back = cli::decode_score(bytes);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->constraint_cost, 0);
  for (auto [a, b] : {std::pair{s.total, back->total}, {s.joint_motion, back->joint_motion},
                      {s.deformation_mm, back->deformation_mm}, {s.manipulability, back->manipulability}}) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b));
  }
  evaluate::GraspScore infeasible;
  infeasible.constraint_cost = 7;
  EXPECT_EQ(cli::decode_score(cli::encode_score(infeasible))->constraint_cost, 7);
  EXPECT_FALSE(cli::decode_score(bytes.substr(1)));
  EXPECT_FALSE(cli::decode_score("\x02" + bytes.substr(1)));
}

}  // namespace
