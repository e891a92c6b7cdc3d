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
  // A plugin is its library and the data files its library read for it
  // (ABI 1.2: a URDF robot's description, a Python class's modules).
  auto identity = [](const Plugin& p) {
    std::string id = p.content_hash;
    for (const DataFile& f : p.data_files)
      id += " " + f.content_hash + ":" + f.path;
    return id;
  };
  for (const auto& c : plan.configs) {
    // A robot's version names what it was read from besides its library
    // (a URDF robot's carries its file's hash).
    plugins.insert(identity(*c.robot) + " " + c.robot->info->version);
    plugins.insert(identity(*c.controller));
  }
  for (const Plugin* p : {plan.human.planar_model, plan.human.spatial_model,
                          plan.human.policy, plan.human.controller}) {
    if (p != nullptr) plugins.insert(identity(*p));
  }
  for (const auto& h : plugins) text += "\nplugin " + h;
  return content_hash_of_text(text);
}

}  // namespace bis::host
