#include "report/report_data.h"

#include <algorithm>
#include <cmath>

#include "io/input_manifest.h"
#include "io/proto_io.h"
#include "loader/content_hash.h"
#include "loader/instances.h"
#include "loader/params.h"
#include "report/config_labels.h"
#include "run/execute.h"
#include "sim/agent.h"
#include "sim/episode.h"

namespace bis::host {
namespace {

// The given parameters back as the (name, text) pairs the user would type:
// choices by name, numbers in their shortest round-trip form, so the
// rebuilt configuration id is the stored one.
std::vector<std::pair<std::string, std::string>> given(
    const google::protobuf::RepeatedPtrField<bis::v1::ParamValue>& params) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& p : params)
    out.emplace_back(
        p.name(), p.choice().empty() ? format_number(p.value()) : p.choice());
  return out;
}

const MethodAnalysis* find_method(const RobotAnalysis& robot,
                                  const std::string& label) {
  for (const auto& m : robot.methods)
    if (m.controller_label == label) return &m;
  return nullptr;
}

bool is_ball(const std::string& robot) { return robot.rfind("ball", 0) == 0; }

// The traced episodes of the selection.
void trace_episodes(const bis::v1::ResultFile& result,
                    const ReportSelection& sel, const PluginRegistry& registry,
                    ReportData* data, double* dt) {
  const RobotAnalysis* robot = nullptr;
  for (const auto& r : data->robots)
    if (sel.robot.empty() ? is_ball(r.robot) : r.robot == sel.robot) {
      robot = &r;
      break;
    }
  if (robot == nullptr && sel.robot.empty() && !data->robots.empty())
    robot = &data->robots.front();
  if (robot == nullptr)
    throw AnalysisError("--robot: no configuration of robot model '" +
                        sel.robot + "' in the result");
  data->robot = robot->robot;
  std::vector<std::string> methods = sel.methods;
  if (methods.empty()) {
    if (find_method(*robot, "sma") && find_method(*robot, "sss")) {
      methods = {"sma", "sss"};
    } else {
      for (const auto& m : robot->methods)
        if (methods.size() < 2 && !m.points.empty())
          methods.push_back(m.controller_label);
    }
  }
  if (result.scenarios_size() == 0)
    throw AnalysisError("scenarios: the result lists no scenario");
  data->scenario = sel.scenario.empty() ? result.scenarios(0) : sel.scenario;
  if (std::find(result.scenarios().begin(), result.scenarios().end(),
                data->scenario) == result.scenarios().end())
    throw AnalysisError("--episode: scenario '" + data->scenario +
                        "' is not in the result");
  const LoadedScenario scenario =
      locate_scenario(result, data->scenario, sel.scenarios, sel.bundled);
  *dt = scenario.scenario.frame_period();
  data->frame_period = *dt;
  data->collision_distance =
      scaled_for(scenario.scenario, EpisodeOptions{}).safe_distance;
  for (const auto& label : methods) {
    const MethodAnalysis* m = find_method(*robot, label);
    if (m == nullptr)
      throw AnalysisError("--methods: no method '" + label + "' on " +
                          robot->robot);
    TracedEpisode t;
    t.method = label;
    t.configuration = representative_configuration(*m);
    if (t.configuration < 0)
      throw AnalysisError("--methods: method '" + label + "' on " +
                          robot->robot + " has no OK episode");
    t.d_min = controller_d_min(
        config_spec(result.configurations(t.configuration), registry),
        scenario.scenario.length_scale());
    t.episode = resimulate(result, t.configuration, scenario, registry);
    const bis::v1::Episode* stored =
        find_episode(result, t.configuration, data->scenario);
    t.matches_result =
        stored != nullptr && stored->metrics().SerializeAsString() ==
                                 t.episode.metrics().SerializeAsString();
    if (!t.matches_result)
      data->notes.push_back(
          "The re-simulated episode of " + label + " (" +
          result.configurations(t.configuration).id() +
          ") differs from the stored one: the binary, plugins or scenario "
          "changed since the sweep.");
    if (t.episode.status() != bis::v1::Episode::OK)
      data->notes.push_back("The episode of " + label +
                            " failed: " + t.episode.reason());
    data->episodes.push_back(std::move(t));
  }
}

void phase_fields(const bis::v1::ResultFile& result,
                  const PluginRegistry& registry, double dt, ReportData* data) {
  const RobotAnalysis* ball = nullptr;
  for (const auto& r : data->robots)
    if (is_ball(r.robot)) {
      ball = &r;
      break;
    }
  if (ball == nullptr) {
    data->notes.push_back(
        "No phase graphs: the result has no ball model (ball2d, ball3d).");
    return;
  }
  for (const auto& m : ball->methods) {
    const int c = representative_configuration(m);
    if (c < 0) continue;
    const ConfigSpec spec = config_spec(result.configurations(c), registry);
    PhaseField field = phase_field(spec, dt, 6.0, 2.0, 30, 24);
    field.method = m.controller_label;
    field.robot = ball->robot;
    field.configuration = c;
    data->phases.push_back(std::move(field));
  }
}

}  // namespace

ConfigSpec config_spec(const bis::v1::Configuration& configuration,
                       const PluginRegistry& registry) {
  ConfigSpec spec;
  const std::string origin = "configuration '" + configuration.id() + "'";
  spec.robot = &registry.get(configuration.robot(), BIS_KIND_ROBOT);
  spec.controller =
      &registry.get(configuration.controller(), BIS_KIND_CONTROLLER);
  spec.robot_params =
      resolve_params(*spec.robot, given(configuration.robot_params()), origin);
  spec.controller_params = resolve_params(
      *spec.controller, given(configuration.controller_params()), origin);
  if (configuration.controller_label() != configuration.controller())
    spec.label = configuration.controller_label();
  spec.disturbances = disturbances_from(configuration.disturbances(),
                                        origin + ": disturbances");
  const std::string id = configuration_id(spec);
  if (id != configuration.id())
    throw AnalysisError("configurations: id '" + configuration.id() +
                        "' does not match its plugins and parameters ('" + id +
                        "')");
  return spec;
}

namespace {

bool has_scenario_extension(const std::filesystem::path& p) {
  const auto ext = p.extension().string();
  return ext == ".txtpb" || ext == ".binpb" || ext == ".pbtxt" ||
         ext == ".textproto" || ext == ".pb";
}

}  // namespace

LoadedScenario locate_scenario(const bis::v1::ResultFile& result,
                               const std::string& name,
                               const std::filesystem::path& given,
                               const std::filesystem::path& bundled) {
  const ScenarioRules rules{
      .default_interactive =
          result.options().human_mode() == bis::v1::Options::INTERACTIVE ||
          result.options().human_mode() == bis::v1::Options::ADVERSARIAL,
      .lookahead =
          result.options().frame_timing() == bis::v1::Options::BIS_LOOKAHEAD};
  const InputManifest inputs = stored_manifest(result.provenance());
  const std::string* hash = find_input(inputs, "scenario '" + name + "'");
  if (hash == nullptr) {
    if (given.empty())
      throw FileError("scenario '" + name +
                      "': the result records no content hash for it (written "
                      "before bis kept them), so the file it ran on cannot be "
                      "found; pass --scenarios=DIR holding that file");
    for (auto& s : load_scenarios(given, rules))
      if (s.scenario.name() == name) return std::move(s);
    throw FileError(given.string() + ": no scenario named '" + name + "'");
  }
  std::error_code ec;
  std::vector<std::filesystem::path> places;
  if (!given.empty()) {
    places.push_back(given);
  } else {
    for (const auto& e : std::filesystem::directory_iterator(bundled, ec))
      if (e.is_directory(ec)) places.push_back(e.path());
    std::sort(places.begin(), places.end());
  }
  std::string same_name;  // a file of that name with other content
  for (const auto& place : places) {
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(place, ec)) {
      for (const auto& e : std::filesystem::directory_iterator(place, ec))
        if (e.is_regular_file(ec) && has_scenario_extension(e.path()))
          files.push_back(e.path());
      std::sort(files.begin(), files.end());
    } else {
      files.push_back(place);
    }
    for (const auto& f : files) {
      if (content_hash(f) != *hash) {
        if (same_name.empty() && f.stem() == name) same_name = f.string();
        continue;
      }
      for (auto& s : load_scenarios(f, rules))
        if (s.scenario.name() == name) return std::move(s);
    }
  }
  std::string where = given.string();
  if (given.empty()) {
    for (const auto& p : places)
      where += (where.empty() ? "" : ", ") + p.filename().string();
    where = "the bundled sets (" + where + ")";
  }
  throw FileError("scenario '" + name + "' (" + *hash +
                  "): no file with the content it was run on in " + where +
                  (same_name.empty()
                       ? std::string()
                       : "; " + same_name + " has its name but other content") +
                  " (pass --scenarios=DIR holding the file it was run on)");
}

bis::v1::Episode resimulate(const bis::v1::ResultFile& result,
                            int configuration, const LoadedScenario& scenario,
                            const PluginRegistry& registry) {
  RunPlan plan;
  plan.configs.push_back(
      config_spec(result.configurations(configuration), registry));
  plan.scenarios.push_back(scenario);
  bis::v1::Options options = result.options();
  options.set_trace(true);
  set_options(&plan, options);
  if (needs_human_agents(plan)) plan.human = human_agent(registry, options);
  plan.experiment = result.experiment();
  bis::v1::ResultFile one = execute(plan, 1, nullptr);
  bis::v1::Episode episode = std::move(*one.mutable_episodes(0));
  episode.set_configuration(static_cast<uint32_t>(configuration));
  return episode;
}

const bis::v1::Episode* find_episode(const bis::v1::ResultFile& result,
                                     int configuration,
                                     const std::string& scenario) {
  for (const auto& e : result.episodes())
    if (static_cast<int>(e.configuration()) == configuration &&
        e.scenario() == scenario)
      return &e;
  return nullptr;
}

double controller_d_min(const ConfigSpec& config, double length_scale) {
  for (const auto& p : config.controller_params.entries())
    if (p.name == "d_min") return p.value;
  const auto& info = *config.controller->info;
  const double s = length_scale == 0 ? 1.0 : length_scale;
  for (uint32_t i = 0; i < info.param_count; ++i)
    if (std::string(info.params[i].name) == "d_min")
      return s == 1.0 ? info.params[i].default_value
                      : info.params[i].default_value * s;
  return 0;
}

int representative_configuration(const MethodAnalysis& method) {
  if (method.hybrid.value) return method.hybrid.configuration;
  if (!method.frontier.empty()) return method.frontier.back().configuration;
  if (!method.points.empty()) return method.points.front().configuration;
  return -1;
}

const MethodUncertainty* find_method(const ModelUncertainty& model,
                                     const std::string& method) {
  for (const auto& m : model.methods)
    if (m.method == method) return &m;
  return nullptr;
}

ReportData collect_report_data(const bis::v1::ResultFile& result,
                               const ReportSelection& selection,
                               const PluginRegistry& registry) {
  ReportData data;
  data.robots = analyze_results(result);
  data.labels = short_labels(result);
  // Once here, so the page only draws; models matched by name, as the
  // leaderboard's tracks do.
  data.uncertainty_options = selection.uncertainty;
  const std::vector<ModelSamples> samples = model_samples(result);
  const bool baselines = declares_baselines(result);
  for (const auto& r : data.robots) {
    const ModelSamples* found = nullptr;
    for (const auto& s : samples)
      if (s.robot == r.robot) found = &s;
    data.uncertainty.push_back(
        found ? analyze_uncertainty(*found, selection.uncertainty)
              : ModelUncertainty{});
    if (baselines)
      data.equal_safety.push_back(
          model_equal_safety(result, r.robot, found, selection.uncertainty));
  }
  double dt = 0.05;  // the bundled scenarios' frame period
  try {
    trace_episodes(result, selection, registry, &data, &dt);
  } catch (const std::exception& e) {
    if (!selection.best_effort) throw;
    data.episodes.clear();
    data.notes.push_back(std::string("No trajectory figures: ") + e.what());
  }
  try {
    phase_fields(result, registry, dt, &data);
  } catch (const std::exception& e) {
    if (!selection.best_effort) throw;
    data.phases.clear();
    data.notes.push_back(std::string("No phase graphs: ") + e.what());
  }
  return data;
}

PhaseField phase_field(const ConfigSpec& config, double dt, double d_max,
                       double rate_max, int d_count, int rate_count) {
  PhaseField field;
  SimAgent robot(*config.robot, config.robot_params, dt);
  const int nx = robot.state_dim(), nu = robot.control_dim();
  const int dim = static_cast<int>(robot.model().description().workspace_dim);
  if (nx != 2 * dim || nu != dim)
    throw AnalysisError("phase graph: robot '" +
                        std::string(config.robot->name()) +
                        "' is not a ball model (state (p, v), control a)");
  for (int i = 0; i < d_count; ++i)
    field.d.push_back(d_max * (i + 0.5) / d_count);
  for (int j = 0; j < rate_count; ++j)
    field.d_dot.push_back(-rate_max + 2 * rate_max * (j + 0.5) / rate_count);
  field.u_max = std::max(robot.u_max().cwiseAbs().maxCoeff(),
                         robot.u_min().cwiseAbs().maxCoeff());
  PairRecord pair;
  VecN f, u0 = VecN::Zero(nu), u(nu), lg(nu);
  MatN g, metric;
  for (const double rate : field.d_dot) {
    for (const double d : field.d) {
      VecN x = VecN::Zero(nx);
      x[0] = d;
      x[dim] = rate;
      robot.measure_pair(x, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), &pair);
      robot.dynamics(x, &f, &g);
      bis_control_input in{};
      in.struct_size = sizeof(bis_control_input);
      in.state_dim = static_cast<uint32_t>(nx);
      in.control_dim = static_cast<uint32_t>(nu);
      in.dt = dt;
      in.x = x.data();
      in.u0 = u0.data();
      in.f = f.data();
      in.g = g.data();
      in.u_min = robot.u_min().data();
      in.u_max = robot.u_max().data();
      in.pair_count = 1;
      in.pairs = &pair.pair;
      in.length_scale = 1.0;  // the field is drawn in the paper's lengths
      // As prepare_call does: the model's metric at x, or none.
      in.metric = nullptr;
      if (robot.has_control_metric()) {
        robot.control_metric(x, &metric);
        in.metric = metric.data();
      }
      bis_control_output out{};
      out.struct_size = sizeof(bis_control_output);
      out.u = u.data();
      out.lg_phi = lg.data();
      // A fresh instance per cell: a controller may keep state between
      // frames, and each cell is a first frame.
      Controller controller(*config.controller, config.controller_params);
      controller.compute_control(in, out);
      const Vec3 e =
          (Vec3(pair.pair.robot_point) - Vec3(pair.pair.obstacle_point))
              .normalized();
      double c = 0;
      for (int k = 0; k < dim; ++k) c += (u[k] - u0[k]) * e[k];
      field.correction.push_back(c);
    }
  }
  return field;
}

}  // namespace bis::host
