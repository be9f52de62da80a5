// SPDX-License-Identifier: GPL-3.0-or-later
// Pictures of a 3D run. Per face and per step, as in the paper's Figures 23-29 (Section 6):
// the face's triangulation drawn in the face's own plane, input points black, inserted
// points white, the face's input segments bold. And one oblique overview of the final
// face triangulations. Drawing only: every coordinate computed here is for the eye, no
// geometric decision is taken from it.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/face_cdt.h"
#include "core/face_geometry.h"
#include "core/vec3.h"
#include "delfs/write.h"
#include "io/svg_common.h"

namespace delfs {

using vec3::cross;
using vec3::dot;
using vec3::normalized;
using vec3::scale;
using vec3::sub;

namespace {

// Layout of the per-face pictures, in pixels.
constexpr double kFaceWidth = 400;    // width of one face picture (and of a page cell)
constexpr double kLabelHeight = 20;   // the title line above each face
constexpr double kMargin = 10;
// The overview: the size of its larger side, and the face-triangle count above which only
// subsegments and input points are drawn (a picture of millions of triangles helps nobody
// and weighs hundreds of megabytes).
constexpr double kOverviewSize = 800;
constexpr double kOverviewMargin = 12;
constexpr std::size_t kOverviewTriangleLimit = 200'000;

/// An orthonormal frame of a face's plane: picture coordinates of p are
/// ((p - origin).u, (p - origin).v). Seen from the side the face frame normal points to,
/// so the face triangles (counter-clockwise around that normal) stay counter-clockwise.
struct PictureFrame {
  Point3 origin, u, v;
  Point2 map(const Point3& p) const {
    const Point3 d = sub(p, origin);
    return {dot(d, u), dot(d, v)};
  }
};

PictureFrame picture_frame(const Plc3& plc, FaceId f) {
  const Face3& face = plc.faces[f.value];
  const FaceFrame frame = face_frame(plc, f);
  PictureFrame out;
  Point3 normal = frame.normal;
  std::array<PointId, 3> corners;
  if (face_plane_corners(plc, f, corners)) {
    // Three well-spread corners give a normal that rounding cannot turn.
    const Point3 a = plc.points[corners[0].value];
    out.origin = a;
    const Point3 spread = cross(sub(plc.points[corners[1].value], a), sub(plc.points[corners[2].value], a));
    normal = dot(spread, frame.normal) < 0 ? scale(-1.0, spread) : spread;
  } else if (!face.points.empty()) {
    out.origin = plc.points[face.points.front().value];
  }
  normal = normalized(normal);
  if (dot(normal, normal) == 0) normal = {0, 0, 1};
  // u along the face's longest input segment, so that a rectangle is drawn upright; the
  // first longest one in segment order, for a deterministic picture.
  Point3 u;
  double best = 0;
  for (const SegmentId s : face.segments) {
    const Segment& segment = plc.segments[s.value];
    const Point3 d = sub(plc.points[segment.b.value], plc.points[segment.a.value]);
    if (dot(d, d) > best) {
      best = dot(d, d);
      u = d;
    }
  }
  u = normalized(sub(u, scale(dot(u, normal), normal)));
  if (dot(u, u) == 0) {
    // No usable segment: any direction in the plane, across the normal's smallest axis.
    const double ax = std::abs(normal.x), ay = std::abs(normal.y), az = std::abs(normal.z);
    const Point3 axis = ax <= ay && ax <= az ? Point3{1, 0, 0}
                        : ay <= az           ? Point3{0, 1, 0}
                                             : Point3{0, 0, 1};
    u = normalized(cross(axis, normal));
  }
  out.u = u;
  out.v = cross(normal, u);
  return out;
}

/// What one face picture shows, in the face's picture coordinates.
struct FacePicture {
  std::string title;
  std::map<std::uint32_t, Point2> at;                       ///< drawn vertices
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;  ///< triangle edges, each once
  std::vector<std::pair<std::uint32_t, std::uint32_t>> segments;  ///< the face's subsegments
  std::size_t input_points = 0;  ///< vertices below this index are input points
  double min_x = 0, max_x = 0, min_y = 0, max_y = 0;
};

FacePicture face_picture(const Plc3& plc, const Estimate3dResult& r, const StepSnapshot& step,
                         FaceId f) {
  const PictureFrame frame = picture_frame(plc, f);
  // Only vertices [0, step.vertices) existed after the step.
  const std::size_t existing = std::min(step.vertices, r.vertices.size());
  FacePicture pic;
  pic.input_points = r.input_points;
  auto add = [&](std::uint32_t v) { pic.at.emplace(v, frame.map(r.vertices[v].p)); };
  for (const FaceTriangle& t : step.face_triangles) {
    if (t.face != f) continue;
    if (t.v[0] >= existing || t.v[1] >= existing || t.v[2] >= existing) continue;
    for (int i = 0; i < 3; ++i) {
      add(t.v[i]);
      pic.edges.emplace(std::min(t.v[i], t.v[(i + 1) % 3]), std::max(t.v[i], t.v[(i + 1) % 3]));
    }
  }
  std::vector<bool> on_face(plc.segments.size(), false);
  for (const SegmentId s : plc.faces[f.value].segments) on_face[s.value] = true;
  for (const Subsegment3& s : step.subsegments) {
    if (s.segment.value >= on_face.size() || !on_face[s.segment.value]) continue;
    if (s.a >= existing || s.b >= existing) continue;
    add(s.a);
    add(s.b);
    pic.segments.emplace_back(s.a, s.b);
  }
  pic.title = fmt::format("face {}, after step {}: {} vertices", f.value + plc.first_id,
                          svg_escape(step.step), pic.at.size());
  // The box around what is drawn, or around the face's input points when the step kept
  // nothing for this face, so that the picture still has a sensible scale.
  std::vector<Point2> box;
  for (const auto& [v, p] : pic.at) box.push_back(p);
  if (box.empty()) {
    for (const PointId p : plc.faces[f.value].points) box.push_back(frame.map(plc.points[p.value]));
  }
  if (box.empty()) box.push_back({0, 0});
  pic.min_x = pic.max_x = box.front().x;
  pic.min_y = pic.max_y = box.front().y;
  for (const Point2& p : box) {
    pic.min_x = std::min(pic.min_x, p.x);
    pic.max_x = std::max(pic.max_x, p.x);
    pic.min_y = std::min(pic.min_y, p.y);
    pic.max_y = std::max(pic.max_y, p.y);
  }
  return pic;
}

/// Scale that makes a face picture kFaceWidth wide (the larger of its sides fills the
/// width less the margins).
double face_scale(const FacePicture& pic) {
  const double extent = std::max({pic.max_x - pic.min_x, pic.max_y - pic.min_y, 1e-300});
  return (kFaceWidth - 2 * kMargin) / extent;
}

/// Height of a face picture drawn kFaceWidth wide, its label included.
double face_height(const FacePicture& pic) {
  return kLabelHeight + 2 * kMargin + (pic.max_y - pic.min_y) * face_scale(pic);
}

/// Draws `pic` into the cell whose top-left corner is (left, top) and which is kFaceWidth
/// wide and `height` tall: the label on the first line, the face centred below it.
void append_face(TextStream& out, const FacePicture& pic, double left, double top,
                 double height) {
  const double scale = face_scale(pic);
  const double drawn_width = (pic.max_x - pic.min_x) * scale;
  const double drawn_height = (pic.max_y - pic.min_y) * scale;
  const double area_height = height - kLabelHeight - 2 * kMargin;
  const SvgView view{pic.min_x, pic.max_y, scale,
                     left + kMargin + (kFaceWidth - 2 * kMargin - drawn_width) / 2,
                     top + kLabelHeight + kMargin + (area_height - drawn_height) / 2};
  out.format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"sans-serif\" font-size=\"13\">{}</text>\n",
      left + kMargin, top + kLabelHeight - 5, pic.title);
  out += "<g stroke=\"#888\" stroke-width=\"0.5\" fill=\"none\">\n<path d=\"";
  for (const auto& [a, b] : pic.edges) {
    const Point2& p = pic.at.at(a);
    const Point2& q = pic.at.at(b);
    svg_append_line(out, view.x(p.x), view.y(p.y), view.x(q.x), view.y(q.y));
  }
  out += "\"/>\n</g>\n<g stroke=\"black\" stroke-width=\"2\" stroke-linecap=\"round\">\n<path d=\"";
  for (const auto& [a, b] : pic.segments) {
    const Point2& p = pic.at.at(a);
    const Point2& q = pic.at.at(b);
    svg_append_line(out, view.x(p.x), view.y(p.y), view.x(q.x), view.y(q.y));
  }
  out += "\"/>\n</g>\n<g stroke=\"black\" stroke-width=\"0.6\">\n";
  const double radius = svg_dot_radius(pic.at.size(), kFaceWidth - 2 * kMargin);
  // Inserted points first, so that the input points (black) are drawn on top.
  for (const bool input : {false, true}) {
    for (const auto& [v, p] : pic.at) {
      if ((v < pic.input_points) == input) {
        svg_append_dot(out, view.x(p.x), view.y(p.y), radius, input);
      }
    }
  }
  out += "</g>\n";
}

}  // namespace

void write_svg_face_3d(OutputStream& stream, const Plc3& plc, const Estimate3dResult& r,
                       const StepSnapshot& step, FaceId face) {
  const FacePicture pic = face_picture(plc, r, step, face);
  const double height = face_height(pic);
  TextStream out(stream);
  svg_open(out, kFaceWidth, height);
  out.format("<!-- delfs: face {} after step {}; {} of the {} mesh vertices -->\n",
             face.value + plc.first_id, svg_escape(step.step), pic.at.size(), step.vertices);
  append_face(out, pic, 0, 0, height);
  out += "</svg>\n";
}

void write_svg_faces_page_3d(OutputStream& stream, const Plc3& plc, const Estimate3dResult& r,
                             const StepSnapshot& step) {
  const std::size_t faces = plc.faces.size();
  const std::size_t columns = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(faces)))));
  const std::size_t rows = (faces + columns - 1) / columns;
  // Square cells: every face gets the same box, its larger side filling the width.
  const double cell_height = kFaceWidth + kLabelHeight;
  const double header = kLabelHeight + kMargin;
  const double width = static_cast<double>(columns) * kFaceWidth;
  const double height = header + static_cast<double>(rows) * cell_height;
  TextStream out(stream);
  svg_open(out, width, height);
  out.format("<!-- delfs: {} faces after step {}, {} mesh vertices -->\n", faces,
             svg_escape(step.step), step.vertices);
  out.format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"sans-serif\" font-size=\"15\">after step {}: "
      "{} vertices</text>\n",
      kMargin, kLabelHeight, svg_escape(step.step), step.vertices);
  for (std::size_t f = 0; f < faces; ++f) {
    const FacePicture pic = face_picture(plc, r, step, FaceId{static_cast<std::uint32_t>(f)});
    append_face(out, pic, static_cast<double>(f % columns) * kFaceWidth,
                header + static_cast<double>(f / columns) * cell_height, cell_height);
  }
  out += "</svg>\n";
}

void write_svg_overview_3d(OutputStream& stream, const Plc3& plc, const Estimate3dResult& r) {
  // Oblique view: turn 30 degrees about z, then look down 25 degrees. In view space X is
  // to the right, Y up and D away from the viewer.
  const double turn = 30 * std::numbers::pi / 180, tilt = 25 * std::numbers::pi / 180;
  const double ct = std::cos(turn), st = std::sin(turn), cl = std::cos(tilt), sl = std::sin(tilt);
  std::vector<Point3> view(r.vertices.size());
  for (std::size_t i = 0; i < r.vertices.size(); ++i) {
    const Point3& p = r.vertices[i].p;
    const double x1 = ct * p.x - st * p.y, y1 = st * p.x + ct * p.y;
    view[i] = {x1, sl * y1 + cl * p.z, cl * y1 - sl * p.z};
  }
  double min_x = 0, max_x = 0, min_y = 0, max_y = 0;
  if (!view.empty()) {
    min_x = max_x = view.front().x;
    min_y = max_y = view.front().y;
  }
  for (const Point3& q : view) {
    min_x = std::min(min_x, q.x);
    max_x = std::max(max_x, q.x);
    min_y = std::min(min_y, q.y);
    max_y = std::max(max_y, q.y);
  }
  const double extent = std::max({max_x - min_x, max_y - min_y, 1e-300});
  const SvgView to_px{min_x, max_y, kOverviewSize / extent, kOverviewMargin, kOverviewMargin};
  const double width = 2 * kOverviewMargin + (max_x - min_x) * to_px.scale;
  const double height = 2 * kOverviewMargin + (max_y - min_y) * to_px.scale;

  TextStream out(stream);
  svg_open(out, width, height);
  out.format(
      "<!-- delfs: {} input faces; {} vertices ({} input), {} face triangles, {} subsegments; "
      "oblique view (30 degrees about z, 25 degrees down) -->\n",
      plc.faces.size(), r.vertices.size(), r.input_points, r.face_triangles.size(),
      r.subsegments.size());
  const bool draw_triangles = r.face_triangles.size() <= kOverviewTriangleLimit;
  if (!draw_triangles) {
    out.format(
        "<!-- delfs: more than {} face triangles: only the subsegments and input points are "
        "drawn -->\n",
        kOverviewTriangleLimit);
  }
  // Painter's algorithm over triangles, subsegments and input points, farthest first. A
  // triangle's depth is its centroid's. A subsegment or point is drawn right after the
  // nearest triangle it bounds (or at its own depth if nearer), so the triangles around it
  // never cover it while the faces in front of it still do. Ties: triangles first, then by
  // index, so the picture is deterministic.
  enum Kind { kTriangle, kSubsegment, kPoint };
  struct Item {
    double depth;
    Kind kind;
    std::size_t index;
  };
  const std::size_t input_points = std::min(r.input_points, view.size());
  std::vector<Item> items;
  std::vector<double> point_depth(input_points);
  for (std::size_t i = 0; i < input_points; ++i) point_depth[i] = view[i].z;
  std::unordered_map<std::uint64_t, double> edge_depth;
  auto edge_key = [](std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::max(a, b)) << 32) | std::min(a, b);
  };
  if (draw_triangles) {
    items.reserve(r.face_triangles.size() + r.subsegments.size() + input_points);
    for (std::size_t t = 0; t < r.face_triangles.size(); ++t) {
      const auto& v = r.face_triangles[t].v;
      const double depth = (view[v[0]].z + view[v[1]].z + view[v[2]].z) / 3;
      items.push_back({depth, kTriangle, t});
      for (int i = 0; i < 3; ++i) {
        if (v[i] < input_points) point_depth[v[i]] = std::min(point_depth[v[i]], depth);
        const auto [it, inserted] = edge_depth.emplace(edge_key(v[i], v[(i + 1) % 3]), depth);
        if (!inserted) it->second = std::min(it->second, depth);
      }
    }
  }
  for (std::size_t i = 0; i < r.subsegments.size(); ++i) {
    const Subsegment3& s = r.subsegments[i];
    double depth = (view[s.a].z + view[s.b].z) / 2;
    if (const auto it = edge_depth.find(edge_key(s.a, s.b)); it != edge_depth.end()) {
      depth = std::min(depth, it->second);
    }
    items.push_back({depth, kSubsegment, i});
  }
  for (std::size_t i = 0; i < input_points; ++i) items.push_back({point_depth[i], kPoint, i});
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    if (a.depth != b.depth) return a.depth > b.depth;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.index < b.index;
  });

  // Two-sided Lambert shade, light from the viewer's upper left; 16 grey levels keep the
  // file small.
  const Point3 light = normalized({-0.4, 0.6, -1});
  const double radius = svg_dot_radius(input_points, kOverviewSize);
  out += "<g stroke=\"#555\" stroke-width=\"0.3\" stroke-linejoin=\"round\" "
         "stroke-linecap=\"round\">\n";
  for (const Item& item : items) {
    if (item.kind == kTriangle) {
      const auto& v = r.face_triangles[item.index].v;
      const Point3 normal = normalized(cross(sub(view[v[1]], view[v[0]]), sub(view[v[2]], view[v[0]])));
      const double level = std::round(std::abs(dot(normal, light)) * 16) / 16;
      const int grey = static_cast<int>(std::lround(175 + 70 * level));
      out.format("<path d=\"M{:.2f} {:.2f}L{:.2f} {:.2f}L{:.2f} {:.2f}Z\" "
                 "fill=\"#{:02x}{:02x}{:02x}\"/>\n",
                 to_px.x(view[v[0]].x), to_px.y(view[v[0]].y), to_px.x(view[v[1]].x),
                 to_px.y(view[v[1]].y), to_px.x(view[v[2]].x), to_px.y(view[v[2]].y), grey, grey,
                 grey);
    } else if (item.kind == kSubsegment) {
      const Subsegment3& s = r.subsegments[item.index];
      out += "<path d=\"";
      svg_append_line(out, to_px.x(view[s.a].x), to_px.y(view[s.a].y), to_px.x(view[s.b].x),
                      to_px.y(view[s.b].y));
      out += "\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
    } else {
      svg_append_dot(out, to_px.x(view[item.index].x), to_px.y(view[item.index].y), radius, true);
    }
  }
  out += "</g>\n</svg>\n";
}

std::string svg_face_3d(const Plc3& plc, const Estimate3dResult& r, const StepSnapshot& step,
                        FaceId face) {
  return collect_text([&](OutputStream& out) { write_svg_face_3d(out, plc, r, step, face); });
}
std::string svg_faces_page_3d(const Plc3& plc, const Estimate3dResult& r,
                              const StepSnapshot& step) {
  return collect_text([&](OutputStream& out) { write_svg_faces_page_3d(out, plc, r, step); });
}
std::string svg_overview_3d(const Plc3& plc, const Estimate3dResult& r) {
  return collect_text([&](OutputStream& out) { write_svg_overview_3d(out, plc, r); });
}

}  // namespace delfs
