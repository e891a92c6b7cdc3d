// The parts of the `bis._bis` extension, each binding its classes.
#ifndef BIS_PYTHON_MODULE_H_
#define BIS_PYTHON_MODULE_H_

#include <pybind11/pybind11.h>

namespace bis::python {

/// bis.load's Result (result_module.cc).
void bind_results(pybind11::module_& m);
/// The Gymnasium-style Episode (episode_module.cc).
void bind_episode(pybind11::module_& m);

}  // namespace bis::python

#endif  // BIS_PYTHON_MODULE_H_
