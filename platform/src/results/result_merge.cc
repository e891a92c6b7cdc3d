#include "results/result_merge.h"

#include <algorithm>
#include <unordered_set>

#include "io/proto_io.h"
#include "run/run_plan.h"

namespace bis::host {
namespace {

bis::v1::Options without_trace(bis::v1::Options o) {
  o.set_trace(false);
  return o;
}

}  // namespace

std::string incompatibility(const bis::v1::ResultFile& base,
                            const bis::v1::ResultFile& extra) {
  if (base.has_shard() || extra.has_shard()) return "shard";
  if (!std::equal(base.scenarios().begin(), base.scenarios().end(),
                  extra.scenarios().begin(), extra.scenarios().end()))
    return "scenarios";
  if (std::max(1u, base.replications()) != std::max(1u, extra.replications()))
    return "replications";
  if (serialize_deterministic(without_trace(base.options())) !=
      serialize_deterministic(without_trace(extra.options())))
    return "options";
  return "";
}

void append_configurations(bis::v1::ResultFile* base,
                           const bis::v1::ResultFile& extra,
                           const std::string& extra_name) {
  const std::string what = incompatibility(*base, extra);
  if (!what.empty())
    throw FileError(extra_name + ": " + what + ": expected the same as in " +
                    base->experiment() +
                    " (the same scenarios, replications and options), so "
                    "its episodes are comparable");
  std::unordered_set<std::string> ids;
  for (const auto& c : base->configurations()) ids.insert(c.id());
  for (int i = 0; i < extra.configurations_size(); ++i)
    if (ids.count(extra.configurations(i).id()))
      throw FileError(extra_name + ": configurations[" + std::to_string(i) +
                      "].id: '" + extra.configurations(i).id() + "' is in " +
                      base->experiment() +
                      " already (give the controller a label of its own)");
  const uint32_t offset = static_cast<uint32_t>(base->configurations_size());
  for (const auto& c : extra.configurations()) *base->add_configurations() = c;
  for (const auto& e : extra.episodes()) {
    if (e.configuration() >= static_cast<uint32_t>(extra.configurations_size()))
      throw FileError(extra_name + ": episodes: configuration " +
                      std::to_string(e.configuration()) + " is out of range");
    auto* copy = base->add_episodes();
    *copy = e;
    copy->set_configuration(e.configuration() + offset);
  }
  compute_aggregates(base);
}

}  // namespace bis::host
