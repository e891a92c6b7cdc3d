#include "report/config_labels.h"

#include <map>
#include <set>
#include <utility>

#include "loader/params.h"
#include "sim/disturbances.h"

namespace bis::host {
namespace {

using Params = google::protobuf::RepeatedPtrField<bis::v1::ParamValue>;

// A parameter's value as the configuration id writes it.
std::string value_text(const bis::v1::ParamValue& p) {
  return p.choice().empty() ? format_number(p.value()) : p.choice();
}

// "r." or "c." before the name, so that a robot and a controller parameter
// of the same name stay apart.
void collect(const Params& params, const char* side,
             std::map<std::string, std::string>* out) {
  for (const auto& p : params) (*out)[side + p.name()] = value_text(p);
}

// "d." before a disturbance's name: the set ones of a configuration, in
// their proto order (unset ones are absent, i.e. differ from any value).
std::vector<std::pair<std::string, std::string>> disturbance_texts(
    const bis::v1::Configuration& config) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::vector<double> values = disturbance_values(config.disturbances());
  const auto& names = disturbance_names();
  for (size_t i = 0; i < names.size(); ++i)
    if (values[i] != 0) out.emplace_back(names[i], format_number(values[i]));
  return out;
}

}  // namespace

std::vector<std::string> short_labels(const bis::v1::ResultFile& result) {
  const int n = result.configurations_size();
  // Each configuration's parameters, and the groups (robot model, method).
  std::vector<std::map<std::string, std::string>> values(n);
  std::map<std::pair<std::string, std::string>, std::vector<int>> groups;
  for (int c = 0; c < n; ++c) {
    const auto& config = result.configurations(c);
    collect(config.robot_params(), "r.", &values[c]);
    collect(config.controller_params(), "c.", &values[c]);
    for (const auto& [name, text] : disturbance_texts(config))
      values[c]["d." + name] = text;
    groups[{config.robot(), config.controller_label()}].push_back(c);
  }
  std::vector<std::string> out(n);
  for (const auto& [key, members] : groups) {
    // A parameter varies when two members differ in it (or one lacks it).
    std::set<std::string> varying;
    for (const int c : members)
      for (const auto& [name, text] : values[c])
        for (const int d : members) {
          const auto it = values[d].find(name);
          if (it == values[d].end() || it->second != text) varying.insert(name);
        }
    for (const int c : members) {
      const auto& config = result.configurations(c);
      std::string params;
      // In the id's order: the robot's, then the controller's.
      for (const auto* list :
           {&config.robot_params(), &config.controller_params()})
        for (const auto& p : *list) {
          const char* side = list == &config.robot_params() ? "r." : "c.";
          if (!varying.count(side + p.name())) continue;
          if (!params.empty()) params += ',';
          params += p.name() + "=" + value_text(p);
        }
      for (const auto& [name, text] : disturbance_texts(config)) {
        if (!varying.count("d." + name)) continue;
        if (!params.empty()) params += ',';
        params += name + "=" + text;
      }
      out[c] = key.second.empty() ? config.controller() : key.second;
      if (!params.empty()) out[c] += "{" + params + "}";
    }
  }
  return out;
}

}  // namespace bis::host
