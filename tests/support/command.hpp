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

#ifdef BIS_MPIEXEC
/// `bis <args>` under mpirun on this machine with `ranks` ranks: root needs
/// Open MPI's consent, and a 2-core machine needs --oversubscribe for 3
/// ranks. In a sanitizer build leak checks are off for the ranks: Open
/// MPI's runtime leaks at exit from components it has already unloaded,
/// which LeakSanitizer can neither attribute nor suppress (every other test
/// checks for leaks).
inline CommandResult mpirun(int ranks, const std::string& args) {
  return run_command(
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
      "ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" timeout 120 " +
      std::string(BIS_MPIEXEC) + " --oversubscribe -np " +
      std::to_string(ranks) + " " + BIS_BINARY + " " + args);
}
#endif

}  // namespace bis::testing

#endif  // BIS_TESTS_SUPPORT_COMMAND_HPP_
