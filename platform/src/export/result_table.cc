#include "export/result_table.h"

#include <google/protobuf/descriptor.h>

#include <algorithm>
#include <string>
#include <vector>

namespace bis::host {
namespace {

using bis::v1::Configuration;
using bis::v1::ParamValue;
using bis::v1::ResultFile;

// The configuration part of a row: its columns and each configuration's
// cells for them.
struct ConfigColumns {
  std::vector<std::string> robot_params, controller_params;

  explicit ConfigColumns(const ResultFile& result) {
    for (const auto& c : result.configurations()) {
      collect(c.robot_params(), &robot_params);
      collect(c.controller_params(), &controller_params);
    }
  }

  void add_columns(std::vector<std::string>* columns) const {
    for (const char* name :
         {"configuration", "robot", "controller", "controller_label"})
      columns->push_back(name);
    for (const auto& p : robot_params) columns->push_back("robot_param:" + p);
    for (const auto& p : controller_params) columns->push_back("param:" + p);
  }

  void add_cells(const Configuration& c, std::vector<Cell>* row) const {
    row->push_back(c.id());
    row->push_back(c.robot());
    row->push_back(c.controller());
    row->push_back(c.controller_label());
    add_params(c.robot_params(), robot_params, row);
    add_params(c.controller_params(), controller_params, row);
  }

 private:
  using Params = google::protobuf::RepeatedPtrField<ParamValue>;

  static void collect(const Params& params, std::vector<std::string>* names) {
    for (const auto& p : params)
      if (std::find(names->begin(), names->end(), p.name()) == names->end())
        names->push_back(p.name());
  }

  static void add_params(const Params& params,
                         const std::vector<std::string>& names,
                         std::vector<Cell>* row) {
    for (const auto& name : names) {
      Cell cell;
      for (const auto& p : params) {
        if (p.name() != name) continue;
        if (p.choice().empty()) {
          cell = p.value();
        } else {
          cell = p.choice();
        }
        break;
      }
      row->push_back(std::move(cell));
    }
  }
};

void add_metric_columns(std::vector<std::string>* columns) {
  const auto* desc = bis::v1::Metrics::descriptor();
  for (int f = 0; f < desc->field_count(); ++f)
    columns->push_back(desc->field(f)->name());
}

void add_metric_cells(const bis::v1::Metrics& m, std::vector<Cell>* row) {
  const auto* desc = bis::v1::Metrics::descriptor();
  const auto* refl = bis::v1::Metrics::GetReflection();
  for (int f = 0; f < desc->field_count(); ++f)
    row->push_back(refl->GetDouble(m, desc->field(f)));
}

const Configuration& configuration_at(const ResultFile& result, uint32_t index,
                                      const std::string& field) {
  if (index >= static_cast<uint32_t>(result.configurations_size()))
    throw ExportError(
        field + ": " + std::to_string(index) + " is out of range (" +
        std::to_string(result.configurations_size()) + " configurations)");
  return result.configurations(static_cast<int>(index));
}

}  // namespace

Table episode_table(const ResultFile& result) {
  const ConfigColumns config(result);
  Table table;
  config.add_columns(&table.columns);
  for (const char* name :
       {"scenario", "replication", "seed", "status", "reason"})
    table.columns.push_back(name);
  add_metric_columns(&table.columns);
  for (int i = 0; i < result.episodes_size(); ++i) {
    const auto& e = result.episodes(i);
    std::vector<Cell> row;
    config.add_cells(
        configuration_at(result, e.configuration(),
                         "episodes[" + std::to_string(i) + "].configuration"),
        &row);
    row.push_back(e.scenario());
    row.push_back(static_cast<uint64_t>(e.replication()));
    row.push_back(static_cast<uint64_t>(e.seed()));
    row.push_back(bis::v1::Episode::Status_Name(e.status()));
    row.push_back(e.reason());
    add_metric_cells(e.metrics(), &row);
    table.rows.push_back(std::move(row));
  }
  return table;
}

Table aggregate_table(const ResultFile& result) {
  const ConfigColumns config(result);
  Table table;
  config.add_columns(&table.columns);
  table.columns.push_back("episodes");
  table.columns.push_back("failed");
  add_metric_columns(&table.columns);
  for (int i = 0; i < result.aggregates_size(); ++i) {
    const auto& a = result.aggregates(i);
    std::vector<Cell> row;
    config.add_cells(
        configuration_at(result, a.configuration(),
                         "aggregates[" + std::to_string(i) + "].configuration"),
        &row);
    row.push_back(static_cast<uint64_t>(a.episodes()));
    row.push_back(static_cast<uint64_t>(a.failed()));
    add_metric_cells(a.mean(), &row);
    table.rows.push_back(std::move(row));
  }
  return table;
}

namespace {

Cell optional_cell(const std::optional<double>& v) {
  return v ? Cell(*v) : Cell();
}

}  // namespace

Table interval_table(const ResultFile& result,
                     const UncertaintyOptions& options) {
  const ConfigColumns config(result);
  Table table;
  config.add_columns(&table.columns);
  table.columns.push_back("complete");
  for (const char* m : {"efficiency", "collisions", "safety"})
    for (const char* suffix : {"", "_lo", "_hi"})
      table.columns.push_back(std::string(m) + suffix);
  for (const auto& samples : model_samples(result)) {
    const ModelUncertainty u = analyze_uncertainty(samples, options);
    for (const auto& c : u.configurations) {
      std::vector<Cell> row;
      config.add_cells(
          configuration_at(result, static_cast<uint32_t>(c.configuration),
                           "configuration"),
          &row);
      row.push_back(static_cast<uint64_t>(c.complete ? 1 : 0));
      for (const auto& [mean, iv] :
           {std::pair{c.efficiency, c.efficiency_interval},
            std::pair{c.collisions, c.collisions_interval},
            std::pair{c.safety, c.safety_interval}}) {
        row.push_back(mean);
        row.push_back(iv.lo);
        row.push_back(iv.hi);
      }
      table.rows.push_back(std::move(row));
    }
  }
  return table;
}

Table method_table(const ResultFile& result,
                   const UncertaintyOptions& options) {
  const std::vector<ModelSamples> models = model_samples(result);
  std::vector<std::string> names;
  for (const auto& m : models)
    for (const auto& name : m.methods)
      if (std::find(names.begin(), names.end(), name) == names.end())
        names.push_back(name);
  Table table;
  table.columns = {"robot",
                   "method",
                   "score",
                   "configuration",
                   "score_lo",
                   "score_hi",
                   "p_null",
                   "p_best",
                   "held_out",
                   "held_out_lo",
                   "held_out_hi",
                   "held_out_p_null",
                   "held_out_collisions"};
  for (const auto& name : names)
    table.columns.push_back("p_improvement:" + name);
  for (const auto& samples : models) {
    const ModelUncertainty u = analyze_uncertainty(samples, options);
    for (size_t a = 0; a < u.methods.size(); ++a) {
      const MethodUncertainty& m = u.methods[a];
      std::vector<Cell> row;
      row.push_back(samples.robot);
      row.push_back(m.method);
      row.push_back(optional_cell(m.score));
      if (m.score_configuration >= 0) {
        row.push_back(
            configuration_at(result,
                             static_cast<uint32_t>(
                                 samples.configuration[m.score_configuration]),
                             "configuration")
                .id());
      } else {
        row.emplace_back();
      }
      row.push_back(m.score_interval ? Cell(m.score_interval->lo) : Cell());
      row.push_back(m.score_interval ? Cell(m.score_interval->hi) : Cell());
      row.push_back(m.p_null);
      row.push_back(m.p_best);
      row.push_back(optional_cell(m.held_out_efficiency));
      row.push_back(m.held_out_interval ? Cell(m.held_out_interval->lo)
                                        : Cell());
      row.push_back(m.held_out_interval ? Cell(m.held_out_interval->hi)
                                        : Cell());
      row.push_back(m.held_out_p_null);
      row.push_back(optional_cell(m.held_out_collisions));
      for (const auto& name : names) {
        const auto it = std::find_if(
            u.methods.begin(), u.methods.end(),
            [&](const MethodUncertainty& x) { return x.method == name; });
        row.push_back(it == u.methods.end()
                          ? Cell()
                          : Cell(u.p_improvement[a][it - u.methods.begin()]));
      }
      table.rows.push_back(std::move(row));
    }
  }
  return table;
}

}  // namespace bis::host
