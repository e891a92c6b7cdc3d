// The `bis` command: dispatches to one subcommand per file of this folder.
#include <gflags/gflags.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "command.h"
#include "execution.h"
#include "flags.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "results/provenance.h"
#include "run/worker_pool.h"

DECLARE_string(plugins);
DECLARE_string(python);
DECLARE_string(urdf);
DECLARE_string(package_path);
DECLARE_string(episode_timeout);

namespace bis::tools {
namespace {

std::string g_command_line;

void print_overview() {
  std::printf(
      "bis: the benchmark platform for energy-function-based safe control\n\n"
      "usage: bis <command> [flags]   (bis <command> --help for its flags)\n"
      "       bis --version           (package, plugin ABI and result "
      "format)\n\n"
      "commands:\n");
  for (const auto& c : commands())
    std::printf("  %-12s %s\n", c.name, c.summary);
}

void print_help(const Command& command) {
  std::printf("bis %s: %s\n\nusage: %s\n\nflags:\n", command.name,
              command.summary, command.usage);
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  for (const auto& f : flags) {
    if (!flag_belongs(f, command)) continue;
    std::printf("  --%s (%s) default: %s\n      %s\n", f.name.c_str(),
                f.type.c_str(),
                f.type == "string" ? ("\"" + f.default_value + "\"").c_str()
                                   : f.default_value.c_str(),
                f.description.c_str());
  }
}

// --python=module:Class,...: the bridge library joins --plugins; the classes
// reach it through the libraries' configuration.
bool use_python_bridge(const char* command) {
  namespace fs = std::filesystem;
  const fs::path exe(boost::dll::program_location().string());
  const fs::path bridge = (exe.parent_path() / ".." / "lib" / "bis" / "python" /
                           "bis_python_bridge.so")
                              .lexically_normal();
  if (!fs::is_regular_file(bridge)) {
    std::fprintf(stderr,
                 "bis %s: --python: %s: no such file (this bis was built "
                 "without Python: BIS_WITH_PYTHON=OFF)\n",
                 command, bridge.c_str());
    return false;
  }
  FLAGS_plugins += (FLAGS_plugins.empty() ? "" : ",") + bridge.string();
  return true;
}

}  // namespace

std::string command_line() { return g_command_line; }

std::string bundled_scenarios_dir() {
  namespace fs = std::filesystem;
  const fs::path exe(boost::dll::program_location().string());
  const fs::path installed =
      exe.parent_path() / ".." / "share" / "bis" / "scenarios";
  if (fs::is_directory(installed)) return installed.lexically_normal().string();
  return std::string(BIS_SOURCE_DIR) + "/scenarios";
}

std::vector<std::string> take_repeated_flag(std::vector<std::string>* args,
                                            const std::string& name) {
  std::vector<std::string> values, rest;
  const std::string eq = "--" + name + "=", bare = "--" + name;
  for (size_t i = 0; i < args->size(); ++i) {
    const std::string& a = (*args)[i];
    std::string value;
    if (a.rfind(eq, 0) == 0) {
      value = a.substr(eq.size());
    } else if (a == bare && i + 1 < args->size()) {
      value = (*args)[++i];
    } else {
      rest.push_back(a);
      continue;
    }
    std::stringstream in(value);
    std::string item;
    while (std::getline(in, item, ','))
      if (!item.empty()) values.push_back(item);
  }
  *args = rest;
  return values;
}

// The libraries' configuration (ABI 1.2) from --urdf, --python and
// --package_path. BIS_URDF and ROS_PACKAGE_PATH are their defaults, and
// --urdf adds to BIS_URDF; paths are made absolute, since workers and
// libraries may resolve them elsewhere.
void set_library_config_from_flags() {
  auto absolute_list = [](const std::string& list, char sep) {
    std::string out;
    std::stringstream in(list);
    for (std::string item; std::getline(in, item, sep);) {
      const auto first = item.find_first_not_of(" \t");
      if (first == std::string::npos) continue;
      item = item.substr(first, item.find_last_not_of(" \t") - first + 1);
      out += (out.empty() ? "" : std::string(1, sep)) +
             std::filesystem::absolute(item).lexically_normal().string();
    }
    return out;
  };
  const char* env_urdf = std::getenv("BIS_URDF");
  std::string urdf = env_urdf != nullptr ? env_urdf : "";
  if (!FLAGS_urdf.empty()) urdf += (urdf.empty() ? "" : ",") + FLAGS_urdf;
  const char* env_packages = std::getenv("ROS_PACKAGE_PATH");
  const std::string packages =
      !FLAGS_package_path.empty()
          ? FLAGS_package_path
          : (env_packages != nullptr ? env_packages : "");
  // The Python bridge bounds its imports by the episodes' time limit
  // (python/bridge/bridge.cc reads this key); --episode_timeout has been
  // range-checked by now.
  const std::string import_timeout =
      FLAGS_python.empty() ? ""
                           : bis::host::format_number(parse_duration(
                                 FLAGS_episode_timeout, "--episode_timeout"));
  bis::host::set_library_config(
      {{BIS_CONFIG_URDF, absolute_list(urdf, ',')},
       {BIS_CONFIG_PYTHON, FLAGS_python},
       {BIS_CONFIG_PACKAGE_PATH, absolute_list(packages, ':')},
       {"python_import_timeout", import_timeout}});
}

}  // namespace bis::tools

int main(int argc, char** argv) {
  using namespace bis::tools;
  // The hidden worker mode of isolated runs (run/worker_pool.h):
  // `bis __episode_worker --plugins=LIST --host_pid=PID
  // [--library_config=KEY=VALUE...]`, tasks on fd 3, episodes on fd 4.
  const size_t host_prefix = std::strlen(bis::host::kWorkerParentArgument);
  if (argc >= 4 && !std::strcmp(argv[1], bis::host::kWorkerArgument) &&
      !std::strncmp(argv[2], "--plugins=", 10) &&
      !std::strncmp(argv[3], bis::host::kWorkerParentArgument, host_prefix)) {
    char* end = nullptr;
    const long host_pid = std::strtol(argv[3] + host_prefix, &end, 10);
    if (end == argv[3] + host_prefix || *end != '\0' || host_pid <= 0)
      return kExitUsage;
    bis::host::LibraryConfig config;
    const size_t prefix = std::strlen(bis::host::kWorkerConfigArgument);
    for (int i = 4; i < argc; ++i) {
      const std::string a = argv[i];
      const size_t eq = a.find('=', prefix);
      if (a.compare(0, prefix, bis::host::kWorkerConfigArgument) != 0 ||
          eq == std::string::npos)
        return kExitUsage;
      config.emplace_back(a.substr(prefix, eq - prefix), a.substr(eq + 1));
    }
    return bis::host::worker_main(
        argv[2] + 10, config, bis::host::kWorkerTaskFd,
        bis::host::kWorkerEpisodeFd, static_cast<pid_t>(host_pid));
  }
  for (int i = 0; i < argc; ++i) {
    if (i) g_command_line += " ";
    g_command_line += argv[i];
  }
  if (argc == 2 && !std::strcmp(argv[1], "--version")) {
    std::fputs(bis::host::version_report().c_str(), stdout);
#ifdef BIS_PYTHON_BUILT_FOR
    // The Python module and --python's bridge run on this interpreter only.
    std::fputs("python module and --python built for " BIS_PYTHON_BUILT_FOR
               "\n",
               stdout);
#endif
    return kExitOk;
  }
  if (argc < 2 || !std::strcmp(argv[1], "--help") ||
      !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    print_overview();
    return argc < 2 ? kExitUsage : kExitOk;
  }
  const Command* command = nullptr;
  for (const auto& c : commands()) {
    if (std::strcmp(argv[1], c.name) == 0) command = &c;
  }
  if (command == nullptr) {
    std::fprintf(stderr, "bis: unknown command '%s' (see bis --help)\n",
                 argv[1]);
    return kExitUsage;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& a : args) {
    if (a == "--help" || a == "-h" || a == "--helpfull") {
      print_help(*command);
      return kExitOk;
    }
  }
  // Repeatable flags are taken out before gflags, which keeps only the last.
  std::vector<std::string> rest = args;
  std::vector<std::string> repeated;
  for (const char* name :
       {"param", "robot_param", "human_param", "disturbance"}) {
    for (auto& v : take_repeated_flag(&rest, name))
      repeated.push_back("--" + std::string(name) + "=" + v);
  }
  std::vector<std::string> positional;
  gflags::SetUsageMessage(command->usage);
  if (!parse_command_flags(*command, rest, &positional)) return kExitUsage;
  if (!FLAGS_python.empty() && !use_python_bridge(command->name))
    return kExitUsage;
  set_library_config_from_flags();
  positional.insert(positional.end(), repeated.begin(), repeated.end());
  return command->run(positional);
}
