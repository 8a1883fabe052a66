#include "parse/ahp.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace pipegrasp::parse {

double random_index(int m) {
  static const double kRandomIndex[] = {0.58, 0.90, 1.12, 1.24, 1.32, 1.41, 1.45, 1.49};
  if (m < 3 || m > 10) return 0;
  return kRandomIndex[m - 3];
}

std::string ahp_weights(const Eigen::MatrixXd& matrix, AhpResult& result) {
  const auto m = matrix.rows();
  if (matrix.cols() != m || m < 3 || m > 10) return "expected a square matrix of order 3 to 10";
  for (Eigen::Index r = 0; r < m; ++r) {
    for (Eigen::Index c = 0; c < m; ++c) {
      const double a = matrix(r, c);
      std::ostringstream where;
      where << "entry [" << r << "][" << c << "]";
      if (!std::isfinite(a) || !(a > 0)) return where.str() + " must be positive and finite";
      if (r == c && a != 1.0) return where.str() + " must be 1 (an objective compared with itself)";
      if (r < c && std::fabs(a * matrix(c, r) - 1.0) > 1e-3) {
        std::ostringstream message;
        message << where.str() << " = " << a << " and its mirror [" << c << "][" << r
                << "] = " << matrix(c, r) << " must be reciprocal";
        return message.str();
      }
    }
  }
  // A positive matrix has a simple, real, largest eigenvalue with a positive eigenvector
  // (Perron–Frobenius).
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(matrix);
  Eigen::Index principal = 0;
  for (Eigen::Index i = 1; i < m; ++i) {
    if (solver.eigenvalues()(i).real() > solver.eigenvalues()(principal).real()) principal = i;
  }
  Eigen::VectorXd weights = solver.eigenvectors().col(principal).real();
  weights /= weights.sum();
  result.weights = weights;
  result.lambda_max = solver.eigenvalues()(principal).real();
  result.consistency_index = (result.lambda_max - static_cast<double>(m)) / static_cast<double>(m - 1);
  result.consistency_ratio = result.consistency_index / random_index(static_cast<int>(m));
  if (result.consistency_ratio >= 0.10) {
    std::ostringstream message;
    message.precision(3);
    message << "the comparison matrix is inconsistent: consistency ratio "
            << result.consistency_ratio * 100 << "% (λmax " << result.lambda_max
            << "); it must be below 10%";
    return message.str();
  }
  return {};
}

}  // namespace pipegrasp::parse
