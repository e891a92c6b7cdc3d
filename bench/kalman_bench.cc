// One Kalman step (covariance prediction with A and B, then the measurement
// update) for a double integrator of n/2 axes, as the robot and the human
// filters run it every frame. n = 4, 6, 8 take the fixed-size kernels
// (ball2d, scara, unicycle; ball3d and the human; arm4dof); n = 10 the
// general dynamic-size path.
#include <benchmark/benchmark.h>

#include <random>

#include "sim/kalman_filter.h"

namespace bis::host {
namespace {

// range(1) = 1: the filter replays the thread's shared covariance sequence
// (what the sweep does for models with constant A and B after the first
// episode); 0: it computes every step (the unicycle's robot filter).
void kalman_step(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), half = n / 2;
  const bool shared = state.range(1) != 0;
  const double dt = 0.05;
  MatN f = MatN::Zero(n, n), g = MatN::Zero(n, half), a, b;
  f.block(0, half, half, half).setIdentity();
  g.block(half, 0, half, half).setIdentity();
  discretize(f, g, dt, &a, &b);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.01);
  VecN z = VecN::Zero(n);
  KalmanFilter kf;
  kf.set_shared_sequences(shared);
  kf.reset(z, 0.01, 0.01, 0);
  std::vector<VecN> measurements(64, VecN(n));
  for (auto& m : measurements)
    for (int i = 0; i < n; ++i) m[i] = noise(rng);
  size_t k = 0;
  for (auto _ : state) {
    if (shared && k == 600) {  // a paper episode's length
      state.PauseTiming();
      kf.reset(z, 0.01, 0.01, 0);
      k = 0;
      state.ResumeTiming();
    }
    const VecN predicted = a * kf.mean();
    kf.predict(predicted, a, b);
    kf.update(measurements[k++ & 63]);
    benchmark::DoNotOptimize(kf.mean().data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(kalman_step)->ArgsProduct({{4, 6, 8, 10}, {0, 1}});

void discretize_step(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), half = n / 2;
  MatN f = MatN::Zero(n, n), g = MatN::Zero(n, half), a, b;
  f.block(0, half, half, half).setIdentity();
  g.block(half, 0, half, half).setIdentity();
  for (auto _ : state) {
    discretize(f, g, 0.05, &a, &b);
    benchmark::DoNotOptimize(a.data());
    benchmark::DoNotOptimize(b.data());
  }
}
BENCHMARK(discretize_step)->Arg(4)->Arg(6)->Arg(8)->Arg(10);

}  // namespace
}  // namespace bis::host

BENCHMARK_MAIN();
