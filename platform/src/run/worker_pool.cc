#include "run/worker_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "io/input_manifest.h"
#include "io/little_endian.h"
#include "io/proto_io.h"
#include "loader/params.h"
#include "sim/random_stream.h"

extern char** environ;

namespace bis::host {
namespace {

using Clock = std::chrono::steady_clock;

bool write_all(int fd, const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

// Reads exactly `size` bytes; false at end of input or on error.
bool read_exact(int fd, void* data, size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

void put_frame(std::string* out, const std::string& payload) {
  put_u32(out, static_cast<uint32_t>(payload.size()));
  out->append(payload);
}

bool read_frame(int fd, std::string* payload) {
  char head[4];
  if (!read_exact(fd, head, 4)) return false;
  payload->resize(get_u32(head));
  return read_exact(fd, payload->data(), payload->size());
}

// The code a process runs the plan with: its own executable (by inode: a
// running executable cannot be written to, only replaced) and, for every
// plugin the plan uses, the library and data files it loaded, by the hashes
// taken when they were loaded. The parent's is what the provenance records;
// a worker whose own differs (a file swapped since) refuses its episodes.
InputManifest code_identity(const RunPlan& plan) {
  InputManifest out;
  struct stat self {};
  if (::stat("/proc/self/exe", &self) == 0)
    out.push_back({"the bis executable", "inode " +
                                             std::to_string(self.st_dev) + ":" +
                                             std::to_string(self.st_ino)});
  std::vector<const Plugin*> plugins;
  for (const auto& c : plan.configs)
    for (const Plugin* p : {c.robot, c.controller}) plugins.push_back(p);
  for (const Plugin* p : {plan.human.planar_model, plan.human.spatial_model,
                          plan.human.policy, plan.human.controller})
    if (p != nullptr) plugins.push_back(p);
  std::sort(plugins.begin(), plugins.end());
  plugins.erase(std::unique(plugins.begin(), plugins.end()), plugins.end());
  for (const Plugin* p : plugins) {
    const std::string who =
        std::string(kind_name(p->kind())) + " '" + std::string(p->name()) + "'";
    out.push_back({who + " library " + p->path.string(), p->content_hash});
    for (const DataFile& f : p->data_files)
      out.push_back({who + " data " + f.path, f.content_hash});
  }
  std::sort(out.begin(), out.end(), [](const InputItem& a, const InputItem& b) {
    return a.what < b.what;
  });
  return out;
}

// The plan as the workers receive it: the result skeleton (configurations
// with their parameters, options), every scenario, and the code identity
// the parent ran with.
std::string plan_message(const RunPlan& plan) {
  std::string out;
  put_frame(&out, serialize_deterministic(result_skeleton(plan)));
  put_u32(&out, static_cast<uint32_t>(plan.scenarios.size()));
  for (const auto& s : plan.scenarios)
    put_frame(&out, serialize_deterministic(s.scenario));
  put_frame(&out, manifest_text(code_identity(plan)));
  return out;
}

ParamSet params_from(
    const Plugin& plugin,
    const google::protobuf::RepeatedPtrField<bis::v1::ParamValue>& values) {
  std::vector<std::pair<std::string, std::string>> given;
  for (const auto& v : values)
    given.emplace_back(
        v.name(), v.choice().empty() ? format_number(v.value()) : v.choice());
  return resolve_params(plugin, given, "worker");
}

int fd_above(int fd) {
  // Keeps the parent's pipe ends clear of the numbers the worker uses.
  const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 10);
  ::close(fd);
  return moved;
}

struct Worker {
  pid_t pid = -1;
  int to = -1;    // tasks, parent -> worker
  int from = -1;  // episodes, worker -> parent
  bool busy = false;
  size_t task = 0;
  Clock::time_point started, deadline;
  std::string buffer;
};

void spawn(Worker* w, const ExecuteOptions& options, const std::string& plan) {
  int tasks[2], episodes[2];
  if (::pipe2(tasks, O_CLOEXEC) != 0 || ::pipe2(episodes, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot create a worker pipe: ") +
                             std::strerror(errno));
  for (int* fd : {&tasks[0], &tasks[1], &episodes[0], &episodes[1]})
    *fd = fd_above(*fd);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, tasks[0], kWorkerTaskFd);
  posix_spawn_file_actions_adddup2(&actions, episodes[1], kWorkerEpisodeFd);
  // Whatever a plugin prints goes to stderr, never into the protocol.
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  const std::string binary = options.worker_binary.string();
  const std::string plugins = "--plugins=" + options.plugins;
  const std::string host =
      kWorkerParentArgument + std::to_string(static_cast<long>(::getpid()));
  // The libraries' configuration (ABI 1.2) travels as arguments, so a
  // worker lists the same plugins as its parent.
  std::vector<std::string> config;
  for (const auto& [key, value] : library_config())
    config.push_back(std::string(kWorkerConfigArgument) + key + "=" + value);
  std::vector<char*> argv = {
      const_cast<char*>(binary.c_str()), const_cast<char*>(kWorkerArgument),
      const_cast<char*>(plugins.c_str()), const_cast<char*>(host.c_str())};
  for (std::string& c : config) argv.push_back(c.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, binary.c_str(), &actions, nullptr,
                               argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(tasks[0]);
  ::close(episodes[1]);
  if (rc != 0) {
    ::close(tasks[1]);
    ::close(episodes[0]);
    throw std::runtime_error("cannot start a worker (" + binary +
                             "): " + std::strerror(rc));
  }
  w->pid = pid;
  w->to = tasks[1];
  w->from = episodes[0];
  w->buffer.clear();
  // A worker that dies at once is noticed when its episode pipe closes.
  write_all(w->to, plan.data(), plan.size());
}

// Closes a worker's pipes and collects its exit status; kills it if it does
// not exit by itself within a second.
int reap(Worker* w, bool kill_first) {
  if (kill_first) ::kill(w->pid, SIGKILL);
  ::close(w->to);
  ::close(w->from);
  int status = 0;
  const auto give_up = Clock::now() + std::chrono::seconds(1);
  for (;;) {
    const pid_t r = ::waitpid(w->pid, &status, WNOHANG);
    if (r == w->pid || (r < 0 && errno != EINTR)) break;
    if (r == 0 && Clock::now() > give_up) {
      ::kill(w->pid, SIGKILL);
      ::waitpid(w->pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  *w = Worker{};
  return status;
}

std::string crash_reason(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "killed by signal " + std::to_string(sig) + " (" + signal_name(sig) +
           ")";
  }
  if (WIFEXITED(status))
    return "worker exited with code " + std::to_string(WEXITSTATUS(status)) +
           " during the episode";
  return "worker ended during the episode";
}

}  // namespace

std::string signal_name(int sig) {
  switch (sig) {
    case SIGHUP:
      return "SIGHUP";
    case SIGINT:
      return "SIGINT";
    case SIGQUIT:
      return "SIGQUIT";
    case SIGILL:
      return "SIGILL";
    case SIGTRAP:
      return "SIGTRAP";
    case SIGABRT:
      return "SIGABRT";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGKILL:
      return "SIGKILL";
    case SIGSEGV:
      return "SIGSEGV";
    case SIGPIPE:
      return "SIGPIPE";
    case SIGALRM:
      return "SIGALRM";
    case SIGTERM:
      return "SIGTERM";
    case SIGXCPU:
      return "SIGXCPU";
    case SIGSYS:
      return "SIGSYS";
    default:
      return "signal " + std::to_string(sig);
  }
}

void run_isolated(const RunPlan& plan, const std::vector<size_t>& todo,
                  const ExecuteOptions& options,
                  const std::function<void(size_t, bis::v1::Episode)>& finish) {
  const std::string plan_bytes = plan_message(plan);
  // Clamped so that a huge limit cannot overflow the clock's nanoseconds
  // (1e10 s would wrap to about a second); a year is as good as forever.
  const auto limit =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
          std::clamp(options.episode_timeout, 0.0, 365 * 86400.0)));
  // A dead worker's pipe must give EPIPE, not kill the host.
  struct sigaction ignore {
  }, old{};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &old);

  // An episode that did not come back: its identity, status and reason.
  auto lost = [&](const Worker& w, bis::v1::Episode::Status status,
                  const std::string& reason) {
    const size_t k = w.task;
    bis::v1::Episode e = episode_identity(plan, k);
    e.set_status(status);
    e.set_reason(reason);
    e.mutable_timing()->set_episode_seconds(
        std::chrono::duration<double>(Clock::now() - w.started).count());
    finish(k, std::move(e));
  };

  std::vector<Worker> workers(
      std::max<size_t>(1, std::min<size_t>(options.jobs, todo.size())));
  size_t next = 0, remaining = todo.size();
  std::vector<pollfd> fds;
  std::vector<Worker*> polled;
  char chunk[65536];
  while (remaining > 0) {
    for (auto& w : workers) {
      if (w.busy || next >= todo.size()) continue;
      if (w.pid < 0) spawn(&w, options, plan_bytes);
      w.task = todo[next++];
      w.busy = true;
      w.started = Clock::now();
      w.deadline = w.started + limit;
      std::string task;
      put_u64(&task, w.task);
      write_all(w.to, task.data(), task.size());
    }
    fds.clear();
    polled.clear();
    auto wake = Clock::time_point::max();
    for (auto& w : workers) {
      if (!w.busy) continue;
      fds.push_back({w.from, POLLIN, 0});
      polled.push_back(&w);
      wake = std::min(wake, w.deadline);
    }
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(
                          wake - Clock::now())
                          .count() +
                      1;
    const int n =
        ::poll(fds.data(), fds.size(),
               static_cast<int>(std::clamp<long long>(wait, 0, 1000)));
    if (n < 0 && errno != EINTR)
      throw std::runtime_error(std::string("waiting for workers: ") +
                               std::strerror(errno));
    for (size_t i = 0; i < polled.size(); ++i) {
      Worker& w = *polled[i];
      if (n > 0 && fds[i].revents != 0) {
        const ssize_t got = ::read(w.from, chunk, sizeof(chunk));
        if (got < 0 && (errno == EINTR || errno == EAGAIN)) continue;
        if (got <= 0) {
          const Worker dead = w;
          const int status = reap(&w, false);
          lost(dead, bis::v1::Episode::CRASHED, crash_reason(status));
          --remaining;
          continue;
        }
        w.buffer.append(chunk, static_cast<size_t>(got));
        if (w.buffer.size() < 4) continue;
        const size_t size = get_u32(w.buffer.data());
        if (w.buffer.size() < 4 + size) continue;
        bis::v1::Episode e;
        if (!e.ParseFromArray(w.buffer.data() + 4, static_cast<int>(size))) {
          const Worker bad = w;
          reap(&w, true);
          lost(bad, bis::v1::Episode::CRASHED,
               "worker sent a malformed episode");
        } else {
          w.buffer.erase(0, 4 + size);
          w.busy = false;
          finish(w.task, std::move(e));
        }
        --remaining;
      } else if (Clock::now() >= w.deadline) {
        const Worker slow = w;
        reap(&w, true);
        lost(slow, bis::v1::Episode::TIMEOUT,
             "exceeded the time limit of " +
                 format_number(options.episode_timeout) +
                 " s per episode (worker killed)");
        --remaining;
      }
    }
  }
  // Idle workers exit when their task pipe closes.
  for (auto& w : workers) {
    if (w.pid >= 0) reap(&w, false);
  }
  ::sigaction(SIGPIPE, &old, nullptr);
}

int worker_main(const std::string& plugins, const LibraryConfig& config,
                int in_fd, int out_fd, pid_t host_pid) {
  // A worker must not outlive its host (killed with SIGKILL, it could not
  // stop its workers, which would go on running a looping plugin). The
  // death signal is set here, after exec, as posix_spawn offers no hook in
  // the child; the host may have died before it was set, which the parent
  // check below catches (the worker was reparented by then). The host spawns
  // and reaps its workers from the one thread that runs run_isolated, so
  // the signal, which follows the spawning thread, fires only with the host.
  if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != host_pid)
    return 3;
  try {
    set_library_config(config);
    const PluginRegistry registry = load_plugins(plugins);
    std::string blob;
    if (!read_frame(in_fd, &blob)) return 0;
    bis::v1::ResultFile skeleton;
    if (!skeleton.ParseFromString(blob))
      throw std::runtime_error("malformed plan");
    RunPlan plan;
    plan.experiment = skeleton.experiment();
    set_options(&plan, skeleton.options());
    plan.replications =
        std::max<int>(1, static_cast<int>(skeleton.replications()));
    for (const auto& c : skeleton.configurations()) {
      ConfigSpec spec;
      spec.robot = &registry.get(c.robot(), BIS_KIND_ROBOT);
      spec.robot_params = params_from(*spec.robot, c.robot_params());
      spec.controller = &registry.get(c.controller(), BIS_KIND_CONTROLLER);
      spec.controller_params =
          params_from(*spec.controller, c.controller_params());
      if (c.controller_label() != c.controller())
        spec.label = c.controller_label();
      spec.disturbances =
          disturbances_from(c.disturbances(), "configuration " + c.id());
      plan.configs.push_back(std::move(spec));
    }
    char head[4];
    if (!read_exact(in_fd, head, 4)) return 0;
    plan.scenarios.resize(get_u32(head));
    for (auto& s : plan.scenarios) {
      if (!read_frame(in_fd, &blob) || !s.scenario.ParseFromString(blob))
        throw std::runtime_error("malformed plan");
    }
    if (needs_human_agents(plan))
      plan.human = human_agent(registry, skeleton.options());
    InputManifest expected;
    if (!read_frame(in_fd, &blob) || !parse_manifest(blob, &expected))
      throw std::runtime_error("malformed plan");
    // Episodes run only with the code the parent's provenance records.
    const std::string change = manifest_change(expected, code_identity(plan));
    char task[8];
    while (read_exact(in_fd, task, sizeof(task))) {
      // The task is the episode's global index (put_u64).
      const size_t k = get_u64(task);
      bis::v1::Episode e;
      if (change.empty()) {
        e = run_episode(episode_request(plan, k));
      } else {
        e = episode_identity(plan, k);
        e.set_status(bis::v1::Episode::FAILED);
        e.set_reason(
            "not run: this worker loaded other code than the "
            "sweep's provenance records (" +
            change + ")");
      }
      std::string out;
      put_frame(&out, serialize_deterministic(e));
      if (!write_all(out_fd, out.data(), out.size())) return 0;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis worker: %s\n", e.what());
    return 3;
  }
}

}  // namespace bis::host
