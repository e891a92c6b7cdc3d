// The equal-safety comparison on hand-made data whose answer is known: a
// method that dominates its baseline by exactly 0.5, two identical methods,
// a method safe only at loose thresholds; its pairing with
// analyze_uncertainty (the same resamples, the same numbers at 0.05),
// determinism, the pairs a result file declares, and that declaring
// baselines changes no other number of a track.
#include "analysis/equal_safety.h"

#include <gtest/gtest.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/equal_safety_report.h"
#include "analysis/hybrid_score.h"
#include "analysis/resampling.h"
#include "analysis/track_analysis.h"
#include "analysis/track_report.h"
#include "io/proto_io.h"
#include "run/run_plan.h"

namespace bis::host {
namespace {

using Row = std::vector<double>;

// Builds a ModelSamples one method and one configuration at a time.
class Samples {
 public:
  int method(const std::string& name) {
    m_.methods.push_back(name);
    return static_cast<int>(m_.methods.size()) - 1;
  }
  void add(int method, const Row& efficiency, const Row& collisions,
           bool complete = true) {
    m_.method_of.push_back(method);
    m_.complete.push_back(complete);
    m_.configuration.push_back(static_cast<int>(m_.configuration.size()));
    m_.efficiency.push_back(efficiency);
    m_.collisions.push_back(collisions);
    m_.safety.push_back(Row(efficiency.size(), -1.0));
  }
  const ModelSamples& get() const { return m_; }

 private:
  ModelSamples m_;
};

Row plus(Row row, double d) {
  for (auto& x : row) x += d;
  return row;
}

// Eight scenarios of dyadic numbers: with 8 scenarios and integer
// multiplicities every resampled mean is exact, so a shift of 0.5 in every
// cell shifts every mean, and every score, by exactly 0.5.
const Row kEfficiency = {1, 2.5, 3, 0.75, 4, 2, 1.5, 3.25};
const Row kFaster = {3, 4.5, 2, 5, 6, 1.25, 4, 5.5};
const Row kNoCollision(8, 0.0);
// One collision in one scenario: 1/8 mean, below 0.05 only in resamples
// that miss scenario 2, so the winner changes from resample to resample.
const Row kOneCollision = {0, 0, 1, 0, 0, 0, 0, 0};

TEST(EqualSafety, DominatingMethodImprovesByExactlyItsMargin) {
  Samples s;
  const int base = s.method("ssa");
  const int better = s.method("ssa_weighted");
  for (int m : {base, better}) {
    const double shift = m == better ? 0.5 : 0.0;
    s.add(m, plus(kEfficiency, shift), kNoCollision);
    s.add(m, plus(kFaster, shift), kOneCollision);
  }
  UncertaintyOptions options;
  options.resamples = 500;
  const auto es = analyze_equal_safety(s.get(), {{better, base}}, options);
  EXPECT_EQ(es.resamples, 500);
  EXPECT_EQ(es.thresholds, equal_safety_thresholds());
  ASSERT_EQ(es.pairs.size(), 1u);
  const auto& p = es.pairs[0];
  EXPECT_EQ(p.method, "ssa_weighted");
  EXPECT_EQ(p.baseline, "ssa");
  ASSERT_EQ(p.thresholds.size(), 4u);
  for (const auto& c : p.thresholds) {
    SCOPED_TRACE(c.threshold);
    ASSERT_TRUE(c.delta && c.delta_interval && c.baseline.score);
    EXPECT_EQ(*c.delta, 0.5);
    EXPECT_EQ(c.delta_interval->lo, 0.5);
    EXPECT_EQ(c.delta_interval->hi, 0.5);
    EXPECT_EQ(c.delta_resamples, 500);
    EXPECT_EQ(c.p_improvement, 1.0);
    EXPECT_EQ(c.verdict, EqualSafetyVerdict::kImproves);
    EXPECT_EQ(*c.relative, 0.5 / *c.baseline.score);
    EXPECT_EQ(c.method.p_null, 0.0);
    EXPECT_EQ(c.method.interval->lo, c.baseline.interval->lo + 0.5);
  }
  // Below 0.05 only the collision-free configuration counts on all
  // scenarios (mean 2.25); from 0.2 on the faster one (mean 3.90625) does.
  EXPECT_EQ(*p.thresholds[0].baseline.score, 2.25);
  EXPECT_EQ(*p.thresholds[1].baseline.score, 2.25);
  EXPECT_EQ(*p.thresholds[2].baseline.score, 3.90625);
  EXPECT_EQ(*p.thresholds[3].baseline.score, 3.90625);
  EXPECT_STREQ(equal_safety_verdict_text(p.thresholds[0].verdict), "improves");
  EXPECT_EQ(delta_text(p.thresholds[0]), "+0.50");
  EXPECT_EQ(delta_interval_text(p.thresholds[0]), "[0.50, 0.50]");
  EXPECT_EQ(relative_text(p.thresholds[0]), "+22.2%");
  // The other way round: worse by exactly as much.
  const auto back = analyze_equal_safety(s.get(), {{base, better}}, options);
  for (const auto& c : back.pairs[0].thresholds) {
    EXPECT_EQ(*c.delta, -0.5);
    EXPECT_EQ(c.p_improvement, 0.0);
    EXPECT_EQ(c.verdict, EqualSafetyVerdict::kWorse);
  }
}

TEST(EqualSafety, IdenticalMethodsDifferByZeroWithinNoise) {
  boost::random::mt19937_64 rng(4);
  boost::random::normal_distribution<double> normal(3.0, 1.0);
  Samples s;
  const int a = s.method("bfm");
  const int b = s.method("bfm_twin");
  for (int k = 0; k < 4; ++k) {
    Row eff(30), coll(30, 0.0);
    for (auto& x : eff) x = normal(rng);
    coll[k] = 2;  // 2/30 on all scenarios: null at 0.05, defined at 0.1
    s.add(a, eff, coll);
    s.add(b, eff, coll);
  }
  const auto es = analyze_equal_safety(s.get(), {{b, a}});
  for (const auto& c : es.pairs[0].thresholds) {
    SCOPED_TRACE(c.threshold);
    EXPECT_EQ(c.p_improvement, 0.5);
    EXPECT_EQ(c.method.score, c.baseline.score);
    EXPECT_EQ(c.method.p_null, c.baseline.p_null);
    // Null on the data (0.05): no verdict, whatever the few resamples in
    // which both qualify say.
    EXPECT_EQ(c.verdict, c.delta ? EqualSafetyVerdict::kWithinNoise
                                 : EqualSafetyVerdict::kUndefined);
    if (!c.delta_interval) continue;
    EXPECT_EQ(c.delta_interval->lo, 0.0);
    EXPECT_EQ(c.delta_interval->hi, 0.0);
    if (c.delta)
      EXPECT_STREQ(equal_safety_verdict_text(c.verdict), "within noise");
  }
  // From 0.1 on both are defined on all scenarios, and the difference is
  // defined exactly where the (equal) scores are.
  for (int t = 1; t < 4; ++t) {
    const auto& c = es.pairs[0].thresholds[t];
    ASSERT_TRUE(c.delta);
    EXPECT_EQ(*c.delta, 0.0);
    EXPECT_EQ(*c.relative, 0.0);
    EXPECT_EQ(relative_text(c), "+0.0%");
    EXPECT_EQ(c.delta_resamples, 2000 - c.method.p_null * 2000);
    EXPECT_GT(c.delta_resamples, 0);
  }
  EXPECT_FALSE(es.pairs[0].thresholds[0].delta);
}

TEST(EqualSafety, AMethodSafeOnlyAtLooseThresholdsIsNullAtTheStrictOnes) {
  Samples s;
  const int base = s.method("sss");
  const int loose = s.method("nullspace_sss");
  s.add(base, kEfficiency, kNoCollision);
  // A quarter of a collision per episode in every scenario: 0.25 in every
  // resample, so it qualifies below 0.5 only.
  s.add(loose, kFaster, Row(8, 0.25));
  UncertaintyOptions options;
  options.resamples = 300;
  const auto es = analyze_equal_safety(s.get(), {{loose, base}}, options);
  const auto& ts = es.pairs[0].thresholds;
  for (int t = 0; t < 3; ++t) {
    SCOPED_TRACE(ts[t].threshold);
    EXPECT_FALSE(ts[t].method.score);
    EXPECT_FALSE(ts[t].method.interval);
    EXPECT_EQ(ts[t].method.p_null, 1.0);
    EXPECT_EQ(*ts[t].baseline.score, 2.25);
    EXPECT_FALSE(ts[t].delta);
    EXPECT_FALSE(ts[t].relative);
    EXPECT_FALSE(ts[t].delta_interval);
    EXPECT_EQ(ts[t].delta_resamples, 0);
    // Null is below every score, and the baseline always has one.
    EXPECT_EQ(ts[t].p_improvement, 0.0);
    EXPECT_EQ(ts[t].verdict, EqualSafetyVerdict::kOnlyBaseline);
    EXPECT_EQ(delta_text(ts[t]), "null");
    EXPECT_EQ(delta_interval_text(ts[t]), "-");
  }
  const auto& at_half = ts[3];
  EXPECT_EQ(at_half.threshold, 0.5);
  ASSERT_TRUE(at_half.method.score && at_half.delta);
  EXPECT_EQ(*at_half.method.score, 3.90625);
  EXPECT_EQ(*at_half.delta, 3.90625 - 2.25);
  EXPECT_EQ(at_half.delta_resamples, 300);
  EXPECT_EQ(at_half.method.p_null, 0.0);
  ASSERT_TRUE(at_half.delta_interval);
  EXPECT_EQ(at_half.verdict, EqualSafetyVerdict::kImproves);
  // The other way round only the method qualifies at the strict thresholds.
  const auto rev = analyze_equal_safety(s.get(), {{base, loose}}, options);
  EXPECT_EQ(rev.pairs[0].thresholds[0].verdict,
            EqualSafetyVerdict::kOnlyMethod);
  EXPECT_STREQ(equal_safety_verdict_text(rev.pairs[0].thresholds[0].verdict),
               "only the method qualifies");
}

TEST(EqualSafety, IncompleteConfigurationsNeverQualify) {
  Samples s;
  const int base = s.method("a");
  const int other = s.method("b");
  s.add(base, kEfficiency, kNoCollision);
  s.add(other, Row(8, 100.0), kNoCollision, /*complete=*/false);
  const auto es = analyze_equal_safety(s.get(), {{other, base}});
  for (const auto& c : es.pairs[0].thresholds) {
    EXPECT_FALSE(c.method.score);
    EXPECT_EQ(c.method.p_null, 1.0);
  }
}

// Random data with nulls, ties and changing winners: at 0.05 the comparison
// is analyze_uncertainty's to the bit, which only holds on the very same
// resamples (same scenario multiplicities, same sums).
ModelSamples noisy_model(int scenarios) {
  boost::random::mt19937_64 rng(11);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  Samples s;
  const std::vector<int> methods = {s.method("ssa"), s.method("ssa_weighted"),
                                    s.method("nullspace_ssa"), s.method("sss")};
  for (int k = 0; k < 24; ++k) {
    Row eff(scenarios), coll(scenarios, 0.0);
    for (auto& x : eff) x = 3 + 0.2 * k + normal(rng);
    // 0 to 4 collisions (method 3: 1 to 5), so at 0.05 some configurations
    // always qualify, some in part of the resamples, some never.
    const int n = k % 5 + (k % 4 == 3 ? 1 : 0);
    for (int i = 0; i < n; ++i) coll[(3 * i + k) % scenarios] = 1;
    s.add(methods[k % 4], eff, coll, k != 7);
  }
  return s.get();
}

TEST(EqualSafety, AtBisThresholdItIsAnalyzeUncertaintysComparison) {
  const ModelSamples samples = noisy_model(20);
  UncertaintyOptions options;
  options.resamples = 700;
  options.seed = 5;
  const std::vector<BaselinePair> pairs = {{1, 0}, {2, 0}, {3, 2}, {0, 3}};
  const auto u = analyze_uncertainty(samples, options);
  const auto es = analyze_equal_safety(samples, pairs, options);
  ASSERT_EQ(es.pairs.size(), pairs.size());
  int defined = 0, nulls = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    const auto& c = es.pairs[i].thresholds[0];
    ASSERT_EQ(c.threshold, kBisCollisionThreshold);
    const int m = pairs[i].method, b = pairs[i].baseline;
    EXPECT_EQ(c.p_improvement, u.p_improvement[m][b]) << i;
    for (const auto& [side, mu] :
         {std::pair{&c.method, &u.methods[m]}, {&c.baseline, &u.methods[b]}}) {
      EXPECT_EQ(side->score, mu->score) << i;
      EXPECT_EQ(side->p_null, mu->p_null) << i;
      ASSERT_EQ(side->interval.has_value(), mu->score_interval.has_value());
      if (side->interval) {
        EXPECT_EQ(side->interval->lo, mu->score_interval->lo) << i;
        EXPECT_EQ(side->interval->hi, mu->score_interval->hi) << i;
      }
      defined += mu->p_null < 1;
      nulls += mu->p_null > 0;
    }
  }
  // The data exercise both: scores that are null in some resamples only.
  EXPECT_GT(defined, 0);
  EXPECT_GT(nulls, 0);
}

TEST(EqualSafety, ResamplesAreTheBootstrapWeights) {
  // Each resample draws S scenarios: its multiplicities sum to S, and the
  // same seed gives the same resamples.
  const auto w = bootstrap_weights(7, 50, 3);
  ASSERT_EQ(w.size(), 350u);
  for (int r = 0; r < 50; ++r) {
    double sum = 0;
    for (int s = 0; s < 7; ++s) sum += w[r * 7 + s];
    EXPECT_EQ(sum, 7.0);
  }
  EXPECT_EQ(w, bootstrap_weights(7, 50, 3));
  EXPECT_NE(w, bootstrap_weights(7, 50, 4));
}

std::string bytes(const ModelEqualSafety& es) {
  bis::v1::EqualSafety message;
  set_equal_safety(es, &message);
  return serialize_deterministic(message);
}

TEST(EqualSafety, SameSeedSameBytesOtherSeedDiffers) {
  const ModelSamples samples = noisy_model(20);
  const std::vector<BaselinePair> pairs = {{1, 0}, {3, 2}};
  UncertaintyOptions options;
  options.seed = 9;
  const std::string a = bytes(analyze_equal_safety(samples, pairs, options));
  EXPECT_EQ(a, bytes(analyze_equal_safety(samples, pairs, options)));
  options.seed = 10;
  EXPECT_NE(a, bytes(analyze_equal_safety(samples, pairs, options)));
}

TEST(EqualSafety, RejectsBadPairsThresholdsAndSamples) {
  const ModelSamples samples = noisy_model(10);
  EXPECT_THROW(analyze_equal_safety(samples, {{0, 4}}), std::invalid_argument);
  EXPECT_THROW(analyze_equal_safety(samples, {{-1, 0}}), std::invalid_argument);
  EXPECT_THROW(analyze_equal_safety(samples, {{1, 0}}, {}, {0.1, 0.0}),
               std::invalid_argument);
  UncertaintyOptions options;
  options.resamples = 0;
  EXPECT_THROW(analyze_equal_safety(samples, {{1, 0}}, options),
               std::invalid_argument);
  ModelSamples ragged = samples;
  ragged.collisions[3].pop_back();
  EXPECT_THROW(analyze_equal_safety(ragged, {{1, 0}}), std::invalid_argument);
  // No pairs: nothing to compare, nothing thrown.
  EXPECT_TRUE(analyze_equal_safety(samples, {}).pairs.empty());
}

TEST(EqualSafety, HybridScoreBelowIsTheBisRuleWithAnotherThreshold) {
  std::vector<TradeoffPoint> points(3);
  points[0] = {.safety = -1,
               .efficiency = 2,
               .collisions = 0.0,
               .configuration = 10,
               .episodes = 4};
  points[1] = {.safety = -1,
               .efficiency = 5,
               .collisions = 0.1,
               .configuration = 11,
               .episodes = 4};
  points[2] = {.safety = -1,
               .efficiency = 9,
               .collisions = 0.0,
               .configuration = 12,
               .episodes = 4,
               .failed = 1};
  EXPECT_EQ(hybrid_score_below(points, 0.05).configuration, 10);
  EXPECT_EQ(hybrid_score_below(points, 0.05).value,
            hybrid_score(points, HybridRule::kBis).value);
  // Strictly below: 0.1 collisions do not pass a threshold of 0.1.
  EXPECT_EQ(hybrid_score_below(points, 0.1).configuration, 10);
  EXPECT_EQ(hybrid_score_below(points, 0.2).configuration, 11);
  EXPECT_FALSE(hybrid_score_below(points, 0.0).value);
}

// --- from a result file ----------------------------------------------------

int add_configuration(bis::v1::ResultFile* r, const std::string& robot,
                      const std::string& label, const std::string& baseline) {
  auto* c = r->add_configurations();
  const int index = r->configurations_size() - 1;
  c->set_id(robot + "/" + label + std::to_string(index));
  c->set_robot(robot);
  c->set_controller("ssa");
  c->set_controller_label(label);
  c->set_baseline(baseline);
  return index;
}

// Two models, 8 scenarios x 2 replications. On ball: ssa, ssa_weighted and
// nullspace_ssa (both with baseline ssa); on arm ssa_weighted only, whose
// baseline never ran there.
bis::v1::ResultFile result_with_baselines() {
  bis::v1::ResultFile r;
  r.set_experiment("equal_safety_unit");
  r.set_replications(2);
  for (int s = 0; s < 8; ++s) r.add_scenarios("s" + std::to_string(s));
  boost::random::mt19937_64 rng(2);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  const struct {
    const char* robot;
    const char* label;
    const char* baseline;
  } grids[] = {{"ball", "ssa", ""},
               {"ball", "ssa_weighted", "ssa"},
               {"ball", "nullspace_ssa", "ssa"},
               {"arm", "ssa_weighted", "ssa"}};
  for (const auto& g : grids) {
    for (int k = 0; k < 3; ++k) {
      const int c = add_configuration(&r, g.robot, g.label, g.baseline);
      for (int s = 0; s < 8; ++s) {
        for (int rep = 0; rep < 2; ++rep) {
          auto* e = r.add_episodes();
          e->set_configuration(c);
          e->set_scenario(r.scenarios(s));
          e->set_replication(rep);
          e->set_status(bis::v1::Episode::OK);
          e->mutable_metrics()->set_efficiency(2 + k + normal(rng));
          e->mutable_metrics()->set_collisions((s + rep + k) % 7 == 0 ? 1 : 0);
          e->mutable_metrics()->set_safety(-1 - k);
        }
      }
    }
  }
  compute_aggregates(&r);
  return r;
}

TEST(EqualSafety, PairsComeFromTheConfigurationsOfEachModel) {
  bis::v1::ResultFile r = result_with_baselines();
  EXPECT_TRUE(declares_baselines(r));
  const auto models = model_samples(r);
  ASSERT_EQ(models.size(), 2u);
  const auto ball = baseline_pairs(r, models[0]);
  ASSERT_EQ(ball.size(), 2u);  // each pair once, in the order declared
  EXPECT_EQ(models[0].methods[ball[0].method], "ssa_weighted");
  EXPECT_EQ(models[0].methods[ball[0].baseline], "ssa");
  EXPECT_EQ(models[0].methods[ball[1].method], "nullspace_ssa");
  // arm has no ssa: its pair is left out.
  EXPECT_TRUE(baseline_pairs(r, models[1]).empty());
  for (auto& c : *r.mutable_configurations()) c.clear_baseline();
  EXPECT_FALSE(declares_baselines(r));
  EXPECT_TRUE(baseline_pairs(r, models[0]).empty());
}

// Removes the lines containing `marker`.
std::string without_lines(const std::string& text, const std::string& marker) {
  std::string out;
  size_t at = 0;
  while (at < text.size()) {
    const size_t end = std::min(text.find('\n', at), text.size() - 1);
    const std::string line = text.substr(at, end + 1 - at);
    if (line.find(marker) == std::string::npos) out += line;
    at = end + 1;
  }
  return out;
}

TEST(EqualSafety, BaselinesChangeNoOtherNumberOfATrack) {
  const bis::v1::ResultFile with = result_with_baselines();
  bis::v1::ResultFile without = with;
  for (auto& c : *without.mutable_configurations()) c.clear_baseline();
  UncertaintyOptions options;
  options.resamples = 400;
  options.splits = 50;
  std::vector<TrackAnalysis> one, other;
  one.push_back(analyze_track(with, "t", false, options));
  other.push_back(analyze_track(without, "t", false, options));
  ASSERT_EQ(one[0].equal_safety.size(), 2u);
  EXPECT_TRUE(other[0].equal_safety.empty());
  // Every number of the JSON but the new ones.
  bis::v1::Track a = track_message(one[0]);
  const bis::v1::Track b = track_message(other[0]);
  for (auto& m : *a.mutable_models()) {
    EXPECT_TRUE(m.has_equal_safety());
    m.clear_equal_safety();
  }
  for (const auto& m : b.models()) EXPECT_FALSE(m.has_equal_safety());
  EXPECT_EQ(serialize_deterministic(a), serialize_deterministic(b));
  // The Markdown: the same page plus the section at the end of the track.
  const std::string section = equal_safety_markdown(one[0]);
  EXPECT_EQ(equal_safety_markdown(other[0]), "");
  EXPECT_EQ(tracks_markdown(one), tracks_markdown(other) + section);
  EXPECT_EQ(section.rfind("\n### Efficiency at equal safety\n", 0), 0u);
  EXPECT_NE(section.find("| ssa_weighted vs ssa | 0.05 | "), std::string::npos)
      << section;
  EXPECT_NE(section.find("| nullspace_ssa vs ssa | 0.5 | "), std::string::npos);
  EXPECT_NE(section.find("arm:\n\nNo method ran on this model with its "
                         "baseline.\n"),
            std::string::npos);
  // The text: the same plus one line per pair.
  const std::string text = track_text(one[0]);
  EXPECT_NE(text.find("  ssa_weighted vs ssa at equal safety: < 0.05 "),
            std::string::npos)
      << text;
  EXPECT_EQ(without_lines(text, " at equal safety: "), track_text(other[0]));
  // analyze_uncertainty itself sees the same samples either way.
  const auto sw = model_samples(with), so = model_samples(without);
  ASSERT_EQ(sw.size(), so.size());
  for (size_t i = 0; i < sw.size(); ++i) {
    const auto ua = analyze_uncertainty(sw[i], options);
    const auto ub = analyze_uncertainty(so[i], options);
    EXPECT_EQ(ua.p_improvement, ub.p_improvement);
    for (size_t m = 0; m < ua.methods.size(); ++m) {
      EXPECT_EQ(ua.methods[m].score, ub.methods[m].score);
      EXPECT_EQ(ua.methods[m].p_best, ub.methods[m].p_best);
      EXPECT_EQ(ua.methods[m].held_out_efficiency,
                ub.methods[m].held_out_efficiency);
    }
  }
}

}  // namespace
}  // namespace bis::host
