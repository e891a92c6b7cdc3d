// The bounded projection QP (bis/qp.hpp): minimise |u - u0|^2 subject to m
// half-spaces and the control box, for n_u = 2, 3, 4, with u0 outside both
// so that constraints and bounds are active at the solution.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "bis/qp.hpp"

namespace bis {
namespace {

struct Problem {
  VecN u0;
  QpMatrix a;
  QpVec b;
};

void bounded_qp(benchmark::State& state) {
  const int nu = static_cast<int>(state.range(0));
  const int m = static_cast<int>(state.range(1));
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  const VecN u_min = VecN::Constant(nu, -1.0), u_max = VecN::Constant(nu, 1.0);
  std::vector<Problem> problems;
  while (problems.size() < 64) {
    Problem p;
    p.u0.resize(nu);
    for (int i = 0; i < nu; ++i) p.u0[i] = 3.0 * normal(rng);
    p.a.resize(m, nu);
    p.b.resize(m);
    for (int r = 0; r < m; ++r) {
      for (int i = 0; i < nu; ++i) p.a(r, i) = normal(rng);
      // The origin is feasible (b > 0): every problem has a solution.
      p.b[r] = 0.2 + 0.5 * std::abs(normal(rng));
    }
    if (solve_projection_qp(p.u0, p.a, p.b, u_min, u_max).status ==
        QpStatus::kOptimal)
      problems.push_back(p);
  }
  size_t k = 0;
  for (auto _ : state) {
    const Problem& p = problems[k++ & 63];
    const QpSolution s = solve_projection_qp(p.u0, p.a, p.b, u_min, u_max);
    benchmark::DoNotOptimize(s.u.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(bounded_qp)->ArgsProduct({{2, 3, 4}, {1, 2, 4}});

}  // namespace
}  // namespace bis

BENCHMARK_MAIN();
