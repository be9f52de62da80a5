// SPDX-License-Identifier: GPL-3.0-or-later
/// \file svg_common.h
/// Private: the drawing vocabulary shared by the 2D and 3D pictures, so that every picture
/// delfs writes uses the same dots, line widths and number formats (the paper's style:
/// input points black, inserted points white, segments bold, mesh edges thin).
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "io/text_stream.h"

namespace delfs {

/// Maps drawing coordinates (y up) into a box of the picture (SVG pixels, y down): the
/// drawing's (min_x, max_y) lands on the box corner (left, top), lengths scale by `scale`.
struct SvgView {
  double min_x = 0, max_y = 0, scale = 1, left = 0, top = 0;
  double x(double px) const { return left + (px - min_x) * scale; }
  double y(double py) const { return top + (max_y - py) * scale; }
};

/// Radius of a vertex dot in a picture about `size` pixels across holding `vertices`
/// dots: dots shrink with the count so that a dense mesh stays readable.
inline double svg_dot_radius(std::size_t vertices, double size) {
  return std::clamp(size / 2 / std::sqrt(static_cast<double>(vertices) + 1), 0.6, 4.0);
}

/// The opening <svg> element of a width x height picture, with a white background.
inline void svg_open(TextStream& out, double width, double height) {
  out.format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.1f}\" height=\"{:.1f}\" "
      "viewBox=\"0 0 {:.1f} {:.1f}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width, height, width, height);
}

/// Appends a line from (x0, y0) to (x1, y1), pixel coordinates, to a path's "d" data
/// (a TextStream or a std::string).
template <class Out>
void svg_append_line(Out& d, double x0, double y0, double x1, double y1) {
  format_into(d, "M{:.2f} {:.2f}L{:.2f} {:.2f}", x0, y0, x1, y1);
}

/// Appends a vertex dot; the stroke comes from the enclosing group.
inline void svg_append_dot(TextStream& out, double x, double y, double radius, bool input_point) {
  out.format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" fill=\"{}\"/>\n", x, y,
                     radius, input_point ? "black" : "white");
}

/// Characters that cannot appear raw in SVG text content, escaped.
inline std::string svg_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace delfs
