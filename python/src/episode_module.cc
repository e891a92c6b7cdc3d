// bis.Episode's C++ side: one episode stepped from Python with the
// Gymnasium conventions, through the host's own EpisodeStepper (prepare()
// gives the controller's input, apply(u) runs the rest of the frame).
#include <dlfcn.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "module.h"
#include "run/run_plan.h"
#include "scenario/scenario_set.h"
#include "sim/episode.h"

namespace py = pybind11;

namespace bis::python {
namespace {

namespace fs = std::filesystem;

// The bundled plugins, found from this module's file: build/python/bis
// (build tree) or lib/python3/dist-packages/bis (installed) beside lib/bis.
fs::path plugin_dir() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&plugin_dir), &info) == 0 ||
      info.dli_fname == nullptr)
    throw std::runtime_error("bis: cannot locate the _bis module's file");
  const fs::path here = fs::path(info.dli_fname).parent_path();
  for (const fs::path& p : {here / ".." / ".." / "lib" / "bis" / "plugins",
                            here / ".." / ".." / ".." / "bis" / "plugins"}) {
    if (fs::is_directory(p)) return p.lexically_normal();
  }
  throw std::runtime_error("bis: no bundled plugins beside " + here.string() +
                           " (expected ../../lib/bis/plugins or "
                           "../../../bis/plugins)");
}

template <class E>
E choose(const std::string& value, const std::string& field,
         std::initializer_list<std::pair<const char*, E>> names) {
  std::string list;
  for (const auto& [n, e] : names) {
    if (value == n) return e;
    list += (list.empty() ? "" : ", ") + std::string(n);
  }
  throw std::invalid_argument(field + ": expected " + list + ", got '" + value +
                              "'");
}

py::array_t<double> copy(const double* p, size_t n) {
  py::array_t<double> a(static_cast<py::ssize_t>(n));
  std::copy(p, p + n, a.mutable_data());
  return a;
}
// Column-major rows x cols into a C-ordered array.
py::array_t<double> copy(const double* p, size_t rows, size_t cols) {
  py::array_t<double> a(
      {static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  auto m = a.mutable_unchecked<2>();
  for (size_t c = 0; c < cols; ++c)
    for (size_t r = 0; r < rows; ++r)
      m(static_cast<py::ssize_t>(r), static_cast<py::ssize_t>(c)) =
          p[c * rows + r];
  return a;
}

py::dict observation(const bis_control_input& in, int frame) {
  const size_t nx = in.state_dim, nu = in.control_dim;
  py::dict o;
  o["frame"] = frame;
  o["dt"] = in.dt;
  o["x"] = copy(in.x, nx);
  o["u0"] = copy(in.u0, nu);
  o["f"] = copy(in.f, nx);
  o["g"] = copy(in.g, nx, nu);
  o["u_min"] = copy(in.u_min, nu);
  o["u_max"] = copy(in.u_max, nu);
  o["metric"] = in.metric != nullptr ? py::object(copy(in.metric, nu, nu))
                                     : py::object(py::none());
  py::list pairs;
  for (uint32_t i = 0; i < in.pair_count; ++i) {
    const bis_obstacle_pair& p = in.pairs[i];
    py::dict d;
    d["distance"] = p.distance;
    d["distance_rate"] = p.distance_rate;
    d["robot_point"] = copy(p.robot_point, 3);
    d["robot_point_velocity"] = copy(p.robot_point_velocity, 3);
    d["obstacle_point"] = copy(p.obstacle_point, 3);
    d["obstacle_point_velocity"] = copy(p.obstacle_point_velocity, 3);
    d["obstacle_point_acceleration"] = copy(p.obstacle_point_acceleration, 3);
    d["body"] = p.body;
    d["jacobian"] = copy(p.jacobian, 6, nx);
    d["obstacle_state"] = copy(p.obstacle_state, p.obstacle_state_dim);
    pairs.append(d);
  }
  o["pairs"] = pairs;
  return o;
}

py::dict metrics_dict(const bis::v1::Metrics& m) {
  py::dict d;
  const auto* desc = m.GetDescriptor();
  const auto* refl = m.GetReflection();
  for (int i = 0; i < desc->field_count(); ++i) {
    const auto* f = desc->field(i);
    if (f->is_repeated()) continue;
    if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE)
      d[py::str(f->name())] = refl->GetDouble(m, f);
  }
  return d;
}

class Episode {
 public:
  Episode(const std::string& robot, const std::string& scenario,
          const std::map<std::string, std::string>& robot_params,
          const std::string& estimation, const std::string& safety_score,
          const std::string& human, int scenario_index, int replication,
          double collision_penalty, bool trace)
      : penalty_(collision_penalty) {
    // The libraries' configuration as the bis command's defaults give it:
    // BIS_URDF's robot descriptions, ROS_PACKAGE_PATH's packages.
    host::LibraryConfig libraries;
    for (const auto& [key, env] :
         {std::pair{BIS_CONFIG_URDF, "BIS_URDF"},
          std::pair{BIS_CONFIG_PACKAGE_PATH, "ROS_PACKAGE_PATH"}})
      if (const char* v = std::getenv(env)) libraries.emplace_back(key, v);
    registry_.load_directory(plugin_dir(), libraries);
    bis::v1::Options options;
    options.set_estimation(choose<bis::v1::Options::Estimation>(
        estimation, "estimation",
        {{"kalman", bis::v1::Options::KALMAN},
         {"ground_truth", bis::v1::Options::GROUND_TRUTH}}));
    options.set_safety_score(choose<bis::v1::Options::SafetyScore>(
        safety_score, "safety_score",
        {{"bis", bis::v1::Options::BIS}, {"paper", bis::v1::Options::PAPER}}));
    options.set_human_mode(choose<bis::v1::Options::HumanMode>(
        human, "human",
        {{"passive", bis::v1::Options::PASSIVE},
         {"interactive", bis::v1::Options::INTERACTIVE}}));
    options.set_trace(trace);
    host::set_options(&plan_, options);
    host::ConfigSpec config;
    config.robot = &registry_.get(robot, BIS_KIND_ROBOT);
    // The pass-through controller: the control comes from Python.
    config.controller = &registry_.get("none", BIS_KIND_CONTROLLER);
    std::vector<std::pair<std::string, std::string>> given(robot_params.begin(),
                                                           robot_params.end());
    config.robot_params =
        host::resolve_params(*config.robot, given, "robot_params");
    plan_.configs.push_back(config);
    plan_.scenarios = host::load_scenarios(
        scenario, {.default_interactive = plan_.options.interactive,
                   .lookahead = plan_.options.bis_lookahead});
    if (scenario_index < 0 ||
        scenario_index >= static_cast<int>(plan_.scenarios.size()))
      throw std::invalid_argument(
          "scenario_index: " + std::to_string(scenario_index) +
          " is out of range (" + std::to_string(plan_.scenarios.size()) +
          " scenarios in " + scenario + ")");
    if (replication < 0)
      throw std::invalid_argument("replication: expected >= 0");
    if (host::needs_human_agents(plan_))
      plan_.human = host::default_human(registry_);
    plan_.replications = replication + 1;
    plan_.experiment = "python";
    request_ = host::episode_request(
        plan_, static_cast<size_t>(scenario_index) * plan_.replications +
                   static_cast<size_t>(replication));
  }

  py::tuple reset(std::optional<uint64_t> seed) {
    stepper_.reset();
    episode_ = std::make_unique<bis::v1::Episode>();
    run_request_ = request_;
    if (seed) run_request_.seed = *seed;
    episode_->set_seed(run_request_.seed);
    stepper_ =
        std::make_unique<host::EpisodeStepper>(run_request_, episode_.get());
    goals_ = collision_frames_ = 0;
    done_ = false;
    const bis_control_input& in = stepper_->prepare();
    return py::make_tuple(observation(in, stepper_->frame()), info());
  }

  py::tuple step(
      const py::array_t<double, py::array::c_style | py::array::forcecast>& u) {
    if (!stepper_ || done_)
      throw std::invalid_argument("step: call reset() first (the episode " +
                                  std::string(done_ ? "is over"
                                                    : "has not "
                                                      "started") +
                                  ")");
    const size_t nu = stepper_->last_control().input->control_dim;
    if (u.ndim() != 1 || static_cast<size_t>(u.shape(0)) != nu)
      throw std::invalid_argument("step: u: expected " + std::to_string(nu) +
                                  " values");
    for (py::ssize_t i = 0; i < u.shape(0); ++i)
      if (!std::isfinite(u.data()[i]))
        throw std::invalid_argument("step: u: not finite");
    stepper_->apply(u.data());
    done_ = stepper_->done();
    py::object obs = py::none();
    if (!done_) {
      obs = observation(stepper_->prepare(), stepper_->frame());
    } else {
      stepper_->finish();
    }
    bis::v1::Metrics m;
    stepper_->metrics_so_far(&m);
    const double reward = (m.robot_goals() - goals_) -
                          penalty_ * (m.collision_frames() - collision_frames_);
    goals_ = m.robot_goals();
    collision_frames_ = m.collision_frames();
    return py::make_tuple(obs, reward, done_, false, info());
  }

  int frame_count() const {
    return static_cast<int>(request_.scenario->frame_count());
  }
  uint64_t default_seed() const { return request_.seed; }

 private:
  py::dict info() const {
    py::dict d;
    d["frame"] = stepper_->frame();
    d["seed"] = run_request_.seed;
    bis::v1::Metrics m;
    stepper_->metrics_so_far(&m);
    d["metrics"] = metrics_dict(m);
    return d;
  }

  host::PluginRegistry registry_;
  host::RunPlan plan_;
  host::EpisodeRequest request_, run_request_;
  std::unique_ptr<bis::v1::Episode> episode_;
  std::unique_ptr<host::EpisodeStepper> stepper_;
  double penalty_;
  double goals_ = 0, collision_frames_ = 0;
  bool done_ = false;
};

}  // namespace

void bind_episode(py::module_& m) {
  py::class_<Episode>(m, "Episode")
      .def(py::init<const std::string&, const std::string&,
                    const std::map<std::string, std::string>&,
                    const std::string&, const std::string&, const std::string&,
                    int, int, double, bool>(),
           py::arg("robot"), py::arg("scenario"), py::arg("robot_params"),
           py::arg("estimation"), py::arg("safety_score"), py::arg("human"),
           py::arg("scenario_index"), py::arg("replication"),
           py::arg("collision_penalty"), py::arg("trace"))
      .def("reset", &Episode::reset, py::arg("seed") = py::none())
      .def("step", &Episode::step, py::arg("u"))
      .def_property_readonly("frame_count", &Episode::frame_count)
      .def_property_readonly("default_seed", &Episode::default_seed);
}

}  // namespace bis::python
