// The leaderboard's uncertainty statistics on hand-made data whose answer is
// known: bootstrap intervals, P(best), probability of improvement, P(null),
// the selection-corrected score, the efficiency-safety correlation,
// determinism, and building the samples from a result file with
// replications.
#include "analysis/uncertainty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/method_points.h"

namespace bis::host {
namespace {

using bis::v1::Episode;
using bis::v1::ResultFile;
using Row = std::vector<double>;

// Builds a ModelSamples one method and one configuration at a time.
class Samples {
 public:
  int method(const std::string& name) {
    m_.methods.push_back(name);
    return static_cast<int>(m_.methods.size()) - 1;
  }
  // Adds a configuration; safety defaults to a constant row of -1.
  void add(int method, const Row& efficiency, const Row& collisions,
           Row safety = {}, bool complete = true) {
    if (safety.empty()) safety.assign(efficiency.size(), -1.0);
    m_.method_of.push_back(method);
    m_.complete.push_back(complete);
    m_.configuration.push_back(static_cast<int>(m_.configuration.size()));
    m_.efficiency.push_back(efficiency);
    m_.collisions.push_back(collisions);
    m_.safety.push_back(safety);
  }
  const ModelSamples& get() const { return m_; }

 private:
  ModelSamples m_;
};

// n draws of N(mean, sd) from a fixed seed (Boost's normal distribution is
// a specified algorithm, so the data are the same everywhere).
Row normal_row(int n, double mean, double sd, boost::random::mt19937_64& rng) {
  boost::random::normal_distribution<double> normal(mean, sd);
  Row row(n);
  for (auto& x : row) x = normal(rng);
  return row;
}

double mean(const Row& row) {
  return std::accumulate(row.begin(), row.end(), 0.0) / row.size();
}

// The plug-in standard deviation (divisor n): the one the bootstrap
// reproduces.
double plugin_sd(const Row& row) {
  const double m = mean(row);
  double ss = 0;
  for (double x : row) ss += (x - m) * (x - m);
  return std::sqrt(ss / row.size());
}

bool contains(const Interval& i, double x) { return i.lo <= x && x <= i.hi; }

TEST(Percentile, IsLinearInterpolationBetweenOrderStatistics) {
  // Type 7 on {1, 2, 3, 4}: h = 3p.
  const Row data = {4, 1, 3, 2};
  auto v = data;
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  v = data;
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 4.0);
  v = data;
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 2.5);
  v = data;
  EXPECT_DOUBLE_EQ(percentile(v, 0.25), 1.75);
  v = data;
  EXPECT_DOUBLE_EQ(percentile(v, 0.9), 3.7);
  Row one = {7};
  EXPECT_DOUBLE_EQ(percentile(one, 0.3), 7.0);
  Row none;
  EXPECT_THROW(percentile(none, 0.5), std::invalid_argument);
}

TEST(Percentile, IntervalMatchesTwoPercentiles) {
  // percentile_interval takes shortcuts; it must give exactly the two
  // percentiles, at every size and level, with ties and narrow intervals.
  boost::random::mt19937_64 rng(8);
  boost::random::uniform_int_distribution<int> small(0, 5);
  boost::random::normal_distribution<double> normal;
  for (int n : {1, 2, 3, 4, 5, 10, 39, 40, 41, 200, 2000}) {
    for (double level : {0.01, 0.1, 0.5, 0.9, 0.95, 0.99, 0.999}) {
      for (bool ties : {false, true}) {
        Row data(n);
        for (auto& x : data) x = ties ? small(rng) : normal(rng);
        auto a = data, b = data, c = data;
        const Interval i = percentile_interval(a, level);
        EXPECT_EQ(i.lo, percentile(b, (1 - level) / 2)) << n << " " << level;
        EXPECT_EQ(i.hi, percentile(c, (1 + level) / 2)) << n << " " << level;
      }
    }
  }
  Row none;
  EXPECT_THROW(percentile_interval(none, 0.95), std::invalid_argument);
}

TEST(Bootstrap, IntervalCoversTheMeanWithTheNormalWidth) {
  // One configuration, 40 scenarios from known normals; each metric its
  // own distribution so a mix-up between them shows.
  constexpr int n = 40;
  boost::random::mt19937_64 rng(42);
  const Row eff = normal_row(n, 5.0, 2.0, rng);
  const Row coll = normal_row(n, 0.3, 0.1, rng);
  const Row safe = normal_row(n, -2.0, 0.5, rng);
  Samples s;
  s.add(s.method("m"), eff, coll, safe);
  const auto u = analyze_uncertainty(s.get());
  ASSERT_EQ(u.configurations.size(), 1u);
  const auto& c = u.configurations[0];
  EXPECT_DOUBLE_EQ(c.efficiency, mean(eff));
  EXPECT_DOUBLE_EQ(c.collisions, mean(coll));
  EXPECT_DOUBLE_EQ(c.safety, mean(safe));

  const std::pair<Interval, std::pair<Row, std::pair<double, double>>> cases[] =
      {{c.efficiency_interval, {eff, {5.0, 2.0}}},
       {c.collisions_interval, {coll, {0.3, 0.1}}},
       {c.safety_interval, {safe, {-2.0, 0.5}}}};
  for (const auto& [interval, data] : cases) {
    const auto& [row, truth] = data;
    const auto [true_mean, true_sd] = truth;
    EXPECT_TRUE(contains(interval, mean(row)))
        << interval.lo << " " << interval.hi;
    EXPECT_TRUE(contains(interval, true_mean))
        << interval.lo << " " << interval.hi;
    const double width = interval.hi - interval.lo;
    // Against the sample's own (plug-in) spread what remains is the Monte
    // Carlo error of 2000 resamples' 2.5% and 97.5% points and the
    // bootstrap distribution's departure from a normal one: within 5% over
    // many data seeds, checked within 10%.
    EXPECT_NEAR(width, 2 * 1.96 * plugin_sd(row) / std::sqrt(n), 0.10 * width);
    // Against the true sd add the sampling error of a 40-point sd (about
    // 11% relative): within 25%.
    EXPECT_NEAR(width, 2 * 1.96 * true_sd / std::sqrt(n), 0.25 * width);
  }
}

TEST(Bootstrap, ThresholdOnARareCollisionGivesTheBinomialNullRate) {
  // One collision in scenario 0 of 40: the mean is 1/40 < 0.05, so the
  // point score exists; a resample fails the threshold when it draws
  // scenario 0 twice or more (2/40 is not < 0.05), with probability
  // 1 - (39/40)^40 - (39/40)^39 = 0.2643.
  Row coll(40, 0.0);
  coll[0] = 1;
  Samples s;
  s.add(s.method("m"), Row(40, 3.0), coll);
  const auto u = analyze_uncertainty(s.get());
  ASSERT_TRUE(u.methods[0].score.has_value());
  EXPECT_DOUBLE_EQ(*u.methods[0].score, 3.0);
  const double expected = 1 - std::pow(39.0 / 40, 40) - std::pow(39.0 / 40, 39);
  // Binomial sd over 2000 resamples: sqrt(0.26 * 0.74 / 2000) = 0.0099.
  EXPECT_NEAR(u.methods[0].p_null, expected, 0.03);
  EXPECT_DOUBLE_EQ(u.methods[0].p_best, 1 - u.methods[0].p_null);
  EXPECT_DOUBLE_EQ(u.p_no_method, u.methods[0].p_null);
  ASSERT_TRUE(u.methods[0].score_interval.has_value());
  EXPECT_DOUBLE_EQ(u.methods[0].score_interval->lo, 3.0);
  EXPECT_DOUBLE_EQ(u.methods[0].score_interval->hi, 3.0);
}

TEST(Bootstrap, DominatingMethodIsBestInEveryResample) {
  // Every scenario of "top" beats every scenario of the others, so every
  // resampled mean does too.
  boost::random::mt19937_64 rng(7);
  Samples s;
  const int top = s.method("top");
  const int mid = s.method("mid");
  const int low = s.method("low");
  for (int k = 0; k < 5; ++k) {
    Row a(40), b(40), c(40);
    for (int i = 0; i < 40; ++i) {
      a[i] = 10 + 0.1 * ((i * 7 + k) % 11);
      b[i] = 5 + 0.1 * ((i * 3 + k) % 13);
      c[i] = 1 + 0.1 * ((i * 5 + k) % 7);
    }
    s.add(top, a, Row(40, 0.0));
    s.add(mid, b, Row(40, 0.0));
    s.add(low, c, Row(40, 0.0));
  }
  const auto u = analyze_uncertainty(s.get());
  EXPECT_EQ(u.methods[top].p_best, 1.0);
  EXPECT_EQ(u.methods[mid].p_best, 0.0);
  EXPECT_EQ(u.methods[low].p_best, 0.0);
  EXPECT_EQ(u.p_no_method, 0.0);
  for (int other : {mid, low}) {
    EXPECT_EQ(u.p_improvement[top][other], 1.0);
    EXPECT_EQ(u.p_improvement[other][top], 0.0);
  }
  EXPECT_EQ(u.p_improvement[mid][low], 1.0);
  for (int m : {top, mid, low}) {
    EXPECT_EQ(u.p_improvement[m][m], 0.5);
    EXPECT_EQ(u.methods[m].p_null, 0.0);
  }
}

TEST(Bootstrap, IdenticalMethodsSplitEverything) {
  boost::random::mt19937_64 rng(3);
  Samples s;
  const int a = s.method("a");
  const int b = s.method("b");
  for (int k = 0; k < 4; ++k) {
    const Row eff = normal_row(40, 4.0, 1.0, rng);
    Row coll(40, 0.0);
    coll[k] = 1;  // 1/40: qualifies in some resamples only
    s.add(a, eff, coll);
    s.add(b, eff, coll);
  }
  const auto u = analyze_uncertainty(s.get());
  // Ties in every resample (including the all-null ones, which give no
  // share to anyone: so 0.5 of the rest each).
  EXPECT_DOUBLE_EQ(u.methods[a].p_best, u.methods[b].p_best);
  EXPECT_DOUBLE_EQ(u.methods[a].p_best, 0.5 * (1 - u.p_no_method));
  EXPECT_EQ(u.p_improvement[a][b], 0.5);
  EXPECT_EQ(u.p_improvement[b][a], 0.5);
  EXPECT_EQ(u.methods[a].p_null, u.methods[b].p_null);
}

TEST(Bootstrap, IdenticalMethodsThatAlwaysQualifySplitBestInHalf) {
  boost::random::mt19937_64 rng(5);
  Samples s;
  const int a = s.method("a");
  const int b = s.method("b");
  for (int k = 0; k < 3; ++k) {
    const Row eff = normal_row(40, 4.0, 1.0, rng);
    s.add(a, eff, Row(40, 0.0));
    s.add(b, eff, Row(40, 0.0));
  }
  const auto u = analyze_uncertainty(s.get());
  EXPECT_EQ(u.p_no_method, 0.0);
  EXPECT_EQ(u.methods[a].p_best, 0.5);
  EXPECT_EQ(u.methods[b].p_best, 0.5);
  EXPECT_EQ(u.p_improvement[a][b], 0.5);
}

TEST(Bootstrap, NullOnlyMethodIsNeverBest) {
  Samples s;
  const int safe = s.method("safe");
  const int reckless = s.method("reckless");
  s.add(safe, Row(40, 2.0), Row(40, 0.0));
  // Collides in every scenario: never qualifies.
  s.add(reckless, Row(40, 9.0), Row(40, 1.0));
  // Never collides and is fastest, but has a failed episode: an
  // incomplete configuration must not qualify either.
  s.add(reckless, Row(40, 20.0), Row(40, 0.0), {}, /*complete=*/false);
  const auto u = analyze_uncertainty(s.get());
  EXPECT_FALSE(u.methods[reckless].score.has_value());
  EXPECT_EQ(u.methods[reckless].score_configuration, -1);
  EXPECT_FALSE(u.methods[reckless].score_interval.has_value());
  EXPECT_EQ(u.methods[reckless].p_null, 1.0);
  EXPECT_EQ(u.methods[reckless].p_best, 0.0);
  EXPECT_EQ(u.methods[safe].p_best, 1.0);
  EXPECT_EQ(u.p_improvement[safe][reckless], 1.0);
  EXPECT_EQ(u.p_improvement[reckless][safe], 0.0);
  EXPECT_EQ(u.methods[reckless].held_out_p_null, 1.0);
  EXPECT_FALSE(u.methods[reckless].held_out_efficiency.has_value());
  ASSERT_TRUE(u.methods[safe].score.has_value());
  EXPECT_EQ(*u.methods[safe].score, 2.0);
  EXPECT_EQ(u.methods[safe].score_configuration, 0);
}

TEST(Bootstrap, AllNullResamplesGiveNoOneAShare) {
  Samples s;
  s.add(s.method("a"), Row(40, 2.0), Row(40, 1.0));
  s.add(s.method("b"), Row(40, 3.0), Row(40, 0.5));
  const auto u = analyze_uncertainty(s.get());
  EXPECT_EQ(u.p_no_method, 1.0);
  EXPECT_EQ(u.methods[0].p_best, 0.0);
  EXPECT_EQ(u.methods[1].p_best, 0.0);
  // Two nulls are equal.
  EXPECT_EQ(u.p_improvement[0][1], 0.5);
}

TEST(Bootstrap, TieBreakFollowsTheHybridRule) {
  // Equal efficiency: the safer configuration is the one behind the score.
  Samples s;
  const int m = s.method("m");
  s.add(m, Row(10, 4.0), Row(10, 0.0), Row(10, -3.0));
  s.add(m, Row(10, 4.0), Row(10, 0.0), Row(10, -1.0));
  const auto u = analyze_uncertainty(s.get());
  EXPECT_EQ(u.methods[m].score_configuration, 1);
}

TEST(SelectionCorrected, RemovesTheWinnersCurse) {
  // 100 configurations with the same true efficiency 5 and independent
  // per-scenario noise (sd 1, so each 40-scenario mean has sd 0.16): the max
  // over the grid is about 2.5 sd above the truth, the held-out score is
  // not.
  constexpr double truth = 5.0;
  boost::random::mt19937_64 rng(11);
  Samples s;
  const int m = s.method("grid");
  for (int k = 0; k < 100; ++k)
    s.add(m, normal_row(40, truth, 1.0, rng), Row(40, 0.0));
  const auto u = analyze_uncertainty(s.get());
  const auto& mu = u.methods[m];
  ASSERT_TRUE(mu.score.has_value());
  EXPECT_GT(*mu.score - truth, 0.25) << "naive " << *mu.score;
  EXPECT_EQ(u.held_out_cases, 400);
  ASSERT_TRUE(mu.held_out_efficiency.has_value());
  // The held-out score is unbiased but noisy: over many data seeds it
  // scatters around the truth with an sd of about 0.09 (this seed: +0.02),
  // so 0.2 is the tolerance, while the naive score's bias is 0.3 to 0.5.
  EXPECT_NEAR(*mu.held_out_efficiency, truth, 0.2)
      << "held out " << *mu.held_out_efficiency;
  EXPECT_LT(*mu.held_out_efficiency, *mu.score - 0.2);
  ASSERT_TRUE(mu.held_out_interval.has_value());
  EXPECT_TRUE(contains(*mu.held_out_interval, truth));
  EXPECT_EQ(mu.held_out_p_null, 0.0);
  ASSERT_TRUE(mu.held_out_collisions.has_value());
  EXPECT_EQ(*mu.held_out_collisions, 0.0);
  // The bootstrap interval of the naive score sits above the truth too:
  // bootstrapping a max does not correct its selection.
  ASSERT_TRUE(mu.score_interval.has_value());
  EXPECT_GT(mu.score_interval->lo, truth);
}

TEST(SelectionCorrected, ChoosesOnOneHalfAndScoresOnTheOther) {
  // "fast" reaches 10 goals everywhere but collides 10 times in scenario 0;
  // "slow" reaches 1 and never collides. On the 20-scenario half without
  // scenario 0 fast qualifies, is chosen and then scored on the half with
  // it (10 goals, 10/20 collisions); on the half with scenario 0 fast
  // fails the threshold and slow is chosen (1 goal, 0 collisions). So every
  // split gives one case of each, whatever the split.
  Row fast_coll(40, 0.0);
  fast_coll[0] = 10;
  Samples s;
  const int m = s.method("m");
  s.add(m, Row(40, 10.0), fast_coll);
  s.add(m, Row(40, 1.0), Row(40, 0.0));
  UncertaintyOptions options;
  options.splits = 50;
  const auto u = analyze_uncertainty(s.get(), options);
  const auto& mu = u.methods[m];
  // On all data fast has 10/40 collisions: the point score is slow's.
  ASSERT_TRUE(mu.score.has_value());
  EXPECT_EQ(*mu.score, 1.0);
  EXPECT_EQ(u.held_out_cases, 100);
  EXPECT_EQ(mu.held_out_p_null, 0.0);
  ASSERT_TRUE(mu.held_out_efficiency.has_value());
  EXPECT_DOUBLE_EQ(*mu.held_out_efficiency, 5.5);
  ASSERT_TRUE(mu.held_out_collisions.has_value());
  EXPECT_DOUBLE_EQ(*mu.held_out_collisions, 0.25);
  ASSERT_TRUE(mu.held_out_interval.has_value());
  EXPECT_DOUBLE_EQ(mu.held_out_interval->lo, 1.0);
  EXPECT_DOUBLE_EQ(mu.held_out_interval->hi, 10.0);
}

TEST(SelectionCorrected, OddScenarioCountAndTooFewToSplit) {
  Samples odd;
  odd.add(odd.method("m"), {1, 2, 3, 4, 5}, Row(5, 0.0));
  const auto u = analyze_uncertainty(odd.get());
  EXPECT_EQ(u.held_out_cases, 400);
  ASSERT_TRUE(u.methods[0].held_out_interval.has_value());
  // Held-out halves of 2 or 3 of {1..5}: means between 1.5 and 4.5.
  EXPECT_GE(u.methods[0].held_out_interval->lo, 1.5);
  EXPECT_LE(u.methods[0].held_out_interval->hi, 4.5);

  Samples single;
  single.add(single.method("m"), {3}, {0});
  const auto v = analyze_uncertainty(single.get());
  EXPECT_EQ(v.held_out_cases, 0);
  EXPECT_EQ(v.methods[0].held_out_p_null, 1.0);
  EXPECT_FALSE(v.methods[0].held_out_efficiency.has_value());
  EXPECT_EQ(v.configurations[0].efficiency_interval.lo, 3.0);
  EXPECT_EQ(v.configurations[0].efficiency_interval.hi, 3.0);
}

// A model whose every statistic depends on the random draws.
ModelSamples noisy_model() {
  boost::random::mt19937_64 rng(99);
  Samples s;
  for (int m = 0; m < 3; ++m) {
    const int method = s.method(std::string("m").append(std::to_string(m)));
    for (int k = 0; k < 6; ++k) {
      Row coll(30, 0.0);
      coll[(m * 6 + k) % 30] = 1;
      s.add(method, normal_row(30, 3.0 + 0.05 * m, 1.0, rng), coll,
            normal_row(30, -2.0, 0.5, rng));
    }
  }
  return s.get();
}

void expect_same(const Interval& a, const Interval& b) {
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
}

void expect_same(const std::optional<Interval>& a,
                 const std::optional<Interval>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a) expect_same(*a, *b);
}

void expect_same(const ModelUncertainty& a, const ModelUncertainty& b) {
  ASSERT_EQ(a.configurations.size(), b.configurations.size());
  for (size_t c = 0; c < a.configurations.size(); ++c) {
    expect_same(a.configurations[c].efficiency_interval,
                b.configurations[c].efficiency_interval);
    expect_same(a.configurations[c].collisions_interval,
                b.configurations[c].collisions_interval);
    expect_same(a.configurations[c].safety_interval,
                b.configurations[c].safety_interval);
  }
  ASSERT_EQ(a.methods.size(), b.methods.size());
  for (size_t m = 0; m < a.methods.size(); ++m) {
    const auto& x = a.methods[m];
    const auto& y = b.methods[m];
    EXPECT_EQ(x.score, y.score);
    expect_same(x.score_interval, y.score_interval);
    EXPECT_EQ(x.p_null, y.p_null);
    EXPECT_EQ(x.p_best, y.p_best);
    EXPECT_EQ(x.held_out_efficiency, y.held_out_efficiency);
    expect_same(x.held_out_interval, y.held_out_interval);
    EXPECT_EQ(x.held_out_p_null, y.held_out_p_null);
    EXPECT_EQ(x.held_out_collisions, y.held_out_collisions);
  }
  EXPECT_EQ(a.p_improvement, b.p_improvement);
  EXPECT_EQ(a.p_no_method, b.p_no_method);
  EXPECT_EQ(a.efficiency_safety_correlation, b.efficiency_safety_correlation);
  expect_same(a.correlation_interval, b.correlation_interval);
  EXPECT_EQ(a.correlation_resamples, b.correlation_resamples);
  EXPECT_EQ(a.p_negative_correlation, b.p_negative_correlation);
}

TEST(Determinism, SameSeedSameResultOtherSeedDiffers) {
  const ModelSamples samples = noisy_model();
  UncertaintyOptions options;
  options.seed = 17;
  const auto a = analyze_uncertainty(samples, options);
  const auto b = analyze_uncertainty(samples, options);
  expect_same(a, b);

  options.seed = 18;
  const auto c = analyze_uncertainty(samples, options);
  // Resample-based and split-based figures each move.
  EXPECT_NE(a.configurations[0].efficiency_interval.lo,
            c.configurations[0].efficiency_interval.lo);
  EXPECT_NE(a.p_improvement[0][1], c.p_improvement[0][1]);
  EXPECT_NE(a.methods[0].p_null, c.methods[0].p_null);
  ASSERT_TRUE(a.methods[0].held_out_efficiency &&
              c.methods[0].held_out_efficiency);
  EXPECT_NE(*a.methods[0].held_out_efficiency,
            *c.methods[0].held_out_efficiency);
  ASSERT_TRUE(a.correlation_interval && c.correlation_interval);
  EXPECT_NE(a.correlation_interval->lo, c.correlation_interval->lo);
  // The point estimates do not depend on the seed.
  EXPECT_EQ(a.methods[0].score, c.methods[0].score);
  EXPECT_EQ(a.configurations[0].efficiency, c.configurations[0].efficiency);
  EXPECT_EQ(a.efficiency_safety_correlation, c.efficiency_safety_correlation);
}

// --- efficiency-safety correlation -----------------------------------------

// Pearson's r by the one-pass textbook formula (not the two-pass one the
// analysis uses), so agreement is not the same code twice.
double textbook_pearson(const Row& x, const Row& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    syy += y[i] * y[i];
    sxy += x[i] * y[i];
  }
  return (n * sxy - sx * sy) /
         std::sqrt((n * sxx - sx * sx) * (n * syy - sy * sy));
}

// Per-scenario rows in which efficiency and safety are related through a
// shared per-configuration level plus independent noise, and one incomplete
// configuration far off the trend that must not count.
ModelSamples correlated_model(int scenarios) {
  boost::random::mt19937_64 rng(21);
  Samples s;
  const int a = s.method("a");
  const int b = s.method("b");
  for (int k = 0; k < 8; ++k) {
    const double level = 0.5 * k;
    Row eff = normal_row(scenarios, 2.0 + level, 1.0, rng);
    Row safe = normal_row(scenarios, -1.0 - 0.4 * level, 0.6, rng);
    for (auto& x : safe) x = std::min(x, 0.0);
    s.add(k % 2 ? a : b, eff, Row(scenarios, 0.0), safe);
  }
  s.add(a, Row(scenarios, 50.0), Row(scenarios, 0.0), Row(scenarios, 0.0),
        /*complete=*/false);
  return s.get();
}

TEST(Correlation, EqualsAnIndependentPearsonROnTheSameResamples) {
  constexpr int S = 25;
  const ModelSamples samples = correlated_model(S);
  UncertaintyOptions options;
  options.resamples = 400;
  options.seed = 5;
  const auto u = analyze_uncertainty(samples, options);

  // The point estimate: over the 8 complete configurations' means.
  Row eff, safe;
  for (size_t c = 0; c < samples.method_of.size(); ++c) {
    if (!samples.complete[c]) continue;
    eff.push_back(mean(samples.efficiency[c]));
    safe.push_back(mean(samples.safety[c]));
  }
  ASSERT_EQ(eff.size(), 8u);
  const double expected = textbook_pearson(eff, safe);
  ASSERT_TRUE(u.efficiency_safety_correlation.has_value());
  EXPECT_NEAR(*u.efficiency_safety_correlation, expected, 1e-12);
  EXPECT_LT(expected, -0.5);  // the data are built with a trade-off
  ASSERT_TRUE(pearson_correlation(eff, safe).has_value());
  EXPECT_NEAR(*pearson_correlation(eff, safe), expected, 1e-12);

  // The bootstrap: the documented resamples (S scenario indices per
  // resample, uniform with replacement, from mt19937_64(seed)) redrawn here,
  // and r of every resample's means.
  boost::random::mt19937_64 engine(options.seed);
  boost::random::uniform_int_distribution<int> pick(0, S - 1);
  Row rs;
  int negative = 0;
  for (int r = 0; r < options.resamples; ++r) {
    Row w(S, 0.0);
    for (int i = 0; i < S; ++i) w[pick(engine)] += 1;
    Row x, y;
    for (size_t c = 0; c < samples.method_of.size(); ++c) {
      if (!samples.complete[c]) continue;
      double ex = 0, sy = 0;
      for (int i = 0; i < S; ++i) {
        ex += w[i] * samples.efficiency[c][i];
        sy += w[i] * samples.safety[c][i];
      }
      x.push_back(ex / S);
      y.push_back(sy / S);
    }
    rs.push_back(textbook_pearson(x, y));
    negative += rs.back() < 0;
  }
  EXPECT_EQ(u.correlation_resamples, options.resamples);
  EXPECT_DOUBLE_EQ(u.p_negative_correlation,
                   static_cast<double>(negative) / options.resamples);
  const Interval want = percentile_interval(rs, options.level);
  ASSERT_TRUE(u.correlation_interval.has_value());
  EXPECT_NEAR(u.correlation_interval->lo, want.lo, 1e-12);
  EXPECT_NEAR(u.correlation_interval->hi, want.hi, 1e-12);
  EXPECT_TRUE(contains(*u.correlation_interval, expected));
}

TEST(Correlation, PerfectlyRelatedConfigurationsGiveMinusOrPlusOne) {
  // Safety an exact affine function of efficiency in every scenario of
  // every configuration: so is every resample's mean, and r is -1 (or +1)
  // in each.
  for (const double slope : {-0.5, 0.5}) {
    Samples s;
    const int m = s.method("m");
    for (int k = 0; k < 5; ++k) {
      Row eff(30), safe(30);
      for (int i = 0; i < 30; ++i) {
        eff[i] = k + 0.25 * ((i * 7 + k) % 5);
        safe[i] = slope * eff[i] - 10;
      }
      s.add(m, eff, Row(30, 0.0), safe);
    }
    const auto u = analyze_uncertainty(s.get());
    const double sign = slope < 0 ? -1 : 1;
    ASSERT_TRUE(u.efficiency_safety_correlation.has_value());
    EXPECT_NEAR(*u.efficiency_safety_correlation, sign, 1e-12);
    ASSERT_TRUE(u.correlation_interval.has_value());
    EXPECT_NEAR(u.correlation_interval->lo, sign, 1e-12);
    EXPECT_NEAR(u.correlation_interval->hi, sign, 1e-12);
    EXPECT_EQ(u.correlation_resamples, 2000);
    EXPECT_EQ(u.p_negative_correlation, slope < 0 ? 1.0 : 0.0);
    EXPECT_EQ(correlation_verdict(u), slope < 0
                                          ? CorrelationVerdict::kTradeOff
                                          : CorrelationVerdict::kPositive);
  }
}

TEST(Correlation, UncorrelatedMeansContainZero) {
  // Safety -(e - 3)^2 of efficiency e = 1..5: r is exactly 0, and with
  // constant rows every resample has the same means.
  Samples s;
  const int m = s.method("m");
  for (int k = 1; k <= 5; ++k)
    s.add(m, Row(10, k), Row(10, 0.0), Row(10, -(k - 3.0) * (k - 3.0)));
  const auto u = analyze_uncertainty(s.get());
  ASSERT_TRUE(u.efficiency_safety_correlation.has_value());
  EXPECT_EQ(*u.efficiency_safety_correlation, 0.0);
  ASSERT_TRUE(u.correlation_interval.has_value());
  EXPECT_EQ(u.correlation_interval->lo, 0.0);
  EXPECT_EQ(u.correlation_interval->hi, 0.0);
  EXPECT_EQ(u.p_negative_correlation, 0.0);
  EXPECT_EQ(correlation_verdict(u), CorrelationVerdict::kInconclusive);
}

TEST(Correlation, EmptyWithFewerThanThreeCompleteOrConstantMeans) {
  // Four configurations, two of them incomplete: two complete is too few.
  boost::random::mt19937_64 rng(2);
  Samples few;
  const int m = few.method("m");
  for (int k = 0; k < 4; ++k)
    few.add(m, normal_row(20, k, 1.0, rng), Row(20, 0.0),
            normal_row(20, -k, 1.0, rng), /*complete=*/k < 2);
  const auto u = analyze_uncertainty(few.get());
  EXPECT_FALSE(u.efficiency_safety_correlation.has_value());
  EXPECT_FALSE(u.correlation_interval.has_value());
  EXPECT_EQ(u.correlation_resamples, 0);
  EXPECT_EQ(u.p_negative_correlation, 0.0);
  EXPECT_EQ(correlation_verdict(u), CorrelationVerdict::kUndefined);
  // The other numbers are there all the same.
  EXPECT_TRUE(u.methods[0].score.has_value());

  // Enough configurations but one safety score for all: no correlation.
  Samples flat;
  const int f = flat.method("f");
  for (int k = 0; k < 4; ++k)
    flat.add(f, normal_row(20, k, 1.0, rng), Row(20, 0.0));
  const auto v = analyze_uncertainty(flat.get());
  EXPECT_FALSE(v.efficiency_safety_correlation.has_value());
  EXPECT_FALSE(v.correlation_interval.has_value());

  EXPECT_FALSE(pearson_correlation({1, 2}, {2, 1}).has_value());
  EXPECT_FALSE(pearson_correlation({1, 2, 3}, {5, 5, 5}).has_value());
  EXPECT_THROW(pearson_correlation({1, 2, 3}, {1, 2}), std::invalid_argument);
  // No configurations at all.
  Samples nothing;
  nothing.method("m");
  EXPECT_FALSE(analyze_uncertainty(nothing.get())
                   .efficiency_safety_correlation.has_value());
}

TEST(Correlation, VerdictIsTheIntervalAgainstZero) {
  ModelUncertainty u;
  EXPECT_EQ(correlation_verdict(u), CorrelationVerdict::kUndefined);
  u.correlation_interval = Interval{-0.75, -0.45};
  EXPECT_EQ(correlation_verdict(u), CorrelationVerdict::kTradeOff);
  u.correlation_interval = Interval{-0.6, 0.2};
  EXPECT_EQ(correlation_verdict(u), CorrelationVerdict::kInconclusive);
  u.correlation_interval = Interval{-0.6, 0.0};  // touches 0: contains it
  EXPECT_EQ(correlation_verdict(u), CorrelationVerdict::kInconclusive);
  u.correlation_interval = Interval{0.0, 0.3};
  EXPECT_EQ(correlation_verdict(u), CorrelationVerdict::kInconclusive);
  u.correlation_interval = Interval{0.1, 0.4};
  EXPECT_EQ(correlation_verdict(u), CorrelationVerdict::kPositive);
  EXPECT_STREQ(correlation_verdict_text(CorrelationVerdict::kTradeOff),
               "trade-off (negative correlation)");
  EXPECT_STREQ(correlation_verdict_text(CorrelationVerdict::kInconclusive),
               "no significant correlation");
  EXPECT_STREQ(correlation_verdict_text(CorrelationVerdict::kPositive),
               "positive correlation");
  EXPECT_STREQ(correlation_verdict_text(CorrelationVerdict::kUndefined),
               "undefined");
}

TEST(Bootstrap, SmallDiscreteSample) {
  Samples s;
  s.add(s.method("m"), {1, 2, 3, 4, 5, 6, 7, 8}, Row(8, 0.0));
  UncertaintyOptions options;
  options.resamples = 200;
  const auto u = analyze_uncertainty(s.get(), options);
  const auto& i = u.configurations[0].efficiency_interval;
  // The true 95% interval of a mean of 8 draws from {1..8} is about
  // 4.5 +- 1.96 * 2.29 / sqrt(8) = [2.9, 6.1].
  EXPECT_NEAR(i.lo, 2.9, 0.4);
  EXPECT_NEAR(i.hi, 6.1, 0.4);
}

TEST(Validation, RejectsInconsistentSamplesAndOptions) {
  Samples ragged;
  const int m = ragged.method("m");
  ragged.add(m, Row(3, 1.0), Row(3, 0.0));
  ragged.add(m, Row(4, 1.0), Row(4, 0.0));
  EXPECT_THROW(analyze_uncertainty(ragged.get()), std::invalid_argument);

  Samples bad_method;
  bad_method.add(3, Row(3, 1.0), Row(3, 0.0));
  EXPECT_THROW(analyze_uncertainty(bad_method.get()), std::invalid_argument);

  Samples nan;
  nan.add(nan.method("m"), {1, NAN, 2}, Row(3, 0.0));
  EXPECT_THROW(analyze_uncertainty(nan.get()), std::invalid_argument);

  Samples empty_rows;
  empty_rows.add(empty_rows.method("m"), {}, {});
  EXPECT_THROW(analyze_uncertainty(empty_rows.get()), std::invalid_argument);

  Samples ok;
  ok.add(ok.method("m"), Row(3, 1.0), Row(3, 0.0));
  UncertaintyOptions options;
  options.resamples = 0;
  EXPECT_THROW(analyze_uncertainty(ok.get(), options), std::invalid_argument);
  options = {};
  options.level = 1.0;
  EXPECT_THROW(analyze_uncertainty(ok.get(), options), std::invalid_argument);

  // No configurations at all: every method null, nothing to resample.
  Samples nothing;
  nothing.method("m");
  const auto u = analyze_uncertainty(nothing.get());
  EXPECT_EQ(u.methods[0].p_null, 1.0);
  EXPECT_EQ(u.p_no_method, 1.0);
}

TEST(Scale, ThreeHundredConfigurationsFortyScenarios) {
  // The size of one model of the paper's sweep. Logs the time (no
  // assertion on it) and checks that the probabilities add up.
  boost::random::mt19937_64 rng(1);
  Samples s;
  for (int m = 0; m < 6; ++m) {
    const int method = s.method(std::string("m").append(std::to_string(m)));
    for (int k = 0; k < 50; ++k) {
      Row coll(40, 0.0);
      coll[(m * 50 + k) % 40] = (k % 3 == 0) ? 1 : 0;
      s.add(method, normal_row(40, 3.0 + 0.02 * m, 1.0, rng), coll,
            normal_row(40, -2.0, 0.5, rng));
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const auto u = analyze_uncertainty(s.get());
  const double ms = std::chrono::duration<double, std::milli>(
                        std::chrono::steady_clock::now() - start)
                        .count();
  std::cout << "analyze_uncertainty 300 x 40, 2000 resamples, 200 splits: "
            << ms << " ms\n";
  double best = u.p_no_method;
  for (const auto& mu : u.methods) best += mu.p_best;
  EXPECT_NEAR(best, 1.0, 1e-12);
  for (size_t a = 0; a < u.methods.size(); ++a)
    for (size_t b = 0; b < u.methods.size(); ++b)
      EXPECT_NEAR(u.p_improvement[a][b] + u.p_improvement[b][a], 1.0, 1e-12);
}

// --- model_samples ---------------------------------------------------------

int add_configuration(ResultFile* r, const std::string& robot,
                      const std::string& controller,
                      const std::string& label = "") {
  auto* cfg = r->add_configurations();
  const int c = r->configurations_size() - 1;
  cfg->set_id(robot + "/" + controller + std::to_string(c));
  cfg->set_robot(robot);
  cfg->set_controller(controller);
  cfg->set_controller_label(label);
  return c;
}

Episode* add_episode(ResultFile* r, int configuration,
                     const std::string& scenario, int replication,
                     double efficiency, double collisions, double safety,
                     Episode::Status status = Episode::OK) {
  auto* e = r->add_episodes();
  e->set_configuration(configuration);
  e->set_scenario(scenario);
  e->set_replication(replication);
  e->set_status(status);
  e->mutable_metrics()->set_efficiency(efficiency);
  e->mutable_metrics()->set_collisions(collisions);
  e->mutable_metrics()->set_safety(safety);
  return e;
}

TEST(ModelSamplesFromResult, AveragesReplicationsPerScenario) {
  ResultFile r;
  r.add_scenarios("s0");
  r.add_scenarios("s1");
  r.set_replications(2);
  const int a0 = add_configuration(&r, "ball", "ssa");
  const int b0 = add_configuration(&r, "arm", "ssa");
  const int a1 = add_configuration(&r, "ball", "sma");
  const int a2 = add_configuration(&r, "ball", "ssa");
  const int a3 = add_configuration(&r, "ball", "unified", "sss-like");
  const int a4 = add_configuration(&r, "ball", "sma");  // no episodes at all
  // a0: complete; per scenario the mean of its two replications.
  add_episode(&r, a0, "s0", 0, 4, 0, -1);
  add_episode(&r, a0, "s0", 1, 6, 1, -3);
  add_episode(&r, a0, "s1", 0, 1, 0, -2);
  add_episode(&r, a0, "s1", 1, 2, 0, -4);
  // b0, other model; episodes listed out of order.
  add_episode(&r, b0, "s1", 1, 8, 0, 0);
  add_episode(&r, b0, "s0", 0, 5, 0, 0);
  add_episode(&r, b0, "s1", 0, 6, 0, 0);
  add_episode(&r, b0, "s0", 1, 7, 0, 0);
  // a1: one failed replication in s1: the cell is the OK one; incomplete.
  add_episode(&r, a1, "s0", 0, 3, 0, -1);
  add_episode(&r, a1, "s0", 1, 3, 0, -1);
  add_episode(&r, a1, "s1", 0, 9, 2, -5);
  add_episode(&r, a1, "s1", 1, 100, 100, -100, Episode::FAILED);
  // a2: s1 missing altogether: incomplete, the s1 cell is 0.
  add_episode(&r, a2, "s0", 0, 2, 0, -1);
  add_episode(&r, a2, "s0", 1, 4, 0, -1);
  // a3: only one replication of s1 present (all OK): incomplete.
  add_episode(&r, a3, "s0", 0, 1, 0, -1);
  add_episode(&r, a3, "s0", 1, 1, 0, -1);
  add_episode(&r, a3, "s1", 1, 5, 0, -1);
  (void)a4;

  const auto models = model_samples(r);
  ASSERT_EQ(models.size(), 2u);
  const auto& ball = models[0];
  EXPECT_EQ(ball.robot, "ball");
  EXPECT_EQ(ball.methods, (std::vector<std::string>{"ssa", "sma", "sss-like"}));
  // a4 (no episodes) is left out; sma is still listed through a1.
  EXPECT_EQ(ball.configuration, (std::vector<int>{a0, a1, a2, a3}));
  EXPECT_EQ(ball.method_of, (std::vector<int>{0, 1, 0, 2}));
  EXPECT_EQ(ball.complete, (std::vector<bool>{true, false, false, false}));
  EXPECT_EQ(ball.efficiency[0], (Row{5, 1.5}));
  EXPECT_EQ(ball.collisions[0], (Row{0.5, 0}));
  EXPECT_EQ(ball.safety[0], (Row{-2, -3}));
  EXPECT_EQ(ball.efficiency[1], (Row{3, 9}));
  EXPECT_EQ(ball.collisions[1], (Row{0, 2}));
  EXPECT_EQ(ball.safety[1], (Row{-1, -5}));
  EXPECT_EQ(ball.efficiency[2], (Row{3, 0}));
  EXPECT_EQ(ball.efficiency[3], (Row{1, 5}));

  const auto& arm = models[1];
  EXPECT_EQ(arm.robot, "arm");
  EXPECT_EQ(arm.methods, (std::vector<std::string>{"ssa"}));
  EXPECT_EQ(arm.configuration, (std::vector<int>{b0}));
  EXPECT_EQ(arm.complete, (std::vector<bool>{true}));
  EXPECT_EQ(arm.efficiency[0], (Row{6, 7}));

  // The samples feed the analysis: a0 has 0.25 mean collisions, so ssa's
  // only complete configuration fails the threshold.
  const auto u = analyze_uncertainty(ball);
  EXPECT_FALSE(u.methods[0].score.has_value());
  EXPECT_EQ(u.configurations[0].configuration, a0);
}

TEST(ModelSamplesFromResult, ZeroReplicationsMeansOne) {
  ResultFile r;
  r.add_scenarios("s0");
  r.add_scenarios("s1");
  const int c = add_configuration(&r, "ball", "ssa");
  add_episode(&r, c, "s0", 0, 2, 0, -1);
  add_episode(&r, c, "s1", 0, 4, 0, -1);
  const auto models = model_samples(r);
  ASSERT_EQ(models.size(), 1u);
  EXPECT_EQ(models[0].complete, (std::vector<bool>{true}));
  EXPECT_EQ(models[0].efficiency[0], (Row{2, 4}));

  add_episode(&r, c, "s1", 1, 4, 0, -1);
  EXPECT_THROW(model_samples(r), AnalysisError);  // replication 1 of 1
}

TEST(ModelSamplesFromResult, RejectsEpisodesThatDoNotFit) {
  ResultFile base;
  base.add_scenarios("s0");
  base.set_replications(2);
  const int c = add_configuration(&base, "ball", "ssa");
  add_episode(&base, c, "s0", 0, 1, 0, -1);

  ResultFile repeat = base;
  add_episode(&repeat, c, "s0", 0, 1, 0, -1);
  EXPECT_THROW(model_samples(repeat), AnalysisError);

  ResultFile unknown = base;
  add_episode(&unknown, c, "s9", 1, 1, 0, -1);
  EXPECT_THROW(model_samples(unknown), AnalysisError);

  ResultFile out_of_range = base;
  add_episode(&out_of_range, 5, "s0", 1, 1, 0, -1);
  EXPECT_THROW(model_samples(out_of_range), AnalysisError);

  ResultFile names = base;
  names.add_scenarios("s0");
  EXPECT_THROW(model_samples(names), AnalysisError);

  EXPECT_NO_THROW(model_samples(base));
}

}  // namespace
}  // namespace bis::host
