// A Kalman filter on one agent's full state, measured directly (H = I).
#ifndef BIS_HOST_SIM_KALMAN_FILTER_H_
#define BIS_HOST_SIM_KALMAN_FILTER_H_

#include <Eigen/Core>
#include <cstdint>

#include "bis/plugin.hpp"

namespace bis::host {

using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                           bis::kMaxDim, bis::kMaxDim>;

/// The benchmark's estimator (REFERENCE.md, "Noise and estimation"):
/// discrete model x+ = A x + B u with Q = B B^T sigma_u^2, R = I sigma_m^2,
/// P0 = R, x0 = the first measurement, Joseph-form covariance update.
/// The mean is propagated by the caller (through the nonlinear dynamics);
/// the filter propagates the covariance with the linearisation A.
class KalmanFilter {
 public:
  /// `angular` bit i: component i is an angle, so innovations wrap.
  void reset(const VecN& first_measurement, double measurement_sigma,
             double control_sigma, uint64_t angular);
  /// Time update: the caller's predicted mean and the step's A and B.
  void predict(const VecN& predicted_mean, const MatN& a, const MatN& b);
  /// Measurement update with z = x + noise.
  void update(const VecN& measurement);
  const VecN& mean() const { return mean_; }
  VecN& mutable_mean() { return mean_; }
  const MatN& covariance() const { return covariance_; }

 private:
  VecN mean_;
  MatN covariance_;
  double measurement_var_ = 0;
  double control_var_ = 0;
  uint64_t angular_ = 0;
};

/// A and B of one step of length dt for x_dot = f(x) + g(x) u from the
/// Jacobian F = d(f + g u)/dx and g: A = I + F dt + F^2 dt^2 / 2,
/// B = (I dt + F dt^2 / 2) g; exact (zero-order hold) for double integrators.
void discretize(const MatN& f_jacobian, const MatN& g, double dt, MatN* a,
                MatN* b);

/// Wraps an angle to (-pi, pi].
double wrap_angle(double angle);

}  // namespace bis::host

#endif  // BIS_HOST_SIM_KALMAN_FILTER_H_
