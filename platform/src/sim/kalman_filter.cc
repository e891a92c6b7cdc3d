#include "sim/kalman_filter.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

namespace bis::host {
namespace {

// The formulas once, for fixed sizes (the bundled models and the human) and
// for the general dynamic case. Fixed-size Eigen types keep the 8 x 8
// products and the Cholesky solve unrolled and on the stack; the dynamic
// path goes through Eigen's blocked kernels, which cost more than the
// arithmetic at these sizes.

// X = S^-1 P for symmetric positive definite S: Cholesky S = L L^T, then
// forward and back substitution per column. Eigen's solve() with a matrix
// right-hand side takes its blocked triangular kernels even at fixed sizes.
template <int N>
Eigen::Matrix<double, N, N> spd_solve(const Eigen::Matrix<double, N, N>& s,
                                      const Eigen::Matrix<double, N, N>& p) {
  Eigen::Matrix<double, N, N> l = Eigen::Matrix<double, N, N>::Zero();
  for (int j = 0; j < N; ++j) {
    double d = s(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    const double ljj = std::sqrt(d);
    l(j, j) = ljj;
    for (int i = j + 1; i < N; ++i) {
      double v = s(i, j);
      for (int k = 0; k < j; ++k) v -= l(i, k) * l(j, k);
      l(i, j) = v / ljj;
    }
  }
  Eigen::Matrix<double, N, N> x;
  for (int c = 0; c < N; ++c) {
    double y[N];
    for (int i = 0; i < N; ++i) {
      double v = p(i, c);
      for (int k = 0; k < i; ++k) v -= l(i, k) * y[k];
      y[i] = v / l(i, i);
    }
    for (int i = N - 1; i >= 0; --i) {
      double v = y[i];
      for (int k = i + 1; k < N; ++k) v -= l(k, i) * x(k, c);
      x(i, c) = v / l(i, i);
    }
  }
  return x;
}

// Products at these sizes are cheapest coefficient by coefficient
// (lazyProduct); the default operator* would pick the blocked GEMM kernel
// from 8 x 8 up.

// The measurement update of the covariance: the gain K and P+ from P-.
template <int N>
void correct_fixed(double* covariance, double* gain_out, double var) {
  using M = Eigen::Matrix<double, N, N>;
  Eigen::Map<M> p(covariance);
  M s = p;
  s.diagonal().array() += var;  // S = P + R, R = var I
  // K = P S^-1 = (S^-1 P)^T with S symmetric positive definite.
  const M gain = spd_solve<N>(s, p).transpose();
  const M i_minus_k = M::Identity() - gain;
  // Joseph form: (I - K) P (I - K)^T + K R K^T.
  const M ikp = i_minus_k.lazyProduct(p);
  const M next = ikp.lazyProduct(i_minus_k.transpose()) +
                 (gain * var).lazyProduct(gain.transpose());
  p = next;
  Eigen::Map<M>(gain_out, N, N) = gain;
}

template <int N>
void add_gain_fixed(double* mean, const double* gain,
                    const double* innovation) {
  using M = Eigen::Matrix<double, N, N>;
  using V = Eigen::Matrix<double, N, 1>;
  Eigen::Map<V>(mean, N) +=
      Eigen::Map<const M>(gain).lazyProduct(Eigen::Map<const V>(innovation));
}

template <int N, int NU>
void predict_fixed(double* covariance, const double* a, const double* b,
                   double control_var) {
  using M = Eigen::Matrix<double, N, N>;
  using B = Eigen::Matrix<double, N, NU>;
  Eigen::Map<M> p(covariance);
  const Eigen::Map<const M> am(a);
  const Eigen::Map<const B> bm(b);
  const M ap = am.lazyProduct(p);
  const M next = ap.lazyProduct(am.transpose()) +
                 control_var * bm.lazyProduct(bm.transpose());
  p = next;
}

template <int N, int NU>
void discretize_fixed(const double* f_jacobian, const double* g, double dt,
                      double* a, double* b) {
  using M = Eigen::Matrix<double, N, N>;
  using B = Eigen::Matrix<double, N, NU>;
  const Eigen::Map<const M> f(f_jacobian);
  const Eigen::Map<const B> gm(g);
  const M f2 = f.lazyProduct(f);
  Eigen::Map<M> am(a);
  Eigen::Map<B> bm(b);
  am = M::Identity() + f * dt + f2 * (0.5 * dt * dt);
  const M c = M::Identity() * dt + f * (0.5 * dt * dt);
  bm = c.lazyProduct(gm);
}

}  // namespace

double wrap_angle(double angle) {
  double a = std::remainder(angle, 2.0 * M_PI);  // [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

// One shared covariance sequence: the constant step (n, n_u, noise, A, B)
// and, per update k, the gain K_k and the covariance P_k after it.
struct KalmanFilter::Track {
  Eigen::Index n = 0, nu = 0;
  double measurement_var = 0, control_var = 0;
  MatN a, b;
  std::vector<double> steps;  // per step: K (n x n), then P (n x n)
  bool replayed = false;      // some filter has followed it from memory
  int count() const { return static_cast<int>(steps.size() / (2 * n * n)); }
  const double* gain(int k) const { return steps.data() + 2 * n * n * k; }
  const double* covariance(int k) const { return gain(k) + n * n; }
};

namespace {

// Bounds of one thread's sequences: a few models per sweep, episodes of at
// most this many frames are replayed (longer ones compute the rest).
constexpr size_t kMaxTracks = 16;
constexpr int kMaxTrackSteps = 1 << 14;

bool same(const MatN& x, const MatN& y) {
  return x.rows() == y.rows() && x.cols() == y.cols() &&
         std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) == 0;
}

// This thread's sequences. Filters hold them by shared_ptr, so dropping one
// from the table never pulls it from under a filter that follows it.
std::vector<std::shared_ptr<KalmanFilter::Track>>& thread_tracks() {
  thread_local std::vector<std::shared_ptr<KalmanFilter::Track>> tracks;
  return tracks;
}

std::shared_ptr<KalmanFilter::Track> find_track(Eigen::Index n,
                                                double measurement_var,
                                                double control_var,
                                                const MatN& a, const MatN& b) {
  auto& tracks = thread_tracks();
  for (auto& t : tracks) {
    if (t->n == n && t->nu == b.cols() &&
        t->measurement_var == measurement_var &&
        t->control_var == control_var && same(t->a, a) && same(t->b, b))
      return t;
  }
  if (tracks.size() >= kMaxTracks) return nullptr;
  auto t = std::make_shared<KalmanFilter::Track>();
  t->n = n;
  t->nu = b.cols();
  t->measurement_var = measurement_var;
  t->control_var = control_var;
  t->a = a;
  t->b = b;
  tracks.push_back(t);
  return t;
}

void predict_covariance(MatN* p, const MatN& a, const MatN& b, double var) {
  const auto n = a.rows(), nu = b.cols();
  if (n == 4 && nu == 2)
    return predict_fixed<4, 2>(p->data(), a.data(), b.data(), var);
  if (n == 6 && nu == 3)
    return predict_fixed<6, 3>(p->data(), a.data(), b.data(), var);
  if (n == 8 && nu == 4)
    return predict_fixed<8, 4>(p->data(), a.data(), b.data(), var);
  *p = a * *p * a.transpose() + var * (b * b.transpose());
}

void correct_covariance(MatN* p, MatN* gain, double var) {
  const auto n = p->rows();
  gain->resize(n, n);
  switch (n) {
    case 4:
      return correct_fixed<4>(p->data(), gain->data(), var);
    case 6:
      return correct_fixed<6>(p->data(), gain->data(), var);
    case 8:
      return correct_fixed<8>(p->data(), gain->data(), var);
    default:
      break;
  }
  const MatN r = MatN::Identity(n, n) * var;
  const MatN s = *p + r;
  // K = P S^-1 with S symmetric positive definite.
  *gain = s.llt().solve(*p).transpose();
  const MatN i_minus_k = MatN::Identity(n, n) - *gain;
  *p = i_minus_k * *p * i_minus_k.transpose() + *gain * r * gain->transpose();
}

void add_gain(VecN* mean, const double* gain, const VecN& innovation) {
  switch (mean->size()) {
    case 4:
      return add_gain_fixed<4>(mean->data(), gain, innovation.data());
    case 6:
      return add_gain_fixed<6>(mean->data(), gain, innovation.data());
    case 8:
      return add_gain_fixed<8>(mean->data(), gain, innovation.data());
    default:
      break;
  }
  const auto n = mean->size();
  *mean += Eigen::Map<const MatN>(gain, n, n) * innovation;
}

}  // namespace

void KalmanFilter::reset(const VecN& first_measurement,
                         double measurement_sigma, double control_sigma,
                         uint64_t angular) {
  const auto n = first_measurement.size();
  mean_ = first_measurement;
  measurement_var_ = measurement_sigma * measurement_sigma;
  control_var_ = control_sigma * control_sigma;
  covariance_ = MatN::Identity(n, n) * measurement_var_;
  angular_ = angular;
  track_ = nullptr;
  step_ = 0;
  pending_ = false;
  // Exact measurements need no covariance sequence (see update()).
  own_ = !share_ || measurement_var_ == 0;
}

void KalmanFilter::predict(const VecN& predicted_mean, const MatN& a,
                           const MatN& b) {
  mean_ = predicted_mean;
  if (track_ == nullptr && !own_ && step_ == 0) {
    track_ = find_track(a.rows(), measurement_var_, control_var_, a, b);
  }
  if (track_ != nullptr && same(track_->a, a) && same(track_->b, b)) {
    pending_ = true;  // the update replays or extends the sequence
    return;
  }
  leave_track();  // A or B changed: compute from here on
  predict_covariance(&covariance_, a, b, control_var_);
}

void KalmanFilter::update(const VecN& measurement) {
  const auto n = mean_.size();
  if (measurement_var_ == 0) {
    // R = 0: the measurement is the state, so the filter degenerates to it
    // (K = I, P+ = 0). The general formulas would factor S = P + R, which is
    // singular here (zero, or rank n_u from Q alone) and yields NaN.
    mean_ = measurement;
    covariance_.setZero(n, n);
    gain_.setIdentity(n, n);
    ++step_;
    return;
  }
  VecN innovation = measurement - mean_;
  for (Eigen::Index i = 0; i < n; ++i) {
    if ((angular_ >> i) & 1u) innovation[i] = wrap_angle(innovation[i]);
  }
  if (pending_) {
    pending_ = false;
    if (step_ < track_->count()) {
      // Replay: covariance_ holds P_{k-1}, the same as the sequence's.
      const double* p = track_->covariance(step_);
      std::copy(p, p + n * n, covariance_.data());
      track_->replayed = true;
      add_gain(&mean_, track_->gain(step_), innovation);
      ++step_;
      return;
    }
    predict_covariance(&covariance_, track_->a, track_->b, control_var_);
    correct_covariance(&covariance_, &gain_, measurement_var_);
    if (step_ == track_->count() && step_ < kMaxTrackSteps) {
      track_->steps.insert(track_->steps.end(), gain_.data(),
                           gain_.data() + n * n);
      track_->steps.insert(track_->steps.end(), covariance_.data(),
                           covariance_.data() + n * n);
    } else {
      leave_track();
    }
    ++step_;
  } else {
    correct_covariance(&covariance_, &gain_, measurement_var_);
    ++step_;
  }
  add_gain(&mean_, gain_.data(), innovation);
}

void KalmanFilter::leave_track() {
  if (track_ != nullptr && !track_->replayed) {
    auto& tracks = thread_tracks();
    tracks.erase(std::remove(tracks.begin(), tracks.end(), track_),
                 tracks.end());
  }
  track_ = nullptr;
  own_ = true;
}

void discretize(const MatN& f_jacobian, const MatN& g, double dt, MatN* a,
                MatN* b) {
  const auto n = f_jacobian.rows(), nu = g.cols();
  a->resize(n, n);
  b->resize(n, nu);
  if (n == 4 && nu == 2)
    return discretize_fixed<4, 2>(f_jacobian.data(), g.data(), dt, a->data(),
                                  b->data());
  if (n == 6 && nu == 3)
    return discretize_fixed<6, 3>(f_jacobian.data(), g.data(), dt, a->data(),
                                  b->data());
  if (n == 8 && nu == 4)
    return discretize_fixed<8, 4>(f_jacobian.data(), g.data(), dt, a->data(),
                                  b->data());
  const MatN f2 = f_jacobian * f_jacobian;
  *a = MatN::Identity(n, n) + f_jacobian * dt + f2 * (0.5 * dt * dt);
  *b = (MatN::Identity(n, n) * dt + f_jacobian * (0.5 * dt * dt)) * g;
}

}  // namespace bis::host
