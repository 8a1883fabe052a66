#include "parse/ahp.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pipegrasp::parse {
namespace {

TEST(Ahp, ThePapersMatrix) {
  Eigen::Matrix3d m;
  m << 1, 6, 2, 1.0 / 6, 1, 1.0 / 4, 1.0 / 2, 4, 1;
  AhpResult result;
  ASSERT_EQ(ahp_weights(m, result), "");
  // The principal eigenvector [0.5876, 0.0890, 0.3234] (≈ [0.587, 0.089, 0.324] to 1e-3), not
  // the paper's printed [0.56, 0.12, 0.32]. For a 3 × 3 matrix it equals the normalised
  // geometric means of the rows: 12^(1/3), (1/24)^(1/3), 2^(1/3).
  EXPECT_NEAR(result.weights(0), 0.587, 1e-3);
  EXPECT_NEAR(result.weights(1), 0.089, 1e-3);
  EXPECT_NEAR(result.weights(2), 0.324, 1e-3);
  const double g0 = std::cbrt(12.0), g1 = std::cbrt(1.0 / 24), g2 = std::cbrt(2.0);
  EXPECT_NEAR(result.weights(0), g0 / (g0 + g1 + g2), 1e-14);
  EXPECT_NEAR(result.weights(1), g1 / (g0 + g1 + g2), 1e-14);
  EXPECT_NEAR(result.weights.sum(), 1.0, 1e-15);
  EXPECT_NEAR(result.lambda_max, 3.0092, 5e-5);
  EXPECT_NEAR(result.consistency_ratio, 0.0079, 5e-5);  // 0.79% as printed
  // It is an eigenvector: M w = λ w.
  EXPECT_TRUE((m * result.weights).isApprox(result.lambda_max * result.weights, 1e-12));
}

TEST(Ahp, AConsistentMatrixGivesItsRatiosExactly) {
  // w = [0.5, 0.25, 0.25]: a_ij = w_i / w_j, λmax = m, CR = 0.
  Eigen::Matrix3d m;
  m << 1, 2, 2, 0.5, 1, 1, 0.5, 1, 1;
  AhpResult result;
  ASSERT_EQ(ahp_weights(m, result), "");
  EXPECT_NEAR(result.weights(0), 0.5, 1e-14);
  EXPECT_NEAR(result.weights(1), 0.25, 1e-14);
  EXPECT_NEAR(result.lambda_max, 3.0, 1e-13);
  EXPECT_NEAR(result.consistency_ratio, 0.0, 1e-12);
}

TEST(Ahp, RefusesInconsistentAndMalformedMatrices) {
  AhpResult result;
  Eigen::Matrix3d inconsistent;  // O1 > O2 > O3 > O1
  inconsistent << 1, 9, 1.0 / 9, 1.0 / 9, 1, 9, 9, 1.0 / 9, 1;
  EXPECT_NE(ahp_weights(inconsistent, result).find("inconsistent: consistency ratio"), std::string::npos);
  EXPECT_GE(result.consistency_ratio, 0.10);
  Eigen::Matrix3d not_reciprocal;
  not_reciprocal << 1, 6, 2, 1.0 / 5, 1, 0.25, 0.5, 4, 1;
  EXPECT_NE(ahp_weights(not_reciprocal, result).find("must be reciprocal"), std::string::npos);
  Eigen::Matrix3d diagonal;
  diagonal << 2, 6, 2, 1.0 / 6, 1, 0.25, 0.5, 4, 1;
  EXPECT_NE(ahp_weights(diagonal, result).find("entry [0][0] must be 1"), std::string::npos);
  Eigen::Matrix3d negative;
  negative << 1, -6, 2, 1.0 / 6, 1, 0.25, 0.5, 4, 1;
  EXPECT_NE(ahp_weights(negative, result).find("must be positive and finite"), std::string::npos);
  EXPECT_NE(ahp_weights(Eigen::Matrix2d::Ones(), result).find("order 3 to 10"), std::string::npos);
}

TEST(Ahp, RandomIndexIsThePapersTable1) {
  const double expected[] = {0.58, 0.9, 1.12, 1.24, 1.32, 1.41, 1.45, 1.49};
  for (int m = 3; m <= 10; ++m) EXPECT_EQ(random_index(m), expected[m - 3]);
}

}  // namespace
}  // namespace pipegrasp::parse
