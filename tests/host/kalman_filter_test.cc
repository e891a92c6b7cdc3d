// The estimator against closed forms.
#include "sim/kalman_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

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

// Exact measurements (sigma_m = 0): S = P + R is singular (0, or rank n_u
// from Q), and the estimate is the measurement itself, with P = 0; with or
// without control noise, with or without shared sequences.
TEST(KalmanFilter, ZeroMeasurementNoiseGivesTheMeasurement) {
  MatN f = MatN::Zero(4, 4), g = MatN::Zero(4, 2), a, b;
  f.block(0, 2, 2, 2).setIdentity();
  g.block(2, 0, 2, 2).setIdentity();
  discretize(f, g, 0.05, &a, &b);
  for (const double control_sigma : {0.0, 0.02}) {
    for (const bool share : {true, false}) {
      KalmanFilter kf;
      kf.set_shared_sequences(share);
      VecN z(4);
      z << 1, 2, 3, 4;
      kf.reset(z, 0.0, control_sigma, 0);
      for (int k = 1; k < 5; ++k) {
        VecN predicted = kf.mean();
        predicted[0] += 0.3;  // a prediction that misses the truth
        kf.predict(predicted, a, b);
        z << 1 + k, 2 - k, 3 * k, 0.5 * k;
        kf.update(z);
        for (int i = 0; i < 4; ++i) {
          EXPECT_EQ(kf.mean()[i], z[i]) << control_sigma << " step " << k;
          for (int j = 0; j < 4; ++j) EXPECT_EQ(kf.covariance()(i, j), 0);
        }
      }
    }
  }
}

TEST(WrapAngle, RangeIsOpenBelowClosedAbove) {
  EXPECT_DOUBLE_EQ(wrap_angle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrap_angle(-M_PI), M_PI);
  EXPECT_NEAR(wrap_angle(3 * M_PI / 2), -M_PI / 2, 1e-15);
}

// Replaying a thread's shared covariance sequence gives the numbers of
// computing it, bit for bit, also for a filter that leaves the sequence
// (its A changes) and for the dynamic-size path.
TEST(KalmanFilter, SharedSequencesMatchComputingBitForBit) {
  for (int n : {4, 6, 8, 10}) {
    const int half = n / 2;
    MatN f = MatN::Zero(n, n), g = MatN::Zero(n, half), a, b, a2, b2;
    f.block(0, half, half, half).setIdentity();
    g.block(half, 0, half, half).setIdentity();
    discretize(f, g, 0.05, &a, &b);
    f(0, 1) = 0.3;  // a different linearisation from step 40 on
    discretize(f, g, 0.05, &a2, &b2);
    for (int leave_at : {1000, 40}) {
      VecN z = VecN::Zero(n);
      KalmanFilter first, replay, computed;
      computed.set_shared_sequences(false);
      // `first` fills the sequence, `replay` follows it, `computed` not.
      for (int episode = 0; episode < 2; ++episode) {
        first.reset(z, 0.02, 0.02, 0);
        replay.reset(z, 0.02, 0.02, 0);
        computed.reset(z, 0.02, 0.02, 0);
        for (int k = 1; k < 80; ++k) {
          const bool left = k >= leave_at;
          for (int i = 0; i < n; ++i) z[i] = std::sin(0.7 * k + i);
          for (KalmanFilter* kf : {&first, &replay, &computed}) {
            kf->predict(kf->mean(), left ? a2 : a, left ? b2 : b);
            kf->update(z);
          }
          for (KalmanFilter* kf : {&first, &replay}) {
            ASSERT_EQ(0, std::memcmp(kf->mean().data(), computed.mean().data(),
                                     sizeof(double) * n))
                << n << " " << k;
            ASSERT_EQ(0, std::memcmp(kf->covariance().data(),
                                     computed.covariance().data(),
                                     sizeof(double) * n * n))
                << n << " " << k;
          }
        }
      }
    }
  }
}

// A model whose linearisation changes every episode (the unicycle) must not
// use up the thread's table of sequences: a double integrator filtered after
// many such episodes still finds (and then replays) its sequence.
TEST(KalmanFilter, ModelsWithChangingAKeepNoSequences) {
  const int n = 4;
  MatN f = MatN::Zero(n, n), g = MatN::Zero(n, 2), a, b;
  f.block(0, 2, 2, 2).setIdentity();
  g.block(2, 0, 2, 2).setIdentity();
  VecN z = VecN::Zero(n);
  for (int episode = 0; episode < 100; ++episode) {
    KalmanFilter changing;
    changing.reset(z, 0.03, 0.03, 0);
    MatN fa = f;
    fa(0, 1) = 1.0 + 1e-3 * episode;  // a new A in every episode...
    for (int k = 1; k < 5; ++k) {
      fa(1, 0) = 1e-3 * k;  // ...and at every step
      discretize(fa, g, 0.05, &a, &b);
      changing.predict(changing.mean(), a, b);
      changing.update(z);
    }
    EXPECT_FALSE(changing.on_shared_sequence());
  }
  discretize(f, g, 0.05, &a, &b);
  for (int episode = 0; episode < 2; ++episode) {
    KalmanFilter constant;
    constant.reset(z, 0.03, 0.03, 0);
    for (int k = 1; k < 10; ++k) {
      constant.predict(constant.mean(), a, b);
      constant.update(z);
      ASSERT_TRUE(constant.on_shared_sequence()) << episode << " " << k;
    }
  }
}

}  // namespace
}  // namespace bis::host
