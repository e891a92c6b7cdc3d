#include "certify/certify.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <pagmo/algorithms/compass_search.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <stdexcept>
#include <vector>

#include "analysis/worst_case.h"
#include "certify/viability_kernel.h"
#include "falsify/falsification_run.h"
#include "falsify/search.h"
#include "io/proto_io.h"
#include "scenario/scenario_set.h"
#include "sim/random_stream.h"

namespace bis::host {
namespace {

constexpr uint32_t kCertificateFormatVersion = 1;
constexpr double kPi = std::numbers::pi;

// A state of robot and human as a point of a box, so that sampling and
// refinement search the same set: [x (n_x), t (the point along the chosen
// body's segment), the direction from it (an angle; in 3-D also its z),
// s (the gap to the robot's surface), v (per workspace axis)].
class StateSpace {
 public:
  StateSpace(FeasibilityProbe& probe, const CertifySettings& settings,
             double length_scale)
      : probe_(probe),
        nx_(probe.robot().state_dim()),
        dim_(probe.workspace_dim()) {
    SimAgent& robot = probe.robot();
    VecN x0(nx_);
    robot.model().initial_state(x0.data());
    const uint64_t angular = robot.model().description().angular_states;
    const double half = settings.workspace_half_width * length_scale;
    for (int i = 0; i < nx_; ++i) {
      double lo = robot.x_min()[i], hi = robot.x_max()[i];
      if ((angular >> i) & 1u) {
        lo = std::max(lo, -kPi);
        hi = std::min(hi, kPi);
      }
      if (!std::isfinite(lo)) lo = x0[i] - half;
      if (!std::isfinite(hi)) hi = x0[i] + half;
      lower_.push_back(lo);
      upper_.push_back(hi);
    }
    lower_.push_back(0.0);  // t
    upper_.push_back(1.0);
    lower_.push_back(-kPi);  // angle
    upper_.push_back(kPi);
    if (dim_ == 3) {
      lower_.push_back(-1.0);  // z of the direction
      upper_.push_back(1.0);
    }
    min_gap_ = settings.min_distance * length_scale;
    lower_.push_back(min_gap_);  // gap
    upper_.push_back(settings.max_distance * length_scale);
    const double speed = probe.bound().speed;
    for (int i = 0; i < dim_; ++i) {
      lower_.push_back(-speed);
      upper_.push_back(speed);
    }
    bodies_ = robot.bodies();
    poses_.resize(bodies_.size());
  }

  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  int bodies() const { return static_cast<int>(bodies_.size()); }
  int state_dim() const { return nx_; }
  /// Whether a state is in the domain: its measured gap (over every body)
  /// not below the least one sampled.
  bool in_domain(const Feasibility& f) const { return f.distance >= min_gap_; }

  // The robot state (projected onto the model's admissible set) and the
  // human's centre and velocity at z, measured from body `body`.
  void decode(const std::vector<double>& z, int body, VecN* x, Vec3* p,
              Vec3* v) {
    x->resize(nx_);
    for (int i = 0; i < nx_; ++i) (*x)[i] = z[i];
    probe_.robot().model().project_state(x->data());
    probe_.robot().model().body_poses(x->data(), poses_.data());
    int k = nx_;
    const double t = z[k++];
    const double angle = z[k++];
    const double w = dim_ == 3 ? z[k++] : 0.0;
    const double gap = z[k++];
    const bis_segment& seg = poses_[body];
    const Vec3 a(seg.a), b(seg.b);
    const Vec3 point = a + t * (b - a);
    const double r = std::sqrt(std::max(0.0, 1.0 - w * w));
    const Vec3 dir(r * std::cos(angle), r * std::sin(angle), w);
    *p = point + dir * (bodies_[body].radius + probe_.bound().radius + gap);
    *v = Vec3::Zero();
    for (int i = 0; i < dim_; ++i) (*v)[i] = z[k++];
    if (dim_ == 2) (*p)[2] = 0.0;
  }

  Feasibility evaluate(const std::vector<double>& z, int body, VecN* x, Vec3* p,
                       Vec3* v) {
    decode(z, body, x, p, v);
    return probe_.evaluate(*x, *p, *v);
  }

 private:
  FeasibilityProbe& probe_;
  int nx_, dim_;
  double min_gap_ = 0;
  std::vector<double> lower_, upper_;
  std::vector<bis_body> bodies_;
  std::vector<bis_segment> poses_;
};

// What refinement maximises: the violation where the constraint is
// enforced in the domain; elsewhere a floor below any violation found there.
constexpr double kNotEnforced = -1e12;

double objective(const StateSpace& space, const Feasibility& f) {
  return f.enforced && space.in_domain(f) ? f.violation : kNotEnforced;
}

// pagmo's problem (a copyable view of the space; pagmo minimises).
struct RefineProblem {
  StateSpace* space = nullptr;
  int body = 0;
  pagmo::vector_double fitness(const pagmo::vector_double& z) const {
    VecN x;
    Vec3 p, v;
    return {-objective(*space, space->evaluate(z, body, &x, &p, &v))};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {space->lower(), space->upper()};
  }
};

struct Candidate {
  std::vector<double> z;
  int body = 0;
  double value = kNotEnforced;
};

bis::v1::Vec3 to_proto(const Vec3& v) {
  bis::v1::Vec3 out;
  out.set_x(v[0]);
  out.set_y(v[1]);
  out.set_z(v[2]);
  return out;
}

Vec3 from_proto(const bis::v1::Vec3& v) { return Vec3(v.x(), v.y(), v.z()); }

bis::v1::FeasibilityCounterexample describe(StateSpace& space,
                                            const Candidate& c) {
  VecN x;
  Vec3 p, v;
  const Feasibility f = space.evaluate(c.z, c.body, &x, &p, &v);
  bis::v1::FeasibilityCounterexample out;
  for (int i = 0; i < x.size(); ++i) out.add_robot_state(x[i]);
  *out.mutable_human_position() = to_proto(p);
  *out.mutable_human_velocity() = to_proto(v);
  *out.mutable_human_acceleration() = to_proto(f.worst_acceleration);
  out.set_distance(f.distance);
  out.set_phi(f.phi);
  out.set_violation(f.violation);
  return out;
}

bool same_state(const bis::v1::FeasibilityCounterexample& a,
                const bis::v1::FeasibilityCounterexample& b) {
  double d =
      (from_proto(a.human_position()) - from_proto(b.human_position())).norm() +
      (from_proto(a.human_velocity()) - from_proto(b.human_velocity())).norm();
  for (int i = 0; i < a.robot_state_size(); ++i)
    d += std::abs(a.robot_state(i) - b.robot_state(i));
  return d < 1e-6;
}

// A configuration's robot parameters as text, to tell two apart.
std::string serialize_deterministic_params(const bis::v1::Configuration& c) {
  std::string out;
  for (const auto& p : c.robot_params())
    out += (out.empty() ? "" : ",") + p.name() + "=" +
           (p.choice().empty() ? format_value(p.value()) : p.choice());
  return "{" + out + "}";
}

}  // namespace

void check_settings(const CertifySettings& s) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(
      s.samples >= 1 && s.samples <= 10000000,
      "--samples: expected 1 to 10000000, got " + std::to_string(s.samples));
  require(s.delta > 0 && s.delta < 1,
          "--delta: expected a number in (0, 1), got " + format_value(s.delta));
  require(s.human_speed >= 0 && s.human_speed <= 1000,
          "--human_speed: expected 0 to 1000 (m/s), got " +
              format_value(s.human_speed));
  require(s.human_acceleration >= 0 && s.human_acceleration <= 1e5,
          "--human_acceleration: expected 0 to 100000 (m/s^2), got " +
              format_value(s.human_acceleration));
  require(s.max_distance > 0 && s.max_distance <= 1000,
          "--max_distance: expected a number in (0, 1000] (m), got " +
              format_value(s.max_distance));
  require(s.min_distance >= 0 && s.min_distance < s.max_distance,
          "--min_distance: expected a number in [0, --max_distance) (m), "
          "got " +
              format_value(s.min_distance));
  require(s.workspace_half_width > 0 && s.workspace_half_width <= 1000,
          "--workspace_half_width: expected a number in (0, 1000] (m), got " +
              format_value(s.workspace_half_width));
  require(s.refine_starts <= 1000, "--refine_starts: expected 0 to 1000, got " +
                                       std::to_string(s.refine_starts));
  require(s.refine_evaluations <= 100000,
          "--refine_evaluations: expected 0 to 100000, got " +
              std::to_string(s.refine_evaluations));
  require(s.counterexamples <= 100,
          "--counterexamples: expected 0 to 100, got " +
              std::to_string(s.counterexamples));
}

std::string verdict_name(bis::v1::CertificateResult::Verdict verdict) {
  switch (verdict) {
    case bis::v1::CertificateResult::NOT_FALSIFIED:
      return "not falsified";
    case bis::v1::CertificateResult::INFEASIBLE:
      return "infeasible";
    case bis::v1::CertificateResult::NOT_APPLICABLE:
      return "not applicable";
    case bis::v1::CertificateResult::NEVER_ENFORCED:
      return "never enforced";
    default:
      return "unspecified";
  }
}

bis::v1::Scenario counterexample_scenario(
    const bis::v1::Scenario& base, const bis::v1::FeasibilityCounterexample& c,
    const HumanBound& bound, const std::string& name) {
  bis::v1::Scenario s = base;
  s.set_name(name);
  s.clear_agents();
  s.clear_obstacles();
  s.mutable_noise()->Clear();
  const double dt = base.frame_period();
  const int frames = static_cast<int>(std::min<double>(
      base.frame_count(), std::max(1.0, std::round(3.0 / dt))));
  s.set_frame_count(static_cast<uint32_t>(frames));
  for (const auto& a : base.agents()) {
    if (a.role() != bis::v1::Agent::ROBOT) continue;
    bis::v1::Agent* robot = s.add_agents();
    *robot = a;
    robot->clear_initial_state();
    for (double xi : c.robot_state()) robot->add_initial_state(xi);
  }
  const int human = first_human(base);
  bis::v1::Agent* h = s.add_agents();
  *h = base.agents(human);
  h->clear_recorded();
  h->set_behaviour(bis::v1::Agent::REPLAYED);
  h->set_radius(bound.radius);
  const Vec3 a = from_proto(c.human_acceleration());
  Vec3 p = from_proto(c.human_position()), v = from_proto(c.human_velocity());
  // The frame before: v_prev + a dt = v, p_prev + v_prev dt + a dt^2/2 = p.
  const Vec3 v_prev = v - a * dt;
  const Vec3 p_prev = p - v_prev * dt - 0.5 * a * dt * dt;
  bis::v1::PointState* prev = h->mutable_previous();
  *prev->mutable_position() = to_proto(p_prev);
  *prev->mutable_velocity() = to_proto(v_prev);
  *prev->mutable_acceleration() = to_proto(a);
  *h->mutable_initial() = *prev;
  for (int t = 0; t < frames; ++t) {
    // Keep pushing the same way, within the bound's one-frame set.
    Vec3 cmd = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      const double lo =
          std::max(-bound.acceleration, (-bound.speed - v[i]) / dt);
      const double hi = std::min(bound.acceleration, (bound.speed - v[i]) / dt);
      cmd[i] = std::clamp(a[i], lo, std::max(lo, hi));
    }
    bis::v1::PointState* row = h->add_recorded();
    *row->mutable_position() = to_proto(p);
    *row->mutable_velocity() = to_proto(v);
    *row->mutable_acceleration() = to_proto(cmd);
    p += v * dt + 0.5 * cmd * dt * dt;
    v += cmd * dt;
  }
  return s;
}

bis::v1::CertificateResult certify(const RunPlan& plan,
                                   const CertifySettings& settings,
                                   const std::filesystem::path& out,
                                   bool overwrite, const std::string& prefix) {
  check_settings(settings);
  if (plan.configs.size() != 1)
    throw std::invalid_argument("certify: expected one configuration");
  if (plan.scenarios.empty())
    throw std::invalid_argument("certify: expected a scenario");
  const ConfigSpec& config = plan.configs[0];
  const bis::v1::Scenario& base = plan.scenarios[0].scenario;
  const double scale = base.length_scale() == 0 ? 1.0 : base.length_scale();
  const double dt = base.frame_period();
  HumanBound bound;
  bound.speed = settings.human_speed * scale;
  bound.acceleration = settings.human_acceleration * scale;
  bound.radius = base.agents(first_human(base)).radius();
  FeasibilityProbe probe(*config.robot, config.robot_params, *config.controller,
                         config.controller_params, dt, scale, bound);
  StateSpace space(probe, settings, scale);

  bis::v1::CertificateResult result;
  result.set_schema_version(kCertificateFormatVersion);
  *result.mutable_configuration() = result_skeleton(plan).configurations(0);
  result.set_base_scenario(base.name());
  result.mutable_human()->set_speed(bound.speed);
  result.mutable_human()->set_acceleration(bound.acceleration);
  result.mutable_human()->set_radius(bound.radius);
  auto* domain = result.mutable_domain();
  for (int i = 0; i < space.state_dim(); ++i) {
    domain->add_state_min(space.lower()[i]);
    domain->add_state_max(space.upper()[i]);
  }
  domain->set_workspace_half_width(settings.workspace_half_width * scale);
  domain->set_max_distance(settings.max_distance * scale);
  domain->set_min_distance(settings.min_distance * scale);
  result.set_frame_period(dt);
  result.set_length_scale(scale);
  result.set_seed(settings.seed);
  result.set_samples(settings.samples);
  result.set_delta(settings.delta);

  // 1. Uniform samples; the worst enforced ones are kept for refinement.
  RandomStream rng(mix64(settings.seed));
  const size_t dims = space.lower().size();
  std::vector<Candidate> best;  // the refine_starts worst, descending
  const size_t keep = std::max<uint32_t>(settings.refine_starts, 1);
  uint32_t enforced = 0, infeasible = 0, solved = 0;
  VecN x;
  Vec3 p, v;
  for (uint32_t n = 0; n < settings.samples; ++n) {
    Candidate c;
    c.z.resize(dims);
    for (size_t i = 0; i < dims; ++i)
      // (A bound of 0, a human at rest, leaves an axis of no width.)
      c.z[i] = space.upper()[i] > space.lower()[i]
                   ? rng.uniform(space.lower()[i], space.upper()[i])
                   : space.lower()[i];
    c.body = static_cast<int>(
        std::min<double>(space.bodies() - 1, rng.uniform(0, space.bodies())));
    const Feasibility f = space.evaluate(c.z, c.body, &x, &p, &v);
    if (!(f.enforced && space.in_domain(f))) continue;
    ++enforced;
    solved += f.solved;
    infeasible += f.infeasible();
    c.value = f.violation;
    if (best.size() < keep || c.value > best.back().value) {
      best.insert(std::upper_bound(best.begin(), best.end(), c,
                                   [](const Candidate& a, const Candidate& b) {
                                     return a.value > b.value;
                                   }),
                  c);
      if (best.size() > keep) best.pop_back();
    }
  }
  result.set_enforced_samples(enforced);
  result.set_infeasible_samples(infeasible);
  const Proportion share = wilson_interval(infeasible, enforced);
  result.set_infeasible_fraction(share.value);
  result.set_infeasible_fraction_low(share.low);
  result.set_infeasible_fraction_high(share.high);
  if (enforced == 0) {
    result.set_verdict(bis::v1::CertificateResult::NEVER_ENFORCED);
    result.set_reason("no sampled state had the constraint enforced");
    return result;
  }
  if (solved == 0) {
    result.set_verdict(bis::v1::CertificateResult::NOT_APPLICABLE);
    result.set_reason(
        "the method intervenes without solving a constraint (solver status "
        "NOT_RUN wherever it acts: a correction law such as PFM's or SMA's), "
        "so there is no constraint whose feasibility could fail");
    return result;
  }

  // 2. Local refinement of the worst samples, deterministic (compass
  // search draws nothing).
  const long calls_before = probe.calls();
  for (Candidate& c : best) {
    if (settings.refine_evaluations == 0) break;
    pagmo::problem problem(RefineProblem{&space, c.body});
    pagmo::population pop(problem, 0, settings.seed);
    pop.push_back(c.z);
    const pagmo::compass_search search(settings.refine_evaluations, 0.1, 1e-5,
                                       0.5);
    pop = search.evolve(pop);
    const double value = -pop.champion_f()[0];
    if (value > c.value) {
      c.z = pop.champion_x();
      c.value = value;
    }
  }
  std::stable_sort(
      best.begin(), best.end(),
      [](const Candidate& a, const Candidate& b) { return a.value > b.value; });
  result.set_refinement_evaluations(
      static_cast<uint32_t>((probe.calls() - calls_before)));
  const bis::v1::FeasibilityCounterexample worst = describe(space, best[0]);
  result.set_worst_violation(worst.violation());
  *result.mutable_worst() = worst;
  VecN wx;
  Vec3 wp, wv;
  const Feasibility wf = space.evaluate(best[0].z, best[0].body, &wx, &wp, &wv);
  if (!wf.infeasible()) {
    result.set_verdict(bis::v1::CertificateResult::NOT_FALSIFIED);
    result.set_epsilon(std::log(1.0 / settings.delta) / enforced);
    result.set_reason(
        "no state of " + std::to_string(enforced) +
        " sampled where the constraint is enforced, nor of the refinement, "
        "is infeasible");
    return result;
  }
  result.set_verdict(bis::v1::CertificateResult::INFEASIBLE);
  result.set_reason(
      "no control in the box satisfies the constraint against "
      "the worst human at the counterexample states");

  // 3. Counterexamples: the distinct infeasible refined states, worst first.
  bis::v1::Options ground_truth;
  ground_truth.set_estimation(bis::v1::Options::GROUND_TRUTH);
  for (const Candidate& c : best) {
    if (static_cast<uint32_t>(result.counterexamples_size()) >=
        settings.counterexamples)
      break;
    bis::v1::FeasibilityCounterexample ce = describe(space, c);
    if (!(ce.violation() > 0)) break;
    bool repeated = false;
    for (const auto& other : result.counterexamples())
      repeated = repeated || same_state(ce, other);
    if (repeated) continue;
    if (!out.empty()) {
      const int k = result.counterexamples_size();
      const std::string name =
          prefix + base.name() + "_infeasible_" + std::to_string(k);
      const std::string file = "counterexamples/" + name + ".binpb";
      const bis::v1::Scenario s =
          counterexample_scenario(base, ce, bound, name);
      validate_scenario(s, out / file, ScenarioRules{});
      write_proto(out / file, s, overwrite);
      ce.set_scenario(file);
      ce.set_reproduce(
          reproduce_command(result.configuration(), ground_truth, file) +
          " --trace");
    }
    *result.add_counterexamples() = ce;
  }
  return result;
}

bis::v1::KernelComparison compare_with_kernel(
    const RunPlan& plan, const CertifySettings& settings,
    const bis::v1::ViabilityKernelFile& kernel, const std::string& file) {
  const bis::v1::Configuration config = result_skeleton(plan).configurations(0);
  if (kernel.configuration().robot() != config.robot() ||
      serialize_deterministic_params(kernel.configuration()) !=
          serialize_deterministic_params(config))
    throw std::invalid_argument(
        "--kernel: " + file + " is the kernel of " +
        kernel.configuration().robot() +
        serialize_deterministic_params(kernel.configuration()) + ", not of " +
        config.robot() + serialize_deterministic_params(config));
  KernelProblem problem;
  problem.axes = static_cast<int>(kernel.axes());
  problem.robot_acceleration = kernel.robot_acceleration();
  problem.robot_speed = kernel.robot_speed();
  problem.human_speed = kernel.human_speed();
  problem.collision_distance = kernel.collision_distance();
  problem.step = kernel.step();
  problem.extent = kernel.extent();
  problem.points = static_cast<int>(kernel.points());
  problem.horizon = kernel.horizon();
  const ViabilityKernel k(
      problem, {kernel.values().begin(), kernel.values().end()},
      static_cast<int>(kernel.iterations()), kernel.converged());
  if (problem.axes != 2)
    throw std::invalid_argument("--kernel: " + file +
                                ": expected a planar kernel");
  const ConfigSpec& spec = plan.configs[0];
  const bis::v1::Scenario& base = plan.scenarios[0].scenario;
  const double scale = base.length_scale() == 0 ? 1.0 : base.length_scale();
  HumanBound bound;
  bound.speed = problem.human_speed;
  bound.acceleration = 0;  // the kinematic human's: its speed changes at will
  FeasibilityProbe probe(*spec.robot, spec.robot_params, *spec.controller,
                         spec.controller_params, base.frame_period(), scale,
                         bound);
  if (probe.robot().state_dim() != 4 || probe.workspace_dim() != 2)
    throw std::invalid_argument(
        "--kernel: the robot is not planar with 4 "
        "states, as the kernel's game is");
  RandomStream rng(mix64(settings.seed) ^ 0x6b65726e656cull);
  bis::v1::KernelComparison out;
  out.set_file(file);
  uint32_t states = 0, safe = 0, viable = 0, safe_only = 0, viable_only = 0;
  const double sign[3] = {-1, 0, 1};
  for (uint32_t n = 0; n < settings.samples; ++n) {
    const double r[2] = {rng.uniform(-problem.extent, problem.extent),
                         rng.uniform(-problem.extent, problem.extent)};
    const double v[2] = {
        rng.uniform(-problem.robot_speed, problem.robot_speed),
        rng.uniform(-problem.robot_speed, problem.robot_speed)};
    if (std::hypot(r[0], r[1]) <= problem.collision_distance) continue;
    ++states;
    // The robot at r from a human at the origin (the kernel's game is
    // translation invariant): x = (p, v), as bis kernel checked.
    VecN x(4);
    x << r[0], r[1], v[0], v[1];
    double phi = -INFINITY;
    for (int c = 0; c < 9; ++c) {
      const Vec3 w(sign[c % 3] * bound.speed, sign[c / 3] * bound.speed, 0);
      phi = std::max(phi, probe.phi(x, Vec3::Zero(), w));
    }
    const bool is_safe = phi <= 0;
    const bool is_viable = k.contains(r, v);
    safe += is_safe;
    viable += is_viable;
    safe_only += is_safe && !is_viable;
    viable_only += is_viable && !is_safe;
  }
  out.set_states(states);
  out.set_index_safe(safe);
  out.set_viable(viable);
  out.set_safe_not_viable(safe_only);
  out.set_viable_not_safe(viable_only);
  const Proportion a = wilson_interval(safe_only, safe);
  const Proportion b = wilson_interval(viable_only, viable);
  out.set_unsaveable_share(a.value);
  out.set_unsaveable_low(a.low);
  out.set_unsaveable_high(a.high);
  out.set_excluded_share(b.value);
  out.set_excluded_low(b.low);
  out.set_excluded_high(b.high);
  return out;
}

double largest_unfalsified_bound(const RunPlan& plan,
                                 const CertifySettings& settings,
                                 const std::string& which) {
  if (which != "speed" && which != "acceleration" && which != "both")
    throw std::invalid_argument(
        "--bound_search: expected speed, acceleration or both, got '" + which +
        "'");
  auto holds = [&](double f) {
    CertifySettings scaled = settings;
    if (which != "acceleration") scaled.human_speed *= f;
    if (which != "speed") scaled.human_acceleration *= f;
    scaled.counterexamples = 0;
    return certify(plan, scaled, {}, false).verdict() ==
           bis::v1::CertificateResult::NOT_FALSIFIED;
  };
  if (holds(1.0)) return 1.0;
  if (!holds(0.0)) return -1.0;
  double lo = 0.0, hi = 1.0;  // holds at lo, not at hi
  for (int i = 0; i < 10; ++i) {
    const double mid = 0.5 * (lo + hi);
    (holds(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace bis::host
