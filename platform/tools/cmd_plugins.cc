// bis plugins: what is loaded, with every declared parameter.
#include <gflags/gflags.h>

#include <cstdio>
#include <string>

#include "command.h"
#include "io/json.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"

DECLARE_string(plugins);
DECLARE_string(format);

namespace bis::tools {
namespace {

// A C string of a plugin's tables as JSON ("" for NULL).
host::Json text(const char* s) { return s ? s : ""; }

void print_json(const host::PluginRegistry& registry) {
  host::Json plugins = host::Json::array();
  for (const auto& p : registry.plugins()) {
    const auto& info = *p.info;
    host::Json params = host::Json::array();
    for (uint32_t i = 0; i < info.param_count; ++i) {
      const auto& d = info.params[i];
      host::Json param = {{"name", text(d.name)},
                          {"type", host::type_name(d.type)},
                          {"default", host::json_number(d.default_value)},
                          {"min", host::json_number(d.min_value)},
                          {"max", host::json_number(d.max_value)}};
      if (d.type == BIS_PARAM_CHOICE) param["choices"] = host::choices_of(d);
      param["doc"] = text(d.doc);
      params.push_back(std::move(param));
    }
    plugins.push_back({{"name", text(info.name)},
                       {"kind", std::string(host::kind_name(info.kind))},
                       {"version", text(info.version)},
                       {"summary", text(info.summary)},
                       {"library", p.path.string()},
                       {"hash", p.content_hash},
                       {"parameters", std::move(params)}});
  }
  const host::Json out = {{"abi", std::to_string(BIS_ABI_MAJOR) + "." +
                                      std::to_string(BIS_ABI_MINOR)},
                          {"plugins", std::move(plugins)}};
  std::printf("%s\n", host::json_text(out, 2).c_str());
}

// Six significant digits: readable ranges (pi shows as 3.14159).
std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

void print_text(const host::PluginRegistry& registry) {
  for (bis_kind kind : {BIS_KIND_ROBOT, BIS_KIND_CONTROLLER, BIS_KIND_AGENT}) {
    std::printf("%s plugins:\n", std::string(host::kind_name(kind)).c_str());
    for (const auto& p : registry.plugins()) {
      if (p.kind() != kind) continue;
      const auto& info = *p.info;
      std::printf("  %s %s  %s\n", info.name, info.version, info.summary);
      for (uint32_t i = 0; i < info.param_count; ++i) {
        const auto& d = info.params[i];
        std::string range;
        if (d.type == BIS_PARAM_CHOICE) {
          range = std::string("{") + d.choices + "}";
        } else if (d.type == BIS_PARAM_BOOL) {
          range = "{true, false}";
        } else {
          range = "[" + short_number(d.min_value) + ", " +
                  short_number(d.max_value) + "]";
        }
        std::string def = short_number(d.default_value);
        if (d.type == BIS_PARAM_CHOICE) {
          const auto c = host::choices_of(d);
          const auto idx = static_cast<size_t>(d.default_value);
          if (idx < c.size()) def = c[idx];
        } else if (d.type == BIS_PARAM_BOOL) {
          def = d.default_value != 0 ? "true" : "false";
        }
        std::printf("      %-26s %-7s default %-16s %-22s %s\n", d.name,
                    host::type_name(d.type).c_str(), def.c_str(), range.c_str(),
                    d.doc ? d.doc : "");
      }
    }
  }
}

}  // namespace

int run_plugins(const std::vector<std::string>& args) {
  if (!args.empty()) {
    std::fprintf(stderr, "bis plugins: unexpected argument '%s'\n",
                 args[0].c_str());
    return kExitUsage;
  }
  if (FLAGS_format.empty()) FLAGS_format = "text";
  if (FLAGS_format != "text" && FLAGS_format != "json") {
    std::fprintf(stderr,
                 "bis plugins: --format: expected text or json, got '%s'\n",
                 FLAGS_format.c_str());
    return kExitUsage;
  }
  try {
    const auto registry = host::load_plugins(FLAGS_plugins);
    if (FLAGS_format == "json") {
      print_json(registry);
    } else {
      print_text(registry);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis plugins: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
