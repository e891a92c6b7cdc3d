// The scenario bootstrap's building blocks, shared by every statistic that
// must be paired with analyze_uncertainty's (the same resamples, the same
// sums to the last bit): the resamples as scenario multiplicities, metrics
// laid out scenario-major, and the weighted means of a resample.
#ifndef BIS_HOST_ANALYSIS_RESAMPLING_H_
#define BIS_HOST_ANALYSIS_RESAMPLING_H_

#include <cstdint>
#include <vector>

namespace bis::host {

/// The bootstrap resamples of `scenarios` (S >= 1) scenarios drawn
/// uniformly with replacement, as multiplicities, resample-major: entry
/// [r * S + s] is how often resample r drew scenario s (each row sums to S).
/// Drawn from mt19937_64(seed) with Boost's uniform_int_distribution, S
/// draws per resample in resample order: the same on every platform, and
/// exactly the resamples analyze_uncertainty uses for the same seed, so
/// anything computed from them is paired with its numbers.
std::vector<double> bootstrap_weights(int scenarios, int resamples,
                                      uint64_t seed);

/// rows[c][s] (every row `scenarios` long) laid out scenario-major, entry
/// [s * C + c]: a resample's means are then weighted sums of whole rows
/// over contiguous memory, skipping the scenarios it did not draw.
std::vector<double> scenario_major(const std::vector<std::vector<double>>& rows,
                                   int scenarios);

/// out[c] = sum_s w[s] x[s * C + c] / divisor for c < C = configurations,
/// x scenario-major (scenario_major). The sum runs in scenario order
/// whatever the weights, so configurations with equal data get bitwise
/// equal means (ties stay ties) and every caller gets the same bits.
void weighted_column_means(const double* w, double divisor, int configurations,
                           int scenarios, const double* x, double* out);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_RESAMPLING_H_
