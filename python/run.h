// SPDX-License-Identifier: GPL-3.0-or-later
/// \file run.h
/// delfs.estimate and Result.write: thin fronts on the library's run plan (run_plan.h).
/// estimate fills a delfs::RunPlan from its keywords (options.h) and runs delfs::execute;
/// write takes the result's plan with the outputs given and runs delfs::write_outputs, so
/// the files are those `delfs estimate` writes for the same options.
#pragma once

#include <pybind11/pybind11.h>

#include <filesystem>
#include <optional>
#include <string>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/run_plan.h"
#include "plc.h"
#include "result.h"

namespace delfs::python {

namespace py = pybind11;

/// The plan of a run on a PLC in memory, before its options: `input` the PLC's file ("" for
/// arrays), `name` that file's stem or "plc", `read` how the PLC was read.
RunPlan plan_on(const PyPlc2& plc);
RunPlan plan_on(const PyPlc3& plc);

/// TypeError unless `progress` is None or callable.
void check_progress(const py::object& progress);

/// The library's options for a run of `plan` (no progress, no cancel flag yet), as
/// execute() makes them. 3D: also keeps what the plan's outputs need
/// (request_output_data: the per-step snapshots for --snapshots and per-face pictures)
/// and always the tetrahedra (Result.tetrahedra; the sizing function's graph).
Estimate2dOptions options_2d(const RunPlan& plan);
Estimate3dOptions options_3d(const RunPlan& plan, const Plc3& plc);

/// Result.write (result.cpp binds it).
py::list write_result(const PyResult& r, const std::filesystem::path& folder,
                      const std::optional<std::string>& name, const py::kwargs& outputs);

}  // namespace delfs::python
