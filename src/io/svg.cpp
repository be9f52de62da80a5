// SPDX-License-Identifier: GPL-3.0-or-later
// Pictures in the style of the paper's figures: input points black, inserted points
// white, input segments bold, mesh edges thin.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "delfs/write.h"
#include "io/svg_common.h"

namespace delfs {

void write_svg_2d(OutputStream& stream, const Plc2& plc, const Estimate2dResult& r) {
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  for (const MeshVertex2& v : r.vertices) {
    min_x = std::min(min_x, v.p.x);
    max_x = std::max(max_x, v.p.x);
    min_y = std::min(min_y, v.p.y);
    max_y = std::max(max_y, v.p.y);
  }
  const double extent = std::max({max_x - min_x, max_y - min_y, 1e-300});
  const double size = 800, margin = 12;
  const SvgView view{min_x, max_y, size / extent, margin, margin};
  const double width = 2 * margin + (max_x - min_x) * view.scale;
  const double height = 2 * margin + (max_y - min_y) * view.scale;
  const double radius = svg_dot_radius(r.vertices.size(), size);

  TextStream out(stream);
  svg_open(out, width, height);
  out.format("<!-- delfs: {} vertices ({} input, {} inserted), {} triangles -->\n",
             r.vertices.size(), r.input_points, r.vertices.size() - r.input_points,
             r.triangles.size());
  // Each Delaunay edge once.
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& t : r.triangles) {
    for (int i = 0; i < 3; ++i) {
      std::uint32_t a = t[i], b = t[(i + 1) % 3];
      if (a > b) std::swap(a, b);
      edges.emplace(a, b);
    }
  }
  out += "<g stroke=\"#888\" stroke-width=\"0.5\" fill=\"none\">\n<path d=\"";
  for (const auto& [a, b] : edges) {
    const Point2& p = r.vertices[a].p;
    const Point2& q = r.vertices[b].p;
    svg_append_line(out, view.x(p.x), view.y(p.y), view.x(q.x), view.y(q.y));
  }
  out += "\"/>\n</g>\n<g stroke=\"black\" stroke-width=\"2\" stroke-linecap=\"round\">\n<path d=\"";
  for (const Segment& s : plc.segments) {
    const Point2& p = plc.points[s.a.value];
    const Point2& q = plc.points[s.b.value];
    svg_append_line(out, view.x(p.x), view.y(p.y), view.x(q.x), view.y(q.y));
  }
  out += "\"/>\n</g>\n<g stroke=\"black\" stroke-width=\"0.6\">\n";
  for (std::size_t i = r.input_points; i < r.vertices.size(); ++i) {
    const Point2& p = r.vertices[i].p;
    svg_append_dot(out, view.x(p.x), view.y(p.y), radius, false);
  }
  for (std::size_t i = 0; i < r.input_points; ++i) {
    const Point2& p = r.vertices[i].p;
    svg_append_dot(out, view.x(p.x), view.y(p.y), radius, true);
  }
  out += "</g>\n</svg>\n";
}

std::string svg_2d(const Plc2& plc, const Estimate2dResult& r) {
  return collect_text([&](OutputStream& out) { write_svg_2d(out, plc, r); });
}

}  // namespace delfs
