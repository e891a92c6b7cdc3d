#include "support/dense_reference.hpp"

#include <Eigen/Dense>
#include <limits>
#include <vector>

namespace bis::testing {

EnumeratedProjection enumerate_projection(const Eigen::VectorXd& u0,
                                          const Eigen::MatrixXd& rows,
                                          const Eigen::VectorXd& rhs,
                                          double tolerance,
                                          const Eigen::MatrixXd& q) {
  const int m = static_cast<int>(rows.rows()), n = static_cast<int>(u0.size());
  const bool weighted = q.size() > 0;
  const Eigen::MatrixXd q_inv =
      weighted ? Eigen::MatrixXd(q.inverse()) : Eigen::MatrixXd();
  EnumeratedProjection best{u0, false};
  double best_cost = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < (1 << m); ++mask) {
    std::vector<int> idx;
    for (int i = 0; i < m; ++i)
      if (mask & (1 << i)) idx.push_back(i);
    if (static_cast<int>(idx.size()) > n) continue;
    Eigen::VectorXd u = u0;
    if (!idx.empty()) {
      Eigen::MatrixXd as(idx.size(), n);
      Eigen::VectorXd bs(idx.size());
      for (size_t k = 0; k < idx.size(); ++k) {
        as.row(k) = rows.row(idx[k]);
        bs[k] = rhs[idx[k]];
      }
      const Eigen::MatrixXd gram =
          weighted ? Eigen::MatrixXd(as * q_inv * as.transpose())
                   : Eigen::MatrixXd(as * as.transpose());
      if (gram.fullPivLu().rank() < static_cast<int>(idx.size())) continue;
      const Eigen::VectorXd lambda = gram.ldlt().solve(as * u0 - bs);
      u = weighted ? Eigen::VectorXd(u0 - q_inv * as.transpose() * lambda)
                   : Eigen::VectorXd(u0 - as.transpose() * lambda);
    }
    const bool feasible =
        m == 0 || ((rows * u - rhs).array() <= tolerance).all();
    const double cost =
        weighted ? (u - u0).dot(q * (u - u0)) : (u - u0).squaredNorm();
    if (feasible && cost < best_cost) {
      best_cost = cost;
      best = {u, true};
    }
  }
  return best;
}

Eigen::VectorXd least_squares(const Eigen::MatrixXd& a,
                              const Eigen::VectorXd& b) {
  return a.colPivHouseholderQr().solve(b);
}

Eigen::VectorXd minimum_norm_least_squares(const Eigen::MatrixXd& a,
                                           const Eigen::VectorXd& b) {
  return a.completeOrthogonalDecomposition().solve(b);
}

Eigen::VectorXd solve_symmetric(const Eigen::MatrixXd& a,
                                const Eigen::VectorXd& b) {
  return a.ldlt().solve(b);
}

SymmetricEigen symmetric_eigen(const Eigen::MatrixXd& q) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(q);
  SymmetricEigen out;
  out.ok = eig.info() == Eigen::Success;
  if (out.ok) {
    out.values = eig.eigenvalues();
    out.vectors = eig.eigenvectors();
  }
  return out;
}

}  // namespace bis::testing
