// SPDX-License-Identifier: GPL-3.0-or-later
// Sizing files for meshers: Triangle's .poly + .area with a 2D .mtr (scripts/delfs-triangle
// grades Triangle's mesh to it) and gmsh's .geo + .pos background mesh, all carrying the
// sizing function of sizing.h (docs/meshers.md, "2D: the domain, gmsh and Triangle"); TetGen's 3D files are in
// write_tetgen_sizing.cpp. The 2D .geo describes the domain Triangle's -p meshes
// (core/domain_2d.h).
//
// gmsh needs a closed surface loop to make a volume (as TetGen's -p removes every
// tetrahedron it can reach from the convex hull without crossing a facet); an input whose
// faces do not close a volume (three separate squares) would mesh to nothing. Such an
// input is therefore put inside a box (mesher_box_corners, plc_encloses_volume), whose
// size at the corners is the sizing function's g-Lipschitz extension.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/domain_2d.h"
#include "core/vec3.h"
#include "delfs/sizing.h"
#include "delfs/write.h"
#include "io/text_stream.h"

namespace delfs {

namespace {

struct Box {
  Point3 lo, hi;
};

template <class P>
Box enlarged_box(const std::vector<P>& points, double z_lo, double z_hi) {
  Box b;
  b.lo = {points[0].x, points[0].y, z_lo};
  b.hi = b.lo;
  for (const P& p : points) {
    b.lo.x = std::min(b.lo.x, p.x);
    b.lo.y = std::min(b.lo.y, p.y);
    b.hi.x = std::max(b.hi.x, p.x);
    b.hi.y = std::max(b.hi.y, p.y);
  }
  b.lo.z = z_lo;
  b.hi.z = z_hi;
  const double dx = b.hi.x - b.lo.x, dy = b.hi.y - b.lo.y, dz = b.hi.z - b.lo.z;
  const double margin = 0.1 * std::sqrt(dx * dx + dy * dy + dz * dz);
  b.lo = {b.lo.x - margin, b.lo.y - margin, b.lo.z - (dz > 0 ? margin : 0)};
  b.hi = {b.hi.x + margin, b.hi.y + margin, b.hi.z + (dz > 0 ? margin : 0)};
  return b;
}

std::vector<Point3> vertex_points(const Estimate3dResult& r) {
  std::vector<Point3> p;
  p.reserve(r.vertices.size());
  for (const MeshVertex3& v : r.vertices) p.push_back(v.p);
  return p;
}

std::vector<Point3> vertex_points(const Estimate2dResult& r) {
  std::vector<Point3> p;
  p.reserve(r.vertices.size());
  for (const MeshVertex2& v : r.vertices) p.push_back({v.p.x, v.p.y, 0});
  return p;
}

}  // namespace

void write_triangle_poly_2d(OutputStream& stream, const Plc2& plc, const Estimate2dResult& r) {
  const int base = plc.first_id;
  TextStream out(stream);
  out +=
      "# delfs: the refined PLC; segments = the subsegments (marker = input segment id); the "
      "input's holes and regions\n";
  // A .poly's vertex section is a .node file in Triangle's format: writing NAME.1.node's
  // text here keeps the numbering, coordinates and markers of the two files identical, as
  // `triangle -r`, which takes the vertices from the .poly and the triangles from
  // NAME.1.ele, needs.
  write_node_file_2d(out.stream(), plc, r);
  out.format("{} 1\n", r.subsegments.size());
  for (std::size_t i = 0; i < r.subsegments.size(); ++i) {
    const Subsegment2& s = r.subsegments[i];
    out.format("{} {} {} {}\n", i + base, s.a + base, s.b + base, s.segment.value + base);
  }
  out.format("{}\n", plc.holes.size());
  for (std::size_t i = 0; i < plc.holes.size(); ++i) {
    out.format("{} {} {}\n", i + base, real(plc.holes[i].x), real(plc.holes[i].y));
  }
  out.format("{}\n", plc.regions.size());
  for (std::size_t i = 0; i < plc.regions.size(); ++i) {
    const Region2& g = plc.regions[i];
    out.format("{} {} {} {} {}\n", i + base, real(g.p.x), real(g.p.y), real(g.attribute),
               real(g.max_area));
  }
}

void write_tetgen_mtr_2d(OutputStream& stream, const Estimate2dResult& r,
                         const std::vector<double>& sizing) {
  TextStream out(stream);
  out.format("{} 1\n", r.vertices.size());
  for (std::size_t i = 0; i < r.vertices.size(); ++i) out.format("{}\n", real(sizing[i]));
}

void write_triangle_area_2d(OutputStream& stream, const Plc2& plc, const Estimate2dResult& r,
                            const std::vector<double>& sizing) {
  // Triangle's -a bounds a triangle's area, not its edges: the bound is the area of the
  // equilateral triangle of side h, with h the smallest of the three corners' sizes so that
  // the bound is safe wherever h varies across the triangle.
  const double equilateral = std::sqrt(3.0) / 4;
  TextStream out(stream);
  out.format("{}\n", r.triangles.size());
  for (std::size_t i = 0; i < r.triangles.size(); ++i) {
    const auto& t = r.triangles[i];
    const double h = std::min({sizing[t[0]], sizing[t[1]], sizing[t[2]]});
    out.format("{} {}\n", i + plc.first_id, real(equilateral * h * h));
  }
}

void write_gmsh_pos_2d(OutputStream& stream, const Estimate2dResult& r,
                       const std::vector<double>& sizing) {
  TextStream out(stream);
  out += "// delfs: the sizing function on the final Delaunay triangles\n";
  out += "View \"sizing\" {\n";
  for (const auto& t : r.triangles) {
    const Point2 &a = r.vertices[t[0]].p, &b = r.vertices[t[1]].p, &c = r.vertices[t[2]].p;
    out.format("ST({},{},0,{},{},0,{},{},0){{{},{},{}}};\n", real(a.x), real(a.y),
               real(b.x), real(b.y), real(c.x), real(c.y), real(sizing[t[0]]),
               real(sizing[t[1]]), real(sizing[t[2]]));
  }
  out += "};\n";
}

void write_gmsh_pos_3d(OutputStream& stream, const Estimate3dResult& r,
                       const std::vector<double>& sizing) {
  TextStream out(stream);
  out += "// delfs: the sizing function on the final Delaunay tetrahedra\n";
  out += "View \"sizing\" {\n";
  for (const auto& t : r.tetrahedra) {
    out += "SS(";
    for (int i = 0; i < 4; ++i) {
      const Point3& p = r.vertices[t[i]].p;
      out.format("{}{},{},{}", i ? "," : "", real(p.x), real(p.y), real(p.z));
    }
    out.format("){{{},{},{},{}}};\n", real(sizing[t[0]]), real(sizing[t[1]]),
               real(sizing[t[2]]), real(sizing[t[3]]));
  }
  out += "};\n";
}

namespace {

/// The old 2D .geo, for an input whose segments bound no region: a rectangle around the
/// input with every input point and segment embedded.
void write_gmsh_geo_rectangle_2d(TextStream& out, const Plc2& plc, const Estimate2dResult& r,
                                 const std::vector<double>& sizing, double gradation) {
  const std::size_t n = plc.points.size();
  out += "// delfs: the input's segments bound no region: its points and segments, embedded "
         "in an enclosing rectangle\n";
  for (std::size_t i = 0; i < n; ++i) {
    out.format("Point({}) = {{{}, {}, 0, {}}};\n", i + 1, real(plc.points[i].x),
               real(plc.points[i].y), real(sizing[i]));
  }
  const Box b = enlarged_box(plc.points, 0, 0);
  const std::vector<Point3> points = vertex_points(r);
  const Point3 rect[4] = {{b.lo.x, b.lo.y, 0}, {b.hi.x, b.lo.y, 0}, {b.hi.x, b.hi.y, 0},
                          {b.lo.x, b.hi.y, 0}};
  for (int k = 0; k < 4; ++k) {
    out.format("Point({}) = {{{}, {}, 0, {}}};\n", n + k + 1, real(rect[k].x),
               real(rect[k].y), real(sizing_at(points, sizing, gradation, rect[k])));
  }
  for (std::size_t s = 0; s < plc.segments.size(); ++s) {
    out.format("Line({}) = {{{}, {}}};\n", s + 1, plc.segments[s].a.value + 1,
               plc.segments[s].b.value + 1);
  }
  const std::size_t m = plc.segments.size();
  for (int k = 0; k < 4; ++k) {
    out.format("Line({}) = {{{}, {}}};\n", m + k + 1, n + k + 1, n + (k + 1) % 4 + 1);
  }
  out.format("Curve Loop(1) = {{{}, {}, {}, {}}};\nPlane Surface(1) = {{1}};\n", m + 1,
             m + 2, m + 3, m + 4);
  if (m > 0) out.format("Curve{{1:{}}} In Surface{{1}};\n", m);
  out.format("Point{{1:{}}} In Surface{{1}};\n", n);
}

}  // namespace

bool plc_bounds_region_2d(const Plc2& plc) { return !domain_2d(plc).faces.empty(); }

void write_gmsh_geo_2d(OutputStream& stream, const Plc2& plc, const Estimate2dResult& r,
                       const std::vector<double>& sizing, double gradation) {
  TextStream out(stream);
  const Domain2d domain = domain_2d(plc);
  if (domain.faces.empty()) {
    write_gmsh_geo_rectangle_2d(out, plc, r, sizing, gradation);
    return;
  }
  // The domain Triangle's -p meshes (domain_2d.h): one plane surface per face, numbered
  // from 1; points and lines keep the input's ids (id + 1), and only those the faces use
  // are written (a segment outside the domain would be meshed as a lone curve).
  out.format("// delfs: the domain Triangle's -p meshes: {} plane surface{} bounded by the "
             "input segments (holes carved, dangling segments and free points embedded)\n",
             domain.faces.size(), domain.faces.size() == 1 ? "" : "s");
  std::vector<bool> point_used(plc.points.size(), false), line_used(plc.segments.size(), false);
  auto use = [&](SegmentId s) {
    line_used[s.value] = true;
    point_used[plc.segments[s.value].a.value] = true;
    point_used[plc.segments[s.value].b.value] = true;
  };
  for (const DomainFace2d& f : domain.faces) {
    for (SegmentId s : f.outer.segments) use(s);
    for (const DomainLoop2d& hole : f.holes) {
      for (SegmentId s : hole.segments) use(s);
    }
    for (SegmentId s : f.embedded) use(s);
    for (PointId p : f.points) point_used[p.value] = true;
  }
  // The background mesh alone sets the size: gmsh's sizes from points, interpolated
  // linearly along each line and extended from the boundary into the surface, would carry
  // the small h of a thin spot along a long segment and inward (1,498 triangles instead
  // of 628 on A.poly). Without -bgm, gmsh makes its own default mesh of the domain.
  out += "Mesh.MeshSizeFromPoints = 0;\nMesh.MeshSizeExtendFromBoundary = 0;\n";
  for (std::size_t i = 0; i < plc.points.size(); ++i) {
    if (point_used[i]) {
      out.format("Point({}) = {{{}, {}, 0}};\n", i + 1, real(plc.points[i].x), real(plc.points[i].y));
    }
  }
  for (std::size_t s = 0; s < plc.segments.size(); ++s) {
    if (line_used[s]) {
      out.format("Line({}) = {{{}, {}}};\n", s + 1, plc.segments[s].a.value + 1,
                 plc.segments[s].b.value + 1);
    }
  }
  std::size_t loop_id = 0;
  auto write_loop = [&](const DomainLoop2d& loop) {
    out.format("Curve Loop({}) = {{", ++loop_id);
    for (std::size_t i = 0; i < loop.segments.size(); ++i) {
      // Gmsh's line ids are signed by direction along the loop.
      const Segment& s = plc.segments[loop.segments[i].value];
      const long long id = static_cast<long long>(loop.segments[i].value) + 1;
      out.format("{}{}", i ? ", " : "", s.a.value == loop.corners[i].value ? id : -id);
    }
    out += "};\n";
    return loop_id;
  };
  for (std::size_t f = 0; f < domain.faces.size(); ++f) {
    const DomainFace2d& face = domain.faces[f];
    std::string loops = std::to_string(write_loop(face.outer));
    for (const DomainLoop2d& hole : face.holes) loops += ", " + std::to_string(write_loop(hole));
    out.format("Plane Surface({}) = {{{}}};\n", f + 1, loops);
    for (SegmentId s : face.embedded) out.format("Curve{{{}}} In Surface{{{}}};\n", s.value + 1, f + 1);
    for (PointId p : face.points) out.format("Point{{{}}} In Surface{{{}}};\n", p.value + 1, f + 1);
  }
}

void write_gmsh_geo_3d(OutputStream& stream, const Plc3& plc, const Estimate3dResult& r,
                       const std::vector<double>& sizing, double gradation) {
  const bool boxed = !plc_encloses_volume(plc);
  const std::size_t n = plc.points.size();
  TextStream out(stream);
  out += boxed ? "// delfs: the input's faces, segments and points, embedded in an "
                            "enclosing box (they do not close a volume)\n"
                          : "// delfs: the input's faces bound the volume\n";
  for (std::size_t i = 0; i < n; ++i) {
    const Point3& p = plc.points[i];
    out.format("Point({}) = {{{}, {}, {}, {}}};\n", i + 1, real(p.x), real(p.y),
               real(p.z), real(sizing[i]));
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> segment_of;
  for (std::size_t s = 0; s < plc.segments.size(); ++s) {
    const Segment& seg = plc.segments[s];
    out.format("Line({}) = {{{}, {}}};\n", s + 1, seg.a.value + 1, seg.b.value + 1);
    segment_of[{seg.a.value, seg.b.value}] = s + 1;
  }
  // Gmsh's line ids are signed by direction along a curve loop.
  auto signed_line = [&](PointId a, PointId b) -> long long {
    if (auto it = segment_of.find({a.value, b.value}); it != segment_of.end()) {
      return static_cast<long long>(it->second);
    }
    return -static_cast<long long>(segment_of.at({b.value, a.value}));
  };
  std::size_t loop_id = 0;
  std::string embeds;
  for (std::size_t f = 0; f < plc.faces.size(); ++f) {
    const Face3& face = plc.faces[f];
    // The polygon of largest area is the outer boundary; the others are holes when the
    // face has hole points, and curves embedded in the surface otherwise.
    std::vector<std::pair<double, std::size_t>> loops;
    for (std::size_t k = 0; k < face.polygons.size(); ++k) {
      const auto& c = face.polygons[k].corners;
      if (c.size() < 3) continue;
      Point3 area{0, 0, 0};
      const Point3& o = plc.points[c[0].value];
      for (std::size_t i = 1; i + 1 < c.size(); ++i) {
        const Point3& p = plc.points[c[i].value];
        const Point3& q = plc.points[c[i + 1].value];
        area = vec3::add(area, vec3::cross(vec3::sub(p, o), vec3::sub(q, o)));
      }
      loops.push_back({vec3::norm(area), k});
    }
    std::stable_sort(loops.begin(), loops.end(),
                     [](const auto& x, const auto& y) { return x.first > y.first; });
    std::vector<std::size_t> surface_loops;
    for (std::size_t j = 0; j < loops.size(); ++j) {
      const auto& c = face.polygons[loops[j].second].corners;
      if (j > 0 && face.holes.empty()) {
        for (std::size_t i = 0; i < c.size(); ++i) {
          embeds += fmt::format("Curve{{{}}} In Surface{{{}}};\n",
                                std::llabs(signed_line(c[i], c[(i + 1) % c.size()])), f + 1);
        }
        continue;
      }
      out.format("Curve Loop({}) = {{", ++loop_id);
      for (std::size_t i = 0; i < c.size(); ++i) {
        out.format("{}{}", i ? ", " : "", signed_line(c[i], c[(i + 1) % c.size()]));
      }
      out += "};\n";
      surface_loops.push_back(loop_id);
    }
    out.format("Plane Surface({}) = {{", f + 1);
    for (std::size_t j = 0; j < surface_loops.size(); ++j) {
      out.format("{}{}", j ? ", " : "", surface_loops[j]);
    }
    out += "};\n";
    for (const Polygon3& poly : face.polygons) {
      if (poly.corners.size() == 2) {
        embeds += fmt::format("Curve{{{}}} In Surface{{{}}};\n",
                              std::llabs(signed_line(poly.corners[0], poly.corners[1])), f + 1);
      } else if (poly.corners.size() == 1) {
        embeds += fmt::format("Point{{{}}} In Surface{{{}}};\n", poly.corners[0].value + 1, f + 1);
      }
    }
  }
  out += embeds;
  const std::size_t faces = plc.faces.size();
  std::vector<bool> on_face(n, false), segment_on_face(plc.segments.size(), false);
  for (const Face3& f : plc.faces) {
    for (PointId p : f.points) on_face[p.value] = true;
    for (SegmentId s : f.segments) segment_on_face[s.value] = true;
  }
  std::string volume_embeds;
  for (std::size_t s = 0; s < plc.segments.size(); ++s) {
    if (!segment_on_face[s]) volume_embeds += fmt::format("Curve{{{}}} In Volume{{1}};\n", s + 1);
  }
  for (std::size_t i = 0; i < n; ++i) {
    bool on_segment = false;
    for (const Segment& s : plc.segments) on_segment = on_segment || s.a.value == i || s.b.value == i;
    if (!on_face[i] && !on_segment) volume_embeds += fmt::format("Point{{{}}} In Volume{{1}};\n", i + 1);
  }
  if (!boxed) {
    out.format("Surface Loop(1) = {{1:{}}};\nVolume(1) = {{1}};\n", faces);
    out += volume_embeds;
    return;
  }
  const auto c = mesher_box_corners(plc);
  const std::vector<Point3> points = vertex_points(r);
  const std::size_t p0 = n + 1, l0 = plc.segments.size() + 1;
  for (int k = 0; k < 8; ++k) {
    out.format("Point({}) = {{{}, {}, {}, {}}};\n", p0 + k, real(c[k].x), real(c[k].y),
               real(c[k].z), real(sizing_at(points, sizing, gradation, c[k])));
  }
  // The twelve box edges, and each side as a loop of them.
  std::map<std::pair<int, int>, std::size_t> edge_id;
  std::size_t next_line = l0;
  std::string loops_text;
  for (std::size_t s = 0; s < kMesherBoxSides.size(); ++s) {
    std::string loop;
    for (int i = 0; i < 4; ++i) {
      const int a = kMesherBoxSides[s][i], b = kMesherBoxSides[s][(i + 1) % 4];
      long long id;
      if (auto it = edge_id.find({b, a}); it != edge_id.end()) {
        id = -static_cast<long long>(it->second);
      } else {
        edge_id[{a, b}] = next_line;
        out.format("Line({}) = {{{}, {}}};\n", next_line, p0 + a, p0 + b);
        id = static_cast<long long>(next_line++);
      }
      loop += fmt::format("{}{}", i ? ", " : "", id);
    }
    loops_text += fmt::format("Curve Loop({}) = {{{}}};\nPlane Surface({}) = {{{}}};\n",
                              loop_id + s + 1, loop, faces + s + 1, loop_id + s + 1);
  }
  out += loops_text;
  out.format("Surface Loop(1) = {{{}:{}}};\nVolume(1) = {{1}};\n", faces + 1, faces + 6);
  if (faces > 0) out.format("Surface{{1:{}}} In Volume{{1}};\n", faces);
  out += volume_embeds;
}

std::string triangle_poly_2d(const Plc2& plc, const Estimate2dResult& r) {
  return collect_text([&](OutputStream& out) { write_triangle_poly_2d(out, plc, r); });
}
std::string tetgen_mtr_2d(const Estimate2dResult& r, const std::vector<double>& sizing) {
  return collect_text([&](OutputStream& out) { write_tetgen_mtr_2d(out, r, sizing); });
}
std::string triangle_area_2d(const Plc2& plc, const Estimate2dResult& r,
                             const std::vector<double>& sizing) {
  return collect_text([&](OutputStream& out) { write_triangle_area_2d(out, plc, r, sizing); });
}
std::string gmsh_pos_2d(const Estimate2dResult& r, const std::vector<double>& sizing) {
  return collect_text([&](OutputStream& out) { write_gmsh_pos_2d(out, r, sizing); });
}
std::string gmsh_pos_3d(const Estimate3dResult& r, const std::vector<double>& sizing) {
  return collect_text([&](OutputStream& out) { write_gmsh_pos_3d(out, r, sizing); });
}
std::string gmsh_geo_2d(const Plc2& plc, const Estimate2dResult& r,
                        const std::vector<double>& sizing, double gradation) {
  return collect_text(
      [&](OutputStream& out) { write_gmsh_geo_2d(out, plc, r, sizing, gradation); });
}
std::string gmsh_geo_3d(const Plc3& plc, const Estimate3dResult& r,
                        const std::vector<double>& sizing, double gradation) {
  return collect_text(
      [&](OutputStream& out) { write_gmsh_geo_3d(out, plc, r, sizing, gradation); });
}

}  // namespace delfs
