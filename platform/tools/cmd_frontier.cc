// bis frontier: per model and method, the trade-off points, the frontier,
// the hybrid scores and the frontier area of a result file.
#include <gflags/gflags.h>

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "analysis/method_analysis.h"
#include "analysis/track_analysis.h"
#include "command.h"
#include "io/json.h"
#include "io/proto_io.h"
#include "results/result_format.h"

DECLARE_string(format);

namespace bis::tools {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

std::string score(const host::HybridScore& s) {
  return s.value ? number(*s.value) : "null";
}

// A number as `number` prints it, as JSON (null for none).
host::Json json_value(const std::optional<double>& v) {
  return v ? host::json_decimal(number(*v)) : host::Json(nullptr);
}

host::Json json_score(const host::HybridScore& s,
                      const bis::v1::ResultFile& r) {
  if (!s.value) return nullptr;
  return {{"value", json_value(s.value)},
          {"configuration", r.configurations(s.configuration).id()}};
}

void print_text(const bis::v1::ResultFile& r,
                const std::vector<host::RobotAnalysis>& robots) {
  for (const auto& robot : robots) {
    std::printf("%s (common safety range [%s, %s])\n", robot.robot.c_str(),
                number(robot.safety_lo).c_str(),
                number(robot.safety_hi).c_str());
    for (const auto& m : robot.methods) {
      std::printf("  %s: %zu points, hybrid %s, strict %s, frontier area %s\n",
                  m.controller_label.c_str(), m.points.size(),
                  score(m.hybrid).c_str(), score(m.strict).c_str(),
                  m.frontier_area ? number(*m.frontier_area).c_str() : "-");
      for (const auto& p : m.frontier)
        std::printf("    safety %10s  efficiency %7s  collisions %6s  %s\n",
                    number(p.safety).c_str(), number(p.efficiency).c_str(),
                    number(p.collisions).c_str(),
                    r.configurations(p.configuration).id().c_str());
    }
  }
}

host::Json json_interval(const host::Interval& iv) {
  return {json_value(iv.lo), json_value(iv.hi)};
}

host::Json json_interval(const std::optional<host::Interval>& iv) {
  return iv ? json_interval(*iv) : host::Json(nullptr);
}

// The bootstrap statistics of a method (analysis/uncertainty.h).
host::Json json_uncertainty(const host::TrackModel& model,
                            const host::TrackEntry& e) {
  const host::MethodUncertainty* u = e.uncertainty;
  if (u == nullptr) return nullptr;
  host::Json p_improvement = host::Json::object();
  const auto& methods = model.uncertainty->methods;
  const size_t a = u - methods.data();
  for (size_t b = 0; b < methods.size(); ++b)
    p_improvement[methods[b].method] =
        json_value(model.uncertainty->p_improvement[a][b]);
  return {{"score_interval", json_interval(u->score_interval)},
          {"p_null", json_value(u->p_null)},
          {"p_best", json_value(u->p_best)},
          {"held_out", json_value(u->held_out_efficiency)},
          {"held_out_interval", json_interval(u->held_out_interval)},
          {"held_out_p_null", json_value(u->held_out_p_null)},
          {"held_out_collisions", json_value(u->held_out_collisions)},
          {"p_improvement", std::move(p_improvement)}};
}

// One method per line: an array of {robot, method, hybrid, strict,
// frontier_area, uncertainty, points, frontier}.
void print_json(const bis::v1::ResultFile& r, const host::TrackAnalysis& t) {
  std::vector<std::string> lines;
  for (const auto& model : t.models) {
    const auto& robot = *model.robot;
    auto points = [&](const std::vector<host::TradeoffPoint>& ps) {
      host::Json out = host::Json::array();
      for (const auto& p : ps) {
        host::Json point = {
            {"safety", json_value(p.safety)},
            {"efficiency", json_value(p.efficiency)},
            {"collisions", json_value(p.collisions)},
            {"configuration", r.configurations(p.configuration).id()}};
        // Its means' bootstrap intervals.
        for (const auto& c : model.uncertainty->configurations)
          if (c.configuration == p.configuration) {
            point["efficiency_interval"] = json_interval(c.efficiency_interval);
            point["collisions_interval"] = json_interval(c.collisions_interval);
            point["safety_interval"] = json_interval(c.safety_interval);
            break;
          }
        out.push_back(std::move(point));
      }
      return out;
    };
    for (const auto& e : model.entries) {
      const auto& m = *e.method;
      const host::Json method = {{"robot", robot.robot},
                                 {"method", m.controller_label},
                                 {"hybrid", json_score(m.hybrid, r)},
                                 {"strict", json_score(m.strict, r)},
                                 {"frontier_area", json_value(m.frontier_area)},
                                 {"uncertainty", json_uncertainty(model, e)},
                                 {"points", points(m.points)},
                                 {"frontier", points(m.frontier)}};
      lines.push_back("  " + host::json_text(method));
    }
  }
  std::string out = "[";
  for (size_t i = 0; i < lines.size(); ++i)
    out += (i ? ",\n" : "\n") + lines[i];
  std::printf("%s\n]\n", out.c_str());
}

}  // namespace

int run_frontier(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    std::fprintf(stderr, "bis frontier: expected one result file\n");
    return kExitUsage;
  }
  const std::string format = FLAGS_format.empty() ? "text" : FLAGS_format;
  if (format != "text" && format != "json") {
    std::fprintf(stderr,
                 "bis frontier: --format: expected text or json, got '%s'\n",
                 format.c_str());
    return kExitUsage;
  }
  try {
    bis::v1::ResultFile r;
    host::read_result(args[0], &r);
    if (format == "json") {
      print_json(r, host::analyze_track(r, "", false));
    } else {
      print_text(r, host::analyze_results(r));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis frontier: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
