// The `bis._bis` extension: results (bis.load) and episodes (bis.Episode)
// through the host library; bis/__init__.py is the public API on top.
#include "module.h"

#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>

#include "bis/plugin_abi.h"
#include "io/proto_io.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "results/provenance.h"
#include "results/result_format.h"

namespace py = pybind11;

PYBIND11_MODULE(_bis, m) {
  m.doc() =
      "The C++ side of the bis Python module (use bis.load, bis.Episode).";
  // The host's one-line errors (files, plugins, parameters, scenarios), as
  // one Python exception type: bis.Error.
  static py::exception<std::runtime_error> error(m, "Error",
                                                 PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const bis::host::FileError& e) {
      error(e.what());
    } catch (const bis::host::LoadError& e) {
      error(e.what());
    } catch (const bis::host::ParamError& e) {
      error(e.what());
    } catch (const std::invalid_argument& e) {
      error(e.what());
    }
  });
  m.attr("version") = bis::host::platform_version();
  m.attr("abi_version") =
      std::to_string(BIS_ABI_MAJOR) + "." + std::to_string(BIS_ABI_MINOR);
  m.attr("result_format") = bis::host::kResultFormatVersion;
  bis::python::bind_results(m);
  bis::python::bind_episode(m);
}
