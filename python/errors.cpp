// SPDX-License-Identifier: GPL-3.0-or-later
// delfs.InputError (errors.h).
#include "errors.h"

#include <pybind11/eval.h>
#include <pybind11/stl.h>

#include "bindings.h"

namespace delfs::python {

namespace {

// The exception class is written in Python so that it is an ordinary subclass of
// ValueError with plain attributes (pickling, `except ValueError` and tracebacks as users
// expect).
constexpr const char* kInputErrorSource = R"(
class InputError(ValueError):
    """Bad input (a file or arrays that do not describe a valid PLC).

    str(error) is the command line's sentence, "FILE:LINE: MESSAGE".
    Attributes: kind (e.g. "segments-cross", the names of `delfs report`/JSON),
    file (str, "" for arrays), line (int, 0 when none), ids (list of int, the
    offending ids in the input's own numbering), message (the sentence without
    the "FILE:LINE: " prefix).
    """
    def __init__(self, sentence, kind="", file="", line=0, ids=(), message=""):
        super().__init__(sentence)
        self.kind = kind
        self.file = file
        self.line = line
        self.ids = list(ids)
        self.message = message
)";

py::object& input_error_type() {
  // Leaked on purpose: a module-lifetime reference that must not be released after the
  // interpreter has finalized.
  static py::object* type = new py::object();
  return *type;
}

}  // namespace

void bind_errors(py::module_& m) {
  py::dict globals = m.attr("__dict__");
  py::exec(kInputErrorSource, globals);
  input_error_type() = m.attr("InputError");
}

void raise_input_error(const Error& e) {
  py::object type = input_error_type();
  py::object exc = type(format_error(e), error_kind_name(e.kind), e.file, e.line, e.ids,
                        e.message);
  PyErr_SetObject(type.ptr(), exc.ptr());
  throw py::error_already_set();
}

void raise_point_reference_error(const char* record, std::size_t index, std::int64_t point,
                                 std::size_t points) {
  // The readers' sentence for the same record in a 0-based file (tests/python/test_plc.py
  // compares the two). The library words it in its private text_scanner.h (point_reference,
  // numbering_phrase) and validate() words it otherwise, so the sentence is written here;
  // a public helper giving the readers' error would replace these lines.
  Error e;
  e.kind = PlcError::kIndexOutOfRange;
  e.ids = {static_cast<std::int64_t>(index), point};
  e.message = std::string(record) + " " + std::to_string(index) + " refers to point " +
              std::to_string(point) + ", but " +
              (points == 0 ? std::string("there are no points")
                           : "points are numbered 0 to " + std::to_string(points - 1)) +
              ".";
  raise_input_error(e);
}

}  // namespace delfs::python
