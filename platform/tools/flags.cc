// Parsing a subcommand's flags. gflags' own parser is not used: it exits 1
// (the code of a negative finding, such as diff's "differs") on a bad
// value, and takes a single-dash word it does not know for a positional
// argument, so `-controler=ssa` ran with the default controller.
#include "flags.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "execution.h"
#include "loader/nearest_name.h"

DECLARE_string(episode_timeout);

namespace bis::tools {
namespace {

// Integer flags whose type admits values that make no sense, some of which
// exhaust memory or start a process per episode.
struct IntLimit {
  const char* name;
  long long min, max;
  const char* expected;
};
constexpr IntLimit kIntLimits[] = {
    {"jobs", 0, 256, "0 (one per core) to 256"},
    {"resamples", 1, 1000000, "1 to 1000000"},
    {"splits", 0, 100000, "0 to 100000"},
};

std::string what_type_expects(const std::string& type) {
  if (type == "bool") return "true or false";
  if (type == "int32" || type == "int64") return "an integer";
  if (type == "uint32" || type == "uint64") return "an integer >= 0";
  if (type == "double") return "a number";
  return "a " + type;
}

// The flag's info if it is one of the command's; "--noX" names X when X is
// a boolean.
bool find_flag(const Command& command, const std::string& name,
               gflags::CommandLineFlagInfo* info, bool* negated) {
  *negated = false;
  if (gflags::GetCommandLineFlagInfo(name.c_str(), info))
    return flag_belongs(*info, command);
  if (name.rfind("no", 0) == 0 &&
      gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), info) &&
      info->type == "bool") {
    *negated = true;
    return flag_belongs(*info, command);
  }
  return false;
}

std::string nearest_flag(const Command& command, const std::string& name) {
  std::vector<gflags::CommandLineFlagInfo> all;
  gflags::GetAllFlags(&all);
  std::vector<std::string> names;
  for (const auto& f : all)
    if (flag_belongs(f, command)) names.push_back(f.name);
  return host::nearest_name(name, names);
}

// Range checks of the command's numeric flags; "" when all are valid.
std::string check_limits(const Command& command) {
  for (const IntLimit& limit : kIntLimits) {
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(limit.name, &info) ||
        !flag_belongs(info, command))
      continue;
    const long long value =
        std::strtoll(info.current_value.c_str(), nullptr, 10);
    if (value < limit.min || value > limit.max)
      return "--" + info.name + ": expected " + limit.expected + ", got " +
             info.current_value;
  }
  gflags::CommandLineFlagInfo info;
  if (gflags::GetCommandLineFlagInfo("episode_timeout", &info) &&
      flag_belongs(info, command)) {
    try {
      (void)parse_duration(FLAGS_episode_timeout, "--episode_timeout");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
  }
  return "";
}

}  // namespace

bool flag_belongs(const gflags::CommandLineFlagInfo& flag,
                  const Command& command) {
  const std::string file = flag.filename;
  if (file.find(command.source) != std::string::npos) return true;
  if (file.find("tools/common_flags.cc") == std::string::npos) return false;
  const std::string list = std::string(",") + command.shared_flags + ",";
  return list.find("," + flag.name + ",") != std::string::npos;
}

bool parse_command_flags(const Command& command,
                         const std::vector<std::string>& args,
                         std::vector<std::string>* positional) {
  auto fail = [&](const std::string& message) {
    std::fprintf(stderr, "bis %s: %s\n", command.name,
                 host::printable(message).c_str());
    return false;
  };
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--") {
      positional->insert(positional->end(), args.begin() + i + 1, args.end());
      break;
    }
    if (a.size() < 2 || a[0] != '-') {
      positional->push_back(a);
      continue;
    }
    const size_t dashes = a[1] == '-' ? 2 : 1;
    const size_t eq = a.find('=');
    const std::string name = a.substr(
        dashes, eq == std::string::npos ? std::string::npos : eq - dashes);
    const std::string typed = a.substr(0, dashes) + name;
    gflags::CommandLineFlagInfo info;
    bool negated = false;
    if (name.empty() || !find_flag(command, name, &info, &negated)) {
      const std::string near = nearest_flag(command, name);
      return fail("unknown flag " + typed +
                  (near.empty() ? "" : " (did you mean --" + near + "?)") +
                  "; see bis " + command.name + " --help");
    }
    std::string value;
    if (eq != std::string::npos) {
      if (negated)
        return fail(typed + ": takes no value (use --" + info.name + "=false)");
      value = a.substr(eq + 1);
    } else if (info.type == "bool") {
      value = negated ? "false" : "true";
    } else if (i + 1 < args.size()) {
      value = args[++i];
    } else {
      return fail("--" + info.name + ": missing its value (" +
                  what_type_expects(info.type) + ")");
    }
    if (gflags::SetCommandLineOption(info.name.c_str(), value.c_str())
            .empty()) {
      std::string expected = what_type_expects(info.type);
      for (const IntLimit& limit : kIntLimits)
        if (info.name == limit.name) expected = limit.expected;
      return fail("--" + info.name + ": expected " + expected + ", got '" +
                  value + "'");
    }
  }
  const std::string error = check_limits(command);
  return error.empty() || fail(error);
}

}  // namespace bis::tools
