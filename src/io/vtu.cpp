// SPDX-License-Identifier: GPL-3.0-or-later
// NAME.vtu: the final mesh as a VTK XML UnstructuredGrid in ASCII (deterministic text,
// readable by ParaView and meshio), with the estimate and the sizing function as point
// data and the input feature ids as cell data.
#include <fmt/format.h>

#include <cmath>

#include "core/vec3.h"
#include "delfs/sizing.h"
#include "delfs/write.h"

namespace delfs {

namespace {

// VTK cell type numbers (vtkCellType.h).
constexpr int kVtkLine = 3;
constexpr int kVtkTriangle = 5;
constexpr int kVtkTetra = 10;

/// One cell: its vertex indices, VTK type and cell data.
struct Cell {
  std::array<std::uint32_t, 4> v{};
  int size = 0;
  int type = 0;
  long long segment_id = -1;
  long long face_id = -1;
  double length = 0;
};

struct PointData {
  std::vector<double> estimate, sizing;
  std::vector<int> kind;
  std::vector<long long> id;
};

void append_array(std::string& out, const char* type, const char* name,
                  const std::vector<std::string>& values) {
  out += fmt::format("        <DataArray type=\"{}\" Name=\"{}\" format=\"ascii\">\n", type, name);
  std::size_t column = 0;
  for (const std::string& v : values) {
    out += column == 0 ? "          " : " ";
    out += v;
    if (++column == 8) {
      out += '\n';
      column = 0;
    }
  }
  if (column != 0) out += '\n';
  out += "        </DataArray>\n";
}

template <class T, class F>
std::vector<std::string> format_all(const std::vector<T>& values, F&& f) {
  std::vector<std::string> out;
  out.reserve(values.size());
  for (const T& v : values) out.push_back(f(v));
  return out;
}

std::string real(double x) { return fmt::format("{:.17g}", x); }

std::string document(const std::vector<Point3>& points, const PointData& pd,
                     const std::vector<Cell>& cells, bool with_face_id) {
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n";
  out += "  <UnstructuredGrid>\n";
  out += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", points.size(),
                     cells.size());
  out += "      <PointData Scalars=\"estimate\">\n";
  append_array(out, "Float64", "estimate", format_all(pd.estimate, real));
  append_array(out, "Float64", "sizing", format_all(pd.sizing, real));
  append_array(out, "Int32", "feature_kind",
               format_all(pd.kind, [](int k) { return std::to_string(k); }));
  append_array(out, "Int64", "feature_id",
               format_all(pd.id, [](long long k) { return std::to_string(k); }));
  out += "      </PointData>\n";
  out += "      <CellData>\n";
  append_array(out, "Float64", "subsegment_length",
               format_all(cells, [](const Cell& c) { return real(c.length); }));
  append_array(out, "Int64", "segment_id",
               format_all(cells, [](const Cell& c) { return std::to_string(c.segment_id); }));
  if (with_face_id) {
    append_array(out, "Int64", "face_id",
                 format_all(cells, [](const Cell& c) { return std::to_string(c.face_id); }));
  }
  out += "      </CellData>\n";
  out += "      <Points>\n";
  out += "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Point3& p : points) out += fmt::format("          {} {} {}\n", real(p.x), real(p.y), real(p.z));
  out += "        </DataArray>\n";
  out += "      </Points>\n";
  out += "      <Cells>\n";
  out += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const Cell& c : cells) {
    out += "         ";
    for (int i = 0; i < c.size; ++i) out += fmt::format(" {}", c.v[i]);
    out += '\n';
  }
  out += "        </DataArray>\n";
  std::vector<std::string> offsets;
  std::size_t offset = 0;
  for (const Cell& c : cells) {
    offset += static_cast<std::size_t>(c.size);
    offsets.push_back(std::to_string(offset));
  }
  append_array(out, "Int64", "offsets", offsets);
  append_array(out, "UInt8", "types",
               format_all(cells, [](const Cell& c) { return std::to_string(c.type); }));
  out += "      </Cells>\n";
  out += "    </Piece>\n";
  out += "  </UnstructuredGrid>\n";
  out += "</VTKFile>\n";
  return out;
}

using vec3::distance;

}  // namespace

std::string vtu_2d(const Plc2& plc, const Estimate2dResult& r, const std::vector<double>& sizing) {
  std::vector<Point3> points;
  PointData pd;
  pd.estimate = local_spacing_2d(r);
  pd.sizing = sizing;
  pd.sizing.resize(r.vertices.size(), 0);
  for (const MeshVertex2& v : r.vertices) {
    points.push_back({v.p.x, v.p.y, 0});
    pd.kind.push_back(v.kind == VertexKind::kInputPoint ? 0 : 1);
    pd.id.push_back(static_cast<long long>(v.feature) + plc.first_id);
  }
  std::vector<Cell> cells;
  cells.reserve(r.triangles.size() + r.subsegments.size());
  for (const auto& t : r.triangles) cells.push_back({{t[0], t[1], t[2], 0}, 3, kVtkTriangle});
  for (const Subsegment2& s : r.subsegments) {
    Cell c{{s.a, s.b, 0, 0}, 2, kVtkLine};
    c.segment_id = static_cast<long long>(s.segment.value) + plc.first_id;
    c.length = distance(points[s.a], points[s.b]);
    cells.push_back(c);
  }
  return document(points, pd, cells, false);
}

std::string vtu_3d(const Plc3& plc, const Estimate3dResult& r, const std::vector<double>& sizing,
                   bool with_tetrahedra) {
  std::vector<Point3> points;
  PointData pd;
  pd.estimate = local_spacing_3d(r);
  pd.sizing = sizing;
  pd.sizing.resize(r.vertices.size(), 0);
  for (const MeshVertex3& v : r.vertices) {
    points.push_back(v.p);
    pd.kind.push_back(v.kind == VertexKind3::kInputPoint ? 0
                      : v.kind == VertexKind3::kSegmentInterior ? 1
                                                                 : 2);
    pd.id.push_back(static_cast<long long>(v.feature) + plc.first_id);
  }
  std::vector<Cell> cells;
  for (const FaceTriangle& t : r.face_triangles) {
    Cell c{{t.v[0], t.v[1], t.v[2], 0}, 3, kVtkTriangle};
    c.face_id = static_cast<long long>(t.face.value) + plc.first_id;
    cells.push_back(c);
  }
  for (const Subsegment3& s : r.subsegments) {
    Cell c{{s.a, s.b, 0, 0}, 2, kVtkLine};
    c.segment_id = static_cast<long long>(s.segment.value) + plc.first_id;
    c.length = distance(points[s.a], points[s.b]);
    cells.push_back(c);
  }
  if (with_tetrahedra) {
    for (const auto& t : r.tetrahedra) cells.push_back({{t[0], t[1], t[2], t[3]}, 4, kVtkTetra});
  }
  return document(points, pd, cells, true);
}

}  // namespace delfs
