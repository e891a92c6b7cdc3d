// bis plugins: what is loaded, with every declared parameter.
#include <gflags/gflags.h>

#include <cstdio>
#include <string>

#include "command.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"

DECLARE_string(plugins);
DECLARE_string(format);

namespace bis::tools {
namespace {

std::string json_string(const char* s) {
  std::string out = "\"";
  for (const char* c = s ? s : ""; *c; ++c) {
    switch (*c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        if (static_cast<unsigned char>(*c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", *c);
          out += buf;
        } else {
          out += *c;
        }
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  if (v == std::numeric_limits<double>::infinity()) return "\"inf\"";
  if (v == -std::numeric_limits<double>::infinity()) return "\"-inf\"";
  return host::format_number(v);
}

void print_json(const host::PluginRegistry& registry) {
  std::printf("{\n  \"abi\": \"%u.%u\",\n  \"plugins\": [", BIS_ABI_MAJOR,
              BIS_ABI_MINOR);
  bool first = true;
  for (const auto& p : registry.plugins()) {
    const auto& info = *p.info;
    std::printf(
        "%s\n    {\"name\": %s, \"kind\": \"%s\", \"version\": %s, "
        "\"summary\": %s, \"library\": %s, \"hash\": %s, "
        "\"parameters\": [",
        first ? "" : ",", json_string(info.name).c_str(),
        std::string(host::kind_name(info.kind)).c_str(),
        json_string(info.version).c_str(), json_string(info.summary).c_str(),
        json_string(p.path.c_str()).c_str(),
        json_string(p.content_hash.c_str()).c_str());
    first = false;
    for (uint32_t i = 0; i < info.param_count; ++i) {
      const auto& d = info.params[i];
      std::printf(
          "%s\n      {\"name\": %s, \"type\": \"%s\", \"default\": %s, "
          "\"min\": %s, \"max\": %s, ",
          i ? "," : "", json_string(d.name).c_str(),
          host::type_name(d.type).c_str(), json_number(d.default_value).c_str(),
          json_number(d.min_value).c_str(), json_number(d.max_value).c_str());
      if (d.type == BIS_PARAM_CHOICE) {
        std::printf("\"choices\": [");
        const auto choices = host::choices_of(d);
        for (size_t c = 0; c < choices.size(); ++c)
          std::printf("%s%s", c ? ", " : "",
                      json_string(choices[c].c_str()).c_str());
        std::printf("], ");
      }
      std::printf("\"doc\": %s}", json_string(d.doc).c_str());
    }
    std::printf("%s]}", info.param_count ? "\n    " : "");
  }
  std::printf("\n  ]\n}\n");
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
