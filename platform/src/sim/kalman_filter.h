// A Kalman filter on one agent's full state, measured directly (H = I).
#ifndef BIS_HOST_SIM_KALMAN_FILTER_H_
#define BIS_HOST_SIM_KALMAN_FILTER_H_

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "bis/plugin.hpp"

namespace bis::host {

using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                           bis::kMaxDim, bis::kMaxDim>;

/// The benchmark's estimator (docs/original-semantics.md, "Noise and
/// estimation"): x+ = A x + B u, Q = B B^T sigma_u^2, R = I sigma_m^2,
/// P0 = R, x0 = the first measurement, Joseph-form covariance update.
/// With sigma_m = 0 (exact measurements) every update sets the estimate to
/// the measurement and P to 0: the limit of the filter as R -> 0.
/// The mean is propagated by the caller (through the nonlinear dynamics);
/// the filter propagates the covariance with the linearisation A.
///
/// With H = I and R fixed, the covariance and the gain never depend on the
/// measurements: for a model whose A and B are the same every step (every
/// double integrator: the balls, the arms, the human) the sequence P_k, K_k
/// is the same in every episode with the same noise. Each thread keeps the
/// sequences it has computed (a few per model, bounded) and a filter whose
/// A and B match replays them instead of recomputing; the numbers are
/// bit-identical to computing them, since they come from the same code on
/// the same inputs. A filter whose A or B changes leaves the sequence and
/// computes from then on. A filter is used on one thread.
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
  /// Whether the filter may replay shared sequences (default true); false
  /// always computes. Takes effect at the next reset().
  void set_shared_sequences(bool on) { share_ = on; }
  /// Whether the filter currently follows (replays or extends) a shared
  /// sequence.
  bool on_shared_sequence() const { return track_ != nullptr; }

  struct Track;

 private:
  // Leaves the shared sequence; one nobody has replayed is dropped, so a
  // model whose A changes every episode (the unicycle) does not fill the
  // thread's table and shut later models out of replaying.
  void leave_track();

 public:
 private:
  VecN mean_;
  MatN covariance_;
  MatN gain_;
  double measurement_var_ = 0;
  double control_var_ = 0;
  uint64_t angular_ = 0;
  // The shared sequence this filter follows (null: computing on its own),
  // the number of updates done, and whether a predict on the sequence's A
  // and B awaits its update.
  std::shared_ptr<Track> track_;
  int step_ = 0;
  bool pending_ = false;
  bool own_ = false;  // left (or never found) a sequence: no more lookups
  bool share_ = true;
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
