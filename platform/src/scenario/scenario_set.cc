#include "scenario/scenario_set.h"

#include <algorithm>
#include <cmath>

#include "io/proto_io.h"

namespace bis::host {
namespace {

void expect(bool ok, const std::filesystem::path& path,
            const std::string& field, const std::string& expected) {
  if (!ok)
    throw FileError(path.string() + ": " + field + ": expected " + expected);
}

bool finite(const bis::v1::Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

bool is_scenario_file(const std::filesystem::path& p) {
  const auto ext = p.extension().string();
  return ext == ".txtpb" || ext == ".binpb" || ext == ".pbtxt" ||
         ext == ".textproto" || ext == ".pb";
}

}  // namespace

void validate_scenario(const bis::v1::Scenario& s,
                       const std::filesystem::path& path,
                       bool needs_recording) {
  expect(std::isfinite(s.frame_period()) && s.frame_period() > 0, path,
         "frame_period", "a finite number > 0 (seconds per frame)");
  expect(s.frame_count() > 0 && s.frame_count() <= kMaxFrameCount, path,
         "frame_count", "1 to " + std::to_string(kMaxFrameCount));
  expect(std::isfinite(s.noise().measurement_sigma()) &&
             s.noise().measurement_sigma() >= 0,
         path, "noise.measurement_sigma", "a finite number >= 0");
  expect(std::isfinite(s.noise().control_sigma()) &&
             s.noise().control_sigma() >= 0,
         path, "noise.control_sigma", "a finite number >= 0");
  int robots = 0, humans = 0;
  for (int i = 0; i < s.agents_size(); ++i) {
    const auto& a = s.agents(i);
    const std::string where = "agents[" + std::to_string(i) + "]";
    expect(a.role() != bis::v1::Agent::ROLE_UNSPECIFIED, path, where + ".role",
           "ROBOT or HUMAN");
    expect(a.goals_size() > 0, path, where + ".goals", "at least one goal");
    for (int g = 0; g < a.goals_size(); ++g) {
      expect(finite(a.goals(g).position()) && finite(a.goals(g).velocity()),
             path, where + ".goals[" + std::to_string(g) + "]",
             "finite numbers");
    }
    if (a.role() == bis::v1::Agent::ROBOT) ++robots;
    if (a.role() == bis::v1::Agent::HUMAN) {
      ++humans;
      expect(finite(a.initial().position()) && finite(a.initial().velocity()),
             path, where + ".initial", "finite numbers");
      if (needs_recording) {
        expect(a.recorded_size() == static_cast<int>(s.frame_count()), path,
               where + ".recorded",
               std::to_string(s.frame_count()) +
                   " recorded states (one per frame), got " +
                   std::to_string(a.recorded_size()));
      }
      for (int r = 0; r < a.recorded_size(); ++r) {
        const auto& st = a.recorded(r);
        expect(finite(st.position()) && finite(st.velocity()) &&
                   finite(st.acceleration()),
               path, where + ".recorded[" + std::to_string(r) + "]",
               "finite numbers");
      }
    }
  }
  expect(robots == 1, path, "agents", "exactly one ROBOT agent");
  expect(humans == 1, path, "agents", "exactly one HUMAN agent");
}

std::vector<LoadedScenario> load_scenarios(const std::filesystem::path& path,
                                           bool needs_recording) {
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
    validate_scenario(ls.scenario, f, needs_recording);
    out.push_back(std::move(ls));
  }
  return out;
}

}  // namespace bis::host
