#include "optimise/random.hpp"

#include <gtest/gtest.h>

#include <array>
#include <random>

namespace pipegrasp::optimise {
namespace {

// The engine is the standard's (its sequence is fixed by the standard); only the mappings are
// ours, and they are simple enough to state exactly.
TEST(OptimiserRandom, UnitIsTheTop53BitsOfTheStandardEngine) {
  Random random(42);
  std::mt19937_64 engine(42);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(random.unit(), static_cast<double>(engine() >> 11) * 0x1.0p-53);
  }
}

TEST(OptimiserRandom, BelowIsUniform) {
  Random random(7);
  std::array<int, 7> counts{};
  for (int i = 0; i < 70000; ++i) ++counts[random.below(7)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
  EXPECT_THROW(random.below(0), std::invalid_argument);
}

TEST(OptimiserRandom, BetweenIsInclusive) {
  Random random(3);
  bool low = false, high = false;
  for (int i = 0; i < 1000; ++i) {
    const int v = random.between(-3, 3);
    ASSERT_GE(v, -3);
    ASSERT_LE(v, 3);
    low |= v == -3;
    high |= v == 3;
  }
  EXPECT_TRUE(low && high);
  EXPECT_EQ(random.between(5, 5), 5);
  EXPECT_THROW(random.between(1, 0), std::invalid_argument);
}

TEST(OptimiserRandom, SameSeedSameSequence) {
  Random a(2022), b(2022), c(2023);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.below(1000003);
    EXPECT_EQ(x, b.below(1000003));
    differs |= x != c.below(1000003);
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace pipegrasp::optimise
