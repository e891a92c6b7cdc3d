// bis_python_bridge: controllers written in Python as plugins of the C ABI.
// `bis run|sweep --python=module:Class,...` loads this library, whose
// configuration (ABI 1.2's BIS_CONFIG_PYTHON) names the classes; it starts
// one interpreter per process, imports each class and gives it a controller
// table built from its attributes, so the host checks its parameters like
// any plugin's (docs/design/python.md, step 3). Every Python source file the
// classes loaded from outside the Python installation is declared as the
// library's data, so an edited class is a different input.
//
// A class: `name` ([a-z0-9_]+), optional `version` and `summary`, `params`
// (a dict name -> (default, min, max, doc), in declaration order), a
// constructor taking a dict of parameter values, and
// `compute_control(self, input)` returning u (array-like, n_u) or a dict
// with "u" and any of "phi", "lf_phi", "lg_phi", "slack", "critical_pair",
// "intervened", "active_constraints", "solver_status".
#include <dlfcn.h>
#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bis/library.hpp"
#include "bis/plugin.hpp"

namespace py = pybind11;

namespace {

// Classes one configuration may name.
constexpr int kMaxClasses = 64;

struct PyClass {
  std::string spec, name, version, summary;
  std::string who;  // "Python controller 'name' (spec)", for the exit guards
  std::deque<std::string> text;  // storage behind the declarations' char*
  std::vector<bis_param_decl> decls;
  py::object cls;
};

py::object& namespace_type() {
  static auto* t =
      new py::object(py::module_::import("types").attr("SimpleNamespace"));
  return *t;
}

// "ValueError: message": the last line of the traceback, as the reason.
std::string last_line(const py::error_already_set& e) {
  std::string what = e.what();
  // pybind11's what() is "Type: message\n\nAt:\n..." (the trace after).
  const size_t cut = what.find('\n');
  return cut == std::string::npos ? what : what.substr(0, cut);
}

// Read-only NumPy views over the host's buffers (valid during the call).
py::array view(const double* p, std::vector<py::ssize_t> shape,
               std::vector<py::ssize_t> strides) {
  py::array a(py::dtype::of<double>(), std::move(shape), std::move(strides), p,
              py::none());
  py::detail::array_proxy(a.ptr())->flags &=
      ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
py::array vec(const double* p, size_t n) {
  return view(p, {static_cast<py::ssize_t>(n)}, {sizeof(double)});
}
// Column-major rows x cols.
py::array mat(const double* p, size_t rows, size_t cols) {
  return view(
      p, {static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)},
      {sizeof(double), static_cast<py::ssize_t>(rows * sizeof(double))});
}

void fill_input(const bis::ControlInput& in, py::object& ns) {
  const size_t nx = in.state_dim(), nu = in.control_dim();
  ns.attr("dt") = in.dt();
  ns.attr("x") = vec(in.x.data(), nx);
  ns.attr("u0") = vec(in.u0.data(), nu);
  ns.attr("f") = vec(in.f.data(), nx);
  ns.attr("g") = mat(in.g.data(), nx, nu);
  ns.attr("u_min") = vec(in.u_min.data(), nu);
  ns.attr("u_max") = vec(in.u_max.data(), nu);
  ns.attr("metric") = in.has_metric()
                          ? py::object(mat(in.metric().data(), nu, nu))
                          : py::object(py::none());
  py::list pairs;
  for (int i = 0; i < in.pair_count(); ++i) {
    const bis::ObstaclePair p = in.pair(i);
    py::object o = namespace_type()();
    o.attr("distance") = p.distance();
    o.attr("distance_rate") = p.distance_rate();
    o.attr("robot_point") = vec(p.robot_point().data(), 3);
    o.attr("robot_point_velocity") = vec(p.robot_point_velocity().data(), 3);
    o.attr("obstacle_point") = vec(p.obstacle_point().data(), 3);
    o.attr("obstacle_point_velocity") =
        vec(p.obstacle_point_velocity().data(), 3);
    o.attr("obstacle_point_acceleration") =
        vec(p.obstacle_point_acceleration().data(), 3);
    o.attr("body") = p.body();
    o.attr("jacobian") = mat(p.jacobian().data(), 6, nx);
    o.attr("obstacle_state") =
        vec(p.obstacle_state().data(), p.obstacle_state().size());
    pairs.append(o);
  }
  ns.attr("pairs") = pairs;
}

// Copies a returned u (and the optional diagnostics) into the output.
void read_output(const py::handle& r, bis::ControlOutput& out) {
  const size_t nu = static_cast<size_t>(out.u.size());
  py::object u = py::reinterpret_borrow<py::object>(r);
  const bool is_dict = py::isinstance<py::dict>(r);
  if (is_dict) u = r["u"];
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>(u);
  if (a.ndim() != 1 || static_cast<size_t>(a.shape(0)) != nu)
    throw bis::Error(BIS_STATUS_INVALID_ARGUMENT,
                     "compute_control returned u of shape " +
                         py::str(a.attr("shape")).cast<std::string>() +
                         ", expected (" + std::to_string(nu) + ",)");
  std::memcpy(out.u.data(), a.data(), nu * sizeof(double));
  if (!is_dict) return;
  const py::dict d = py::reinterpret_borrow<py::dict>(r);
  if (d.contains("phi")) out.set_phi(d["phi"].cast<double>());
  if (d.contains("lf_phi")) out.set_lf_phi(d["lf_phi"].cast<double>());
  if (d.contains("slack")) out.set_slack(d["slack"].cast<double>());
  if (d.contains("critical_pair"))
    out.set_critical_pair(
        static_cast<int>(d["critical_pair"].cast<uint32_t>()));
  if (d.contains("intervened"))
    out.set_intervened(d["intervened"].cast<bool>());
  if (d.contains("active_constraints"))
    out.set_active_constraints(
        static_cast<int>(d["active_constraints"].cast<uint32_t>()));
  if (d.contains("solver_status"))
    out.set_solver_status(
        static_cast<bis::SolverStatus>(d["solver_status"].cast<int32_t>()));
  if (d.contains("lg_phi")) {
    auto g = py::array_t<double, py::array::c_style | py::array::forcecast>(
        d["lg_phi"]);
    if (g.ndim() != 1 || static_cast<size_t>(g.shape(0)) != nu)
      throw bis::Error(BIS_STATUS_INVALID_ARGUMENT,
                       "compute_control returned lg_phi of another size "
                       "than u");
    std::memcpy(out.lg_phi.data(), g.data(), nu * sizeof(double));
  }
}

// What Python is running for the bridge on this thread: "Python controller
// 'name' (spec)" or "--python: 'spec' (importing)", else null. Per thread:
// the interpreter passes the GIL between threads in the middle of calls.
// Read by the exit guards below, which run on the thread that exits.
thread_local const char* g_running = nullptr;

// Sets g_running for a scope.
class Running {
 public:
  explicit Running(const char* what) : saved_(g_running) { g_running = what; }
  ~Running() { g_running = saved_; }
  Running(const Running&) = delete;
  Running& operator=(const Running&) = delete;

 private:
  const char* saved_;
};

// Ends the process with exit code 2, after one line saying why.
[[noreturn]] void stop(const std::string& line) {
  std::fflush(stdout);
  std::fprintf(stderr, "bis: %s\n", line.c_str());
  std::fflush(stderr);
  ::_exit(2);
}

// A Python class that ends the process (os._exit, or exit() from C) would
// end bis with that code and no word, losing the run; inside a worker
// process it would be reported as the worker's exit. The bridge cannot
// contain it without isolation, so it names the class and exits with 2
// instead. os._exit (posix._exit) cannot be caught in Python and runs no
// atexit handlers: the interpreter's function is replaced by this one.
// exit() from C code (ctypes, an extension) runs std::atexit handlers:
// exit_guard names the class when it happens during one of its calls. An
// exit by a signal (os.kill) is not seen here; isolation reports it.
void refused_exit(py::object code) {
  const char* what = g_running;
  stop(std::string(what != nullptr ? what : "a Python controller") +
       " called os._exit(" + py::repr(code).cast<std::string>() +
       "): a controller may not end the bis process");
}
void exit_guard() {
  const char* what = g_running;
  if (what != nullptr)
    stop(std::string(what) +
         " ended the process (exit from C code): a controller may not end "
         "the bis process");
}

// Installs the exit guards, in an interpreter the bridge started (never in
// a Python program's own interpreter, which loads libraries through the bis
// module).
void guard_exits() {
  const py::cpp_function f(&refused_exit, py::name("_exit"), py::arg("status"));
  py::module_::import("os").attr("_exit") = f;
  py::module_::import("posix").attr("_exit") = f;
  std::atexit(&exit_guard);
}

// Bounds each import by the configured time limit: an import that never
// returns (an endless loop at module level) would hang bis. Python cannot
// be interrupted reliably from another thread (a loop in C code, or one
// catching every exception), so the watchdog names the class and ends the
// process with exit code 2.
class ImportWatchdog {
 public:
  explicit ImportWatchdog(double seconds) : seconds_(seconds) {
    thread_ = std::thread([this] { watch(); });
  }
  ~ImportWatchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      finished_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  ImportWatchdog(const ImportWatchdog&) = delete;
  ImportWatchdog& operator=(const ImportWatchdog&) = delete;

  // Starts the clock for `spec`.
  void start(const std::string& spec) {
    std::lock_guard<std::mutex> lock(mutex_);
    spec_ = spec;
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(seconds_));
    wake_.notify_all();
  }

 private:
  void watch() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!finished_) {
      if (spec_.empty()) {
        wake_.wait(lock);
      } else if (wake_.wait_until(lock, deadline_) == std::cv_status::timeout &&
                 !finished_ && std::chrono::steady_clock::now() >= deadline_) {
        char limit[32];
        std::snprintf(limit, sizeof(limit), "%g", seconds_);
        stop("--python: importing '" + spec_ +
             "' did not finish within the time limit of " + limit +
             " s (--episode_timeout)");
      }
    }
  }

  double seconds_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool finished_ = false;
  std::string spec_;
  std::chrono::steady_clock::time_point deadline_;
  std::thread thread_;
};

// The import time limit the host configured (bis sets it from
// --episode_timeout: tools/main.cc), 60 s when none.
double import_timeout(const bis::LibraryConfig& config) {
  const std::string text = config.value("python_import_timeout");
  char* end = nullptr;
  const double seconds = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(seconds > 0) || seconds > 1e6)
    return 60;
  return seconds;
}

// Runs f with the GIL, Python's errors turned into bis::Error (the SDK's
// adapter reports them across the ABI). `who` names the class for the exit
// guards.
template <class F>
void with_gil(const char* who, F&& f) {
  py::gil_scoped_acquire gil;
  const Running running(who);
  try {
    f();
  } catch (py::error_already_set& e) {
    throw bis::Error(BIS_STATUS_INTERNAL, last_line(e));
  } catch (const py::cast_error& e) {
    throw bis::Error(BIS_STATUS_INVALID_ARGUMENT,
                     std::string("bad return value: ") + e.what());
  }
}

// One instance of a Python class, as an SDK controller made from its class.
class PythonController {
 public:
  PythonController(const PyClass& c, const bis::Params& params)
      : who_(c.who.c_str()) {
    with_gil(who_, [&] {
      py::dict kwargs;
      for (const auto& d : c.decls)
        kwargs[py::str(d.name)] = params.real(d.name);
      controller_ = c.cls(kwargs);
      input_ = namespace_type()();
    });
  }
  ~PythonController() {
    // Python objects are released with the GIL held.
    py::gil_scoped_acquire gil;
    controller_ = py::object();
    input_ = py::object();
  }
  PythonController(const PythonController&) = delete;
  PythonController& operator=(const PythonController&) = delete;

  void compute_control(const bis::ControlInput& in, bis::ControlOutput& out) {
    with_gil(who_, [&] {
      fill_input(in, input_);
      const py::object r = controller_.attr("compute_control")(input_);
      read_output(r, out);
    });
  }

 private:
  const char* who_;  // PyClass::who
  py::object controller_;
  py::object input_;  // a types.SimpleNamespace refilled every frame
};

// Libraries load with RTLD_LOCAL, which would hide libpython's symbols from
// the extension modules Python imports (NumPy's): make them global.
void make_python_global() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&Py_IsInitialized), &info) != 0 &&
      info.dli_fname != nullptr)
    (void)dlopen(info.dli_fname, RTLD_NOW | RTLD_GLOBAL | RTLD_NOLOAD);
}

std::string text_of(const py::handle& o) {
  return py::str(o).cast<std::string>();
}

// Imports "module:Class" or "path/file.py:Class".
PyClass import_class(const std::string& spec) {
  const size_t colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == spec.size())
    throw std::runtime_error("'" + spec +
                             "': expected module:Class or file.py:Class");
  std::string module = spec.substr(0, colon);
  const std::string cls_name = spec.substr(colon + 1);
  if (module.size() > 3 && module.compare(module.size() - 3, 3, ".py") == 0) {
    const size_t slash = module.rfind('/');
    const std::string dir =
        slash == std::string::npos ? "." : module.substr(0, slash);
    py::module_::import("sys").attr("path").attr("insert")(0, dir);
    module = module.substr(slash == std::string::npos ? 0 : slash + 1);
    module.resize(module.size() - 3);
  }
  PyClass c;
  c.spec = spec;
  c.cls = py::module_::import(module.c_str()).attr(cls_name.c_str());
  c.name = text_of(c.cls.attr("name"));
  c.who = "Python controller '" + c.name + "' (" + spec + ")";
  c.version =
      py::hasattr(c.cls, "version") ? text_of(c.cls.attr("version")) : "0.0.0";
  c.summary = py::hasattr(c.cls, "summary")
                  ? text_of(c.cls.attr("summary"))
                  : "A controller written in Python (" + spec + ").";
  const py::dict params = py::hasattr(c.cls, "params")
                              ? py::dict(c.cls.attr("params"))
                              : py::dict();
  for (auto item : params) {
    const py::tuple t = py::reinterpret_borrow<py::object>(item.second);
    if (t.size() != 4)
      throw std::runtime_error("'" + spec + "': params['" +
                               text_of(item.first) +
                               "']: expected (default, min, max, doc)");
    const char* name = c.text.emplace_back(text_of(item.first)).c_str();
    const char* doc = c.text.emplace_back(text_of(t[3])).c_str();
    c.decls.push_back(bis::real_param(name, t[0].cast<double>(),
                                      t[1].cast<double>(), t[2].cast<double>(),
                                      doc));
  }
  return c;
}

// The Python source files loaded so far from outside the Python
// installation (the standard library and the site folders): the user's
// classes and what they import.
std::vector<std::string> user_sources() {
  const py::module_ sysconfig = py::module_::import("sysconfig");
  const py::module_ site = py::module_::import("site");
  std::vector<std::string> roots;
  const py::dict paths = sysconfig.attr("get_paths")();
  for (const char* key : {"stdlib", "platstdlib", "purelib", "platlib"})
    if (paths.contains(key)) roots.push_back(text_of(paths[key]));
  for (const auto& p : site.attr("getsitepackages")())
    roots.push_back(text_of(p));
  roots.push_back(text_of(site.attr("getusersitepackages")()));
  const py::module_ os_path = py::module_::import("os.path");
  std::vector<std::string> files;
  const py::dict modules = py::module_::import("sys").attr("modules");
  for (const auto& item : modules) {
    const py::object file = py::getattr(item.second, "__file__", py::none());
    if (!py::isinstance<py::str>(file)) continue;
    std::string path = text_of(os_path.attr("realpath")(file));
    if (path.size() < 3 || path.compare(path.size() - 3, 3, ".py") != 0)
      continue;
    bool installed = false;
    for (std::string root : roots) {
      root = text_of(os_path.attr("realpath")(root));
      installed =
          installed || path.compare(0, root.size() + 1, root + "/") == 0;
    }
    if (!installed) files.push_back(path);
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}

std::unique_ptr<bis::LibraryBuilder> make_library(
    const bis::LibraryConfig& config) {
  const std::vector<std::string> specs = config.list(BIS_CONFIG_PYTHON);
  if (specs.empty())
    throw std::runtime_error(
        "python bridge: no classes configured (use --python=module:Class)");
  if (specs.size() > static_cast<size_t>(kMaxClasses))
    throw std::runtime_error("--python: at most " +
                             std::to_string(kMaxClasses) + " classes, got " +
                             std::to_string(specs.size()));
  make_python_global();
  if (!Py_IsInitialized()) {
    py::initialize_interpreter();
    guard_exits();
    // The host calls from its own threads: each call takes the GIL.
    (void)PyEval_SaveThread();
  }
  auto lib = std::make_unique<bis::LibraryBuilder>();
  py::gil_scoped_acquire gil;
  // The function-local statics that import modules (the namespace type,
  // pybind11's NumPy API) are made here, by one thread: first made inside
  // a controller's call, a static's guard would be held across an import
  // that releases the GIL while another thread holding the GIL waits on
  // the guard (a deadlock of --noisolate --jobs=2 with a class that does
  // not import NumPy itself).
  (void)namespace_type();
  const double zero = 0;
  (void)py::array_t<double, py::array::c_style | py::array::forcecast>(
      vec(&zero, 1));
  ImportWatchdog watchdog(import_timeout(config));
  try {
    for (const auto& s : specs) {
      watchdog.start(s);
      const std::string who = "--python: '" + s + "' (importing)";
      const Running running(who.c_str());
      // Never destroyed: Python objects must not be released at exit,
      // without the GIL and possibly after the interpreter.
      const PyClass& c = *new PyClass(import_class(s));
      bis::PluginSpec spec(c.name, c.version, c.summary);
      for (const bis_param_decl& d : c.decls) spec.add_param(d);
      lib->add_controller<PythonController>(std::move(spec), c);
    }
    for (const std::string& f : user_sources()) lib->add_data_file(f);
  } catch (py::error_already_set& e) {
    throw std::runtime_error("--python: " + last_line(e));
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("--python: ") + e.what());
  }
  return lib;
}

}  // namespace

BIS_PLUGIN_LIBRARY_CONFIGURED(make_library)
