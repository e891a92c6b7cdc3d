// bis certify: is one configuration's safety constraint feasible wherever
// it is enforced, against every human inside a bound? (docs/certificates.md)
#include <gflags/gflags.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "certify/certify.h"
#include "command.h"
#include "experiment/experiment_plan.h"
#include "io/proto_io.h"
#include "io/safe_file.h"
#include "loader/content_hash.h"
#include "loader/plugin_registry.h"
#include "results/fingerprint.h"
#include "results/provenance.h"
#include "single_configuration.h"

DECLARE_string(plugins);
DECLARE_string(out);
DECLARE_bool(force);
DECLARE_uint64(seed);
DECLARE_string(experiment);
DEFINE_uint32(samples, 100000,
              "bis certify: states drawn uniformly from the domain");
DEFINE_double(delta, 1e-3,
              "bis certify: 1 - confidence of a 'not falsified' verdict's "
              "bound on the infeasible share");
DEFINE_double(human_speed, 2.0,
              "bis certify, bis kernel: the human's speed bound per axis (m/s "
              "at length_scale 1; the plausibility envelope's)");
DEFINE_double(human_acceleration, 4.0,
              "bis certify: the human's acceleration bound per axis (m/s^2 "
              "at length_scale 1; the plausibility envelope's)");
DEFINE_double(max_distance, 6.0,
              "bis certify: the human's surface within this distance (m at "
              "length_scale 1) of the robot's surface ...");
DEFINE_double(min_distance, 1.0,
              "bis certify: ... and not nearer than this (m at length_scale "
              "1; the benchmark's collision distance)");
DEFINE_double(workspace_half_width, 5.0,
              "bis certify: half range (m at length_scale 1) about the "
              "model's initial state of a state without limits");
DEFINE_string(bound_search, "",
              "bis certify: also find the largest factor of the human's "
              "speed, acceleration or both bounds at which the verdict is "
              "'not falsified'");
DEFINE_string(kernel, "",
              "bis certify: a bis kernel file of the same robot: also "
              "compare each index's safe set with that viable set");
DEFINE_uint32(refine_starts, 32, "bis certify: worst samples refined locally");
DEFINE_uint32(refine_evaluations, 2000,
              "bis certify: evaluations per local refinement");
DEFINE_uint32(counterexamples, 3,
              "bis certify: counterexample scenarios written at most");

namespace bis::tools {
namespace {

void print_certificate(const bis::v1::CertificateResult& r) {
  std::printf("%s: %s\n", r.configuration().id().c_str(),
              host::verdict_name(r.verdict()).c_str());
  std::printf("  %s\n", r.reason().c_str());
  std::printf(
      "  human |v_i| <= %s m/s, |a_i| <= %s m/s^2, radius %s m; frame %s s\n",
      host::format_value(r.human().speed()).c_str(),
      host::format_value(r.human().acceleration()).c_str(),
      host::format_value(r.human().radius()).c_str(),
      host::format_value(r.frame_period()).c_str());
  if (r.has_kernel()) {
    const auto& k = r.kernel();
    std::printf(
        "  against the kernel (%u states): of those it calls safe %.3f "
        "cannot be saved [%.3f, %.3f]; of the viable ones it excludes %.3f "
        "[%.3f, %.3f]\n",
        k.states(), k.unsaveable_share(), k.unsaveable_low(),
        k.unsaveable_high(), k.excluded_share(), k.excluded_low(),
        k.excluded_high());
  }
  if (r.verdict() == bis::v1::CertificateResult::NOT_APPLICABLE ||
      r.verdict() == bis::v1::CertificateResult::NEVER_ENFORCED)
    return;
  std::printf(
      "  %u of %u sampled states enforce the constraint; %u infeasible "
      "(%.4f, 95%% interval %.4f to %.4f)\n",
      r.enforced_samples(), r.samples(), r.infeasible_samples(),
      r.infeasible_fraction(), r.infeasible_fraction_low(),
      r.infeasible_fraction_high());
  std::printf("  worst violation of phi_dot <= xi: %s (at distance %s m)\n",
              host::format_value(r.worst_violation()).c_str(),
              host::format_value(r.worst().distance()).c_str());
  if (r.verdict() == bis::v1::CertificateResult::NOT_FALSIFIED)
    std::printf(
        "  with confidence 1 - %s, infeasible states are under %s of the "
        "enforced ones (sampling, not a proof)\n",
        host::format_value(r.delta()).c_str(),
        host::format_value(r.epsilon()).c_str());
  if (!r.bound_search().empty()) {
    if (r.bound_factor() < 0)
      std::printf(
          "  falsified at every scale of the human's %s bound, even 0 (a "
          "human at rest)\n",
          r.bound_search().c_str());
    else
      std::printf(
          "  not falsified up to %s x the human's %s bound (|v_i| <= %s m/s, "
          "|a_i| <= %s m/s^2)\n",
          host::format_value(r.bound_factor()).c_str(),
          r.bound_search().c_str(),
          host::format_value(
              r.human().speed() *
              (r.bound_search() == "acceleration" ? 1.0 : r.bound_factor()))
              .c_str(),
          host::format_value(
              r.human().acceleration() *
              (r.bound_search() == "speed" ? 1.0 : r.bound_factor()))
              .c_str());
  }
  for (const auto& c : r.counterexamples())
    std::printf("  counterexample %s (violation %s): %s\n",
                c.scenario().c_str(), host::format_value(c.violation()).c_str(),
                c.reproduce().c_str());
}

}  // namespace

int run_certify(const std::vector<std::string>& raw_args) {
  std::vector<std::string> args = raw_args;
  const RepeatedFlags flags = take_repeated_flags(&args);
  if (!args.empty()) {
    std::fprintf(stderr, "bis certify: unexpected argument '%s'\n",
                 args[0].c_str());
    return kExitUsage;
  }
  const auto t0 = std::chrono::steady_clock::now();
  bis::v1::CertificateSet set;
  std::filesystem::path file;
  try {
    if (FLAGS_out.empty())
      throw std::invalid_argument("--out: expected the result's folder");
    if (!flags.human_params.empty() || !flags.disturbances.empty())
      throw std::invalid_argument(
          "--human_param and --disturbance: not for bis certify (the human "
          "is every one inside the bound; the model is the undisturbed one)");
    if (!FLAGS_experiment.empty() &&
        (!flags.params.empty() || !flags.robot_params.empty()))
      throw std::invalid_argument(
          "--param and --robot_param: not with --experiment (its grids give "
          "them)");
    host::CertifySettings settings;
    settings.samples = FLAGS_samples;
    settings.seed = FLAGS_seed;
    settings.delta = FLAGS_delta;
    settings.human_speed = FLAGS_human_speed;
    settings.human_acceleration = FLAGS_human_acceleration;
    settings.max_distance = FLAGS_max_distance;
    settings.min_distance = FLAGS_min_distance;
    settings.workspace_half_width = FLAGS_workspace_half_width;
    settings.refine_starts = FLAGS_refine_starts;
    settings.refine_evaluations = FLAGS_refine_evaluations;
    settings.counterexamples = FLAGS_counterexamples;
    host::check_settings(settings);
    if (!FLAGS_bound_search.empty() && FLAGS_bound_search != "speed" &&
        FLAGS_bound_search != "acceleration" && FLAGS_bound_search != "both")
      throw std::invalid_argument(
          "--bound_search: expected speed, acceleration or both, got '" +
          FLAGS_bound_search + "'");
    auto registry = host::load_plugins(FLAGS_plugins);
    const host::RunPlan plan =
        FLAGS_experiment.empty()
            ? single_configuration_plan(registry, flags, false)
            : host::load_experiment(FLAGS_experiment, registry);
    const std::filesystem::path out = FLAGS_out;
    file = out / "certificates.binpb";
    std::error_code ec;
    if (!FLAGS_force &&
        std::filesystem::exists(std::filesystem::symlink_status(file, ec)))
      throw host::FileError(file.string() +
                            ": already exists (pass --force to replace it)");
    bis::v1::ViabilityKernelFile kernel;
    if (!FLAGS_kernel.empty()) {
      if (!host::is_plain_file(FLAGS_kernel))
        throw host::FileError(FLAGS_kernel +
                              ": --kernel: expected a bis kernel file");
      host::read_proto(FLAGS_kernel, &kernel);
      if (kernel.schema_version() != 1)
        throw host::FileError(FLAGS_kernel +
                              ": schema_version: expected 1, got " +
                              std::to_string(kernel.schema_version()));
    }
    std::filesystem::create_directories(out / "counterexamples");
    set.set_schema_version(1);
    set.set_experiment(FLAGS_experiment);
    const bool several = plan.configs.size() > 1;
    for (size_t c = 0; c < plan.configs.size(); ++c) {
      host::RunPlan one = plan;
      one.configs = {plan.configs[c]};
      bis::v1::CertificateResult& r = *set.add_certificates();
      r = host::certify(
          one, settings, out, FLAGS_force,
          several ? "c" + std::to_string(c) + "_" : std::string());
      if (!FLAGS_kernel.empty())
        *r.mutable_kernel() =
            host::compare_with_kernel(one, settings, kernel, FLAGS_kernel);
      if (!FLAGS_bound_search.empty()) {
        r.set_bound_search(FLAGS_bound_search);
        r.set_bound_factor(
            host::largest_unfalsified_bound(one, settings, FLAGS_bound_search));
      }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count();
    host::fill_provenance(
        set.mutable_provenance(),
        host::plugins_used(registry, host::result_skeleton(plan), plan.human),
        1, command_line(), wall);
    host::InputManifest inputs = host::input_manifest(FLAGS_experiment, plan);
    // The kernel compared with shaped the result: its bytes are an input.
    if (!FLAGS_kernel.empty())
      inputs.push_back(
          {"kernel " + FLAGS_kernel, host::content_hash(FLAGS_kernel)});
    set.mutable_provenance()->set_input_fingerprint(
        host::fingerprint_of(inputs));
    host::store_manifest(inputs, set.mutable_provenance());
    host::write_proto(file, set, FLAGS_force);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis certify: %s\n", e.what());
    return kExitUsage;
  }
  bool infeasible = false;
  for (const auto& c : set.certificates()) {
    print_certificate(c);
    infeasible =
        infeasible || c.verdict() == bis::v1::CertificateResult::INFEASIBLE;
  }
  std::printf("%d certificate(s) written to %s in %.2f s\n",
              set.certificates_size(), file.c_str(),
              set.provenance().wall_seconds());
  return infeasible ? 1 : kExitOk;
}

}  // namespace bis::tools
