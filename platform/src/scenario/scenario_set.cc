#include "scenario/scenario_set.h"

#include <algorithm>
#include <charconv>
#include <unordered_map>

#include "bis/qp.hpp"
#include "io/proto_io.h"
#include "loader/nearest_name.h"
#include "loader/params.h"

namespace bis::host {
namespace {

static_assert(kMaxEntities == bis::kMaxQpConstraints,
              "one QP constraint row per human or obstacle");

void expect(bool ok, const std::filesystem::path& path,
            const std::string& field, const std::string& expected) {
  if (!ok)
    throw FileError(path.string() + ": " + field + ": expected " + expected);
}

// lo <= v <= hi, or (lo < v <= hi) when `open_low`; NaN fails either way.
// The message states the range and the value found.
void expect_in(double v, double lo, double hi,
               const std::filesystem::path& path, const std::string& field,
               const std::string& unit, bool open_low = false) {
  const bool ok = (open_low ? v > lo : v >= lo) && v <= hi;
  expect(ok, path, field,
         "a number in " + std::string(open_low ? "(" : "[") + format_value(lo) +
             ", " + format_value(hi) + "] (" + unit + "), got " +
             format_value(v));
}

// Each component of `v` within [-bound, bound], named field.x, .y, .z.
void expect_vec(const bis::v1::Vec3& v, double bound,
                const std::filesystem::path& path, const std::string& field,
                const std::string& unit) {
  expect_in(v.x(), -bound, bound, path, field + ".x", unit);
  expect_in(v.y(), -bound, bound, path, field + ".y", unit);
  expect_in(v.z(), -bound, bound, path, field + ".z", unit);
}

void expect_point_state(const bis::v1::PointState& st,
                        const std::filesystem::path& path,
                        const std::string& where) {
  expect_vec(st.position(), kMaxLength, path, where + ".position", "m");
  expect_vec(st.velocity(), kMaxSpeed, path, where + ".velocity", "m/s");
  expect_vec(st.acceleration(), kMaxAcceleration, path, where + ".acceleration",
             "m/s^2");
}

// An enum value as found: its name when it has one, else its number.
std::string enum_value(int value,
                       const google::protobuf::EnumDescriptor* descriptor) {
  const auto* v = descriptor->FindValueByNumber(value);
  return v != nullptr ? v->name() : std::to_string(value);
}

bool is_scenario_file(const std::filesystem::path& p) {
  const auto ext = p.extension().string();
  return ext == ".txtpb" || ext == ".binpb" || ext == ".pbtxt" ||
         ext == ".textproto" || ext == ".pb";
}

}  // namespace

std::string format_value(double v) {
  char fixed[400];
  const auto r =
      std::to_chars(fixed, fixed + sizeof(fixed), v, std::chars_format::fixed);
  if (r.ec != std::errc() || r.ptr - fixed > 8) return format_number(v);
  return std::string(fixed, r.ptr);
}

void validate_scenario(const bis::v1::Scenario& s,
                       const std::filesystem::path& path,
                       const ScenarioRules& rules) {
  using bis::v1::Agent;
  expect_in(s.frame_period(), kMinFramePeriod, kMaxFramePeriod, path,
            "frame_period", "seconds per frame");
  expect(s.frame_count() > 0 && s.frame_count() <= kMaxFrameCount, path,
         "frame_count",
         "1 to " + std::to_string(kMaxFrameCount) + ", got " +
             std::to_string(s.frame_count()));
  expect_in(s.noise().measurement_sigma(), 0, kMaxSigma, path,
            "noise.measurement_sigma", "state units");
  expect_in(s.noise().control_sigma(), 0, kMaxSigma, path,
            "noise.control_sigma", "control units");
  expect(s.length_scale() == 0 || (s.length_scale() >= kMinLengthScale &&
                                   s.length_scale() <= kMaxLengthScale),
         path, "length_scale",
         "0 (unset: 1) or a number in [" + format_value(kMinLengthScale) +
             ", " + format_value(kMaxLengthScale) + "], got " +
             format_value(s.length_scale()));
  // Every id given so far, with where it was given ("agents[1]").
  std::unordered_map<std::string, std::string> ids;
  auto unique_id = [&](const std::string& id, const std::string& where) {
    const auto [it, fresh] = ids.emplace(id, where);
    if (!fresh)
      expect(false, path, where + ".id",
             "an id unique among agents and obstacles ('" + printable(id) +
                 "' is also " + it->second + "'s)");
  };
  int robots = 0, humans = 0;
  for (int i = 0; i < s.agents_size(); ++i) {
    const auto& a = s.agents(i);
    const std::string where = "agents[" + std::to_string(i) + "]";
    // Open enums: a file may carry any number, which no branch below would
    // take (an agent of role 99 would silently drop out of the world).
    expect(a.role() == Agent::ROBOT || a.role() == Agent::HUMAN, path,
           where + ".role",
           "ROBOT or HUMAN, got " +
               enum_value(a.role(), Agent::Role_descriptor()));
    const std::string behaviour =
        enum_value(a.behaviour(), Agent::Behaviour_descriptor());
    expect(a.goals_size() > 0, path, where + ".goals", "at least one goal");
    for (int g = 0; g < a.goals_size(); ++g) {
      const std::string goal = where + ".goals[" + std::to_string(g) + "]";
      expect_vec(a.goals(g).position(), kMaxLength, path, goal + ".position",
                 "m");
      expect_vec(a.goals(g).velocity(), kMaxSpeed, path, goal + ".velocity",
                 "m/s");
    }
    expect_point_state(a.initial(), path, where + ".initial");
    for (int r = 0; r < a.recorded_size(); ++r)
      expect_point_state(a.recorded(r), path,
                         where + ".recorded[" + std::to_string(r) + "]");
    expect(a.role() == Agent::ROBOT || a.initial_state_size() == 0, path,
           where + ".initial_state",
           "unset for a HUMAN agent (its state is initial / recorded)");
    expect(a.role() == Agent::HUMAN || !a.has_previous(), path,
           where + ".previous", "unset for the ROBOT agent");
    if (a.has_previous())
      expect_point_state(a.previous(), path, where + ".previous");
    expect(a.initial_state_size() <= kMaxDim, path, where + ".initial_state",
           "at most " + std::to_string(kMaxDim) + " entries, got " +
               std::to_string(a.initial_state_size()));
    for (int k = 0; k < a.initial_state_size(); ++k)
      expect_in(a.initial_state(k), -kMaxLength, kMaxLength, path,
                where + ".initial_state[" + std::to_string(k) + "]",
                "the model's units");
    if (a.role() == Agent::ROBOT) {
      ++robots;
      expect(a.behaviour() == Agent::BEHAVIOUR_UNSPECIFIED, path,
             where + ".behaviour",
             "unspecified for the ROBOT agent, got " + behaviour);
      expect(a.radius() == 0, path, where + ".radius",
             "0 for the ROBOT agent (its bodies come from its model), got " +
                 format_value(a.radius()));
    }
    if (a.role() == Agent::HUMAN) {
      ++humans;
      expect(
          a.behaviour() == Agent::BEHAVIOUR_UNSPECIFIED ||
              a.behaviour() == Agent::REPLAYED ||
              a.behaviour() == Agent::INTERACTIVE ||
              a.behaviour() == Agent::ADVERSARIAL,
          path, where + ".behaviour",
          "REPLAYED, INTERACTIVE or ADVERSARIAL (or unset), got " + behaviour);
      const bool interactive = a.behaviour() == Agent::INTERACTIVE ||
                               a.behaviour() == Agent::ADVERSARIAL ||
                               (a.behaviour() == Agent::BEHAVIOUR_UNSPECIFIED &&
                                rules.default_interactive);
      expect(!(interactive && rules.lookahead), path, where + ".behaviour",
             "REPLAYED with options.frame_timing BIS_LOOKAHEAD (an "
             "interactive human has no recording to look ahead in)");
      expect_in(a.radius(), 0, kMaxLength, path, where + ".radius", "m");
      if (!interactive) {
        expect(a.recorded_size() == static_cast<int>(s.frame_count()), path,
               where + ".recorded",
               std::to_string(s.frame_count()) +
                   " recorded states (one per frame), got " +
                   std::to_string(a.recorded_size()));
      }
    }
    // Unnamed agents are told apart by their index.
    if (!a.id().empty()) unique_id(a.id(), where);
  }
  expect(robots == 1, path, "agents",
         "exactly one ROBOT agent, got " + std::to_string(robots));
  for (int j = 0; j < s.obstacles_size(); ++j) {
    const auto& o = s.obstacles(j);
    const std::string where = "obstacles[" + std::to_string(j) + "]";
    const auto& shape = o.shape();
    switch (shape.kind_case()) {
      case bis::v1::Shape::kSphere:
        expect_in(shape.sphere().radius(), 0, kMaxLength, path,
                  where + ".shape.sphere.radius", "m", /*open_low=*/true);
        break;
      case bis::v1::Shape::kCapsule:
        expect_in(shape.capsule().radius(), 0, kMaxLength, path,
                  where + ".shape.capsule.radius", "m", /*open_low=*/true);
        expect_vec(shape.capsule().half_axis(), kMaxLength, path,
                   where + ".shape.capsule.half_axis", "m");
        break;
      case bis::v1::Shape::kBox: {
        const auto& h = shape.box().half_extents();
        const std::string field = where + ".shape.box.half_extents";
        expect_in(h.x(), 0, kMaxLength, path, field + ".x", "m", true);
        expect_in(h.y(), 0, kMaxLength, path, field + ".y", "m", true);
        expect_in(h.z(), 0, kMaxLength, path, field + ".z", "m", true);
        expect(shape.box().yaw() >= -kMaxYaw && shape.box().yaw() <= kMaxYaw,
               path, where + ".shape.box.yaw",
               "a number in [-2 pi, 2 pi] (rad), got " +
                   format_value(shape.box().yaw()));
        break;
      }
      case bis::v1::Shape::KIND_NOT_SET:
        expect(false, path, where + ".shape", "one of sphere, capsule, box");
    }
    if (o.has_path()) {
      expect(!o.has_position(), path, where + ".position",
             "unset when path is set (the path gives the centre)");
      const auto& wps = o.path().waypoints();
      expect(!wps.empty(), path, where + ".path.waypoints",
             "at least one waypoint");
      for (int k = 0; k < wps.size(); ++k) {
        const std::string wp =
            where + ".path.waypoints[" + std::to_string(k) + "]";
        const double t = wps[k].time();
        if (k == 0) {
          expect(t == 0, path, wp + ".time",
                 "0 (paths start at frame 0), got " + format_value(t));
        } else {
          expect(t > wps[k - 1].time() && t <= kMaxWaypointTime, path,
                 wp + ".time",
                 "a time > waypoints[" + std::to_string(k - 1) +
                     "].time and <= " + format_value(kMaxWaypointTime) +
                     " (s), got " + format_value(t));
        }
        expect_vec(wps[k].position(), kMaxLength, path, wp + ".position", "m");
      }
      if (o.path().cyclic()) {
        expect(wps.size() >= 2, path, where + ".path.cyclic",
               "at least 2 waypoints (the last one's time is the period)");
        const auto& first = wps[0].position();
        const auto& last = wps[wps.size() - 1].position();
        expect(first.x() == last.x() && first.y() == last.y() &&
                   first.z() == last.z(),
               path, where + ".path.cyclic",
               "the last waypoint at the first one's position");
      }
    } else {
      expect_vec(o.position(), kMaxLength, path, where + ".position", "m");
    }
    unique_id(o.id().empty() ? where : o.id(), where);
  }
  expect(humans + s.obstacles_size() > 0, path, "agents, obstacles",
         "at least one HUMAN agent or one obstacle (the controller needs a "
         "pair)");
  expect(humans + s.obstacles_size() <= kMaxEntities, path, "obstacles",
         "at most " + std::to_string(kMaxEntities) +
             " humans and obstacles together (the QP's constraint capacity), "
             "got " +
             std::to_string(humans + s.obstacles_size()));
}

std::vector<LoadedScenario> load_scenarios(const std::filesystem::path& path,
                                           const ScenarioRules& rules) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    for (const auto& e : std::filesystem::directory_iterator(path)) {
      if (e.is_regular_file() && is_scenario_file(e.path()))
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty())
      throw FileError(path.string() + ": no scenario files (*.txtpb, *.binpb)");
  } else if (std::filesystem::is_regular_file(path, ec)) {
    files.push_back(path);
  } else {
    throw FileError(path.string() + ": no such scenario file or folder");
  }
  std::vector<LoadedScenario> out;
  out.reserve(files.size());
  for (const auto& f : files) {
    LoadedScenario ls;
    ls.path = f;
    read_proto(f, &ls.scenario);
    if (ls.scenario.name().empty()) ls.scenario.set_name(f.stem().string());
    validate_scenario(ls.scenario, f, rules);
    out.push_back(std::move(ls));
  }
  return out;
}

}  // namespace bis::host
