// The estimator against closed forms.
#include "sim/kalman_filter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace bis::host {
namespace {

TEST(Discretize, ExactZeroOrderHoldForADoubleIntegrator) {
  // x = (p, v), x_dot = (v, u): A = [[1, dt], [0, 1]], B = [dt^2/2, dt].
  MatN f = MatN::Zero(2, 2);
  f(0, 1) = 1;
  MatN g = MatN::Zero(2, 1);
  g(1, 0) = 1;
  MatN a, b;
  const double dt = 0.05;
  discretize(f, g, dt, &a, &b);
  EXPECT_DOUBLE_EQ(a(0, 0), 1);
  EXPECT_DOUBLE_EQ(a(0, 1), dt);
  EXPECT_DOUBLE_EQ(a(1, 0), 0);
  EXPECT_DOUBLE_EQ(a(1, 1), 1);
  EXPECT_DOUBLE_EQ(b(0, 0), dt * dt / 2);
  EXPECT_DOUBLE_EQ(b(1, 0), dt);
}

TEST(KalmanFilter, ScalarUpdateMatchesClosedForm) {
  // Static scalar state, P0 = R = s^2, Q = 0: after n measurements the
  // estimate is their mean and P = s^2 / n.
  KalmanFilter kf;
  const double s = 0.1;
  VecN z(1);
  z << 1.0;
  kf.reset(z, s, 0.0, 0);
  MatN a = MatN::Identity(1, 1), b = MatN::Zero(1, 1);
  const double zs[] = {1.0, 1.3, 0.7, 1.6};
  double sum = 1.0;
  for (int i = 1; i < 4; ++i) {
    kf.predict(kf.mean(), a, b);
    z << zs[i];
    kf.update(z);
    sum += zs[i];
    EXPECT_NEAR(kf.mean()[0], sum / (i + 1), 1e-14);
    EXPECT_NEAR(kf.covariance()(0, 0), s * s / (i + 1), 1e-16);
  }
}

TEST(KalmanFilter, AngularInnovationWraps) {
  // Estimate just below pi, measurement just above -pi: the innovation is
  // +0.02 rad, not -2 pi + 0.02.
  KalmanFilter kf;
  VecN z(1);
  z << M_PI - 0.01;
  kf.reset(z, 0.1, 0.0, 1u);
  kf.predict(kf.mean(), MatN::Identity(1, 1), MatN::Zero(1, 1));
  z << -M_PI + 0.01;
  kf.update(z);
  EXPECT_NEAR(kf.mean()[0], M_PI, 1e-12);  // halfway, P = R
}

TEST(WrapAngle, RangeIsOpenBelowClosedAbove) {
  EXPECT_DOUBLE_EQ(wrap_angle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrap_angle(-M_PI), M_PI);
  EXPECT_NEAR(wrap_angle(3 * M_PI / 2), -M_PI / 2, 1e-15);
}

}  // namespace
}  // namespace bis::host
