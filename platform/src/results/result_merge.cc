#include "results/result_merge.h"

#include <algorithm>
#include <unordered_set>

#include "io/input_manifest.h"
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
  // What both were run on (the host, the scenario files, the plugins both
  // use) must be the same files, not only the same names.
  if (base->provenance().inputs_size() > 0 &&
      extra.provenance().inputs_size() > 0) {
    auto world = [](const bis::v1::Provenance& p) {
      InputManifest m = stored_manifest(p);
      m.erase(std::remove_if(
                  m.begin(), m.end(),
                  [](const InputItem& i) { return i.what == "experiment"; }),
              m.end());
      return m;
    };
    const std::string change = manifest_change(world(base->provenance()),
                                               world(extra.provenance()), true);
    if (!change.empty())
      throw FileError(extra_name + ": provenance.inputs: " + change +
                      " (against " + base->experiment() +
                      "'s result): run on other files, so its episodes are "
                      "not comparable");
  }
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
