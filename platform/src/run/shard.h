// Deterministic sharding of a sweep for batch schedulers: `bis sweep
// --shard i/N` runs every N-th episode and writes a partial result; `bis
// merge` joins the N partial results into the file one process writes.
#ifndef BIS_HOST_RUN_SHARD_H_
#define BIS_HOST_RUN_SHARD_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bis/result.pb.h"
#include "run/run_plan.h"

namespace bis::host {

/// Part i of N of a sweep, 0 <= index < count.
struct ShardSpec {
  uint32_t index = 0;
  uint32_t count = 1;
};

/// Parses "i/N" with 0 <= i < N (Slurm's $SLURM_ARRAY_TASK_ID/$N with
/// --array=0-(N-1)); throws std::invalid_argument naming `flag` otherwise.
ShardSpec parse_shard(const std::string& text, const std::string& flag);

/// "i/N".
std::string shard_name(ShardSpec spec);

/// The global episode indices of a shard: k in [0, total) with
/// k % count == index. Round robin rather than blocks, so each shard gets
/// every robot model's share of the work and shards take similar time.
std::vector<size_t> shard_indices(size_t total, ShardSpec spec);

/// Runs the episodes of one shard (skipping those already in
/// options.finished) and returns the partial result: the skeleton, the
/// shard's episodes in index order, the shard block, no aggregates and no
/// provenance.
bis::v1::ResultFile execute_shard(const RunPlan& plan,
                                  const ExecuteOptions& options, ShardSpec spec,
                                  const ProgressFn& progress);

/// A partial result and the file it was read from (for error messages).
using NamedShard = std::pair<std::string, bis::v1::ResultFile>;

/// Joins the shards 0..N-1 of one sweep into the complete result a single
/// process writes: episodes in index order, aggregates recomputed, the
/// shard block cleared. Provenance: the first shard's, with the jobs
/// summed and the wall time the longest shard's. Throws FileError naming
/// the file, the field and what was expected when the shards are not N
/// distinct parts of the same inputs, or an episode is missing or repeated.
bis::v1::ResultFile merge_shards(const std::vector<NamedShard>& shards);

}  // namespace bis::host

#endif  // BIS_HOST_RUN_SHARD_H_
