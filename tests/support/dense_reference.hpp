// Reference dense linear algebra for the tests, compiled once into
// bis_test_support: the independent solutions that the tests compare the
// SDK's solvers and the models' metrics with. Eigen's decompositions are
// the costliest templates a test can instantiate (a column-pivoting QR adds
// about 9 s to a file's compile, and the test command compiles each file
// twice), so the tests call them through these functions instead of
// instantiating them file by file.
#ifndef BIS_TESTS_SUPPORT_DENSE_REFERENCE_HPP_
#define BIS_TESTS_SUPPORT_DENSE_REFERENCE_HPP_

#include <Eigen/Core>

namespace bis::testing {

/// The result of enumerate_projection.
struct EnumeratedProjection {
  Eigen::VectorXd u;   ///< the minimiser, or u0 if no candidate is feasible
  bool found = false;  ///< whether some candidate is feasible
};

/// The exact minimiser of (u - u0)^T Q (u - u0) subject to rows u <= rhs,
/// found without any QP solver: for every subset of at most n rows whose
/// Gram matrix (rows Q^-1 rows^T) has full rank, the point that makes that
/// subset hold with equality; the feasible one (every row within
/// `tolerance`) of least cost. `q` empty means Q = I. Exponential in the
/// number of rows: for the tests' problems of up to about 14 rows.
EnumeratedProjection enumerate_projection(const Eigen::VectorXd& u0,
                                          const Eigen::MatrixXd& rows,
                                          const Eigen::VectorXd& rhs,
                                          double tolerance,
                                          const Eigen::MatrixXd& q = {});

/// The least-squares solution of a x = b by column-pivoting QR.
Eigen::VectorXd least_squares(const Eigen::MatrixXd& a,
                              const Eigen::VectorXd& b);

/// The minimum-norm least-squares solution of a x = b (complete orthogonal
/// decomposition), for rank-deficient a.
Eigen::VectorXd minimum_norm_least_squares(const Eigen::MatrixXd& a,
                                           const Eigen::VectorXd& b);

/// x with a x = b for a symmetric a (LDL^T with pivoting).
Eigen::VectorXd solve_symmetric(const Eigen::MatrixXd& a,
                                const Eigen::VectorXd& b);

/// The eigen decomposition of a symmetric matrix.
struct SymmetricEigen {
  bool ok = false;          ///< whether the iteration converged
  Eigen::VectorXd values;   ///< ascending
  Eigen::MatrixXd vectors;  ///< column i belongs to values[i]
};

/// The eigenvalues and eigenvectors of symmetric q.
SymmetricEigen symmetric_eigen(const Eigen::MatrixXd& q);

}  // namespace bis::testing

#endif  // BIS_TESTS_SUPPORT_DENSE_REFERENCE_HPP_
