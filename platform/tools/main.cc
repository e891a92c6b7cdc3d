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
#include "loader/plugin_registry.h"
#include "results/provenance.h"
#include "run/worker_pool.h"

DECLARE_string(plugins);
DECLARE_string(python);
DECLARE_string(urdf);
DECLARE_string(package_path);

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

bool flag_belongs(const gflags::CommandLineFlagInfo& flag,
                  const Command& command) {
  const std::string file = flag.filename;
  if (file.find(command.source) != std::string::npos) return true;
  if (file.find("tools/common_flags.cc") == std::string::npos) return false;
  const std::string list = std::string(",") + command.shared_flags + ",";
  return list.find("," + flag.name + ",") != std::string::npos;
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
  bis::host::set_library_config(
      {{BIS_CONFIG_URDF, absolute_list(urdf, ',')},
       {BIS_CONFIG_PYTHON, FLAGS_python},
       {BIS_CONFIG_PACKAGE_PATH, absolute_list(packages, ':')}});
}

}  // namespace bis::tools

int main(int argc, char** argv) {
  using namespace bis::tools;
  // The hidden worker mode of isolated runs (run/worker_pool.h):
  // `bis __episode_worker --plugins=LIST`, tasks on fd 3, episodes on fd 4.
  // `bis __episode_worker --plugins=LIST [--library_config=KEY=VALUE...]`.
  if (argc >= 3 && !std::strcmp(argv[1], bis::host::kWorkerArgument) &&
      !std::strncmp(argv[2], "--plugins=", 10)) {
    bis::host::LibraryConfig config;
    const size_t prefix = std::strlen(bis::host::kWorkerConfigArgument);
    for (int i = 3; i < argc; ++i) {
      const std::string a = argv[i];
      const size_t eq = a.find('=', prefix);
      if (a.compare(0, prefix, bis::host::kWorkerConfigArgument) != 0 ||
          eq == std::string::npos)
        return kExitUsage;
      config.emplace_back(a.substr(prefix, eq - prefix), a.substr(eq + 1));
    }
    return bis::host::worker_main(argv[2] + 10, config,
                                  bis::host::kWorkerTaskFd,
                                  bis::host::kWorkerEpisodeFd);
  }
  for (int i = 0; i < argc; ++i) {
    if (i) g_command_line += " ";
    g_command_line += argv[i];
  }
  if (argc == 2 && !std::strcmp(argv[1], "--version")) {
    std::fputs(bis::host::version_report().c_str(), stdout);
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
  for (const char* name : {"param", "robot_param"}) {
    for (auto& v : take_repeated_flag(&rest, name))
      repeated.push_back("--" + std::string(name) + "=" + v);
  }
  // Unknown flags get a clear line and exit code 2 (gflags would exit 1).
  for (const auto& a : rest) {
    if (a.rfind("--", 0) != 0 || a == "--") continue;
    std::string name = a.substr(2, a.find('=') - 2);
    gflags::CommandLineFlagInfo info;
    const bool known =
        gflags::GetCommandLineFlagInfo(name.c_str(), &info) ||
        (name.rfind("no", 0) == 0 &&
         gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), &info));
    if (!known || !flag_belongs(info, *command)) {
      std::fprintf(stderr, "bis %s: unknown flag --%s (see bis %s --help)\n",
                   command->name, name.c_str(), command->name);
      return kExitUsage;
    }
  }
  std::vector<char*> gargv;
  std::string prog = std::string("bis ") + command->name;
  gargv.push_back(prog.data());
  for (auto& a : rest) gargv.push_back(a.data());
  int gargc = static_cast<int>(gargv.size());
  char** gptr = gargv.data();
  gflags::SetUsageMessage(command->usage);
  gflags::AllowCommandLineReparsing();
  gflags::ParseCommandLineNonHelpFlags(&gargc, &gptr, true);
  if (!FLAGS_python.empty() && !use_python_bridge(command->name))
    return kExitUsage;
  set_library_config_from_flags();
  std::vector<std::string> positional(gptr + 1, gptr + gargc);
  positional.insert(positional.end(), repeated.begin(), repeated.end());
  return command->run(positional);
}
