// SPDX-License-Identifier: GPL-3.0-or-later
/// \file errors.h
/// The library's errors as Python exceptions: delfs.InputError (a ValueError) carrying the
/// command line's sentence, its kind, file, line and ids.
#pragma once

#include <pybind11/pybind11.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "delfs/error.h"

namespace delfs::python {

namespace py = pybind11;

/// Raises delfs.InputError for `e`. With the GIL held.
[[noreturn]] void raise_input_error(const Error& e);

/// The value of `r`, or delfs.InputError. With the GIL held.
template <class T>
T take(Result<T>&& r) {
  if (!r) raise_input_error(r.error());
  return std::move(r.value());
}
/// The error a point id given from Python (0-based) gets when it is not one of `points`:
/// kIndexOutOfRange, with the readers' sentence ("segment 3 refers to point 7, but points
/// are numbered 0 to 5.").
[[noreturn]] void raise_point_reference_error(const char* record, std::size_t index,
                                              std::int64_t point, std::size_t points);

}  // namespace delfs::python
