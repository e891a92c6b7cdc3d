// Running the `bis` binary the way a user does, from tests.
#ifndef BIS_TESTS_SUPPORT_COMMAND_HPP_
#define BIS_TESTS_SUPPORT_COMMAND_HPP_

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace bis::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

/// Runs a shell command line, capturing its output and exit code.
inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  std::FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0)
    r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Runs `bis <args>` from the build tree.
inline CommandResult run_bis(const std::string& args) {
  return run_command(std::string(BIS_BINARY) + " " + args);
}

/// A fresh empty folder under the build tree's test scratch area.
inline std::string scratch_dir(const std::string& name) {
  const std::string dir = std::string(BIS_TEST_SCRATCH) + "/" + name;
  run_command("rm -rf '" + dir + "' && mkdir -p '" + dir + "'");
  return dir;
}

}  // namespace bis::testing

#endif  // BIS_TESTS_SUPPORT_COMMAND_HPP_
