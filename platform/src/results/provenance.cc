#include "results/provenance.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>

#include "build_info.h"

namespace bis::host {

std::string platform_version() { return BIS_VERSION; }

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
                                        const bis::v1::ResultFile& result) {
  std::vector<const Plugin*> out;
  auto add = [&](const std::string& name) {
    const Plugin* p = registry.find(name);
    if (p != nullptr && std::find(out.begin(), out.end(), p) == out.end())
      out.push_back(p);
  };
  for (const auto& c : result.configurations()) {
    add(c.robot());
    add(c.controller());
  }
  // Interactive humans are made of these plugins, whether the experiment's
  // human_mode or a scenario's own human asked for them.
  bool interactive =
      result.options().human_mode() == bis::v1::Options::INTERACTIVE;
  for (const auto& e : result.episodes()) {
    for (const auto& en : e.entities())
      interactive |= en.kind() == bis::v1::EntityResult::INTERACTIVE_HUMAN;
    if (interactive) break;
  }
  if (interactive) {
    for (const char* n : {"ball2d", "ball3d", "heuristic_human", "ssa"}) add(n);
  }
  return out;
}

bis::v1::ResultFile deterministic_content(const bis::v1::ResultFile& result) {
  bis::v1::ResultFile out = result;
  out.clear_provenance();
  for (auto& e : *out.mutable_episodes()) e.clear_timing();
  return out;
}

}  // namespace bis::host
