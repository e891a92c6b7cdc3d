#include "diff/result_diff.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/message_differencer.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <utility>

#include "io/proto_io.h"
#include "loader/nearest_name.h"
#include "loader/params.h"

namespace bis::host {
namespace {

using bis::v1::Aggregate;
using bis::v1::Configuration;
using bis::v1::Episode;
using bis::v1::ResultFile;
using google::protobuf::FieldDescriptor;

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// The parts of one file, indexed by what the comparison matches on.
struct Index {
  std::map<std::string, int> configuration;  // id -> index
  // (configuration id, scenario) -> episode
  std::map<std::pair<std::string, std::string>, const Episode*> episode;
  std::map<std::string, const Aggregate*> aggregate;  // configuration id
  // Episodes of each configuration index, in file order.
  std::vector<std::vector<const Episode*>> episodes_of;
};

// What an episode is matched by besides its configuration: the scenario,
// and "#r" for replication r > 0.
std::string run_name(const Episode& e) {
  return e.replication() == 0
             ? e.scenario()
             : e.scenario() + "#" + std::to_string(e.replication());
}

Index index_file(const ResultFile& file, const std::string& name) {
  Index index;
  const int n = file.configurations_size();
  for (int c = 0; c < n; ++c) {
    const std::string& id = file.configurations(c).id();
    if (!index.configuration.emplace(id, c).second)
      throw DiffError(name + ": configurations[" + std::to_string(c) +
                      "].id: " + quoted(id) + " repeats an earlier id");
  }
  auto id_of = [&](uint32_t c, const std::string& field) -> const std::string& {
    if (c >= static_cast<uint32_t>(n))
      throw DiffError(name + ": " + field + ": " + std::to_string(c) +
                      " is out of range (" + std::to_string(n) +
                      " configurations)");
    return file.configurations(static_cast<int>(c)).id();
  };
  index.episodes_of.resize(static_cast<size_t>(n));
  for (int i = 0; i < file.episodes_size(); ++i) {
    const auto& e = file.episodes(i);
    const std::string field = "episodes[" + std::to_string(i) + "]";
    const auto key = std::make_pair(
        id_of(e.configuration(), field + ".configuration"), run_name(e));
    if (!index.episode.emplace(key, &e).second)
      throw DiffError(name + ": " + field + ": configuration " +
                      quoted(key.first) + " has scenario " +
                      quoted(key.second) + " twice");
    index.episodes_of[e.configuration()].push_back(&e);
  }
  for (int i = 0; i < file.aggregates_size(); ++i) {
    const auto& g = file.aggregates(i);
    const std::string field = "aggregates[" + std::to_string(i) + "]";
    const auto& id = id_of(g.configuration(), field + ".configuration");
    if (!index.aggregate.emplace(id, &g).second)
      throw DiffError(name + ": " + field + ": configuration " + quoted(id) +
                      " already has an aggregate");
  }
  return index;
}

// Collects differences with their printable lines.
class Collector {
 public:
  explicit Collector(const DiffOptions& options) : options_(options) {}

  void add(Difference::Kind kind, std::string configuration,
           std::string scenario, std::string field, std::string what) {
    Difference d;
    d.kind = kind;
    d.configuration = std::move(configuration);
    d.scenario = std::move(scenario);
    d.field = std::move(field);
    d.text = subject(d) + ": " + what;
    report_.differences.push_back(std::move(d));
  }

  void metric(Difference::Kind kind, const std::string& configuration,
              const std::string& scenario, const std::string& field, double a,
              double b) {
    if (within_tolerance(a, b, options_.rtol, options_.atol)) return;
    add(kind, configuration, scenario, field,
        field + " " + format_number(a) + " -> " + format_number(b) +
            " (delta " + format_number(b - a) + ")");
    report_.differences.back().a = a;
    report_.differences.back().b = b;
  }

  DiffReport take() { return std::move(report_); }

 private:
  static std::string subject(const Difference& d) {
    if (d.kind == Difference::Kind::kAggregateMetric ||
        d.field.rfind("aggregate", 0) == 0)
      return "aggregate " + d.configuration;
    if (!d.scenario.empty())
      return "episode " + d.configuration + " scenario " + d.scenario;
    if (!d.configuration.empty()) return "configuration " + d.configuration;
    return d.field;
  }

  const DiffOptions& options_;
  DiffReport report_;
};

std::vector<const FieldDescriptor*> selected_metrics(
    const DiffOptions& options) {
  const auto* desc = bis::v1::Metrics::descriptor();
  std::vector<const FieldDescriptor*> out;
  for (int f = 0; f < desc->field_count(); ++f) {
    const auto* field = desc->field(f);
    bool wanted = options.metrics.empty();
    for (const auto& m : options.metrics) wanted = wanted || m == field->name();
    if (wanted) out.push_back(field);
  }
  return out;
}

void compare_metrics(const bis::v1::Metrics& a, const bis::v1::Metrics& b,
                     const std::vector<const FieldDescriptor*>& fields,
                     Difference::Kind kind, const std::string& configuration,
                     const std::string& scenario, Collector* out) {
  const auto* refl = bis::v1::Metrics::GetReflection();
  for (const auto* f : fields)
    out->metric(kind, configuration, scenario, f->name(), refl->GetDouble(a, f),
                refl->GetDouble(b, f));
}

// Lines describing how two messages differ, "" when they do not.
std::string message_differences(const google::protobuf::Message& a,
                                const google::protobuf::Message& b) {
  std::string text;
  google::protobuf::util::MessageDifferencer differ;
  differ.ReportDifferencesToString(&text);
  differ.Compare(a, b);
  // One line per difference is printed; keep them on the one line.
  for (auto& c : text)
    if (c == '\n') c = ';';
  while (!text.empty() && text.back() == ';') text.pop_back();
  return text;
}

// Traces are compared column by column, with the tolerance for doubles, and
// summarised in one line per column.
void compare_traces(const Episode& a, const Episode& b,
                    const std::string& configuration, const DiffOptions& o,
                    Collector* out) {
  const std::string scenario = run_name(a);
  if (a.has_trace() != b.has_trace()) {
    out->add(
        Difference::Kind::kField, configuration, scenario, "trace",
        std::string("trace only in ") + (a.has_trace() ? o.name_a : o.name_b));
    return;
  }
  if (!a.has_trace()) return;
  const auto* desc = bis::v1::Trace::descriptor();
  const auto* refl = bis::v1::Trace::GetReflection();
  for (int f = 0; f < desc->field_count(); ++f) {
    const auto* field = desc->field(f);
    const std::string name = "trace." + field->name();
    if (!field->is_repeated()) {
      const auto va = refl->GetUInt32(a.trace(), field);
      const auto vb = refl->GetUInt32(b.trace(), field);
      if (va != vb)
        out->add(Difference::Kind::kField, configuration, scenario, name,
                 name + " " + std::to_string(va) + " -> " + std::to_string(vb));
      continue;
    }
    const int na = refl->FieldSize(a.trace(), field);
    const int nb = refl->FieldSize(b.trace(), field);
    if (na != nb) {
      out->add(Difference::Kind::kField, configuration, scenario, name,
               name + ": " + std::to_string(na) + " -> " + std::to_string(nb) +
                   " values");
      continue;
    }
    int count = 0;
    std::string first;
    for (int i = 0; i < na; ++i) {
      std::string va, vb;
      if (field->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
        const double x = refl->GetRepeatedDouble(a.trace(), field, i);
        const double y = refl->GetRepeatedDouble(b.trace(), field, i);
        if (within_tolerance(x, y, o.rtol, o.atol)) continue;
        va = format_number(x);
        vb = format_number(y);
      } else if (field->cpp_type() == FieldDescriptor::CPPTYPE_UINT32) {
        const uint32_t x = refl->GetRepeatedUInt32(a.trace(), field, i);
        const uint32_t y = refl->GetRepeatedUInt32(b.trace(), field, i);
        if (x == y) continue;
        va = std::to_string(x);
        vb = std::to_string(y);
      } else {
        const bool x = refl->GetRepeatedBool(a.trace(), field, i);
        const bool y = refl->GetRepeatedBool(b.trace(), field, i);
        if (x == y) continue;
        va = x ? "true" : "false";
        vb = y ? "true" : "false";
      }
      if (count++ == 0)
        first = "[" + std::to_string(i) + "] " + va + " -> " + vb;
    }
    if (count > 0)
      out->add(Difference::Kind::kField, configuration, scenario, name,
               name + ": " + std::to_string(count) + " of " +
                   std::to_string(na) + " values differ (first " + first + ")");
  }
}

// The per-entity records of worlds with several humans or obstacles: ids,
// kinds and hit frames exactly, the numbers with the tolerance.
void compare_entities(const Episode& a, const Episode& b,
                      const std::string& configuration, const DiffOptions& o,
                      Collector* out) {
  const std::string scenario = run_name(a);
  if (a.entities_size() != b.entities_size()) {
    out->add(Difference::Kind::kField, configuration, scenario, "entities",
             "entities: " + std::to_string(a.entities_size()) + " -> " +
                 std::to_string(b.entities_size()));
    return;
  }
  for (int k = 0; k < a.entities_size(); ++k) {
    const bis::v1::EntityResult& ea = a.entities(k);
    const bis::v1::EntityResult& eb = b.entities(k);
    const std::string where = "entities[" + std::to_string(k) + "]";
    auto add = [&](const std::string& field, const std::string& text) {
      out->add(Difference::Kind::kField, configuration, scenario,
               where + "." + field, where + "." + field + " " + text);
    };
    if (ea.id() != eb.id())
      add("id", quoted(ea.id()) + " -> " + quoted(eb.id()));
    if (ea.kind() != eb.kind())
      add("kind", bis::v1::EntityResult::Kind_Name(ea.kind()) + " -> " +
                      bis::v1::EntityResult::Kind_Name(eb.kind()));
    const std::string shape = message_differences(ea.shape(), eb.shape());
    if (!shape.empty()) add("shape", shape);
    for (auto [field, x, y] :
         {std::tuple{"collisions", ea.collisions(), eb.collisions()},
          std::tuple{"collision_frames", ea.collision_frames(),
                     eb.collision_frames()},
          std::tuple{"safety", ea.safety(), eb.safety()},
          std::tuple{"nearest_distance", ea.nearest_distance(),
                     eb.nearest_distance()},
          std::tuple{"critical_frames", ea.critical_frames(),
                     eb.critical_frames()},
          std::tuple{"goals", ea.goals(), eb.goals()}}) {
      if (!within_tolerance(x, y, o.rtol, o.atol))
        add(field, format_number(x) + " -> " + format_number(y));
    }
    const std::vector<uint32_t> ha(ea.hit_frames().begin(),
                                   ea.hit_frames().end());
    const std::vector<uint32_t> hb(eb.hit_frames().begin(),
                                   eb.hit_frames().end());
    if (ha != hb)
      add("hit_frames", std::to_string(ha.size()) + " -> " +
                            std::to_string(hb.size()) + " hits" +
                            (ha.size() == hb.size() ? ", frames differ" : ""));
  }
}

void compare_episodes(const Episode& a, const Episode& b,
                      const std::string& configuration,
                      const std::vector<const FieldDescriptor*>& metrics,
                      const DiffOptions& o, Collector* out) {
  const std::string scenario = run_name(a);
  if (a.status() != b.status())
    out->add(Difference::Kind::kStatus, configuration, scenario, "status",
             "status " + Episode::Status_Name(a.status()) + " -> " +
                 Episode::Status_Name(b.status()));
  if (a.reason() != b.reason())
    out->add(Difference::Kind::kReason, configuration, scenario, "reason",
             "reason " + quoted(a.reason()) + " -> " + quoted(b.reason()));
  compare_metrics(a.metrics(), b.metrics(), metrics,
                  Difference::Kind::kEpisodeMetric, configuration, scenario,
                  out);
  if (!o.metrics.empty()) return;
  if (a.seed() != b.seed())
    out->add(
        Difference::Kind::kField, configuration, scenario, "seed",
        "seed " + std::to_string(a.seed()) + " -> " + std::to_string(b.seed()));
  compare_entities(a, b, configuration, o, out);
  compare_traces(a, b, configuration, o, out);
}

void compare_aggregates(const Aggregate* a, const Aggregate* b,
                        const std::string& configuration,
                        const std::vector<const FieldDescriptor*>& metrics,
                        const DiffOptions& o, Collector* out) {
  if (a == nullptr && b == nullptr) return;
  if (a == nullptr || b == nullptr) {
    out->add(Difference::Kind::kField, configuration, "", "aggregate",
             "only in " + (a ? o.name_a : o.name_b));
    return;
  }
  if (o.metrics.empty()) {
    for (auto [field, va, vb] :
         {std::tuple{"aggregate.episodes", a->episodes(), b->episodes()},
          std::tuple{"aggregate.failed", a->failed(), b->failed()}}) {
      if (va != vb)
        out->add(Difference::Kind::kField, configuration, "", field,
                 std::string(field).substr(10) + " " + std::to_string(va) +
                     " -> " + std::to_string(vb));
    }
  }
  compare_metrics(a->mean(), b->mean(), metrics,
                  Difference::Kind::kAggregateMetric, configuration, "", out);
}

void compare_headers(const ResultFile& a, const ResultFile& b, Collector* out) {
  if (a.schema_version() != b.schema_version())
    out->add(Difference::Kind::kField, "", "", "schema_version",
             std::to_string(a.schema_version()) + " -> " +
                 std::to_string(b.schema_version()));
  if (a.experiment() != b.experiment())
    out->add(Difference::Kind::kField, "", "", "experiment",
             quoted(a.experiment()) + " -> " + quoted(b.experiment()));
  const std::string options = message_differences(a.options(), b.options());
  if (!options.empty())
    out->add(Difference::Kind::kField, "", "", "options", options);
  if (std::max(1u, a.replications()) != std::max(1u, b.replications()))
    out->add(Difference::Kind::kField, "", "", "replications",
             "replications " + std::to_string(std::max(1u, a.replications())) +
                 " -> " + std::to_string(std::max(1u, b.replications())));
  std::vector<std::string> sa(a.scenarios().begin(), a.scenarios().end());
  std::vector<std::string> sb(b.scenarios().begin(), b.scenarios().end());
  if (sa != sb)
    out->add(Difference::Kind::kField, "", "", "scenarios",
             std::to_string(sa.size()) + " -> " + std::to_string(sb.size()) +
                 " scenarios" +
                 (sa.size() == sb.size() ? ", names differ" : ""));
}

}  // namespace

std::vector<std::string> metric_field_names() {
  const auto* desc = bis::v1::Metrics::descriptor();
  std::vector<std::string> out;
  for (int f = 0; f < desc->field_count(); ++f)
    out.push_back(desc->field(f)->name());
  return out;
}

void check_metric_names(const std::vector<std::string>& names) {
  const auto known = metric_field_names();
  for (const auto& n : names) {
    if (std::find(known.begin(), known.end(), n) != known.end()) continue;
    const std::string near = nearest_name(n, known);
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw DiffError(
        "--metrics: unknown metric '" + n + "' (" +
        (near.empty() ? "known: " + list : "did you mean '" + near + "'?") +
        ")");
  }
}

bool within_tolerance(double a, double b, double rtol, double atol) {
  if (a == b) return true;
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  // An infinity equals only itself; with rtol > 0 the rule below would
  // otherwise accept any pair involving one (inf <= atol + rtol * inf).
  if (std::isinf(a) || std::isinf(b)) return false;
  return std::fabs(a - b) <= atol + rtol * std::fabs(b);
}

DiffReport diff_results(const ResultFile& a, const ResultFile& b,
                        const DiffOptions& options) {
  check_metric_names(options.metrics);
  for (auto [name, v] :
       {std::pair{"--rtol", options.rtol}, std::pair{"--atol", options.atol}})
    if (!(v >= 0) || !std::isfinite(v))
      throw DiffError(std::string(name) +
                      ": expected a finite number >= 0, got " +
                      format_number(v));
  const Index ia = index_file(a, options.name_a);
  const Index ib = index_file(b, options.name_b);
  const auto metrics = selected_metrics(options);
  const bool full = options.metrics.empty();
  Collector out(options);
  if (full) compare_headers(a, b, &out);

  for (const auto& ca : a.configurations()) {
    const std::string& id = ca.id();
    auto found = ib.configuration.find(id);
    if (found == ib.configuration.end()) {
      out.add(Difference::Kind::kOnlyInA, id, "", "",
              "only in " + options.name_a);
      continue;
    }
    if (full) {
      const std::string what =
          message_differences(ca, b.configurations(found->second));
      if (!what.empty())
        out.add(Difference::Kind::kField, id, "", "definition",
                "definition differs: " + what);
    }
    for (const Episode* ea : ia.episodes_of[ia.configuration.at(id)]) {
      auto eb = ib.episode.find({id, run_name(*ea)});
      if (eb == ib.episode.end()) {
        out.add(Difference::Kind::kOnlyInA, id, run_name(*ea), "",
                "only in " + options.name_a);
        continue;
      }
      compare_episodes(*ea, *eb->second, id, metrics, options, &out);
    }
    for (const Episode* eb : ib.episodes_of[found->second])
      if (!ia.episode.count({id, run_name(*eb)}))
        out.add(Difference::Kind::kOnlyInB, id, run_name(*eb), "",
                "only in " + options.name_b);
    auto ga = ia.aggregate.find(id);
    auto gb = ib.aggregate.find(id);
    compare_aggregates(ga == ia.aggregate.end() ? nullptr : ga->second,
                       gb == ib.aggregate.end() ? nullptr : gb->second, id,
                       metrics, options, &out);
  }
  for (const auto& cb : b.configurations())
    if (!ia.configuration.count(cb.id()))
      out.add(Difference::Kind::kOnlyInB, cb.id(), "", "",
              "only in " + options.name_b);
  return out.take();
}

}  // namespace bis::host
