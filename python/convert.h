// SPDX-License-Identifier: GPL-3.0-or-later
/// \file convert.h
/// numpy helpers of the Python module: library vectors to numpy arrays (every array handed
/// to Python is a fresh copy it owns), the checks on arrays given from Python, and a call
/// without the GIL.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "delfs/plc.h"

namespace delfs::python {

namespace py = pybind11;

/// Arrays as Python gives them: C order, converted to the element type when they are not.
using Float2d = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Int2d = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

template <class T>
py::array_t<T> array_1d(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/// A (rows, cols) array whose element (i, j) is at(i, j).
template <class T, class F>
py::array_t<T> array_2d(std::size_t rows, std::size_t cols, F&& at) {
  py::array_t<T> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  auto m = a.template mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < cols; ++j) m(i, j) = at(i, j);
  }
  return a;
}

/// An empty (0, cols) array of vertex ids (a 2D result's tetrahedra, say).
inline py::array_t<std::uint32_t> no_cells(std::size_t cols) {
  return array_2d<std::uint32_t>(0, cols, [](std::size_t, std::size_t) { return 0u; });
}

inline double coordinate(const Point2& p, std::size_t axis) { return axis == 0 ? p.x : p.y; }
inline double coordinate(const Point3& p, std::size_t axis) {
  return axis == 0 ? p.x : axis == 1 ? p.y : p.z;
}

/// Points (n, 2) or (n, 3); `point(i)` is the i-th Point2 or Point3.
template <std::size_t Dim, class F>
py::array_t<double> points_array(std::size_t n, F&& point) {
  return array_2d<double>(n, Dim, [&](std::size_t i, std::size_t j) { return coordinate(point(i), j); });
}
inline py::array_t<double> points_2d(const std::vector<Point2>& p) {
  return points_array<2>(p.size(), [&](std::size_t i) { return p[i]; });
}
inline py::array_t<double> points_3d(const std::vector<Point3>& p) {
  return points_array<3>(p.size(), [&](std::size_t i) { return p[i]; });
}

inline py::array_t<std::uint32_t> segments_array(const std::vector<Segment>& s) {
  return array_2d<std::uint32_t>(s.size(), 2, [&](std::size_t i, std::size_t j) {
    return j == 0 ? s[i].a.value : s[i].b.value;
  });
}

/// The (n, 2) vertex ids of subsegments (Subsegment2 or Subsegment3).
template <class Sub>
py::array_t<std::uint32_t> subsegment_ends(const std::vector<Sub>& s) {
  return array_2d<std::uint32_t>(s.size(), 2, [&](std::size_t i, std::size_t j) { return j == 0 ? s[i].a : s[i].b; });
}
/// The input segment of each subsegment.
template <class Sub>
py::array_t<std::uint32_t> subsegment_segments(const std::vector<Sub>& s) {
  py::array_t<std::uint32_t> a(static_cast<py::ssize_t>(s.size()));
  for (std::size_t i = 0; i < s.size(); ++i) a.mutable_data()[i] = s[i].segment.value;
  return a;
}

/// Triangles or tetrahedra (n, N) of vertex ids.
template <std::size_t N>
py::array_t<std::uint32_t> cells_array(const std::vector<std::array<std::uint32_t, N>>& c) {
  return array_2d<std::uint32_t>(c.size(), N, [&](std::size_t i, std::size_t j) { return c[i][j]; });
}

/// body() with the GIL released (the library keeps no global state); returns its value.
template <class Body>
auto without_gil(Body&& body) {
  py::gil_scoped_release nogil;
  return body();
}

/// Checks that `a` has shape (n, cols); a usage error (ValueError) otherwise.
inline void expect_columns(const py::array& a, py::ssize_t cols, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != cols) {
    throw py::value_error(std::string(what) + " must be an array of shape (n, " +
                          std::to_string(cols) + ")");
  }
}

}  // namespace delfs::python
