// bis kernel: the discriminating kernel of a planar double-integrator robot
// against a speed-bounded kinematic human (docs/certificates.md, "Ground
// truth"), written with its grid.
#include <gflags/gflags.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "bis/certificate.pb.h"
#include "certify/viability_kernel.h"
#include "command.h"
#include "io/proto_io.h"
#include "io/safe_file.h"
#include "loader/instances.h"
#include "loader/plugin_registry.h"
#include "results/provenance.h"
#include "scenario/scenario_set.h"
#include "single_configuration.h"

DECLARE_string(plugins);
DECLARE_string(out);
DECLARE_bool(force);
DECLARE_int32(jobs);
DECLARE_double(human_speed);
DEFINE_uint32(points, 41, "bis kernel: grid points per axis (odd, 5 to 81)");
DEFINE_double(step, 0.1, "bis kernel: the game's time step (s)");
DEFINE_double(horizon, 3.0,
              "bis kernel: survive this long (s); 0: iterate until settled");
DEFINE_double(extent, 6.0,
              "bis kernel: relative positions over [-extent, extent] (m at "
              "length_scale 1)");
DEFINE_double(human_radius, 0.0, "bis kernel: the human's sphere (m)");

namespace bis::tools {
namespace {

// The model's bounds when it is a planar double integrator (x = (p, v),
// f = (v, 0), g = (0, I), one sphere, a symmetric box with the same bound
// on every axis), checked at a few states; throws naming what differs.
host::KernelProblem double_integrator_bounds(host::RobotModel& model) {
  const auto& d = model.description();
  const std::string name(model.plugin().name());
  auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("--robot=" + name +
                                ": bis kernel needs a planar double "
                                "integrator (ball2d's model); " +
                                why);
  };
  if (d.workspace_dim != 2 || d.state_dim != 4 || d.control_dim != 2 ||
      d.body_count != 1)
    refuse("it has " + std::to_string(d.state_dim) + " states, " +
           std::to_string(d.control_dim) + " controls, " +
           std::to_string(d.body_count) + " bodies, workspace dimension " +
           std::to_string(d.workspace_dim));
  double x_min[4], x_max[4], u_min[2], u_max[2];
  model.limits(x_min, x_max, u_min, u_max);
  host::KernelProblem p;
  p.axes = 2;
  p.robot_acceleration = u_max[0];
  p.robot_speed = x_max[2];
  if (u_max[1] != u_max[0] || u_min[0] != -u_max[0] || u_min[1] != -u_max[1] ||
      x_max[3] != x_max[2] || x_min[2] != -x_max[2] || x_min[3] != -x_max[3] ||
      !std::isfinite(p.robot_acceleration) || !std::isfinite(p.robot_speed))
    refuse(
        "its control and speed limits are not one symmetric bound per "
        "axis");
  for (const double x0 : {-1.0, 0.3, 2.0}) {
    const double x[4] = {x0, -x0, 0.5 * p.robot_speed, -0.25 * p.robot_speed};
    double f[4], g[8];
    model.dynamics(x, f, g);
    const double want_f[4] = {x[2], x[3], 0, 0};
    const double want_g[8] = {0, 0, 1, 0, 0, 0, 0, 1};  // column-major
    for (int i = 0; i < 4; ++i)
      if (std::abs(f[i] - want_f[i]) > 1e-12) refuse("f is not (v, 0)");
    for (int i = 0; i < 8; ++i)
      if (std::abs(g[i] - want_g[i]) > 1e-12) refuse("g is not (0, I)");
  }
  return p;
}

}  // namespace

int run_kernel(const std::vector<std::string>& raw_args) {
  std::vector<std::string> args = raw_args;
  const RepeatedFlags flags = take_repeated_flags(&args);
  if (!args.empty()) {
    std::fprintf(stderr, "bis kernel: unexpected argument '%s'\n",
                 args[0].c_str());
    return kExitUsage;
  }
  const auto t0 = std::chrono::steady_clock::now();
  bis::v1::ViabilityKernelFile file;
  try {
    if (FLAGS_out.empty())
      throw std::invalid_argument("--out: expected the kernel's file");
    if (!flags.params.empty() || !flags.human_params.empty() ||
        !flags.disturbances.empty())
      throw std::invalid_argument(
          "--param, --human_param and --disturbance: not for bis kernel (it "
          "reads only the robot)");
    std::error_code ec;
    if (!FLAGS_force &&
        std::filesystem::exists(std::filesystem::symlink_status(FLAGS_out, ec)))
      throw host::FileError(FLAGS_out +
                            ": already exists (pass --force to replace it)");
    auto registry = host::load_plugins(FLAGS_plugins);
    const host::RunPlan plan =
        single_configuration_plan(registry, flags, false);
    const host::ConfigSpec& config = plan.configs[0];
    const bis::v1::Scenario& world = plan.scenarios[0].scenario;
    const double scale = world.length_scale() == 0 ? 1.0 : world.length_scale();
    host::RobotModel model(*config.robot, config.robot_params);
    host::KernelProblem p = double_integrator_bounds(model);
    bis_body body{};
    model.bodies(&body);
    if (!(FLAGS_human_radius >= 0 && FLAGS_human_radius <= 100))
      throw std::invalid_argument("--human_radius: expected 0 to 100 (m)");
    if (!(FLAGS_human_speed >= 0 && FLAGS_human_speed <= 1000))
      throw std::invalid_argument("--human_speed: expected 0 to 1000 (m/s)");
    if (!(FLAGS_extent > 0 && FLAGS_extent <= 1000))
      throw std::invalid_argument("--extent: expected a number in (0, 1000]");
    // The benchmark's collision distance (1 m at scale 1) between surfaces.
    p.collision_distance = 1.0 * scale + body.radius + FLAGS_human_radius;
    p.human_speed = FLAGS_human_speed * scale;
    p.step = FLAGS_step;
    p.horizon = FLAGS_horizon;
    p.extent = FLAGS_extent * scale;
    p.points = static_cast<int>(std::min<uint32_t>(FLAGS_points, 100000));
    host::check_problem(p);
    const host::ViabilityKernel k =
        host::solve_viability_kernel(p, jobs_or_cores(FLAGS_jobs));
    file.set_schema_version(1);
    *file.mutable_configuration() =
        host::result_skeleton(plan).configurations(0);
    file.set_axes(p.axes);
    file.set_robot_acceleration(p.robot_acceleration);
    file.set_robot_speed(p.robot_speed);
    file.set_human_speed(p.human_speed);
    file.set_collision_distance(p.collision_distance);
    file.set_step(p.step);
    file.set_extent(p.extent);
    file.set_points(p.points);
    file.set_horizon(p.horizon);
    *file.mutable_values() = {k.values().begin(), k.values().end()};
    file.set_iterations(k.iterations());
    file.set_converged(k.converged());
    file.set_kernel_fraction(k.kernel_fraction());
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count();
    host::fill_provenance(
        file.mutable_provenance(),
        host::plugins_used(registry, host::result_skeleton(plan), plan.human),
        jobs_or_cores(FLAGS_jobs), command_line(), wall);
    host::write_proto(FLAGS_out, file, FLAGS_force);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis kernel: %s\n", e.what());
    return kExitUsage;
  }
  std::printf(
      "kernel of %s against a human at %s m/s: %u^4 points, %u steps of %s "
      "s%s; %.4f of the grid is viable; written to %s in %.2f s\n",
      file.configuration().id().c_str(),
      host::format_value(file.human_speed()).c_str(), file.points(),
      file.iterations(), host::format_value(file.step()).c_str(),
      file.converged() ? "" : " (not settled)", file.kernel_fraction(),
      FLAGS_out.c_str(), file.provenance().wall_seconds());
  return kExitOk;
}

}  // namespace bis::tools
