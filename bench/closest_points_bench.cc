// Closest-point queries per robot model: FCL (the reference) and the closed
// forms the host uses for spheres and capsules, for one obstacle centre
// against all of the model's bodies at its initial state.
#include <benchmark/benchmark.h>

#include <random>
#include <string>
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
                    ClosestPointMethod method) {
  RobotModel model(registry().get(robot, BIS_KIND_ROBOT), ParamSet());
  const auto n = model.description().body_count;
  std::vector<bis_body> bodies(n);
  std::vector<bis_segment> poses(n);
  std::vector<double> x(model.state_dim());
  model.initial_state(x.data());
  model.bodies(bodies.data());
  model.body_poses(x.data(), poses.data());
  const ClosestPointQuery query(bodies, poses, 0.0, method);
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
  for (const char* robot :
       {"ball2d", "ball3d", "unicycle", "scara", "arm4dof"}) {
    benchmark::RegisterBenchmark(
        (std::string("closest_points/") + robot + "/fcl").c_str(),
        [r = std::string(robot)](benchmark::State& s) {
          closest_points(s, r, ClosestPointMethod::kFcl);
        });
    benchmark::RegisterBenchmark(
        (std::string("closest_points/") + robot + "/closed_form").c_str(),
        [r = std::string(robot)](benchmark::State& s) {
          closest_points(s, r, ClosestPointMethod::kClosedForm);
        });
  }
  return 0;
}();

}  // namespace
}  // namespace bis::host

BENCHMARK_MAIN();
