// SPDX-License-Identifier: GPL-3.0-or-later
/// \file run.h
/// delfs.estimate and Result.write: a run's options from Python, the run, and the files
/// `delfs estimate` writes for the same options.
#pragma once

#include <pybind11/pybind11.h>

#include <filesystem>
#include <optional>
#include <string>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "options.h"
#include "plc.h"
#include "result.h"

namespace delfs::python {

namespace py = pybind11;

/// The library's options for a run with `o` (no progress, no cancel flag yet).
Estimate2dOptions options_2d(const RunOptions& o);
/// 3D: also keeps what Result.write needs with the default outputs, as the command line
/// does (request_output_data: the per-step snapshots when per-face pictures would be drawn)
/// unless `snapshots` says; and always the tetrahedra, whose edges belong to the sizing
/// graph (Result.sizing). Records the snapshot choice in `o`.
Estimate3dOptions options_3d(const PyPlc3& plc, RunOptions& o, std::optional<bool> snapshots);

/// Result.write (result.cpp binds it).
py::list write_result(const PyResult& r, const std::filesystem::path& folder,
                      const std::optional<std::string>& name, bool svg, bool vtu, bool tets,
                      const std::optional<std::string>& sizing, bool snapshots,
                      std::size_t picture_faces, bool timings);

}  // namespace delfs::python
