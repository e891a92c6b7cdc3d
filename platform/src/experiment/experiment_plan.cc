#include "experiment/experiment_plan.h"

#include <algorithm>
#include <unordered_set>

#include "io/proto_io.h"
#include "loader/nearest_name.h"
#include "loader/params.h"

namespace bis::host {
namespace {

using Assignment = std::vector<std::pair<std::string, std::string>>;

// Largest number of configurations an experiment may expand to: a guard
// against grids that would exhaust memory (the paper's has 960).
constexpr size_t kMaxConfigurations = 100000;

// Largest replication count: a guard like kMaxConfigurations.
constexpr uint32_t kMaxReplications = 1000;

// The cartesian product of a grid's axes as (name, text value) lists.
std::vector<Assignment> expand(const bis::v1::PluginGrid& grid,
                               const std::string& where) {
  std::vector<Assignment> points(1);
  for (int a = 0; a < grid.grid_size(); ++a) {
    const auto& axis = grid.grid(a);
    const std::string field = where + ".grid[" + std::to_string(a) + "]";
    if (axis.name().empty())
      throw ParamError(field + ".name: expected a parameter name");
    std::vector<std::string> values;
    for (double v : axis.values()) values.push_back(format_number(v));
    for (const auto& c : axis.choices()) values.push_back(c);
    if (values.empty())
      throw ParamError(field + " ('" + printable(axis.name()) +
                       "'): expected at least one value or choice");
    if (points.size() * values.size() > kMaxConfigurations)
      throw ParamError(field + " ('" + printable(axis.name()) +
                       "'): expected a grid of at most " +
                       std::to_string(kMaxConfigurations) + " points");
    std::vector<Assignment> next;
    for (const auto& p : points) {
      for (const auto& v : values) {
        Assignment q = p;
        q.emplace_back(axis.name(), v);
        next.push_back(std::move(q));
      }
    }
    points = std::move(next);
  }
  return points;
}

}  // namespace

RunPlan plan_experiment(const bis::v1::Experiment& e,
                        const std::filesystem::path& path,
                        const PluginRegistry& registry) {
  const std::string file = path.string();
  if (e.robots_size() == 0)
    throw FileError(file + ": robots: expected at least one robot model");
  if (e.controllers_size() == 0)
    throw FileError(file + ": controllers: expected at least one controller");
  if (e.scenarios().empty())
    throw FileError(file + ": scenarios: expected a scenario folder");
  RunPlan plan;
  plan.experiment = e.name().empty() ? path.stem().string() : e.name();
  set_options(&plan, e.options());
  if (e.replications() > kMaxReplications)
    throw FileError(file + ": replications: expected 1 to " +
                    std::to_string(kMaxReplications) +
                    " runs per (configuration, scenario), got " +
                    std::to_string(e.replications()));
  plan.replications = std::max<int>(1, static_cast<int>(e.replications()));
  struct Point {
    const Plugin* plugin;
    ParamSet params;
    std::string label;
    // Controllers: the robot models (names or labels) the grid is for;
    // empty for all.
    std::vector<std::string> robots;
  };
  std::vector<Point> robots, controllers;
  auto robot_name = [](const Point& r) {
    return r.label.empty() ? std::string(r.plugin->name()) : r.label;
  };
  auto suggestion = [](const std::string& name,
                       const std::vector<std::string>& names) {
    const std::string near = nearest_name(name, names);
    return near.empty() ? std::string() : "; did you mean '" + near + "'?";
  };
  for (int r = 0; r < e.robots_size(); ++r) {
    const std::string where = file + ": robots[" + std::to_string(r) + "]";
    const Plugin* p;
    try {
      p = &registry.get(e.robots(r).plugin(), BIS_KIND_ROBOT);
    } catch (const LoadError& err) {
      throw LoadError(where + ".plugin: " + err.what());
    }
    for (const auto& a : expand(e.robots(r), where))
      robots.push_back(
          {p, resolve_params(*p, a, where), e.robots(r).label(), {}});
  }
  for (int c = 0; c < e.controllers_size(); ++c) {
    const std::string where = file + ": controllers[" + std::to_string(c) + "]";
    const Plugin* p;
    try {
      p = &registry.get(e.controllers(c).plugin(), BIS_KIND_CONTROLLER);
    } catch (const LoadError& err) {
      throw LoadError(where + ".plugin: " + err.what());
    }
    const auto& grid = e.controllers(c);
    std::vector<std::string> only(grid.robots().begin(), grid.robots().end());
    for (size_t i = 0; i < only.size(); ++i) {
      const bool known =
          std::any_of(robots.begin(), robots.end(),
                      [&](const Point& r) { return robot_name(r) == only[i]; });
      if (!known) {
        std::vector<std::string> names;
        for (const auto& r : robots) names.push_back(robot_name(r));
        throw FileError(where + ".robots[" + std::to_string(i) + "]: '" +
                        printable(only[i]) +
                        "' is not a robot model of this experiment" +
                        suggestion(only[i], names));
      }
    }
    for (const auto& a : expand(grid, where))
      controllers.push_back(
          {p, resolve_params(*p, a, where), grid.label(), only});
  }
  if (robots.size() * controllers.size() > kMaxConfigurations)
    throw FileError(file + ": robots x controllers: expected at most " +
                    std::to_string(kMaxConfigurations) +
                    " configurations, got " +
                    std::to_string(robots.size() * controllers.size()));
  for (const auto& r : robots) {
    for (const auto& c : controllers) {
      if (!c.robots.empty() && std::find(c.robots.begin(), c.robots.end(),
                                         robot_name(r)) == c.robots.end())
        continue;
      ConfigSpec spec;
      spec.robot = r.plugin;
      spec.robot_params = r.params;
      spec.controller = c.plugin;
      spec.controller_params = c.params;
      spec.label = c.label;
      plan.configs.push_back(std::move(spec));
    }
  }
  // Configuration ids must be unique: they key results, seeds and diffs.
  // A hash set keeps this linear: grids may hold up to 100,000 points.
  std::unordered_set<std::string> ids;
  for (const auto& c : plan.configs) {
    const std::string id = configuration_id(c);
    if (!ids.insert(id).second)
      throw FileError(file + ": configuration '" + printable(id) +
                      "' appears twice (give controllers distinct labels "
                      "or grids)");
  }
  const std::filesystem::path scen =
      std::filesystem::path(e.scenarios()).is_absolute()
          ? std::filesystem::path(e.scenarios())
          : (path.parent_path() / e.scenarios()).lexically_normal();
  plan.scenarios =
      load_scenarios(scen, {.default_interactive = plan.options.interactive,
                            .lookahead = plan.options.bis_lookahead});
  // After the scenarios: they may ask for interactive humans in a passive
  // experiment.
  if (needs_human_agents(plan)) plan.human = default_human(registry);
  return plan;
}

RunPlan load_experiment(const std::filesystem::path& path,
                        const PluginRegistry& registry) {
  bis::v1::Experiment e;
  read_proto(path, &e);
  return plan_experiment(e, path, registry);
}

}  // namespace bis::host
