// SPDX-License-Identifier: GPL-3.0-or-later
// Python keywords to a run plan and back, from the plan's table (options.h).
#include "options.h"

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <variant>

namespace delfs::python {

namespace {

using Group = PlanOption::Group;
using Flag = bool& (*)(RunPlan&);
using Count = std::size_t& (*)(RunPlan&);
using Number = double& (*)(RunPlan&);

const char* group_name(Group g) {
  return g == Group::kRead ? "read" : g == Group::kRefine ? "refine" : "output";
}

/// Where an option of another function goes, for the sentence refusing it.
const char* belongs_to(Group g) {
  return g == Group::kRead     ? "how a file is read: an option of delfs.read and delfs.estimate"
         : g == Group::kRefine ? "how the refinement runs: an option of delfs.estimate"
                               : "what is written: an option of delfs.estimate and Result.write";
}

std::string type_name(py::handle v) { return py::str(py::type::handle_of(v).attr("__name__")); }

bool is_bool(py::handle v) {
  return PyBool_Check(v.ptr()) || py::isinstance(v, py::module_::import("numpy").attr("bool_"));
}
bool is_integer(py::handle v) { return !is_bool(v) && PyIndex_Check(v.ptr()); }
bool is_real(py::handle v) {
  return !is_bool(v) && py::isinstance(v, py::module_::import("numbers").attr("Real"));
}

std::string choice_list(const PlanOption& o) {
  std::string list;
  for (const std::string& c : o.choices) list += (list.empty() ? "" : ", ") + (c.empty() ? "None" : "'" + c + "'");
  return list;
}

/// A value as set_plan_option takes it (a command line's text), or TypeError when its Python
/// type does not fit the option. Numbers keep every digit: repr(float) round-trips.
std::string option_text(const PlanOption& o, py::handle v) {
  const auto wrong = [&](const std::string& wanted) {
    return py::type_error(std::string(o.name) + " takes " + wanted + ", not " + type_name(v));
  };
  return std::visit(
      [&](auto&& field) -> std::string {
        using F = std::decay_t<decltype(field)>;
        if constexpr (std::is_same_v<F, PlanOption::Choice>) {
          const bool none_allowed = std::find(o.choices.begin(), o.choices.end(), "") != o.choices.end();
          if (v.is_none() && none_allowed) return "";
          if (!py::isinstance<py::str>(v)) throw wrong("a str (" + choice_list(o) + ")");
          return v.cast<std::string>();
        } else if constexpr (std::is_same_v<F, Flag>) {
          if (!is_bool(v)) throw wrong("True or False");
          return py::cast<bool>(v) ? "true" : "false";
        } else if constexpr (std::is_same_v<F, Count>) {
          if (!is_integer(v)) throw wrong("an int");
          return py::str(py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr())));
        } else {
          if (!is_real(v)) throw wrong("a number");
          if (is_integer(v)) return py::str(py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr())));
          return py::repr(py::float_(py::reinterpret_borrow<py::object>(v)));
        }
      },
      o.field);
}

std::string option_names(const OptionFilter& filter) {
  std::string names;
  for (const PlanOption& o : plan_options()) {
    if (filter.takes(o)) names += (names.empty() ? "" : ", ") + std::string(o.name);
  }
  return names;
}

}  // namespace

bool OptionFilter::takes(const PlanOption& o) const {
  return std::find(groups.begin(), groups.end(), o.group) != groups.end() &&
         (dimension == 0 || o.dimension == 0 || o.dimension == dimension);
}

OptionFilter all_options() { return {{Group::kRead, Group::kRefine, Group::kOutput}, 0}; }

std::vector<const PlanOption*> set_keyword_options(RunPlan& plan, const py::kwargs& keywords,
                                                   const char* function, const OptionFilter& filter) {
  std::vector<const PlanOption*> given;
  for (auto [key, value] : keywords) {
    const std::string name = py::str(key);
    const PlanOption* o = find_plan_option(name);
    if (o == nullptr) {
      throw py::type_error(std::string(function) + " got an unexpected keyword argument '" + name +
                           "'; its options are " + option_names(filter));
    }
    if (!filter.takes(*o)) {
      const std::string why = o->dimension != 0 && filter.dimension != 0 && o->dimension != filter.dimension
                                  ? std::to_string(o->dimension) + "D input only"
                                  : belongs_to(o->group);
      throw py::type_error(std::string(function) + " takes no option '" + name + "' (" + why +
                           "); its options are " + option_names(filter));
    }
    if (const std::string error = set_plan_option(plan, name, option_text(*o, value)); !error.empty()) {
      throw py::value_error(error);
    }
    given.push_back(o);
  }
  return given;
}

bool needs_dimension(const RunPlan& plan, const std::vector<const PlanOption*>& given) {
  const RunPlan defaults;
  return std::any_of(given.begin(), given.end(), [&](const PlanOption* o) {
    return o->dimension != 0 && !same_value(*o, plan, defaults);
  });
}

void check_dimension(const RunPlan& plan, const std::vector<const PlanOption*>& given, int dimension) {
  const RunPlan defaults;
  for (const PlanOption* o : given) {
    if (o->dimension != 0 && o->dimension != dimension && !same_value(*o, plan, defaults)) {
      throw py::value_error(std::string(o->name) + " applies to " + std::to_string(o->dimension) +
                            "D input only; this input is " + std::to_string(dimension) + "D");
    }
  }
}

py::object option_value(const PlanOption& o, const RunPlan& plan) {
  RunPlan copy = plan;  // the table's accessors take a plan they may change
  return std::visit(
      [&](auto&& field) -> py::object {
        using F = std::decay_t<decltype(field)>;
        if constexpr (std::is_same_v<F, PlanOption::Choice>) {
          const std::string v = field.get(plan);
          return v.empty() ? py::object(py::none()) : py::object(py::str(v));
        } else if constexpr (std::is_same_v<F, Flag>) {
          return py::bool_(field(copy));
        } else if constexpr (std::is_same_v<F, Count>) {
          return py::int_(field(copy));
        } else {
          return py::float_(field(copy));
        }
      },
      o.field);
}

bool same_value(const PlanOption& o, const RunPlan& a, const RunPlan& b) {
  return option_value(o, a).equal(option_value(o, b));
}

py::dict option_values(const RunPlan& plan) {
  py::dict d;
  for (const PlanOption& o : plan_options()) d[o.name] = option_value(o, plan);
  return d;
}

py::list option_table() {
  const RunPlan defaults;
  py::list table;
  for (const PlanOption& o : plan_options()) {
    py::dict d;
    d["name"] = o.name;
    d["help"] = o.help;
    d["group"] = group_name(o.group);
    d["dimension"] = o.dimension;
    d["default"] = option_value(o, defaults);
    py::list choices;
    for (const std::string& c : o.choices) choices.append(c.empty() ? py::object(py::none()) : py::object(py::str(c)));
    d["choices"] = choices;
    table.append(d);
  }
  return table;
}

std::string keyword_doc(const std::string& head, const OptionFilter& filter, const std::string& summary) {
  const RunPlan defaults;
  std::string signature = head, list;
  for (const PlanOption& o : plan_options()) {
    if (!filter.takes(o)) continue;
    const std::string assignment = std::string(o.name) + "=" + py::repr(option_value(o, defaults)).cast<std::string>();
    signature += ", " + assignment;
    list += "  " + assignment + "\n      " + o.help + "\n";
  }
  // "NAME(...)\n--\n\n": CPython's form for a builtin's signature (__text_signature__).
  return signature + ")\n--\n\n" + summary +
         "\n\nOptions (keywords; the defaults are `delfs estimate`'s, from the run plan's table):\n" + list;
}

}  // namespace delfs::python
