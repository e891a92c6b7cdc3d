// A whole falsification: every (configuration, scenario, seed) search of a
// plan, or a shard's share of them, with the counterexamples written and
// the bis run command that reproduces each. What `bis falsify` and the
// leaderboard's robustness track run.
#ifndef BIS_HOST_FALSIFY_FALSIFICATION_RUN_H_
#define BIS_HOST_FALSIFY_FALSIFICATION_RUN_H_

#include <filesystem>
#include <functional>
#include <string>

#include "bis/falsification.pb.h"
#include "falsify/search.h"
#include "run/shard.h"

namespace bis::host {

struct FalsificationRequest {
  FalsifySettings settings;
  /// Searches per (configuration, scenario), with seeds settings.seed,
  /// settings.seed + 1, ...
  uint32_t seeds = 1;
  /// Part of the searches (every count-th from index); sharded: record it.
  ShardSpec shard;
  bool sharded = false;
  /// The result's folder: counterexamples go to out/counterexamples.
  std::filesystem::path out;
  bool overwrite = false;
  int jobs = 1;
};

/// Runs the searches (index k = (configuration * scenarios + scenario) *
/// seeds + seed) and returns the result without provenance.
/// `progress(done, total)` counts episodes. Counterexample files are named
/// counterexamples/cC_NAME_falsified.binpb (cC_sR_... with several seeds)
/// and checked with validate_scenario before they are written.
bis::v1::FalsificationResult run_falsification(
    const RunPlan& plan, const FalsificationRequest& request,
    const std::function<void(size_t, size_t)>& progress);

/// A bis run command line that runs `config` under `options` on `scenario`
/// (the configuration's parameters and the options as flags).
std::string reproduce_command(const bis::v1::Configuration& config,
                              const bis::v1::Options& options,
                              const std::string& scenario);

}  // namespace bis::host

#endif  // BIS_HOST_FALSIFY_FALSIFICATION_RUN_H_
