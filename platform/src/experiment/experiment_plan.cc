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

// The suffix of an error naming an unknown name: "; did you mean 'X'?" for
// a near candidate, else nothing.
std::string suggestion(const std::string& name,
                       const std::vector<std::string>& names) {
  const std::string near = nearest_name(name, names);
  return near.empty() ? std::string() : "; did you mean '" + near + "'?";
}

// Every controller grid's baseline names another method (label) of this
// experiment, and the grids of one method agree on it, so that the
// analysis of the result (which finds the baseline in each configuration)
// sees one baseline per method. `labels[i]` is controllers[i]'s method.
void check_baselines(const bis::v1::Experiment& e,
                     const std::vector<std::string>& labels,
                     const std::string& file) {
  std::vector<std::string> methods;
  for (const auto& l : labels)
    if (std::find(methods.begin(), methods.end(), l) == methods.end())
      methods.push_back(l);
  auto quoted = [](const std::string& b) {
    return b.empty() ? std::string("none") : "'" + printable(b) + "'";
  };
  for (int c = 0; c < e.controllers_size(); ++c) {
    const std::string& b = e.controllers(c).baseline();
    const std::string where =
        file + ": controllers[" + std::to_string(c) + "].baseline: ";
    if (b == labels[c])
      throw FileError(where +
                      "expected the label of another method, got the grid's "
                      "own ('" +
                      printable(b) + "')");
    if (!b.empty() &&
        std::find(methods.begin(), methods.end(), b) == methods.end())
      throw FileError(where +
                      "expected the label of another controller of this "
                      "experiment, got '" +
                      printable(b) + "'" + suggestion(b, methods));
    for (int d = 0; d < c; ++d)
      if (labels[d] == labels[c] && e.controllers(d).baseline() != b)
        throw FileError(where + "expected " +
                        quoted(e.controllers(d).baseline()) +
                        " as in controllers[" + std::to_string(d) +
                        "] (every grid of '" + printable(labels[c]) +
                        "' names the same baseline), got " + quoted(b));
  }
}

// The disturbance points: options.disturbances with each point of the
// cartesian product of the disturbance axes set on it (the last axis
// varying fastest); the options' alone when there are no axes.
std::vector<Disturbances> disturbance_points(const bis::v1::Experiment& e,
                                             const std::string& file) {
  std::vector<Disturbances> points(1);
  try {
    points[0] = disturbances_from(e.options().disturbances(),
                                  file + ": options.disturbances");
  } catch (const std::invalid_argument& err) {
    throw FileError(err.what());
  }
  for (int a = 0; a < e.disturbances_size(); ++a) {
    const auto& axis = e.disturbances(a);
    const std::string field =
        file + ": disturbances[" + std::to_string(a) + "]";
    if (axis.values().empty() || !axis.choices().empty())
      throw FileError(field + " ('" + printable(axis.name()) +
                      "'): expected at least one value and no choices");
    if (points.size() * axis.values_size() > kMaxConfigurations)
      throw FileError(field + " ('" + printable(axis.name()) +
                      "'): expected a grid of at most " +
                      std::to_string(kMaxConfigurations) + " points");
    try {
      Disturbances named;  // 0 is in every disturbance's range
      set_disturbance(&named, axis.name(), 0, field + ".name");
    } catch (const std::invalid_argument& err) {
      throw FileError(err.what());
    }
    std::vector<Disturbances> next;
    for (const auto& p : points) {
      for (int v = 0; v < axis.values_size(); ++v) {
        Disturbances q = p;
        try {
          set_disturbance(&q, axis.name(), axis.values(v),
                          field + ".values[" + std::to_string(v) + "]");
        } catch (const std::invalid_argument& err) {
          throw FileError(err.what());
        }
        next.push_back(q);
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
  // Before set_options, which checks options.disturbances without the file.
  const std::vector<Disturbances> disturbed = disturbance_points(e, file);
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
    // Controllers: the method compared with at equal safety, or empty.
    std::string baseline;
  };
  std::vector<Point> robots, controllers;
  auto robot_name = [](const Point& r) {
    return r.label.empty() ? std::string(r.plugin->name()) : r.label;
  };
  for (int r = 0; r < e.robots_size(); ++r) {
    const std::string where = file + ": robots[" + std::to_string(r) + "]";
    const Plugin* p;
    try {
      p = &registry.get(e.robots(r).plugin(), BIS_KIND_ROBOT);
    } catch (const LoadError& err) {
      throw LoadError(where + ".plugin: " + err.what());
    }
    if (!e.robots(r).baseline().empty())
      throw FileError(where + ".baseline: expected none (a baseline is a " +
                      "controller grid's: the method it is compared with), " +
                      "got '" + printable(e.robots(r).baseline()) + "'");
    for (const auto& a : expand(e.robots(r), where))
      robots.push_back(
          {p, resolve_params(*p, a, where), e.robots(r).label(), {}, {}});
  }
  std::vector<std::string> labels;  // each controller grid's method
  for (int c = 0; c < e.controllers_size(); ++c) {
    const std::string where = file + ": controllers[" + std::to_string(c) + "]";
    const Plugin* p;
    try {
      p = &registry.get(e.controllers(c).plugin(), BIS_KIND_CONTROLLER);
    } catch (const LoadError& err) {
      throw LoadError(where + ".plugin: " + err.what());
    }
    const auto& grid = e.controllers(c);
    labels.push_back(grid.label().empty() ? std::string(p->name())
                                          : grid.label());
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
      controllers.push_back({p, resolve_params(*p, a, where), grid.label(),
                             only, grid.baseline()});
  }
  check_baselines(e, labels, file);
  if (robots.size() * controllers.size() * disturbed.size() >
      kMaxConfigurations)
    throw FileError(
        file + ": robots x controllers x disturbances: expected at most " +
        std::to_string(kMaxConfigurations) + " configurations, got " +
        std::to_string(robots.size() * controllers.size() * disturbed.size()));
  for (const auto& r : robots) {
    for (const auto& c : controllers) {
      if (!c.robots.empty() && std::find(c.robots.begin(), c.robots.end(),
                                         robot_name(r)) == c.robots.end())
        continue;
      for (const auto& d : disturbed) {
        ConfigSpec spec;
        spec.robot = r.plugin;
        spec.robot_params = r.params;
        spec.controller = c.plugin;
        spec.controller_params = c.params;
        spec.label = c.label;
        spec.baseline = c.baseline;
        spec.disturbances = d;
        plan.configs.push_back(std::move(spec));
      }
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
  if (needs_human_agents(plan)) {
    plan.human =
        human_agent(registry, e.options(), file + ": options.human_policy");
  } else if (e.options().has_human_policy()) {
    throw FileError(file +
                    ": options.human_policy: expected human_mode INTERACTIVE "
                    "or ADVERSARIAL or a scenario whose humans act (no human "
                    "of this experiment would use the policy)");
  }
  return plan;
}

RunPlan load_experiment(const std::filesystem::path& path,
                        const PluginRegistry& registry) {
  bis::v1::Experiment e;
  read_proto(path, &e);
  return plan_experiment(e, path, registry);
}

}  // namespace bis::host
