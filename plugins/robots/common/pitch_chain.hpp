// Kinematics of a serial chain of revolute joints with parallel axes.
//
// Link j points along the angle a_j = theta_1 + ... + theta_j in a plane
// spanned by two unit vectors (r, up): direction cos(a_j) r + sin(a_j) up.
// A material point of the chain is base + sum_j w_j (cos a_j r + sin a_j up)
// with weights w_j = l_j for the links before its own, s l_j on its own link
// (s in [0, 1] from the link's proximal joint) and 0 after it. SCARA uses
// (r, up) = (x, y); the 4-DoF arm uses (horizontal heading, z).
//
// The struct holds the sums that the position, the velocity and their
// derivatives need, so that the models assemble the Jacobians of
// [c_r; c_r_dot] in closed form. With Omega_j = da_j/dt (the sum of the first
// j joint rates):
//   reach       = sum_j w_j cos a_j
//   height      = sum_j w_j sin a_j
//   reach_rate  = sum_j w_j cos a_j Omega_j  (= d height / dt)
//   height_rate = sum_j w_j sin a_j Omega_j  (= -d reach / dt)
// The *_tail[i] versions sum over j >= i only: a_j depends on theta_i exactly
// when j >= i, so d reach / d theta_i = -height_tail[i],
// d height / d theta_i = reach_tail[i],
// d reach_rate / d theta_i = -height_rate_tail[i] and
// d height_rate / d theta_i = reach_rate_tail[i]. Likewise Omega_j depends on
// theta_dot_i exactly when j >= i, so d reach_rate / d theta_dot_i =
// reach_tail[i] and d height_rate / d theta_dot_i = height_tail[i].
#ifndef BIS_ROBOTS_COMMON_PITCH_CHAIN_HPP_
#define BIS_ROBOTS_COMMON_PITCH_CHAIN_HPP_

#include <Eigen/Core>
#include <cmath>
#include <cstring>

#include "robots/common/angles.hpp"

namespace bis::robots {

template <int K>
struct PitchChainPoint {
  using Vec = Eigen::Matrix<double, K, 1>;
  double reach = 0.0;
  double height = 0.0;
  double reach_rate = 0.0;
  double height_rate = 0.0;
  Vec reach_tail = Vec::Zero();
  Vec height_tail = Vec::Zero();
  Vec reach_rate_tail = Vec::Zero();
  Vec height_rate_tail = Vec::Zero();
};

/// cos and sin of the cumulative angles a_j = theta_1 + ... + theta_j,
/// remembered for the last two theta: a model evaluates the chain many times
/// per frame at the same state (body poses, closest-point Jacobian, end
/// effector, reference control), mostly at two states (the true one and the
/// estimate). The values are those of computing them afresh (same
/// expressions, bit for bit). One instance per model instance, not shared
/// between threads.
template <int K>
class PitchChainTrig {
 public:
  using Vec = Eigen::Matrix<double, K, 1>;
  /// Writes cos a_j to `c` and sin a_j to `s`.
  void get(const Vec& theta, Vec& c, Vec& s) const {
    for (Slot& slot : slots_) {
      if (slot.valid && std::memcmp(slot.theta.data(), theta.data(),
                                    sizeof(double) * K) == 0) {
        c = slot.c;
        s = slot.s;
        return;
      }
    }
    Slot& slot = slots_[next_];
    next_ = 1 - next_;
    compute(theta, slot.c, slot.s);
    slot.theta = theta;
    slot.valid = true;
    c = slot.c;
    s = slot.s;
  }
  static void compute(const Vec& theta, Vec& c, Vec& s) {
    double angle = 0.0;
    for (int j = 0; j < K; ++j) {
      angle += theta[j];
      c[j] = std::cos(angle);
      s[j] = std::sin(angle);
    }
  }

 private:
  struct Slot {
    Vec theta, c, s;
    bool valid = false;
  };
  mutable Slot slots_[2];
  mutable int next_ = 0;
};

/// Evaluates the chain sums for the material point with the given weights;
/// `trig`, when given, supplies the cosines and sines.
template <int K>
PitchChainPoint<K> evaluate_pitch_chain(
    const Eigen::Matrix<double, K, 1>& theta,
    const Eigen::Matrix<double, K, 1>& theta_rate,
    const Eigen::Matrix<double, K, 1>& weights,
    const PitchChainTrig<K>* trig = nullptr) {
  PitchChainPoint<K> out;
  Eigen::Matrix<double, K, 1> cos_a, sin_a;
  if (trig != nullptr) {
    trig->get(theta, cos_a, sin_a);
  } else {
    PitchChainTrig<K>::compute(theta, cos_a, sin_a);
  }
  double angle_rate = 0.0;
  Eigen::Matrix<double, K, 1> wc, ws;  // w_j cos a_j, w_j sin a_j
  Eigen::Matrix<double, K, 1> omega;
  for (int j = 0; j < K; ++j) {
    angle_rate += theta_rate[j];
    wc[j] = weights[j] * cos_a[j];
    ws[j] = weights[j] * sin_a[j];
    omega[j] = angle_rate;
  }
  double reach = 0.0, height = 0.0, reach_rate = 0.0, height_rate = 0.0;
  for (int j = K - 1; j >= 0; --j) {
    reach += wc[j];
    height += ws[j];
    reach_rate += wc[j] * omega[j];
    height_rate += ws[j] * omega[j];
    out.reach_tail[j] = reach;
    out.height_tail[j] = height;
    out.reach_rate_tail[j] = reach_rate;
    out.height_rate_tail[j] = height_rate;
  }
  out.reach = reach;
  out.height = height;
  out.reach_rate = reach_rate;
  out.height_rate = height_rate;
  return out;
}

/// Weights of the material point at parameter s on link `link` (0-based).
template <int K>
Eigen::Matrix<double, K, 1> pitch_chain_weights(
    const Eigen::Matrix<double, K, 1>& lengths, int link, double s) {
  Eigen::Matrix<double, K, 1> w = Eigen::Matrix<double, K, 1>::Zero();
  for (int j = 0; j < link; ++j) w[j] = lengths[j];
  w[link] = s * lengths[link];
  return w;
}

}  // namespace bis::robots

#endif  // BIS_ROBOTS_COMMON_PITCH_CHAIN_HPP_
