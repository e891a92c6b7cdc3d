// bis frontier: per model and method, the trade-off points, the frontier,
// the hybrid scores and the frontier area of a result file.
#include <gflags/gflags.h>

#include <cstdio>

#include "analysis/method_analysis.h"
#include "analysis/track_analysis.h"
#include "command.h"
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

std::string json_score(const host::HybridScore& s,
                       const bis::v1::ResultFile& r) {
  if (!s.value) return "null";
  return "{\"value\": " + number(*s.value) + ", \"configuration\": \"" +
         r.configurations(s.configuration).id() + "\"}";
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

std::string json_interval(const host::Interval& iv) {
  return "[" + number(iv.lo) + ", " + number(iv.hi) + "]";
}

std::string json_optional(const std::optional<double>& v) {
  return v ? number(*v) : "null";
}

// The bootstrap statistics of a method (analysis/uncertainty.h).
std::string json_uncertainty(const host::TrackModel& model,
                             const host::TrackEntry& e) {
  const host::MethodUncertainty* u = e.uncertainty;
  if (u == nullptr) return "null";
  std::string out =
      "{\"score_interval\": " +
      (u->score_interval ? json_interval(*u->score_interval) : "null") +
      ", \"p_null\": " + number(u->p_null) +
      ", \"p_best\": " + number(u->p_best) +
      ", \"held_out\": " + json_optional(u->held_out_efficiency) +
      ", \"held_out_interval\": " +
      (u->held_out_interval ? json_interval(*u->held_out_interval) : "null") +
      ", \"held_out_p_null\": " + number(u->held_out_p_null) +
      ", \"held_out_collisions\": " + json_optional(u->held_out_collisions) +
      ", \"p_improvement\": {";
  const auto& methods = model.uncertainty->methods;
  const size_t a = u - methods.data();
  for (size_t b = 0; b < methods.size(); ++b)
    out += (b ? ", \"" : "\"") + methods[b].method +
           "\": " + number(model.uncertainty->p_improvement[a][b]);
  return out + "}}";
}

void print_json(const bis::v1::ResultFile& r, const host::TrackAnalysis& t) {
  std::printf("[");
  bool first = true;
  for (const auto& model : t.models) {
    const auto& robot = *model.robot;
    // Per configuration: its means' bootstrap intervals.
    auto intervals = [&](int configuration) -> std::string {
      for (const auto& c : model.uncertainty->configurations)
        if (c.configuration == configuration)
          return ", \"efficiency_interval\": " +
                 json_interval(c.efficiency_interval) +
                 ", \"collisions_interval\": " +
                 json_interval(c.collisions_interval) +
                 ", \"safety_interval\": " + json_interval(c.safety_interval);
      return "";
    };
    for (const auto& e : model.entries) {
      const auto& m = *e.method;
      std::printf(
          "%s\n  {\"robot\": \"%s\", \"method\": \"%s\", "
          "\"hybrid\": %s, \"strict\": %s, \"frontier_area\": %s, "
          "\"uncertainty\": %s, \"points\": [",
          first ? "" : ",", robot.robot.c_str(), m.controller_label.c_str(),
          json_score(m.hybrid, r).c_str(), json_score(m.strict, r).c_str(),
          m.frontier_area ? number(*m.frontier_area).c_str() : "null",
          json_uncertainty(model, e).c_str());
      first = false;
      auto points = [&](const std::vector<host::TradeoffPoint>& ps) {
        for (size_t i = 0; i < ps.size(); ++i)
          std::printf(
              "%s{\"safety\": %s, \"efficiency\": %s, "
              "\"collisions\": %s, \"configuration\": \"%s\"%s}",
              i ? ", " : "", number(ps[i].safety).c_str(),
              number(ps[i].efficiency).c_str(),
              number(ps[i].collisions).c_str(),
              r.configurations(ps[i].configuration).id().c_str(),
              intervals(ps[i].configuration).c_str());
      };
      points(m.points);
      std::printf("], \"frontier\": [");
      points(m.frontier);
      std::printf("]}");
    }
  }
  std::printf("\n]\n");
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
