#include "scenario/original_import.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>

#include "io/proto_io.h"
#include "io/safe_file.h"
#include "loader/nearest_name.h"
#include "scenario/scenario_set.h"
#include "sim/random_stream.h"

namespace bis::host {
namespace {

using google::protobuf::ListValue;
using google::protobuf::Value;

using Row = std::array<double, 6>;

// The fields of an original file, in the order they are checked.
const std::vector<std::string>& original_fields() {
  static const std::vector<std::string> fields = {"dt", "frames", "robot_goals",
                                                  "human_goals", "human_moves"};
  return fields;
}

// Shortest text that reads back as the same double.
std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

// What a JSON value is, for the "got ..." part of an error; `v` is null for
// a missing field.
std::string describe(const Value* v) {
  if (v == nullptr) return "nothing (the field is missing)";
  switch (v->kind_case()) {
    case Value::kNullValue:
      return "null";
    case Value::kNumberValue:
      return number_text(v->number_value());
    case Value::kStringValue:
      return "a string";
    case Value::kBoolValue:
      return v->bool_value() ? "true" : "false";
    case Value::kStructValue:
      return "an object";
    case Value::kListValue:
      return v->list_value().values_size() == 0
                 ? "an empty list"
                 : "a list of " + std::to_string(v->list_value().values_size());
    default:
      return "no value";
  }
}

// Reads the fields of one parsed file, throwing on the first thing that is
// not what the original writes.
class Reader {
 public:
  Reader(const google::protobuf::Struct& object, std::string name)
      : object_(object), name_(std::move(name)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& expected,
                         const std::string& got) const {
    throw FileError(name_ + ": " + field + ": expected " + expected + ", got " +
                    got);
  }

  const Value* find(const std::string& field) const {
    const auto it = object_.fields().find(field);
    return it == object_.fields().end() ? nullptr : &it->second;
  }

  // A field that must be present: a typo is reported as the field it
  // misses (the unknown name is reported first, see check_no_extra_fields).
  double number(const std::string& field, const std::string& expected) const {
    const Value* v = find(field);
    if (v == nullptr || v->kind_case() != Value::kNumberValue ||
        !std::isfinite(v->number_value()))
      fail(field, expected, describe(v));
    return v->number_value();
  }

  std::vector<Row> rows(const std::string& field) const {
    const Value* v = find(field);
    if (v == nullptr || v->kind_case() != Value::kListValue)
      fail(field, "a list of [x, y, z, vx, vy, vz] rows", describe(v));
    const ListValue& list = v->list_value();
    std::vector<Row> out;
    out.reserve(list.values_size());
    for (int i = 0; i < list.values_size(); ++i)
      out.push_back(row(list.values(i), field + "[" + std::to_string(i) + "]"));
    return out;
  }

  // Unknown fields are refused: a file with more (or misspelt) fields is not
  // one of the original's, and silently dropping data would hide that.
  void check_no_extra_fields() const {
    // Sorted, so the error does not depend on the map's order.
    std::vector<std::string> names;
    for (const auto& [key, value] : object_.fields()) names.push_back(key);
    std::sort(names.begin(), names.end());
    const auto& known = original_fields();
    for (const auto& key : names) {
      if (std::find(known.begin(), known.end(), key) != known.end()) continue;
      const std::string near = nearest_name(key, known);
      fail(printable(key),
           "one of dt, frames, robot_goals, human_goals, "
           "human_moves",
           "an unknown field" +
               (near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
  }

 private:
  Row row(const Value& v, const std::string& field) const {
    if (v.kind_case() != Value::kListValue)
      fail(field, "6 numbers [x, y, z, vx, vy, vz]", describe(&v));
    const ListValue& list = v.list_value();
    if (list.values_size() != 6)
      fail(field, "6 numbers", std::to_string(list.values_size()));
    Row out;
    for (int j = 0; j < 6; ++j) {
      const Value& x = list.values(j);
      if (x.kind_case() != Value::kNumberValue ||
          !std::isfinite(x.number_value()))
        fail(field + "[" + std::to_string(j) + "]", "a finite number",
             describe(&x));
      out[j] = x.number_value();
    }
    return out;
  }

  const google::protobuf::Struct& object_;
  std::string name_;
};

void set_vec(bis::v1::Vec3* out, double x, double y, double z) {
  out->set_x(x);
  out->set_y(y);
  out->set_z(z);
}

void add_goals(bis::v1::Agent* agent, const std::vector<Row>& rows) {
  for (const Row& r : rows) {
    auto* g = agent->add_goals();
    set_vec(g->mutable_position(), r[0], r[1], r[2]);
    set_vec(g->mutable_velocity(), r[3], r[4], r[5]);
  }
}

// The parser's message, on one line (it may quote the input over several).
std::string first_line(std::string text) {
  const auto nl = text.find('\n');
  if (nl != std::string::npos) text.resize(nl);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\r'))
    text.pop_back();
  return printable(text);
}

}  // namespace

std::optional<uint32_t> original_scenario_index(
    const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  const std::string prefix = "data_", suffix = ".json";
  if (name.size() <= prefix.size() + suffix.size() ||
      name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return std::nullopt;
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 6 || (digits.size() > 1 && digits[0] == '0'))
    return std::nullopt;
  uint32_t k = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    k = k * 10 + static_cast<uint32_t>(c - '0');
  }
  if (k > kMaxOriginalIndex) return std::nullopt;
  return k;
}

uint64_t original_scenario_seed(uint32_t index) {
  return mix64(0xB1500000ull + index);
}

std::string original_scenario_source(uint32_t index) {
  return "BIS v1.0 (github.com/intelligent-control-lab/BIS) "
         "scenarios/data_" +
         std::to_string(index) +
         ".json, MIT licence, copyright 2019 Intelligent Control Lab; "
         "converted by bis import-original";
}

bis::v1::Scenario convert_original_scenario(const std::string& json,
                                            uint32_t index,
                                            const std::string& name) {
  // Parsed as a generic JSON value (protobuf's JSON support, already a
  // dependency), so that a top level that is not an object is reported as
  // such rather than as a parser error.
  Value root;
  const auto status = google::protobuf::util::JsonStringToMessage(json, &root);
  if (!status.ok())
    throw FileError(name + ": not valid JSON: " +
                    first_line(std::string(status.message())));
  if (root.kind_case() != Value::kStructValue)
    throw FileError(name +
                    ": expected a JSON object with dt, frames, robot_goals, "
                    "human_goals and human_moves, got " +
                    describe(&root));
  const Reader in(root.struct_value(), name);
  in.check_no_extra_fields();

  const double dt = in.number("dt", "a finite number > 0 (seconds per frame)");
  if (!(dt > 0))
    in.fail("dt", "a finite number > 0 (seconds per frame)", number_text(dt));
  const std::string frames_expected =
      "a whole number 1 to " + std::to_string(kMaxFrameCount);
  const double frames = in.number("frames", frames_expected);
  if (!(frames >= 1 && frames <= kMaxFrameCount &&
        frames == std::floor(frames)))
    in.fail("frames", frames_expected, number_text(frames));
  const auto frame_count = static_cast<uint32_t>(frames);

  const auto robot_goals = in.rows("robot_goals");
  if (robot_goals.empty())
    in.fail("robot_goals", "at least one goal [x, y, z, vx, vy, vz]",
            "an empty list");
  const auto human_goals = in.rows("human_goals");
  if (human_goals.empty())
    in.fail("human_goals", "at least one goal [x, y, z, vx, vy, vz]",
            "an empty list");
  const auto moves = in.rows("human_moves");
  if (moves.size() != frame_count)
    in.fail(
        "human_moves",
        std::to_string(frame_count) + " rows (one per frame, as frames says)",
        std::to_string(moves.size()));

  bis::v1::Scenario s;
  char scenario_name[32];
  std::snprintf(scenario_name, sizeof(scenario_name), "scenario_%03u", index);
  s.set_name(scenario_name);
  s.set_frame_period(dt);
  s.set_frame_count(frame_count);
  s.set_seed(original_scenario_seed(index));
  s.mutable_noise()->set_measurement_sigma(kOriginalMeasurementSigma);
  s.mutable_noise()->set_control_sigma(kOriginalControlSigma);
  // Agents in the order of the generated sets: robot, then human.
  auto* robot = s.add_agents();
  robot->set_id("robot");
  robot->set_role(bis::v1::Agent::ROBOT);
  add_goals(robot, robot_goals);
  auto* human = s.add_agents();
  human->set_id("human");
  human->set_role(bis::v1::Agent::HUMAN);
  add_goals(human, human_goals);
  // The files do not hold the human's start; the original always starts it
  // at (5, 5, 0) at rest (docs/original-semantics.md, "The benchmark's world").
  set_vec(human->mutable_initial()->mutable_position(), 5, 5, 0);
  set_vec(human->mutable_initial()->mutable_velocity(), 0, 0, 0);
  for (const Row& r : moves) {
    auto* rec = human->add_recorded();
    set_vec(rec->mutable_position(), r[0], r[1], r[2]);
    set_vec(rec->mutable_velocity(), r[3], r[4], r[5]);
    // acceleration stays unset (zero): the original did not record the
    // human's command, and its replayed human keeps u = 0.
  }
  s.set_source(original_scenario_source(index));
  return s;
}

bis::v1::Scenario import_original_scenario(const std::filesystem::path& file) {
  const auto index = original_scenario_index(file);
  if (!index)
    throw FileError(file.string() +
                    ": expected a file named data_K.json (K = 0, 1, ..., at "
                    "most " +
                    std::to_string(kMaxOriginalIndex) + ", no leading zeros)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw FileError(file.string() + ": no such file");
  // A recording is a few hundred kB; the bound keeps a wrong file from
  // being read without end.
  return convert_original_scenario(read_file_bounded(file, kMaxInputBytes),
                                   *index, file.string());
}

std::vector<std::filesystem::path> original_scenario_files(
    const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw FileError(dir.string() + ": no such folder");
  std::map<uint32_t, std::filesystem::path> by_index;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    const bool looks_original =
        name.rfind("data_", 0) == 0 && e.path().extension().string() == ".json";
    if (!looks_original) continue;
    const auto index = original_scenario_index(e.path());
    if (!index)
      throw FileError(e.path().string() +
                      ": expected a file named data_K.json (K = 0, 1, ..., "
                      "at most " +
                      std::to_string(kMaxOriginalIndex) +
                      ", no leading zeros)");
    by_index[*index] = e.path();
  }
  if (by_index.empty())
    throw FileError(dir.string() +
                    ": no original scenario files (data_K.json)");
  std::vector<std::filesystem::path> out;
  out.reserve(by_index.size());
  for (auto& [k, path] : by_index) out.push_back(std::move(path));
  return out;
}

std::filesystem::path find_original_license(const std::filesystem::path& dir) {
  std::error_code ec;
  const auto here = dir / "LICENSE";
  if (std::filesystem::is_regular_file(here, ec)) return here;
  // The parent of the absolute, normalised folder, so that "scenarios",
  // "scenarios/" and "./scenarios" all find the LICENSE above them.
  auto folder = std::filesystem::absolute(dir, ec).lexically_normal();
  if (!folder.has_filename()) folder = folder.parent_path();
  const auto above = folder.parent_path() / "LICENSE";
  if (!ec && std::filesystem::is_regular_file(above, ec)) return above;
  throw FileError(here.string() +
                  ": no such file (the original's LICENSE must travel with "
                  "the converted files; expected it in the folder or its "
                  "parent)");
}

}  // namespace bis::host
