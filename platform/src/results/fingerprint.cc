#include "results/fingerprint.h"

#include <boost/dll/runtime_symbol_info.hpp>
#include <set>

#include "loader/content_hash.h"
#include "results/build_info.h"

namespace bis::host {

std::string input_fingerprint(const std::filesystem::path& experiment,
                              const RunPlan& plan) {
  std::string text = std::string("bis ") + BIS_VERSION + " " + BIS_GIT_COMMIT;
  // The host's own code (world loop, estimation, geometry) shapes results
  // as much as the plugins do.
  text += "\nhost " + content_hash(boost::dll::program_location().string());
  text += "\nexperiment " + content_hash(experiment);
  for (const auto& s : plan.scenarios)
    text += "\nscenario " + content_hash(s.path);
  std::set<std::string> plugins;
  for (const auto& c : plan.configs) {
    // A robot's version names what it was read from besides its library
    // (a URDF robot's carries its file's hash).
    plugins.insert(c.robot->content_hash + " " + c.robot->info->version);
    plugins.insert(c.controller->content_hash);
  }
  for (const Plugin* p : {plan.human.planar_model, plan.human.spatial_model,
                          plan.human.policy, plan.human.controller}) {
    if (p != nullptr) plugins.insert(p->content_hash);
  }
  for (const auto& h : plugins) text += "\nplugin " + h;
  return content_hash_of_text(text);
}

}  // namespace bis::host
