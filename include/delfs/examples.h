// SPDX-License-Identifier: GPL-3.0-or-later
/// \file examples.h
/// The paper's examples (Section 5's descriptive example and Section 6's Examples 1-3) as
/// PLCs, rebuilt from the paper's descriptions (the paper gives pictures, not
/// coordinates; our coordinates are documented in examples.cpp and docs/algorithm.md, "The paper's examples").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "delfs/plc.h"

namespace delfs {

/// "three-squares", "pyramid", "wheel", "nonconvex".
std::vector<std::string> paper_example_names();
/// The example as a 3D PLC with topology built; nullopt for an unknown name. As a file:
/// tetgen_poly_text (write.h, delfs::io).
std::optional<Plc3> paper_example(const std::string& name);

}  // namespace delfs
