// SPDX-License-Identifier: GPL-3.0-or-later
/// \file bindings.h
/// The parts of the Python module delfs, each defined in its own file and added to the
/// module by PYBIND11_MODULE (module.cpp) in this order.
#pragma once

#include <pybind11/pybind11.h>

namespace delfs::python {

namespace py = pybind11;

void bind_errors(py::module_& m);  ///< delfs.InputError (errors.cpp)
void bind_plc(py::module_& m);     ///< delfs.Plc2, delfs.Plc3, delfs.read (plc.cpp)
void bind_result(py::module_& m);  ///< delfs.Result (result.cpp)
void bind_run(py::module_& m);     ///< delfs.estimate (run.cpp)
void bind_steps(py::module_& m);   ///< delfs.Refinement2d, delfs.Algorithm4 (steps.cpp)
void bind_check(py::module_& m);   ///< delfs.check (check.cpp)
void bind_report(py::module_& m);  ///< delfs.report (report.cpp)

}  // namespace delfs::python
