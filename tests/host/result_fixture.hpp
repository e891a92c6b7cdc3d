// A small, complete result file for the diff and export tests: two
// configurations with parameters, three scenarios each, aggregates,
// provenance and timing.
#ifndef BIS_TESTS_HOST_RESULT_FIXTURE_HPP_
#define BIS_TESTS_HOST_RESULT_FIXTURE_HPP_

#include <string>

#include "bis/result.pb.h"
#include "results/result_format.h"
#include "run/run_plan.h"

namespace bis::test {

inline void add_param(
    google::protobuf::RepeatedPtrField<bis::v1::ParamValue>* params,
    const std::string& name, double value, const std::string& choice = "") {
  auto* p = params->Add();
  p->set_name(name);
  p->set_value(value);
  p->set_choice(choice);
}

inline bis::v1::ResultFile small_result() {
  bis::v1::ResultFile r;
  r.set_schema_version(host::kResultFormatVersion);
  r.set_replications(1);
  r.set_experiment("fixture");
  for (const char* s : {"s000", "s001", "s002"}) r.add_scenarios(s);
  auto* ssa = r.add_configurations();
  ssa->set_id("ball3d/ssa{d_min=2,eta=1}");
  ssa->set_robot("ball3d");
  ssa->set_controller("ssa");
  ssa->set_controller_label("ssa");
  add_param(ssa->mutable_controller_params(), "d_min", 2);
  add_param(ssa->mutable_controller_params(), "eta", 1);
  auto* bfm = r.add_configurations();
  bfm->set_id("ball3d/bfm{form=zeroing_barrier}");
  bfm->set_robot("ball3d");
  bfm->set_controller("bfm");
  bfm->set_controller_label("bfm \"zb\"");
  add_param(bfm->mutable_controller_params(), "form", 1, "zeroing_barrier");
  add_param(bfm->mutable_robot_params(), "radius", 0.5);
  for (int c = 0; c < 2; ++c) {
    for (int s = 0; s < 3; ++s) {
      auto* e = r.add_episodes();
      e->set_configuration(c);
      e->set_scenario(r.scenarios(s));
      e->set_status(bis::v1::Episode::OK);
      e->set_seed(1000 + 10 * c + s);
      auto* m = e->mutable_metrics();
      m->set_efficiency(10 + c + s);
      m->set_collisions(s == 2 ? 1 : 0);
      m->set_safety(-0.1 * (s + 1));  // 0.1 has no exact binary form
      m->set_nearest_distance(1.25 + c);
      e->mutable_timing()->set_episode_seconds(0.01 * (s + 1));
    }
  }
  host::compute_aggregates(&r);
  r.mutable_provenance()->set_host("machine-a");
  r.mutable_provenance()->set_wall_seconds(1.5);
  return r;
}

}  // namespace bis::test

#endif  // BIS_TESTS_HOST_RESULT_FIXTURE_HPP_
