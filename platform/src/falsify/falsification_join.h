// Joining the shards of one bis falsify run (--shard=i/N) into the result
// the whole run would have written.
#ifndef BIS_HOST_FALSIFY_FALSIFICATION_JOIN_H_
#define BIS_HOST_FALSIFY_FALSIFICATION_JOIN_H_

#include <string>
#include <utility>
#include <vector>

#include "bis/falsification.pb.h"

namespace bis::host {

/// A shard's result with the name (its folder) errors cite.
using NamedFalsification = std::pair<std::string, bis::v1::FalsificationResult>;

/// The searches of every shard in search order, with the first shard's
/// provenance (jobs summed, wall time the longest). Throws
/// std::invalid_argument naming the file and the field when the shards are
/// not parts of one run: another schema version, other options
/// (FalsificationOptions), another input fingerprint, another total, a
/// search index out of range or twice, or a search missing.
bis::v1::FalsificationResult join_falsifications(
    const std::vector<NamedFalsification>& shards);

}  // namespace bis::host

#endif  // BIS_HOST_FALSIFY_FALSIFICATION_JOIN_H_
