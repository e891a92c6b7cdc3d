#include "results/fingerprint.h"

#include <link.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <filesystem>
#include <map>
#include <set>

#include "loader/content_hash.h"
#include "results/build_info.h"

namespace bis::host {
namespace {

// "controller 'ssa'": how a manifest names a plugin.
std::string plugin_label(const Plugin& p) {
  return std::string(kind_name(p.kind())) + " '" + std::string(p.name()) + "'";
}

// The shared libraries of the system this process has loaded (those under
// /usr and /lib: protobuf, FCL, Boost, urdfdom, KDL, libpython, NumPy's
// extension modules...), each by the file it resolved to, whose name
// carries its version (libfcl.so.0.7 -> libfcl.so.0.7.0). Their code shapes
// results too, but hashing them all on every run would cost more than the
// version tells.
std::map<std::string, std::string> system_libraries() {
  std::map<std::string, std::string> out;
  ::dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* data) {
        const std::string name = info->dlpi_name ? info->dlpi_name : "";
        if (name.rfind("/usr/", 0) == 0 || name.rfind("/lib", 0) == 0) {
          std::error_code ec;
          const auto real = std::filesystem::canonical(name, ec);
          (*static_cast<std::map<std::string, std::string>*>(
              data))[std::filesystem::path(name).filename().string()] =
              ec ? name : real.filename().string();
        }
        return 0;
      },
      &out);
  return out;
}

}  // namespace

InputManifest input_manifest(const std::filesystem::path& experiment,
                             const RunPlan& plan) {
  InputManifest out;
  out.push_back({"platform", std::string(BIS_VERSION) + " " + BIS_GIT_COMMIT});
  // The host's own code (world loop, estimation, geometry) shapes results
  // as much as the plugins do.
  out.push_back(
      {"host", content_hash(boost::dll::program_location().string())});
  if (!experiment.empty())
    out.push_back({"experiment", content_hash(experiment)});
  for (const auto& s : plan.scenarios)
    out.push_back(
        {"scenario '" + s.scenario.name() + "'", content_hash(s.path)});
  // Each plugin once, in a fixed order: its library, its version (a URDF
  // robot's names its file) and the data files its library read for it.
  std::set<const Plugin*> seen;
  std::vector<const Plugin*> plugins;
  auto add = [&](const Plugin* p) {
    if (p != nullptr && seen.insert(p).second) plugins.push_back(p);
  };
  for (const auto& c : plan.configs) {
    add(c.robot);
    add(c.controller);
  }
  for (const Plugin* p : {plan.human.planar_model, plan.human.spatial_model,
                          plan.human.policy, plan.human.controller})
    add(p);
  std::sort(plugins.begin(), plugins.end(),
            [](const Plugin* a, const Plugin* b) {
              return std::make_pair(a->kind(), a->name()) <
                     std::make_pair(b->kind(), b->name());
            });
  for (const Plugin* p : plugins) {
    const std::string who = plugin_label(*p);
    out.push_back({who + " library", p->content_hash});
    out.push_back({who + " version", p->info->version ? p->info->version : ""});
    for (const DataFile& f : p->data_files)
      out.push_back({who + " data " + f.path, f.content_hash});
  }
  // The policy's parameters too (its library is among the plugins above);
  // only when the options name one, so that other manifests stay as they
  // were.
  if (plan.options_message.has_human_policy())
    out.push_back({"human policy", human_policy_id(plan.human)});
  for (const auto& [name, file] : system_libraries())
    out.push_back({"system library " + name, file});
  return out;
}

std::string fingerprint_of(const InputManifest& manifest) {
  return content_hash_of_text(manifest_text(manifest));
}

std::string input_fingerprint(const std::filesystem::path& experiment,
                              const RunPlan& plan) {
  return fingerprint_of(input_manifest(experiment, plan));
}

}  // namespace bis::host
