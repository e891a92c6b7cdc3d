#include "falsify/falsification_join.h"

#include <algorithm>
#include <stdexcept>

#include "io/proto_io.h"

namespace bis::host {

bis::v1::FalsificationResult join_falsifications(
    const std::vector<NamedFalsification>& shards) {
  if (shards.empty())
    throw std::invalid_argument("--join: expected the shards' folders");
  const auto& [first_name, first] = shards.front();
  const std::string options = serialize_deterministic(first.options());
  const std::string& fingerprint = first.provenance().input_fingerprint();
  const uint32_t total = first.total_searches();
  std::vector<const bis::v1::Search*> slot(total, nullptr);
  bis::v1::FalsificationResult out;
  out.set_schema_version(first.schema_version());
  *out.mutable_options() = first.options();
  *out.mutable_provenance() = first.provenance();
  out.set_total_searches(total);
  uint32_t jobs = 0;
  double wall = 0;
  for (const auto& [name, part] : shards) {
    auto refuse = [&](const std::string& field, const std::string& what) {
      throw std::invalid_argument(name + ": " + field + ": " + what +
                                  " (not a part of the run of " + first_name +
                                  ")");
    };
    if (part.schema_version() != first.schema_version())
      refuse("schema_version", std::to_string(part.schema_version()) +
                                   " where the first has " +
                                   std::to_string(first.schema_version()));
    if (serialize_deterministic(part.options()) != options)
      refuse("options", "other search options");
    if (part.provenance().input_fingerprint() != fingerprint)
      refuse("provenance.input_fingerprint",
             part.provenance().input_fingerprint() + " where the first has " +
                 fingerprint);
    if (part.total_searches() != total)
      refuse("total_searches", std::to_string(part.total_searches()) +
                                   " where the first has " +
                                   std::to_string(total));
    for (const auto& s : part.searches()) {
      if (s.search_index() >= total)
        refuse("searches.search_index", std::to_string(s.search_index()) +
                                            " of " + std::to_string(total) +
                                            " searches");
      if (slot[s.search_index()] != nullptr)
        refuse("searches.search_index",
               std::to_string(s.search_index()) + " is in two shards");
      slot[s.search_index()] = &s;
    }
    jobs += part.provenance().jobs();
    wall = std::max(wall, part.provenance().wall_seconds());
  }
  for (uint32_t k = 0; k < total; ++k) {
    if (slot[k] == nullptr)
      throw std::invalid_argument("--join: search " + std::to_string(k) +
                                  " of " + std::to_string(total) +
                                  " is in no shard given");
    *out.add_searches() = *slot[k];
  }
  out.mutable_provenance()->set_jobs(jobs);
  out.mutable_provenance()->set_wall_seconds(wall);
  return out;
}

}  // namespace bis::host
