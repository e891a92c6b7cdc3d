#include "loader/params.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "loader/nearest_name.h"

namespace bis::host {

void ParamSet::rebuild() {
  view_.clear();
  for (const auto& e : entries_) view_.push_back({e.name.c_str(), e.value});
}

std::string ParamSet::to_string() const {
  std::string out;
  for (const auto& e : entries_) {
    if (!out.empty()) out += ",";
    out +=
        e.name + "=" + (e.choice.empty() ? format_number(e.value) : e.choice);
  }
  return out;
}

std::vector<std::string> choices_of(const bis_param_decl& decl) {
  std::vector<std::string> out;
  if (decl.choices == nullptr) return out;
  std::stringstream in(decl.choices);
  std::string item;
  while (std::getline(in, item, '|')) out.push_back(item);
  return out;
}

std::string type_name(bis_param_type type) {
  switch (type) {
    case BIS_PARAM_REAL:
      return "real";
    case BIS_PARAM_INTEGER:
      return "integer";
    case BIS_PARAM_BOOL:
      return "bool";
    case BIS_PARAM_CHOICE:
      return "choice";
    default:
      return "unknown";
  }
}

std::string format_number(double value) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, res.ptr);
}

namespace {

bool parse_double(const std::string& text, double* out) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  auto res = std::from_chars(begin, end, *out);
  return res.ec == std::errc() && res.ptr == end;
}

}  // namespace

std::pair<std::string, std::string> split_assignment(
    const std::string& text, const std::string& origin) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ParamError(origin + ": expected name=value, got '" + printable(text) +
                     "'");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

ParamSet resolve_params(
    const Plugin& plugin,
    const std::vector<std::pair<std::string, std::string>>& given,
    const std::string& origin) {
  const bis_plugin_info& info = *plugin.info;
  std::vector<std::string> names;
  for (uint32_t i = 0; i < info.param_count; ++i)
    names.emplace_back(info.params[i].name);
  // Declaration order keeps configuration ids stable whatever the input
  // order.
  std::vector<const std::pair<std::string, std::string>*> by_decl(
      info.param_count, nullptr);
  for (const auto& kv : given) {
    uint32_t index = info.param_count;
    for (uint32_t i = 0; i < info.param_count; ++i) {
      if (kv.first == info.params[i].name) index = i;
    }
    const std::string who = origin + ": " + std::string(kind_name(info.kind)) +
                            " '" + info.name + "'";
    if (index == info.param_count) {
      std::string msg = who + " has no parameter '" + printable(kv.first) + "'";
      const std::string near = nearest_name(kv.first, names);
      if (!near.empty()) msg += "; did you mean '" + near + "'?";
      if (names.empty()) msg += " (it declares none)";
      throw ParamError(msg);
    }
    if (by_decl[index] != nullptr)
      throw ParamError(who + " parameter '" + printable(kv.first) +
                       "' given twice");
    by_decl[index] = &kv;
  }
  ParamSet out;
  for (uint32_t i = 0; i < info.param_count; ++i) {
    if (by_decl[i] == nullptr) continue;
    const bis_param_decl& d = info.params[i];
    const std::string& text = by_decl[i]->second;
    const std::string who = origin + ": parameter '" + d.name + "' of " +
                            std::string(kind_name(info.kind)) + " '" +
                            info.name + "'";
    ParamSet::Entry entry{d.name, 0.0, ""};
    if (d.type == BIS_PARAM_CHOICE) {
      const auto choices = choices_of(d);
      double index = -1;
      for (size_t c = 0; c < choices.size(); ++c) {
        if (choices[c] == text) index = static_cast<double>(c);
      }
      if (index < 0) {
        std::string msg = who + ": expected one of " + d.choices + ", got '" +
                          printable(text) + "'";
        const std::string near = nearest_name(text, choices);
        if (!near.empty()) msg += "; did you mean '" + near + "'?";
        throw ParamError(msg);
      }
      entry.value = index;
      entry.choice = text;
    } else if (d.type == BIS_PARAM_BOOL) {
      if (text == "true" || text == "1") {
        entry.value = 1.0;
      } else if (text == "false" || text == "0") {
        entry.value = 0.0;
      } else {
        throw ParamError(who + ": expected true or false, got '" +
                         printable(text) + "'");
      }
    } else {
      double v = 0;
      if (!parse_double(text, &v) || !std::isfinite(v))
        throw ParamError(who + ": expected a finite number, got '" +
                         printable(text) + "'");
      if (d.type == BIS_PARAM_INTEGER && v != std::floor(v))
        throw ParamError(who + ": expected an integer, got '" + text + "'");
      if (v < d.min_value || v > d.max_value)
        throw ParamError(who + ": expected a value in [" +
                         format_number(d.min_value) + ", " +
                         format_number(d.max_value) + "], got " + text);
      entry.value = v;
    }
    out.add(std::move(entry));
  }
  return out;
}

}  // namespace bis::host
