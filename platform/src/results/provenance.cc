#include "results/provenance.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>

#include "bis/plugin_abi.h"
#include "results/build_info.h"
#include "results/result_format.h"

namespace bis::host {

std::string platform_version() { return BIS_VERSION; }

std::string version_report() {
  const std::string abi =
      std::to_string(BIS_ABI_MAJOR) + "." + std::to_string(BIS_ABI_MINOR);
  return std::string("bis ") + BIS_VERSION + " (commit " + BIS_GIT_COMMIT +
         ", " + BIS_BUILD_TYPE + ", " + BIS_COMPILER + ")\n" + "plugin ABI " +
         abi + " (loads plugins built for ABI " +
         std::to_string(BIS_ABI_MAJOR) + ".x)\n" + "result format " +
         std::to_string(kResultFormatVersion) + " (reads formats " +
         std::to_string(kOldestResultFormatVersion) + " to " +
         std::to_string(kResultFormatVersion) + ")\n";
}

void fill_provenance(bis::v1::Provenance* out,
                     const std::vector<const Plugin*>& plugins, int jobs,
                     const std::string& command, double wall_seconds) {
  out->set_platform_version(BIS_VERSION);
  out->set_git_commit(BIS_GIT_COMMIT);
  out->set_build_type(BIS_BUILD_TYPE);
  out->set_compiler(BIS_COMPILER);
  for (const Plugin* p : plugins) {
    auto* info = out->add_plugins();
    info->set_name(std::string(p->name()));
    info->set_version(p->info->version ? p->info->version : "");
    info->set_kind(std::string(kind_name(p->kind())));
    info->set_library(p->path.string());
    info->set_content_hash(p->content_hash);
    for (const DataFile& f : p->data_files) {
      auto* d = info->add_data_files();
      d->set_path(f.path);
      d->set_content_hash(f.content_hash);
    }
  }
  char host[256] = {0};
  if (::gethostname(host, sizeof(host) - 1) == 0) out->set_host(host);
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  out->set_started_at(stamp);
  out->set_wall_seconds(wall_seconds);
  out->set_jobs(static_cast<uint32_t>(jobs));
  out->set_command(command);
}

std::vector<const Plugin*> plugins_used(const PluginRegistry& registry,
                                        const bis::v1::ResultFile& result,
                                        const HumanAgent& human) {
  std::vector<const Plugin*> out;
  auto add = [&](const Plugin* p) {
    if (p != nullptr && std::find(out.begin(), out.end(), p) == out.end())
      out.push_back(p);
  };
  for (const auto& c : result.configurations()) {
    add(registry.find(c.robot()));
    add(registry.find(c.controller()));
  }
  // The plan loads the human's plugins exactly when an interactive human
  // can run (the options' human_mode or a scenario's own human).
  for (const Plugin* p : {human.planar_model, human.spatial_model, human.policy,
                          human.controller})
    add(p);
  return out;
}

bis::v1::ResultFile deterministic_content(const bis::v1::ResultFile& result) {
  bis::v1::ResultFile out = result;
  out.clear_provenance();
  for (auto& e : *out.mutable_episodes()) e.clear_timing();
  return out;
}

}  // namespace bis::host
