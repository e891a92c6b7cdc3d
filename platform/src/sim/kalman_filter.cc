#include "sim/kalman_filter.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace bis::host {

double wrap_angle(double angle) {
  double a = std::remainder(angle, 2.0 * M_PI);  // [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

void KalmanFilter::reset(const VecN& first_measurement,
                         double measurement_sigma, double control_sigma,
                         uint64_t angular) {
  const auto n = first_measurement.size();
  mean_ = first_measurement;
  measurement_var_ = measurement_sigma * measurement_sigma;
  control_var_ = control_sigma * control_sigma;
  covariance_ = MatN::Identity(n, n) * measurement_var_;
  angular_ = angular;
}

void KalmanFilter::predict(const VecN& predicted_mean, const MatN& a,
                           const MatN& b) {
  mean_ = predicted_mean;
  covariance_ =
      a * covariance_ * a.transpose() + control_var_ * (b * b.transpose());
}

void KalmanFilter::update(const VecN& measurement) {
  const auto n = mean_.size();
  VecN innovation = measurement - mean_;
  for (Eigen::Index i = 0; i < n; ++i) {
    if ((angular_ >> i) & 1u) innovation[i] = wrap_angle(innovation[i]);
  }
  const MatN r = MatN::Identity(n, n) * measurement_var_;
  const MatN s = covariance_ + r;
  // K = P S^-1 with S symmetric positive definite.
  const MatN gain = s.llt().solve(covariance_).transpose();
  mean_ += gain * innovation;
  const MatN i_minus_k = MatN::Identity(n, n) - gain;
  covariance_ = i_minus_k * covariance_ * i_minus_k.transpose() +
                gain * r * gain.transpose();
}

void discretize(const MatN& f_jacobian, const MatN& g, double dt, MatN* a,
                MatN* b) {
  const auto n = f_jacobian.rows();
  const MatN f2 = f_jacobian * f_jacobian;
  *a = MatN::Identity(n, n) + f_jacobian * dt + f2 * (0.5 * dt * dt);
  *b = (MatN::Identity(n, n) * dt + f_jacobian * (0.5 * dt * dt)) * g;
}

}  // namespace bis::host
