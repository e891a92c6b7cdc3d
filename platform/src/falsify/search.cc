#include "falsify/search.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include "falsify/attacker_space.h"
#include "falsify/cmaes_batches.h"
#include "loader/instances.h"
#include "loader/params.h"
#include "run/execute.h"
#include "sim/random_stream.h"

namespace bis::host {
namespace {

// Scores that rank a candidate behind every valid one, in this order:
// a failed episode, a human outside the workspace, beyond max_deviation.
constexpr double kFailed = 1e12;
constexpr double kOutside = 1e9;
constexpr double kTooFar = 1e6;

struct Candidate {
  std::vector<double> x;
  DecodedMotion motion;  // the path space's (empty for the attacker's)
  std::vector<std::pair<std::string, std::string>> params;  // the attacker's
  bis::v1::Episode episode;
  double objective = 0;
  bool collided = false;
};

double objective_of(const Candidate& c, const FalsifySettings& settings,
                    double scale) {
  if (c.episode.status() != bis::v1::Episode::OK) return kFailed;
  // Graded, so that a search outside finds its way back in.
  if (c.motion.workspace_excess > 0)
    return kOutside + c.motion.workspace_excess / scale;
  const double bound = settings.max_deviation * scale;
  if (bound > 0 && c.motion.max_deviation > bound)
    return kTooFar + (c.motion.max_deviation - bound) / scale;
  const auto& m = c.episode.metrics();
  if (settings.objective == "deviation")
    // Any collision ranks before any miss; among collisions the least
    // deviation from the recording wins.
    return m.collision_frames() > 0 ? c.motion.max_deviation / scale - 1e3
                                    : m.nearest_distance() / scale;
  // Closer is better; once in contact, more frames of it.
  return m.nearest_distance() / scale - m.collision_frames();
}

std::vector<double> uniform_point(std::mt19937_64& rng, int dim) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(dim);
  for (auto& v : x) v = u(rng);
  return x;
}

// Runs one episode of each plan (its scenario 0) on `jobs` threads, each
// handed to `finish` with its plan's index: the attacker's candidates differ
// in the human's parameters, so each is a plan of its own.
void run_each(const std::vector<RunPlan>& plans, int jobs,
              const std::function<void(size_t, bis::v1::Episode)>& finish) {
  ExecuteOptions one;
  one.jobs = 1;
  std::atomic<size_t> next{0};
  // The first error of any thread, rethrown here once all have stopped (an
  // exception escaping a std::thread would end the process).
  std::mutex failed;
  std::exception_ptr error;
  auto work = [&] {
    try {
      for (size_t i = next++; i < plans.size(); i = next++)
        run_episodes(plans[i], one, {0}, [&](size_t, bis::v1::Episode e) {
          finish(i, std::move(e));
        });
    } catch (...) {
      std::lock_guard<std::mutex> lock(failed);
      if (!error) error = std::current_exception();
      next = plans.size();
    }
  };
  std::vector<std::thread> threads;
  const size_t n = std::min<size_t>(std::max(1, jobs), plans.size());
  for (size_t t = 1; t < n; ++t) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

void check_settings(const FalsifySettings& s) {
  if (s.space != "path" && s.space != "attacker")
    throw std::invalid_argument("--space: expected path or attacker, got '" +
                                s.space + "'");
  if (s.space == "attacker" && s.objective != "distance")
    throw std::invalid_argument(
        "--objective: the attacker's space takes distance only (its humans "
        "have no recording to deviate from by choice)");
  if (s.space == "attacker" && s.max_deviation > 0)
    throw std::invalid_argument(
        "--max_deviation: not with --space=attacker (the attacker's path is "
        "not bounded by a recording)");
  if (s.optimizer != "cmaes" && s.optimizer != "random")
    throw std::invalid_argument("--optimizer: expected cmaes or random, got '" +
                                s.optimizer + "'");
  if (s.objective != "distance" && s.objective != "deviation")
    throw std::invalid_argument(
        "--objective: expected distance or deviation, got '" + s.objective +
        "'");
  if (s.population < 5 || s.population > 10000)
    throw std::invalid_argument("--population: expected 5 to 10000, got " +
                                std::to_string(s.population));
  if (s.budget < s.population || s.budget > 100000000)
    throw std::invalid_argument("--budget: expected at least --population (" +
                                std::to_string(s.population) +
                                ") and at most 100000000, got " +
                                std::to_string(s.budget));
  if (s.control_points < 2 || s.control_points > 1000)
    throw std::invalid_argument("--control_points: expected 2 to 1000, got " +
                                std::to_string(s.control_points));
  if (!(s.budget_seconds >= 0 && s.budget_seconds <= 1e7))
    throw std::invalid_argument("--budget_seconds: expected 0 to 1e7");
  if (!(s.max_deviation >= 0 && s.max_deviation <= 1e6))
    throw std::invalid_argument("--max_deviation: expected 0 to 1e6 (m)");
  if (!(s.workspace_margin >= 0 && s.workspace_margin <= 1e6))
    throw std::invalid_argument("--workspace_margin: expected 0 to 1e6 (m)");
}

bis::v1::FalsificationOptions settings_record(const FalsifySettings& s,
                                              const bis::v1::Options& options) {
  bis::v1::FalsificationOptions o;
  o.set_optimizer(s.optimizer);
  o.set_budget(s.budget);
  o.set_budget_seconds(s.budget_seconds);
  o.set_seed(s.seed);
  o.set_population(s.population);
  o.set_control_points(s.control_points);
  o.set_max_deviation(s.max_deviation);
  o.set_objective(s.objective);
  o.set_workspace_margin(s.workspace_margin);
  // Left unset for the default, so the records of path searches are the
  // bytes they were.
  if (s.space != "path") o.set_space(s.space);
  *o.mutable_options() = options;
  return o;
}

int first_human(const bis::v1::Scenario& scenario) {
  for (int i = 0; i < scenario.agents_size(); ++i)
    if (scenario.agents(i).role() == bis::v1::Agent::HUMAN) return i;
  throw std::invalid_argument("scenario '" + scenario.name() +
                              "' has no HUMAN to search over");
}

bis::v1::Scenario candidate_scenario(
    const bis::v1::Scenario& base, int human,
    const std::vector<bis::v1::PointState>& rows, const std::string& name) {
  bis::v1::Scenario s = base;
  s.set_name(name);
  auto* agent = s.mutable_agents(human);
  agent->set_behaviour(bis::v1::Agent::REPLAYED);
  agent->clear_recorded();
  for (const auto& r : rows) *agent->add_recorded() = r;
  *agent->mutable_initial() = rows.front();
  agent->mutable_initial()->clear_acceleration();
  return s;
}

bis::v1::Search falsify_one(const RunPlan& world, size_t config,
                            const LoadedScenario& base,
                            const FalsifySettings& settings,
                            const ExecuteOptions& exec,
                            const CounterexampleWriter& write,
                            const std::function<void(size_t)>& progress) {
  const ConfigSpec& spec = world.configs.at(config);
  const int human = first_human(base.scenario);
  const bool attacker = settings.space == "attacker";
  if (attacker && world.human.policy == nullptr)
    throw std::invalid_argument(
        "falsify: the attacker's space needs the attacker as the world's "
        "human policy");
  const int axes = static_cast<int>(
      RobotModel(*spec.robot, spec.robot_params).description().workspace_dim);
  const HumanMotionSpace space(base.scenario, human, axes,
                               static_cast<int>(settings.control_points),
                               settings.workspace_margin);
  const double scale =
      base.scenario.length_scale() > 0 ? base.scenario.length_scale() : 1.0;
  // The search's own seed: the same for a (configuration, scenario) whatever
  // else the run holds or how it is split.
  const std::string id = configuration_id(spec);
  const std::string name = base.scenario.name() + "_falsified";
  const uint64_t seed =
      mix64(settings.seed ^ hash64(id) ^ mix64(hash64(base.scenario.name())));
  std::mt19937_64 rng(seed);

  RunPlan plan;
  plan.configs = {spec};
  plan.options = world.options;
  plan.options_message = world.options_message;
  plan.human = world.human;
  plan.common_noise = world.common_noise;
  plan.replications = 1;
  ExecuteOptions threads;
  threads.jobs = exec.jobs;

  bis::v1::Search out;
  *out.mutable_configuration() = result_skeleton(plan).configurations(0);
  out.set_base_scenario(base.scenario.name());
  Candidate best, least;  // least: the least-deviating collision
  bool have_best = false, have_least = false;
  uint32_t evaluations = 0;

  // The attacker's candidates: one world, the human's parameters apart.
  const bis::v1::Scenario adversarial =
      attacker ? adversarial_scenario(base.scenario, human, name)
               : bis::v1::Scenario();
  auto attacker_plan = [&](const Candidate& c) {
    RunPlan p = plan;
    // Resolved from the same text bis run's --human_param reads.
    p.human.policy_params =
        resolve_params(*plan.human.policy, c.params, "--space=attacker");
    p.scenarios = {{base.path, adversarial}};
    return p;
  };

  auto evaluate = [&](const std::vector<std::vector<double>>& xs) {
    std::vector<Candidate> batch(xs.size());
    if (attacker) {
      std::vector<RunPlan> plans;
      for (size_t i = 0; i < xs.size(); ++i) {
        batch[i].x = xs[i];
        batch[i].params = attacker_params(xs[i]);
        plans.push_back(attacker_plan(batch[i]));
      }
      run_each(plans, exec.jobs, [&](size_t k, bis::v1::Episode e) {
        batch[k].episode = std::move(e);
      });
    } else {
      plan.scenarios.clear();
      for (size_t i = 0; i < xs.size(); ++i) {
        batch[i].x = xs[i];
        batch[i].motion = space.decode(xs[i]);
        plan.scenarios.push_back(
            {base.path, candidate_scenario(base.scenario, human,
                                           batch[i].motion.rows, name)});
      }
      run_episodes(plan, threads, all_episode_indices(plan),
                   [&](size_t k, bis::v1::Episode e) {
                     batch[k].episode = std::move(e);
                   });
    }
    std::vector<double> f(xs.size());
    for (size_t i = 0; i < xs.size(); ++i) {
      Candidate& c = batch[i];
      ++evaluations;
      if (c.episode.status() != bis::v1::Episode::OK)
        out.set_failed_episodes(out.failed_episodes() + 1);
      c.objective = objective_of(c, settings, scale);
      c.collided =
          c.objective < kTooFar && c.episode.metrics().collision_frames() > 0;
      f[i] = c.objective;
      if (c.collided && out.evaluations_to_first_collision() == 0)
        out.set_evaluations_to_first_collision(evaluations);
      if (!have_best || c.objective < best.objective) {
        best = c;
        have_best = true;
      }
      if (c.collided && (!have_least ||
                         c.motion.max_deviation < least.motion.max_deviation)) {
        least = c;
        have_least = true;
      }
    }
    out.add_best_by_batch(best.objective);
    progress(evaluations);
    return f;
  };

  const auto t0 = std::chrono::steady_clock::now();
  auto out_of_time = [&] {
    if (settings.budget_seconds <= 0) return false;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count();
    return s >= settings.budget_seconds;
  };
  const int dim = attacker ? kAttackerDimension : space.dimension();
  const uint32_t lambda = settings.population;
  const uint32_t batches = settings.budget / lambda;
  // The first batch: the recording itself (x = 0) and uniform points.
  std::vector<std::vector<double>> first{std::vector<double>(dim, 0.0)};
  while (first.size() < lambda) first.push_back(uniform_point(rng, dim));
  const std::vector<double> first_f = evaluate(first);
  if (settings.optimizer == "cmaes") {
    CmaesBatches cmaes(static_cast<unsigned>(dim), first, first_f, 0.25, rng());
    for (uint32_t b = 1; b < batches; ++b) {
      if (out_of_time()) {
        out.set_stopped_by_time(true);
        break;
      }
      const auto xs = cmaes.ask();
      cmaes.tell(evaluate(xs));
    }
  } else {
    for (uint32_t b = 1; b < batches; ++b) {
      if (out_of_time()) {
        out.set_stopped_by_time(true);
        break;
      }
      std::vector<std::vector<double>> xs;
      while (xs.size() < lambda) xs.push_back(uniform_point(rng, dim));
      evaluate(xs);
    }
  }
  out.set_evaluations(evaluations);
  out.set_best_objective(best.objective);
  *out.mutable_best_metrics() = best.episode.metrics();
  out.set_found(have_least);
  if (have_least && !attacker)
    out.set_robustness_margin(least.motion.max_deviation);

  // The best candidate once more, traced: its collision frames, and the
  // proof that a trace does not change what was scored.
  if (have_best && best.episode.status() == bis::v1::Episode::OK) {
    RunPlan traced = attacker ? attacker_plan(best) : plan;
    traced.options.trace = true;
    if (!attacker)
      traced.scenarios = {
          {base.path,
           candidate_scenario(base.scenario, human, best.motion.rows, name)}};
    bis::v1::Episode e;
    run_episodes(traced, threads, {0},
                 [&](size_t, bis::v1::Episode ep) { e = std::move(ep); });
    if (e.metrics().SerializeAsString() !=
        best.episode.metrics().SerializeAsString())
      throw std::logic_error(
          "falsify: the traced re-run of the best candidate of " + id + " on " +
          base.scenario.name() + " differs from its search episode");
    const double collision =
        scaled_for(traced.scenarios[0].scenario, traced.options).safe_distance;
    const auto& d = e.trace().distance();
    for (int t = 0; t < d.size(); ++t)
      if (d[t] < collision) out.add_collision_frames(static_cast<uint32_t>(t));
    // The attacker's margin: how far from the recording the colliding
    // attacker went (one-human worlds, whose trace holds the human).
    if (attacker && have_least && e.trace().human_state_size() > 0)
      out.set_robustness_margin(traced_deviation(
          {e.trace().human_state().begin(), e.trace().human_state().end()},
          base.scenario, human));
  }
  if (have_least && attacker) {
    // In the attacker's space the best candidate is the collision (distance
    // ranks any contact first); its file is the world, its parameters are
    // in the record and its reproduce command.
    for (const auto& [pname, text] : best.params) {
      auto* p = out.add_human_params();
      p->set_name(pname);
      p->set_value(std::stod(text));
    }
    out.add_counterexamples(write(adversarial));
  } else if (have_least) {
    // The best candidate when it collides (it then ranks before every
    // miss), and the least-deviating collision when that is another.
    out.add_counterexamples(write(candidate_scenario(
        base.scenario, human,
        best.collided ? best.motion.rows : least.motion.rows, name)));
    if (best.collided && least.x != best.x)
      out.add_counterexamples(write(candidate_scenario(
          base.scenario, human, least.motion.rows, name + "_least")));
  }
  return out;
}

}  // namespace bis::host
