// Closest-point queries per robot model: FCL (the reference) and the closed
// forms the host uses, for one obstacle centre against all of the model's
// bodies at its initial state. closest_points/<robot>/<method> is the legacy
// sphere of radius 0 (the human); .../<method>/capsule and .../box are the
// obstacle shapes (a vertical pillar and a turned box, as the generator
// draws them).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <utility>
#include <vector>

#include "geometry/closest_points.h"
#include "loader/instances.h"
#include "loader/plugin_registry.h"

namespace bis::host {
namespace {

PluginRegistry& registry() {
  static PluginRegistry r = load_plugins("");
  return r;
}

void closest_points(benchmark::State& state, const std::string& robot,
                    ClosestPointMethod method, const ObstacleShape& shape) {
  RobotModel model(registry().get(robot, BIS_KIND_ROBOT), ParamSet());
  const auto n = model.description().body_count;
  std::vector<bis_body> bodies(n);
  std::vector<bis_segment> poses(n);
  std::vector<double> x(model.state_dim());
  model.initial_state(x.data());
  model.bodies(bodies.data());
  model.body_poses(x.data(), poses.data());
  const ClosestPointQuery query(bodies, poses, shape, method);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  std::vector<Eigen::Vector3d> centers(64);
  const bool planar = model.description().workspace_dim == 2;
  for (auto& c : centers)
    c = Eigen::Vector3d(u(rng), u(rng), planar ? 0 : u(rng));
  size_t i = 0;
  for (auto _ : state) {
    const ClosestPoints cp = query.query(poses.data(), centers[i++ & 63]);
    benchmark::DoNotOptimize(cp);
  }
  state.SetItemsProcessed(state.iterations());
}

const int registered = [] {
  const std::pair<const char*, ClosestPointMethod> methods[] = {
      {"fcl", ClosestPointMethod::kFcl},
      {"closed_form", ClosestPointMethod::kClosedForm}};
  const std::pair<const char*, ObstacleShape> shapes[] = {
      {"", ObstacleShape::sphere(0.0)},
      {"/capsule", ObstacleShape::capsule(0.3, Eigen::Vector3d(0, 0, 1.0))},
      {"/box", ObstacleShape::box(Eigen::Vector3d(0.4, 0.25, 1.0), 0.5)}};
  for (const auto& [shape_name, shape] : shapes) {
    for (const char* robot :
         {"ball2d", "ball3d", "unicycle", "scara", "arm4dof"}) {
      for (const auto& [method_name, method] : methods) {
        benchmark::RegisterBenchmark(
            (std::string("closest_points/") + robot + "/" + method_name +
             shape_name)
                .c_str(),
            [r = std::string(robot), m = method,
             o = shape](benchmark::State& s) { closest_points(s, r, m, o); });
      }
    }
  }
  return 0;
}();

}  // namespace
}  // namespace bis::host

BENCHMARK_MAIN();
