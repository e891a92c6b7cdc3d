#include "run/shard.h"

#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "io/input_manifest.h"
#include "io/proto_io.h"
#include "run/execute.h"

namespace bis::host {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw FileError(file + ": " + what);
}

// The part of a result that must be the same in every shard of a sweep.
std::string inputs_of(const bis::v1::ResultFile& r) {
  bis::v1::ResultFile inputs;
  inputs.set_schema_version(r.schema_version());
  inputs.set_experiment(r.experiment());
  *inputs.mutable_options() = r.options();
  inputs.set_replications(r.replications());
  *inputs.mutable_scenarios() = r.scenarios();
  *inputs.mutable_configurations() = r.configurations();
  return serialize_deterministic(inputs);
}

// Names the first of the shared fields where `b` differs from `a`.
std::string first_difference(const bis::v1::ResultFile& a,
                             const bis::v1::ResultFile& b) {
  if (a.schema_version() != b.schema_version()) return "schema_version";
  if (a.experiment() != b.experiment()) return "experiment";
  if (serialize_deterministic(a.options()) !=
      serialize_deterministic(b.options()))
    return "options";
  if (a.replications() != b.replications()) return "replications";
  if (a.scenarios_size() != b.scenarios_size()) return "scenarios";
  for (int i = 0; i < a.scenarios_size(); ++i)
    if (a.scenarios(i) != b.scenarios(i))
      return "scenarios[" + std::to_string(i) + "]";
  if (a.configurations_size() != b.configurations_size())
    return "configurations";
  for (int i = 0; i < a.configurations_size(); ++i)
    if (serialize_deterministic(a.configurations(i)) !=
        serialize_deterministic(b.configurations(i)))
      return "configurations[" + std::to_string(i) + "]";
  return "";
}

}  // namespace

ShardSpec parse_shard(const std::string& text, const std::string& flag) {
  const auto bad = [&] {
    return std::invalid_argument(
        flag + ": expected i/N with 0 <= i < N (such as 0/4), got '" + text +
        "'");
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad();
  ShardSpec spec;
  const char* b = text.data();
  const char* e = text.data() + text.size();
  auto [p1, ec1] = std::from_chars(b, b + slash, spec.index);
  auto [p2, ec2] = std::from_chars(b + slash + 1, e, spec.count);
  if (ec1 != std::errc() || p1 != b + slash || ec2 != std::errc() || p2 != e ||
      slash == 0 || spec.count == 0 || spec.index >= spec.count)
    throw bad();
  return spec;
}

std::string shard_name(ShardSpec spec) {
  return std::to_string(spec.index) + "/" + std::to_string(spec.count);
}

std::vector<size_t> shard_indices(size_t total, ShardSpec spec) {
  std::vector<size_t> out;
  out.reserve(total / spec.count + 1);
  for (size_t k = spec.index; k < total; k += spec.count) out.push_back(k);
  return out;
}

bis::v1::ResultFile execute_shard(const RunPlan& plan,
                                  const ExecuteOptions& options, ShardSpec spec,
                                  const ProgressFn& progress) {
  bis::v1::ResultFile result = result_skeleton(plan);
  const size_t total = total_episodes(plan);
  const std::vector<size_t> mine = shard_indices(total, spec);
  EpisodeCollector episodes(mine, options, progress);
  run_episodes(
      plan, options, episodes.todo(),
      [&](size_t k, bis::v1::Episode e) { episodes.store(k, std::move(e)); });
  auto* shard = result.mutable_shard();
  shard->set_index(spec.index);
  shard->set_count(spec.count);
  shard->set_total_episodes(total);
  for (size_t k : mine) shard->add_episode_index(k);
  episodes.move_into(&result);
  return result;
}

bis::v1::ResultFile merge_shards(const std::vector<NamedShard>& shards) {
  if (shards.empty()) throw FileError("merge: expected at least one shard");
  const auto& [first_name, first] = shards.front();
  for (const auto& [name, r] : shards)
    if (r.shard().count() == 0)
      fail(name,
           "shard: expected a partial result of bis sweep --shard i/N, "
           "found a complete result");
  const uint32_t count = first.shard().count();
  const size_t total = first.shard().total_episodes();
  const std::string inputs = inputs_of(first);
  std::vector<const NamedShard*> by_index(count, nullptr);
  for (const auto& named : shards) {
    const auto& [name, r] = named;
    const auto& s = r.shard();
    if (s.count() != count)
      fail(name, "shard.count: expected " + std::to_string(count) + " (as in " +
                     first_name + "), got " + std::to_string(s.count()));
    if (r.provenance().input_fingerprint() !=
        first.provenance().input_fingerprint()) {
      // Both name their inputs (files since the manifest): say which differs.
      const std::string change = manifest_change(
          stored_manifest(first.provenance()), stored_manifest(r.provenance()));
      fail(name,
           "provenance.input_fingerprint: expected " +
               first.provenance().input_fingerprint() + " (as in " +
               first_name + "), got " + r.provenance().input_fingerprint() +
               (first.provenance().inputs_size() > 0 &&
                        r.provenance().inputs_size() > 0 && !change.empty()
                    ? " (" + change + ")"
                    : "") +
               "; shards of different inputs or builds cannot be merged");
    }
    if (inputs_of(r) != inputs)
      fail(name, first_difference(first, r) + ": differs from " + first_name +
                     "; shards of different sweeps cannot be merged");
    if (s.total_episodes() != total)
      fail(name, "shard.total_episodes: expected " + std::to_string(total) +
                     " (as in " + first_name + "), got " +
                     std::to_string(s.total_episodes()));
    if (s.index() >= count)
      fail(name, "shard.index: expected a number below shard.count " +
                     std::to_string(count) + ", got " +
                     std::to_string(s.index()));
    if (by_index[s.index()] != nullptr)
      fail(name, "shard.index: shard " + shard_name({s.index(), count}) +
                     " is also " + by_index[s.index()]->first);
    by_index[s.index()] = &named;
  }
  const size_t per_config = static_cast<size_t>(first.scenarios_size()) *
                            std::max<size_t>(1, first.replications());
  const size_t expected_total =
      static_cast<size_t>(first.configurations_size()) * per_config;
  if (total != expected_total)
    fail(first_name, "shard.total_episodes: expected " +
                         std::to_string(expected_total) +
                         " (configurations x scenarios x replications), got " +
                         std::to_string(total));
  for (uint32_t i = 0; i < count; ++i)
    if (by_index[i] == nullptr)
      throw FileError("merge: shard.index: shard " + shard_name({i, count}) +
                      " is missing (expected all " + std::to_string(count) +
                      " shards of the sweep)");

  std::vector<const bis::v1::Episode*> episodes(total, nullptr);
  for (const auto& [name, r] : shards) {
    const auto& s = r.shard();
    const ShardSpec spec{s.index(), count};
    const size_t expected = shard_indices(total, spec).size();
    if (s.episode_index_size() != r.episodes_size() ||
        static_cast<size_t>(r.episodes_size()) != expected)
      fail(name, "episodes: expected " + std::to_string(expected) +
                     " episodes of shard " + shard_name(spec) + ", got " +
                     std::to_string(r.episodes_size()) + " (with " +
                     std::to_string(s.episode_index_size()) + " indices)");
    for (int i = 0; i < r.episodes_size(); ++i) {
      const uint64_t k = s.episode_index(i);
      if (k >= total || k % count != s.index() || episodes[k] != nullptr)
        fail(name, "shard.episode_index[" + std::to_string(i) +
                       "]: expected a distinct index of shard " +
                       shard_name(spec) + " below " + std::to_string(total) +
                       ", got " + std::to_string(k));
      const size_t config = k / per_config;
      if (r.episodes(i).configuration() != config)
        fail(name, "episodes[" + std::to_string(i) +
                       "].configuration: expected " + std::to_string(config) +
                       " for episode index " + std::to_string(k) + ", got " +
                       std::to_string(r.episodes(i).configuration()));
      episodes[k] = &r.episodes(i);
    }
  }

  bis::v1::ResultFile merged = first;
  merged.clear_episodes();
  merged.clear_aggregates();
  merged.clear_shard();
  for (const auto* e : episodes) *merged.add_episodes() = *e;
  compute_aggregates(&merged);
  uint32_t jobs = 0;
  double wall = 0;
  for (const auto& [name, r] : shards) {
    jobs += r.provenance().jobs();
    wall = std::max(wall, r.provenance().wall_seconds());
  }
  merged.mutable_provenance()->set_jobs(jobs);
  merged.mutable_provenance()->set_wall_seconds(wall);
  return merged;
}

}  // namespace bis::host
