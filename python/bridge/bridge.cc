// bis_python_bridge: controllers written in Python as plugins of the C ABI.
// `bis run|sweep --python=module:Class,...` loads this library with the
// classes named in BIS_PYTHON_CONTROLLERS; it starts one interpreter per
// process, imports each class and gives it a controller table built from
// its attributes, so the host checks its parameters like any plugin's
// (docs/design/python.md, step 3).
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

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "bis/plugin.hpp"

namespace py = pybind11;

namespace {

// The C ABI's create() carries no table pointer, so each class gets its own
// trampoline instance; this many classes per process.
constexpr int kMaxClasses = 16;

struct PyClass {
  std::string spec, name, version, summary;
  std::deque<std::string> text;  // storage behind the declarations' char*
  std::vector<bis_param_decl> decls;
  py::object cls;
};

struct Instance {
  py::object controller;
  py::object input;  // a types.SimpleNamespace refilled every frame
};

// Never destroyed: Python objects must not be released at exit, without
// the GIL and possibly after the interpreter.
std::vector<PyClass>& classes() {
  static auto* c = new std::vector<PyClass>;
  return *c;
}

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

void fill_input(const bis_control_input& in, py::object& ns) {
  const size_t nx = in.state_dim, nu = in.control_dim;
  ns.attr("dt") = in.dt;
  ns.attr("x") = vec(in.x, nx);
  ns.attr("u0") = vec(in.u0, nu);
  ns.attr("f") = vec(in.f, nx);
  ns.attr("g") = mat(in.g, nx, nu);
  ns.attr("u_min") = vec(in.u_min, nu);
  ns.attr("u_max") = vec(in.u_max, nu);
  const bool has_metric =
      in.struct_size >=
          offsetof(bis_control_input, metric) + sizeof(in.metric) &&
      in.metric != nullptr;
  ns.attr("metric") =
      has_metric ? py::object(mat(in.metric, nu, nu)) : py::object(py::none());
  py::list pairs;
  for (uint32_t i = 0; i < in.pair_count; ++i) {
    const bis_obstacle_pair& p = in.pairs[i];
    py::object o = namespace_type()();
    o.attr("distance") = p.distance;
    o.attr("distance_rate") = p.distance_rate;
    o.attr("robot_point") = vec(p.robot_point, 3);
    o.attr("robot_point_velocity") = vec(p.robot_point_velocity, 3);
    o.attr("obstacle_point") = vec(p.obstacle_point, 3);
    o.attr("obstacle_point_velocity") = vec(p.obstacle_point_velocity, 3);
    o.attr("obstacle_point_acceleration") =
        vec(p.obstacle_point_acceleration, 3);
    o.attr("body") = p.body;
    o.attr("jacobian") = mat(p.jacobian, 6, nx);
    o.attr("obstacle_state") = vec(p.obstacle_state, p.obstacle_state_dim);
    pairs.append(o);
  }
  ns.attr("pairs") = pairs;
}

// Copies a returned u (and the optional diagnostics) into the output.
void read_output(const py::handle& r, const bis_control_input& in,
                 bis_control_output* out) {
  const size_t nu = in.control_dim;
  py::object u = py::reinterpret_borrow<py::object>(r);
  const bool is_dict = py::isinstance<py::dict>(r);
  if (is_dict) u = r["u"];
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>(u);
  if (a.ndim() != 1 || static_cast<size_t>(a.shape(0)) != nu)
    throw bis::Error(BIS_STATUS_INVALID_ARGUMENT,
                     "compute_control returned u of shape " +
                         py::str(a.attr("shape")).cast<std::string>() +
                         ", expected (" + std::to_string(nu) + ",)");
  std::memcpy(out->u, a.data(), nu * sizeof(double));
  if (!is_dict) return;
  const py::dict d = py::reinterpret_borrow<py::dict>(r);
  if (d.contains("phi")) out->phi = d["phi"].cast<double>();
  if (d.contains("lf_phi")) out->lf_phi = d["lf_phi"].cast<double>();
  if (d.contains("slack")) out->slack = d["slack"].cast<double>();
  if (d.contains("critical_pair"))
    out->critical_pair = d["critical_pair"].cast<uint32_t>();
  if (d.contains("intervened"))
    out->intervened = d["intervened"].cast<bool>() ? 1 : 0;
  if (d.contains("active_constraints"))
    out->active_constraints = d["active_constraints"].cast<uint32_t>();
  if (d.contains("solver_status"))
    out->solver_status = d["solver_status"].cast<int32_t>();
  if (d.contains("lg_phi")) {
    auto g = py::array_t<double, py::array::c_style | py::array::forcecast>(
        d["lg_phi"]);
    if (g.ndim() != 1 || static_cast<size_t>(g.shape(0)) != nu)
      throw bis::Error(BIS_STATUS_INVALID_ARGUMENT,
                       "compute_control returned lg_phi of another size "
                       "than u");
    std::memcpy(out->lg_phi, g.data(), nu * sizeof(double));
  }
}

// plugin.hpp's guard (bis::Error's status, anything else internal) around
// a call made with the GIL, Python's errors turned into bis::Error.
template <class F>
bis_status guarded(bis_message* message, F&& f) noexcept {
  return bis::detail::guarded(message, [&] {
    py::gil_scoped_acquire gil;
    try {
      f();
    } catch (py::error_already_set& e) {
      throw bis::Error(BIS_STATUS_INTERNAL, last_line(e));
    } catch (const py::cast_error& e) {
      throw bis::Error(BIS_STATUS_INVALID_ARGUMENT,
                       std::string("bad return value: ") + e.what());
    }
  });
}

template <int I>
bis_status create(const bis_param_value* values, uint32_t count,
                  void** instance, bis_message* message) noexcept {
  return guarded(message, [&] {
    const PyClass& c = classes().at(I);
    const bis::Params params(
        c.decls.data(), static_cast<uint32_t>(c.decls.size()), values, count);
    py::dict kwargs;
    for (const auto& d : c.decls) kwargs[py::str(d.name)] = params.real(d.name);
    auto* self = new Instance;
    try {
      self->controller = c.cls(kwargs);
      self->input = namespace_type()();
    } catch (...) {
      delete self;
      throw;
    }
    *instance = self;
  });
}

void destroy(void* instance) noexcept {
  if (instance == nullptr) return;
  py::gil_scoped_acquire gil;
  delete static_cast<Instance*>(instance);
}

bis_status compute_control(void* instance, const bis_control_input* in,
                           bis_control_output* out,
                           bis_message* message) noexcept {
  return guarded(message, [&] {
    if (in == nullptr || out == nullptr || out->u == nullptr)
      throw bis::Error(BIS_STATUS_INVALID_ARGUMENT, "no input or output");
    auto* self = static_cast<Instance*>(instance);
    fill_input(*in, self->input);
    const py::object r = self->controller.attr("compute_control")(self->input);
    read_output(r, *in, out);
  });
}

template <int... I>
constexpr std::array<decltype(&create<0>), sizeof...(I)> creators(
    std::integer_sequence<int, I...>) {
  return {&create<I>...};
}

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
  if (c.decls.empty())
    throw std::runtime_error("'" + spec +
                             "': params: declare at least one parameter");
  return c;
}

struct Library {
  std::vector<bis_controller_plugin> tables;
  std::vector<const bis_plugin_info*> list;
  bis_library table{};
};

const bis_library* build_library() {
  const char* env = std::getenv("BIS_PYTHON_CONTROLLERS");
  if (env == nullptr || *env == '\0') {
    std::fprintf(stderr,
                 "bis: python bridge: BIS_PYTHON_CONTROLLERS is "
                 "empty (use --python=module:Class)\n");
    return nullptr;
  }
  std::vector<std::string> specs;
  for (const char* p = env; *p != '\0';) {
    const char* end = std::strchr(p, ',');
    const std::string s(p, end == nullptr ? std::strlen(p) : end - p);
    if (!s.empty()) specs.push_back(s);
    if (end == nullptr) break;
    p = end + 1;
  }
  if (specs.size() > static_cast<size_t>(kMaxClasses)) {
    std::fprintf(stderr, "bis: --python: at most %d classes, got %zu\n",
                 kMaxClasses, specs.size());
    return nullptr;
  }
  make_python_global();
  if (!Py_IsInitialized()) {
    py::initialize_interpreter();
    // The host calls from its own threads: each call takes the GIL.
    (void)PyEval_SaveThread();
  }
  static auto* lib_storage = new Library;
  Library& lib = *lib_storage;
  static constexpr auto create_of =
      creators(std::make_integer_sequence<int, kMaxClasses>());
  py::gil_scoped_acquire gil;
  try {
    for (const auto& s : specs) classes().push_back(import_class(s));
  } catch (py::error_already_set& e) {
    std::fprintf(stderr, "bis: --python: %s\n", last_line(e).c_str());
    return nullptr;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis: --python: %s\n", e.what());
    return nullptr;
  }
  lib.tables.resize(classes().size());
  for (size_t i = 0; i < classes().size(); ++i) {
    const PyClass& c = classes()[i];
    bis_controller_plugin& t = lib.tables[i];
    t.info = {BIS_ABI_MAJOR,
              BIS_ABI_MINOR,
              sizeof(bis_controller_plugin),
              BIS_KIND_CONTROLLER,
              c.name.c_str(),
              c.version.c_str(),
              c.summary.c_str(),
              c.decls.data(),
              static_cast<uint32_t>(c.decls.size()),
              create_of[i],
              &destroy};
    t.compute_control = &compute_control;
    lib.list.push_back(&t.info);
  }
  lib.table = {BIS_ABI_MAJOR, BIS_ABI_MINOR, sizeof(bis_library),
               static_cast<uint32_t>(lib.list.size()), lib.list.data()};
  return &lib.table;
}

}  // namespace

extern "C" BIS_PLUGIN_EXPORT const bis_library* bis_plugin_library() {
  static std::once_flag once;
  static const bis_library* library = nullptr;
  std::call_once(once, [] { library = build_library(); });
  return library;
}
