#pragma once
// Analytic Hierarchy Process (paper §4.2): objective weights from a pairwise comparison
// matrix. The weights are the principal eigenvector of the matrix, normalised to sum 1; the
// consistency ratio CR = CI / RI with CI = (λmax − m) / (m − 1) and RI from the paper's
// Table 1 (Saaty's random indices). A matrix with CR ≥ 10% is refused.
//
// The paper's matrix [[1, 6, 2], [1/6, 1, 1/4], [1/2, 4, 1]] gives λmax = 3.0092 and
// CR = 0.79% as printed, but weights [0.587, 0.089, 0.324] rather than the printed
// [0.56, 0.12, 0.32] (which average normalised columns of a different matrix).

#include <string>
#include <vector>

#include <Eigen/Core>

namespace pipegrasp::parse {

struct AhpResult {
  Eigen::VectorXd weights;       ///< principal eigenvector, positive, sums to 1
  double lambda_max = 0;         ///< principal eigenvalue
  double consistency_index = 0;  ///< CI
  double consistency_ratio = 0;  ///< CR (a fraction: 0.0079 is 0.79%)
};

/// Computes the weights of a positive reciprocal matrix of order 3 … 10. Returns an empty
/// `problem` string and fills `result` on success; otherwise says what is wrong: not square
/// or of an unsupported order, an entry not positive and finite, a diagonal entry not 1, an
/// entry whose mirror is not its reciprocal (within 1e-3 relative, so that 0.1667 stands for
/// 1/6), or CR ≥ 10%.
std::string ahp_weights(const Eigen::MatrixXd& matrix, AhpResult& result);

/// Saaty's random index for order m (Table 1 of the paper), m = 3 … 10.
double random_index(int m);

}  // namespace pipegrasp::parse
