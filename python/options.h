// SPDX-License-Identifier: GPL-3.0-or-later
/// \file options.h
/// The options of a run as Python keywords: looked up in the run plan's table
/// (delfs::plan_options(), run_plan.h), set in a delfs::RunPlan through the library's
/// set_plan_option (its sentences for bad values), and documented from the same table, so
/// that delfs.estimate, delfs.read, Result.write and the step runs name, check and default
/// every option as `delfs estimate` does, without a list of their own.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "delfs/run_plan.h"

namespace delfs::python {

namespace py = pybind11;

/// Which of the table's options a function takes.
struct OptionFilter {
  std::vector<PlanOption::Group> groups;
  int dimension = 0;  ///< 2 or 3: only the options that apply to that dimension; 0: all
  bool takes(const PlanOption& o) const;
};

/// Every option.
OptionFilter all_options();

/// Sets the options of `plan` that `keywords` give. `function` names the caller in
/// messages ("estimate()"). TypeError: a keyword that is not one of `filter`'s options
/// (naming it and listing the valid ones), a value of the wrong Python type; ValueError: a
/// bad value (the library's sentence). Returns the options given, in the keywords' order.
std::vector<const PlanOption*> set_keyword_options(RunPlan& plan, const py::kwargs& keywords,
                                                   const char* function, const OptionFilter& filter);

/// ValueError when one of the options `given` applies to the other dimension than
/// `dimension` only and is not at its default in `plan` (algorithm on a 3D input).
void check_dimension(const RunPlan& plan, const std::vector<const PlanOption*>& given, int dimension);
/// True when check_dimension needs the input's dimension: one of `given` applies to one
/// dimension only and is not at its default.
bool needs_dimension(const RunPlan& plan, const std::vector<const PlanOption*>& given);

/// An option's value in `plan` as Python gives it (a choice "" is None).
py::object option_value(const PlanOption& o, const RunPlan& plan);
/// The same value of option `o` in both plans.
bool same_value(const PlanOption& o, const RunPlan& a, const RunPlan& b);

/// Every option's value in `plan`, by keyword (Result.options).
py::dict option_values(const RunPlan& plan);
/// The table as Python data (delfs.plan_options()): a list of dicts name, help, group
/// ("read", "refine", "output"), dimension, default, choices.
py::list option_table();

/// A docstring whose first line is a signature Python's inspect reads
/// (__text_signature__): `head` (e.g. "estimate(plc_or_path, *, progress=None"), then every
/// option of `filter` with its default, then `summary` and the options with their help.
/// Bind with py::options::disable_function_signatures() in effect.
std::string keyword_doc(const std::string& head, const OptionFilter& filter, const std::string& summary);

}  // namespace delfs::python
