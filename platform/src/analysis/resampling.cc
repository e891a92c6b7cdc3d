#include "analysis/resampling.h"

#include <algorithm>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_int_distribution.hpp>

namespace bis::host {

std::vector<double> bootstrap_weights(int scenarios, int resamples,
                                      uint64_t seed) {
  const int S = scenarios, R = resamples;
  std::vector<double> weights(static_cast<size_t>(R) * S, 0.0);
  boost::random::mt19937_64 engine(seed);
  boost::random::uniform_int_distribution<int> pick(0, S - 1);
  for (int r = 0; r < R; ++r)
    for (int i = 0; i < S; ++i)
      weights[static_cast<size_t>(r) * S + pick(engine)] += 1;
  return weights;
}

std::vector<double> scenario_major(const std::vector<std::vector<double>>& rows,
                                   int scenarios) {
  const size_t n = rows.size();
  std::vector<double> t(n * scenarios);
  for (size_t c = 0; c < n; ++c)
    for (int s = 0; s < scenarios; ++s) t[s * n + c] = rows[c][s];
  return t;
}

void weighted_column_means(const double* w, double divisor, int configurations,
                           int scenarios, const double* x, double* out) {
  std::fill(out, out + configurations, 0.0);
  for (int s = 0; s < scenarios; ++s) {
    const double ws = w[s];
    if (ws == 0) continue;  // adds +-0 to every sum: nothing
    const double* row = x + static_cast<size_t>(s) * configurations;
    for (int c = 0; c < configurations; ++c) out[c] += ws * row[c];
  }
  for (int c = 0; c < configurations; ++c) out[c] /= divisor;
}

}  // namespace bis::host
