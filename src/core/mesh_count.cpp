// SPDX-License-Identifier: GPL-3.0-or-later
// What the mesher files describe (sizing.h): the domain a quality mesher fills, the
// background mesh that carries h over it, and the element count a mesher that follows h
// is expected to make there.
//
// The domain is found the way the meshers find it. TetGen's -p (and gmsh's volume of a
// closed surface loop) keeps what is enclosed by the facets: delfs's Delaunay tetrahedra
// reached from the convex hull without crossing a final face triangle are outside, the
// others inside. Triangle's -p does the same across subsegments in 2D, then eats from
// every hole point. An input that does not close a volume is put in a box (the files mesh
// the whole box), so every tetrahedron of the background mesh counts.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_set>
#include <utility>
#include <vector>

#include "core/assert.h"
#include "core/face_incidence.h"
#include "core/predicates.h"
#include "core/vec3.h"
#include "delfs/sizing.h"

namespace delfs {

namespace {

using Vb3 = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, Kernel>;
using Tds3 = CGAL::Triangulation_data_structure_3<Vb3>;
using Dt3 = CGAL::Delaunay_triangulation_3<Kernel, Tds3>;

/// The finite Delaunay tetrahedra of `points`, as indices into it.
std::vector<std::array<std::uint32_t, 4>> delaunay_tetrahedra(const std::vector<Point3>& points) {
  std::vector<std::pair<CPoint3, std::uint32_t>> input;
  input.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    input.emplace_back(to_cgal(points[i]), static_cast<std::uint32_t>(i));
  }
  Dt3 dt(input.begin(), input.end());
  std::vector<std::array<std::uint32_t, 4>> out;
  out.reserve(dt.number_of_finite_cells());
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    out.push_back({c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(),
                   c->vertex(3)->info()});
  }
  return out;
}

/// A sorted vertex triple (3D) or pair (2D), packed as a key.
struct KeyHash {
  std::size_t operator()(const std::array<std::uint32_t, 3>& k) const {
    std::uint64_t h = k[0];
    h = h * 0x9E3779B97F4A7C15ull + k[1];
    h = h * 0x9E3779B97F4A7C15ull + k[2];
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

std::array<std::uint32_t, 3> sorted3(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  std::array<std::uint32_t, 3> k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

/// Flood fill over cells that share a side: cells reached from `seeds` across sides that
/// are not `walls` are outside. side_of(cell, i) is the i-th side (sorted vertex triple;
/// 2D sides use a zero third entry shifted apart, see callers); returns inside flags.
template <std::size_t Sides, class SideOf>
std::vector<char> inside_cells(std::size_t cells, SideOf side_of,
                               const std::unordered_set<std::array<std::uint32_t, 3>, KeyHash>& walls,
                               const std::vector<std::size_t>& seeds_inside_out) {
  // Cell adjacency by matching sides.
  std::vector<std::array<std::int64_t, Sides>> next(cells);
  {
    std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint64_t>> sides;
    sides.reserve(cells * Sides);
    for (std::size_t c = 0; c < cells; ++c) {
      next[c].fill(-1);
      for (std::size_t i = 0; i < Sides; ++i) sides.push_back({side_of(c, i), c * Sides + i});
    }
    std::sort(sides.begin(), sides.end());
    for (std::size_t k = 0; k + 1 < sides.size(); ++k) {
      if (sides[k].first != sides[k + 1].first) continue;
      const std::uint64_t a = sides[k].second, b = sides[k + 1].second;
      next[a / Sides][a % Sides] = static_cast<std::int64_t>(b / Sides);
      next[b / Sides][b % Sides] = static_cast<std::int64_t>(a / Sides);
      ++k;
    }
  }
  std::vector<char> outside(cells, 0);
  std::vector<std::size_t> stack;
  auto reach = [&](std::size_t c) {
    if (!outside[c]) {
      outside[c] = 1;
      stack.push_back(c);
    }
  };
  // Seeds: cells with a side on the hull that is not a wall, and the given ones.
  for (std::size_t c = 0; c < cells; ++c) {
    for (std::size_t i = 0; i < Sides; ++i) {
      if (next[c][i] < 0 && !walls.count(side_of(c, i))) reach(c);
    }
  }
  for (std::size_t c : seeds_inside_out) reach(c);
  while (!stack.empty()) {
    const std::size_t c = stack.back();
    stack.pop_back();
    for (std::size_t i = 0; i < Sides; ++i) {
      if (next[c][i] >= 0 && !walls.count(side_of(c, i))) reach(static_cast<std::size_t>(next[c][i]));
    }
  }
  std::vector<char> inside(cells);
  for (std::size_t c = 0; c < cells; ++c) inside[c] = !outside[c];
  return inside;
}

/// Volume of a regular tetrahedron of edge 1, and area of an equilateral triangle of side 1.
const double kRegularTetrahedron = 1 / (6 * std::sqrt(2.0));
const double kEquilateralTriangle = std::sqrt(3.0) / 4;

}  // namespace

bool plc_encloses_volume(const Plc3& plc) {
  if (plc.faces.empty()) return false;
  const FaceIncidence faces = face_incidence(plc);
  return std::all_of(faces.of_segment.begin(), faces.of_segment.end(),
                     [](const std::vector<std::uint32_t>& f) { return f.size() >= 2; });
}

std::array<Point3, 8> mesher_box_corners(const Plc3& plc) {
  Point3 lo = plc.points.empty() ? Point3{0, 0, 0} : plc.points[0], hi = lo;
  for (const Point3& p : plc.points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double dx = hi.x - lo.x, dy = hi.y - lo.y, dz = hi.z - lo.z;
  const double margin = 0.1 * std::sqrt(dx * dx + dy * dy + dz * dz);
  // A flat input still needs a box with volume: its z margin is a tenth of the grown x side.
  const double z_margin = dz > 0 ? margin : plc.points.empty() ? 1 : (dx + 2 * margin) * 0.1;
  lo = {lo.x - margin, lo.y - margin, lo.z - z_margin};
  hi = {hi.x + margin, hi.y + margin, hi.z + z_margin};
  std::array<Point3, 8> c;
  for (int k = 0; k < 8; ++k) {
    c[k] = {(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z};
  }
  return c;
}

BackgroundMesh3 background_mesh_3d(const Plc3& plc, const Estimate3dResult& r,
                                   const std::vector<double>& sizing, double gradation) {
  DELFS_ASSERT(sizing.size() == r.vertices.size());
  BackgroundMesh3 b;
  b.boxed = !plc_encloses_volume(plc);
  b.points.reserve(r.vertices.size() + (b.boxed ? 8 : 0));
  for (const MeshVertex3& v : r.vertices) b.points.push_back(v.p);
  b.sizing = sizing;
  if (!b.boxed) {
    b.tetrahedra = r.tetrahedra;
    return b;
  }
  // delfs's tetrahedra cover the hull of its vertices; the box reaches further, so the
  // background mesh is the Delaunay tetrahedralization of the vertices and the corners,
  // whose sizes are the g-Lipschitz extension of h.
  const std::vector<Point3> vertices = b.points;
  for (const Point3& c : mesher_box_corners(plc)) {
    b.points.push_back(c);
    b.sizing.push_back(sizing_at(vertices, sizing, gradation, c));
  }
  b.tetrahedra = delaunay_tetrahedra(b.points);
  return b;
}

namespace {

/// The input faces each final vertex lies on, by its label (a face-interior vertex: its
/// face; on a segment: the segment's faces; an input point: the faces holding it).
std::vector<std::vector<std::uint32_t>> faces_of_vertices(const Plc3& plc, const Estimate3dResult& r) {
  const FaceIncidence faces = face_incidence(plc);
  std::vector<std::vector<std::uint32_t>> out(r.vertices.size());
  for (std::size_t v = 0; v < r.vertices.size(); ++v) {
    const MeshVertex3& m = r.vertices[v];
    switch (m.kind) {
      case VertexKind3::kFaceInterior: out[v] = {m.feature}; break;
      case VertexKind3::kSegmentInterior: out[v] = faces.of_segment[m.feature]; break;
      case VertexKind3::kInputPoint: out[v] = faces.of_point[m.feature]; break;
    }
  }
  return out;
}

bool share_a_face(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b,
                  const std::vector<std::uint32_t>& c) {
  for (std::uint32_t f : a) {
    if (std::binary_search(b.begin(), b.end(), f) && std::binary_search(c.begin(), c.end(), f)) {
      return true;
    }
  }
  return false;
}

}  // namespace

double expected_elements_3d(const Plc3& plc, const Estimate3dResult& r, const BackgroundMesh3& b) {
  std::vector<char> inside(b.tetrahedra.size(), 1);
  if (!b.boxed) {
    // A side of a tetrahedron is a wall when its three corners lie on one input face (by
    // their labels): the final face triangles, and the Delaunay sides that cover a face
    // where its triangulation is not Delaunay.
    const std::vector<std::vector<std::uint32_t>> faces = faces_of_vertices(plc, r);
    std::unordered_set<std::array<std::uint32_t, 3>, KeyHash> walls;
    const auto& tets = b.tetrahedra;
    auto side_of = [&](std::size_t c, std::size_t i) {
      const auto& t = tets[c];
      return sorted3(t[(i + 1) % 4], t[(i + 2) % 4], t[(i + 3) % 4]);
    };
    for (std::size_t c = 0; c < tets.size(); ++c) {
      for (std::size_t i = 0; i < 4; ++i) {
        const auto k = side_of(c, i);
        if (share_a_face(faces[k[0]], faces[k[1]], faces[k[2]])) walls.insert(k);
      }
    }
    inside = inside_cells<4>(tets.size(), side_of, walls, {});
  }
  double count = 0;
  for (std::size_t c = 0; c < b.tetrahedra.size(); ++c) {
    if (!inside[c]) continue;
    const auto& t = b.tetrahedra[c];
    const Point3& p = b.points[t[0]];
    const double volume = std::abs(vec3::dot(vec3::sub(b.points[t[1]], p),
                                             vec3::cross(vec3::sub(b.points[t[2]], p), vec3::sub(b.points[t[3]], p)))) /
                          6;
    const double h = (b.sizing[t[0]] + b.sizing[t[1]] + b.sizing[t[2]] + b.sizing[t[3]]) / 4;
    count += volume / (kRegularTetrahedron * h * h * h);
  }
  return count;
}

double expected_elements_3d(const Plc3& plc, const Estimate3dResult& r, const SizeOptions& o) {
  const VertexSizing f = vertex_sizing_3d(r, o);
  return expected_elements_3d(plc, r, background_mesh_3d(plc, r, f.sizing, o.gradation));
}

std::vector<char> domain_triangles_2d(const Plc2& plc, const Estimate2dResult& r) {
  const auto& tris = r.triangles;
  // Sides are vertex pairs; the third entry of the key is a constant that no vertex has.
  constexpr std::uint32_t kNone = 0xffffffffu;
  auto side = [](std::uint32_t a, std::uint32_t b) {
    return std::array<std::uint32_t, 3>{std::min(a, b), std::max(a, b), kNone};
  };
  std::unordered_set<std::array<std::uint32_t, 3>, KeyHash> walls;
  walls.reserve(r.subsegments.size());
  for (const Subsegment2& s : r.subsegments) walls.insert(side(s.a, s.b));
  // Triangle eats from every hole point: the triangles holding one (on its closure, by
  // exact orientation tests) are seeds of the outside.
  std::vector<std::size_t> hole_seeds;
  for (const Point2& h : plc.holes) {
    const CPoint2 x = to_cgal(h);
    for (std::size_t c = 0; c < tris.size(); ++c) {
      const CPoint2 a = to_cgal(r.vertices[tris[c][0]].p), b = to_cgal(r.vertices[tris[c][1]].p),
                    d = to_cgal(r.vertices[tris[c][2]].p);
      if (CGAL::orientation(a, b, x) != CGAL::RIGHT_TURN &&
          CGAL::orientation(b, d, x) != CGAL::RIGHT_TURN &&
          CGAL::orientation(d, a, x) != CGAL::RIGHT_TURN) {
        hole_seeds.push_back(c);
        break;
      }
    }
  }
  return inside_cells<3>(
      tris.size(),
      [&](std::size_t c, std::size_t i) { return side(tris[c][i], tris[c][(i + 1) % 3]); }, walls,
      hole_seeds);
}

double expected_elements_2d(const Plc2& plc, const Estimate2dResult& r,
                            const std::vector<double>& sizing) {
  DELFS_ASSERT(sizing.size() == r.vertices.size());
  const auto& tris = r.triangles;
  const std::vector<char> inside = domain_triangles_2d(plc, r);
  double count = 0;
  for (std::size_t c = 0; c < tris.size(); ++c) {
    if (!inside[c]) continue;
    const Point2 &p = r.vertices[tris[c][0]].p, &q = r.vertices[tris[c][1]].p,
                 &s = r.vertices[tris[c][2]].p;
    const double area = std::abs((q.x - p.x) * (s.y - p.y) - (q.y - p.y) * (s.x - p.x)) / 2;
    const double h = (sizing[tris[c][0]] + sizing[tris[c][1]] + sizing[tris[c][2]]) / 3;
    count += area / (kEquilateralTriangle * h * h);
  }
  return count;
}

double expected_elements_2d(const Plc2& plc, const Estimate2dResult& r, const SizeOptions& o) {
  return expected_elements_2d(plc, r, vertex_sizing_2d(r, o).sizing);
}

}  // namespace delfs
