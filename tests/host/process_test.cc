// Processes and the command line: workers die with their host, Python
// classes that hang at import or end the process are stopped with a line
// naming them, and every malformed flag or out-of-range number is a usage
// error (exit 2) naming the flag and what it accepts.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "support/command.hpp"

extern char** environ;

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::run_command;
using bis::testing::scratch_dir;

const std::string kSmoke =
    std::string(BIS_SOURCE_DIR) + "/scenarios/smoke.experiment";
const std::string kBridge =
    std::string(BIS_BUILD_DIR) + "/lib/bis/python/bis_python_bridge.so";

// The pids of the processes whose parent is `parent`, and whether `pid` is
// still running (a zombie left to a parent that does not reap is not).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), {});
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}
bool running(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), {});
  const size_t close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() &&
         stat[close + 2] != 'Z' && stat[close + 2] != 'X';
}

TEST(Processes, WorkersDieWithTheirHost) {
  const std::string dir = scratch_dir("processes_host_killed");
  {
    std::ofstream out(dir + "/loop.experiment");
    out << "name: \"loops\"\nscenarios: \"" << BIS_SOURCE_DIR
        << "/scenarios/smoke\"\nrobots { plugin: \"ball2d\" }\n"
        << "controllers { plugin: \"fault_loop\" }\n";
  }
  // Both workers spin in the looping controller until killed.
  std::vector<std::string> args = {
      BIS_BINARY,
      "sweep",
      "--experiment=" + dir + "/loop.experiment",
      "--plugins=" + std::string(BIS_FIXTURE_DIR) + "/fixture_fault_loop.so",
      "--out=" + dir + "/loop.binpb",
      "--isolate",
      "--jobs=2",
      "--quiet"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null",
                                   O_WRONLY, 0);
  pid_t host = -1;
  ASSERT_EQ(
      ::posix_spawn(&host, BIS_BINARY, &actions, nullptr, argv.data(), environ),
      0);
  posix_spawn_file_actions_destroy(&actions);
  std::vector<pid_t> workers;
  const auto give_up =
      std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (workers.size() < 2 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    workers = children_of(host);
  }
  ASSERT_EQ(workers.size(), 2u) << "the sweep did not start its workers";
  ::kill(host, SIGKILL);
  ::waitpid(host, nullptr, 0);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  for (pid_t w : workers) {
    EXPECT_FALSE(running(w)) << "worker " << w << " outlived its host";
    ::kill(w, SIGKILL);  // not to leave a spinning process behind on failure
  }
}

// A Python class file in the scratch folder `dir`.
std::string python_file(const std::string& dir, const std::string& name,
                        const std::string& text) {
  std::ofstream(dir + "/" + name) << text;
  return dir + "/" + name;
}

const char* kExiter =
    "import os\n\n\nclass Exiter:\n    name = \"exiter\"\n    params = {}\n\n"
    "    def __init__(self, params):\n        pass\n\n"
    "    def compute_control(self, input):\n        os._exit(0)\n";
// Imports no NumPy: the bridge's first NumPy import happens in a call.
const char* kPlain =
    "class Plain:\n    name = \"plain\"\n    params = {}\n\n"
    "    def __init__(self, params):\n        pass\n\n"
    "    def compute_control(self, input):\n        return input.u0\n";

TEST(Processes, PythonImportThatNeverEndsIsStopped) {
  if (!std::filesystem::exists(kBridge)) GTEST_SKIP() << "built without Python";
  const std::string dir = scratch_dir("processes_python_import_loop");
  const std::string file =
      python_file(dir, "loop.py", "while True:\n    pass\n");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_command("timeout 30 " + std::string(BIS_BINARY) +
                             " run --python=" + file +
                             ":Loop --episode_timeout=1s --robot=ball2d "
                             "--out=" +
                             dir + "/r.binpb");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bis: --python: importing '" + file +
                          ":Loop' did not finish within the time limit of 1 s "
                          "(--episode_timeout)\n"),
            std::string::npos)
      << r.output;
}

TEST(Processes, PythonExitOutsideIsolationNamesTheController) {
  if (!std::filesystem::exists(kBridge)) GTEST_SKIP() << "built without Python";
  const std::string dir = scratch_dir("processes_python_exit");
  const std::string file = python_file(dir, "exiter.py", kExiter);
  auto r = run_command("timeout 30 " + std::string(BIS_BINARY) +
                       " run --python=" + file +
                       ":Exiter --controller=exiter --robot=ball2d "
                       "--noisolate --jobs=1 --out=" +
                       dir + "/r.binpb");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bis: Python controller 'exiter' (" + file +
                          ":Exiter) called os._exit(0): a controller may not "
                          "end the bis process\n"),
            std::string::npos)
      << r.output;
  // exit() from C code (here through ctypes) during a call.
  const std::string c_exit = python_file(
      dir, "cexit.py",
      "import ctypes\n\n\nclass CExit:\n    name = \"cexit\"\n"
      "    params = {}\n\n    def __init__(self, params):\n        pass\n\n"
      "    def compute_control(self, input):\n"
      "        ctypes.CDLL(None).exit(0)\n");
  r = run_command("timeout 30 " + std::string(BIS_BINARY) +
                  " run --python=" + c_exit +
                  ":CExit --controller=cexit --robot=ball2d --noisolate "
                  "--jobs=1 --out=" +
                  dir + "/c.binpb");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bis: Python controller 'cexit' (" + c_exit +
                          ":CExit) ended the process (exit from C code)"),
            std::string::npos)
      << r.output;
  // At import, too.
  const std::string early =
      python_file(dir, "early.py", "import os\nos._exit(0)\n");
  r = run_bis("plugins --python=" + early + ":Early");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'" + early + ":Early' (importing) called os._exit"),
            std::string::npos)
      << r.output;
}

TEST(Processes, PythonControllersOnTwoThreadsDoNotDeadlock) {
  if (!std::filesystem::exists(kBridge)) GTEST_SKIP() << "built without Python";
  const std::string dir = scratch_dir("processes_python_threads");
  const std::string file = python_file(dir, "plain.py", kPlain);
  const auto r = run_command("timeout 30 " + std::string(BIS_BINARY) +
                             " run --python=" + file +
                             ":Plain --controller=plain --robot=ball2d "
                             "--noisolate --jobs=2 --out=" +
                             dir + "/r.binpb");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

// `bis <args>` is a usage error (exit 2) with exactly the line `line`.
void expect_usage_error(const std::string& args, const std::string& line) {
  const auto r = run_bis(args);  // the line is the last of the output
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  EXPECT_EQ(r.output.substr(r.output.rfind('\n', r.output.size() - 2) + 1),
            line + "\n")
      << args;
}

TEST(CommandLine, NumbersOutOfRangeAreUsageErrors) {
  const std::string dir = scratch_dir("processes_numeric_limits");
  const std::string out = " --out=" + dir + "/r.binpb";
  expect_usage_error("run --episode_timeout=1e10s" + out,
                     "bis run: --episode_timeout: expected a duration from "
                     "1ms to 1000000s such as 60s, 500ms or 2m, got '1e10s'");
  expect_usage_error("run --jobs=-1" + out,
                     "bis run: --jobs: expected 0 (one per core) to 256, got "
                     "-1");
  expect_usage_error(
      "sweep --isolate --jobs=10000 --experiment=" + kSmoke + out,
      "bis sweep: --jobs: expected 0 (one per core) to 256, "
      "got 10000");
  expect_usage_error("run --jobs=99999999999" + out,
                     "bis run: --jobs: expected 0 (one per core) to 256, got "
                     "'99999999999'");
  expect_usage_error(
      "leaderboard --resamples=2000000000 --report=none "
      "--results=" +
          dir + " --experiment=" + kSmoke,
      "bis leaderboard: --resamples: expected 1 to 1000000, "
      "got 2000000000");
  expect_usage_error(
      "leaderboard --splits=2000000000 --report=none "
      "--results=" +
          dir + " --experiment=" + kSmoke,
      "bis leaderboard: --splits: expected 0 to 100000, got "
      "2000000000");
  expect_usage_error("generate --count=4000000000 --out=" + dir + "/set",
                     "bis generate: --count: expected 1 to 100000, got "
                     "4000000000");
  expect_usage_error("generate --count=1 --seconds=1e9 --out=" + dir + "/set",
                     "bis generate: --seconds: expected a number > 0 giving 1 "
                     "to 360000 frames at --fps=20 (at most 18000 s), got "
                     "1e+09");
  ASSERT_EQ(run_bis("run --robot=ball2d --out=" + dir + "/one.binpb").exit_code,
            0);
  expect_usage_error(
      "replay " + dir +
          "/one.binpb --episode=99999999999999999999 --out=" + dir + "/r.html",
      "bis replay: --episode: index 99999999999999999999 out "
      "of range (the result has 4 episodes)");
}

TEST(CommandLine, MisspeltFlagsAreRefusedInEveryForm) {
  const std::string out =
      " --out=" + scratch_dir("processes_misspelt_flags") + "/r.binpb";
  for (const std::string dashes : {"-", "--"})
    expect_usage_error("run " + dashes + "controler=ssa" + out,
                       "bis run: unknown flag " + dashes +
                           "controler (did you mean --controller?); see bis "
                           "run --help");
  expect_usage_error("run -controler ssa" + out,
                     "bis run: unknown flag -controler (did you mean "
                     "--controller?); see bis run --help");
  expect_usage_error("run --robot=ball2d junk" + out,
                     "bis run: unexpected argument 'junk'");
}

TEST(CommandLine, UnparsableValuesAreUsageErrors) {
  const std::string out =
      " --out=" + scratch_dir("processes_unparsable") + "/r.binpb";
  expect_usage_error("run --jobs=abc" + out,
                     "bis run: --jobs: expected 0 (one per core) to 256, got "
                     "'abc'");
  expect_usage_error("diff --rtol=tiny a b",
                     "bis diff: --rtol: expected a number, got 'tiny'");
  expect_usage_error("run --force=maybe" + out,
                     "bis run: --force: expected true or false, got 'maybe'");
  expect_usage_error("run --jobs",
                     "bis run: --jobs: missing its value (an integer)");
}

}  // namespace
}  // namespace bis::host
