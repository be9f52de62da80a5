// SPDX-License-Identifier: GPL-3.0-or-later
// NAME.vtu: the final mesh as a VTK XML UnstructuredGrid (readable by ParaView and meshio),
// with the estimate and the sizing function as point data and the input feature ids as
// cell data. One description of the file (visit_vtu) drives both encodings, so that the
// ASCII and the binary file cannot differ in their arrays, names, types or order.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include "core/vec3.h"
#include "delfs/sizing.h"
#include "delfs/write.h"
#include "io/text_stream.h"

namespace delfs {

namespace {

/// A VTK data type: its name in the file and the C++ type of its values.
template <class T>
struct VtkType {
  const char* name;
};
constexpr VtkType<double> kFloat64{"Float64"};
constexpr VtkType<std::int32_t> kInt32{"Int32"};
constexpr VtkType<std::int64_t> kInt64{"Int64"};
constexpr VtkType<std::uint8_t> kUInt8{"UInt8"};

/// How the ASCII file lays an array's values out: eight to a line, or one line per row
/// (a point's three coordinates, a cell's corners).
enum class Layout { kEightPerLine, kRows };

/// One DataArray of the file.
struct ArrayTag {
  const char* name;  // nullptr: the points (no Name attribute)
  int components;    // 0: no NumberOfComponents attribute
  Layout layout;
  std::size_t values;
};

/// The file, in order: calls v.text(...) for the XML around the arrays and
/// v.array(type, tag, for_values) for each array, where for_values(put, end_row) calls
/// put(value) for every value in order and end_row() after every row (Layout::kRows).
/// Ends after </UnstructuredGrid>.
template <class Visitor>
void visit_vtu(const VtuData& d, Visitor& v) {
  const std::size_t n = d.points.size();
  const std::size_t cells = d.cell_count();
  std::size_t corners = 0;
  for (const VtuCellBlock& b : d.blocks) corners += b.connectivity.size();
  auto each = [](const auto& values) {
    return [&values](auto&& put, auto&&) {
      for (const auto& x : values) put(x);
    };
  };
  v.text("<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
         "  <UnstructuredGrid>\n");
  v.text(fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, cells));
  v.text("      <PointData Scalars=\"estimate\">\n");
  v.array(kFloat64, {"estimate", 0, Layout::kEightPerLine, n}, each(d.estimate));
  v.array(kFloat64, {"sizing", 0, Layout::kEightPerLine, n}, each(d.sizing));
  v.array(kInt32, {"feature_kind", 0, Layout::kEightPerLine, n}, each(d.feature_kind));
  v.array(kInt64, {"feature_id", 0, Layout::kEightPerLine, n}, each(d.feature_id));
  v.text("      </PointData>\n"
         "      <CellData>\n");
  v.array(kFloat64, {"subsegment_length", 0, Layout::kEightPerLine, cells},
          each(d.subsegment_length));
  v.array(kInt64, {"segment_id", 0, Layout::kEightPerLine, cells}, each(d.segment_id));
  if (d.has_face_id) {
    v.array(kInt64, {"face_id", 0, Layout::kEightPerLine, cells}, each(d.face_id));
  }
  v.text("      </CellData>\n"
         "      <Points>\n");
  v.array(kFloat64, {nullptr, 3, Layout::kRows, 3 * n}, [&](auto&& put, auto&& end_row) {
    for (const Point3& p : d.points) {
      put(p.x);
      put(p.y);
      put(p.z);
      end_row();
    }
  });
  v.text("      </Points>\n"
         "      <Cells>\n");
  v.array(kInt64, {"connectivity", 0, Layout::kRows, corners}, [&](auto&& put, auto&& end_row) {
    for (const VtuCellBlock& b : d.blocks) {
      for (std::size_t i = 0; i < b.connectivity.size(); ++i) {
        put(static_cast<std::int64_t>(b.connectivity[i]));
        if ((i + 1) % b.corners == 0) end_row();
      }
    }
  });
  v.array(kInt64, {"offsets", 0, Layout::kEightPerLine, cells}, [&](auto&& put, auto&&) {
    std::int64_t offset = 0;
    for (const VtuCellBlock& b : d.blocks) {
      for (std::size_t i = 0; i < b.size(); ++i) {
        offset += static_cast<std::int64_t>(b.corners);
        put(offset);
      }
    }
  });
  v.array(kUInt8, {"types", 0, Layout::kEightPerLine, cells}, [&](auto&& put, auto&&) {
    for (const VtuCellBlock& b : d.blocks) {
      for (std::size_t i = 0; i < b.size(); ++i) put(static_cast<std::uint8_t>(b.type));
    }
  });
  v.text("      </Cells>\n"
         "    </Piece>\n"
         "  </UnstructuredGrid>\n");
}

void open_data_array(TextStream& out, const char* type, const ArrayTag& tag) {
  out.format("        <DataArray type=\"{}\"", type);
  if (tag.name != nullptr) out.format(" Name=\"{}\"", tag.name);
  if (tag.components != 0) out.format(" NumberOfComponents=\"{}\"", tag.components);
}

/// ASCII: every value as text inside its DataArray element.
struct AsciiWriter {
  TextStream& out;
  void text(std::string_view t) { out += t; }
  template <class T, class ForValues>
  void array(VtkType<T> type, const ArrayTag& tag, ForValues&& for_values) {
    open_data_array(out, type.name, tag);
    out += " format=\"ascii\">\n";
    std::size_t column = 0;
    auto put = [&](T x) {
      out += column == 0 ? "          " : " ";
      if constexpr (std::is_same_v<T, double>) {
        out.format("{}", real(x));
      } else {
        out.format("{}", static_cast<std::int64_t>(x));
      }
      if (++column == 8 && tag.layout == Layout::kEightPerLine) {
        out += '\n';
        column = 0;
      }
    };
    auto end_row = [&] {
      out += '\n';
      column = 0;
    };
    for_values(put, end_row);
    if (column != 0) out += '\n';
    out += "        </DataArray>\n";
  }
};

// The binary file's appended data holds the arrays in the reverse of their order in the
// XML. VTK reads each array at its offset, in any order; meshio 5, which reads raw
// appended data by re-encoding it, walks the data in order and looks up each array by
// its offset, and an array already moved to its new offset can match the offset looked
// for next (the "offsets" array of Triangle's spiral.node, say). In reverse order the
// array looked for always comes before the moved ones in the document, and is found.

/// The size in bytes of every array, in document order.
struct BinarySizes {
  std::vector<std::size_t> bytes;
  void text(std::string_view) {}
  template <class T, class ForValues>
  void array(VtkType<T>, const ArrayTag& tag, ForValues&&) {
    bytes.push_back(sizeof(std::uint64_t) + tag.values * sizeof(T));
  }
};

/// Binary, first pass: the XML, each DataArray pointing at its bytes in the appended data
/// (offset from the byte after the "_": an 8-byte size, then the values).
struct BinaryHeaderWriter {
  TextStream& out;
  std::vector<std::size_t> offsets;  // in document order
  std::size_t index = 0;
  void text(std::string_view t) { out += t; }
  template <class T, class ForValues>
  void array(VtkType<T> type, const ArrayTag& tag, ForValues&&) {
    open_data_array(out, type.name, tag);
    out.format(" format=\"appended\" offset=\"{}\"/>\n", offsets[index++]);
  }
};

/// Binary, second pass: array number `target`'s byte count (UInt64) and values,
/// little-endian, in pieces of 1 MiB.
struct BinaryDataWriter {
  OutputStream& out;
  std::size_t target = 0;
  std::size_t index = 0;
  std::string chunk;
  void text(std::string_view) {}
  template <class T>
  void put(T x) {
    std::array<char, sizeof(T)> bytes;
    std::memcpy(bytes.data(), &x, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(bytes.begin(), bytes.end());
    chunk.append(bytes.data(), bytes.size());
    if (chunk.size() >= (std::size_t{1} << 20)) flush();
  }
  void flush() {
    out.write(chunk);
    chunk.clear();
  }
  template <class T, class ForValues>
  void array(VtkType<T>, const ArrayTag& tag, ForValues&& for_values) {
    if (index++ != target) return;
    put(static_cast<std::uint64_t>(tag.values * sizeof(T)));
    for_values([&](T x) { put(x); }, [] {});
  }
};

using vec3::distance;

}  // namespace

std::size_t VtuData::cell_count() const {
  std::size_t n = 0;
  for (const VtuCellBlock& b : blocks) n += b.size();
  return n;
}

VtuData vtu_data_2d(const Plc2& plc, const Estimate2dResult& r, const std::vector<double>& sizing) {
  VtuData d;
  d.estimate = local_spacing_2d(r);
  d.sizing = sizing;
  d.sizing.resize(r.vertices.size(), 0);
  d.points.reserve(r.vertices.size());
  d.feature_kind.reserve(r.vertices.size());
  d.feature_id.reserve(r.vertices.size());
  for (const MeshVertex2& v : r.vertices) {
    d.points.push_back({v.p.x, v.p.y, 0});
    d.feature_kind.push_back(v.kind == VertexKind::kInputPoint ? 0 : 1);
    d.feature_id.push_back(static_cast<std::int64_t>(v.feature) + plc.first_id);
  }
  VtuCellBlock triangles{VtkCellType::kTriangle, 3, {}};
  triangles.connectivity.reserve(3 * r.triangles.size());
  for (const auto& t : r.triangles) {
    triangles.connectivity.insert(triangles.connectivity.end(), t.begin(), t.end());
  }
  VtuCellBlock lines{VtkCellType::kLine, 2, {}};
  lines.connectivity.reserve(2 * r.subsegments.size());
  const std::size_t cells = r.triangles.size() + r.subsegments.size();
  d.subsegment_length.assign(r.triangles.size(), 0);
  d.segment_id.assign(r.triangles.size(), -1);
  d.subsegment_length.reserve(cells);
  d.segment_id.reserve(cells);
  for (const Subsegment2& s : r.subsegments) {
    lines.connectivity.push_back(s.a);
    lines.connectivity.push_back(s.b);
    d.segment_id.push_back(static_cast<std::int64_t>(s.segment.value) + plc.first_id);
    d.subsegment_length.push_back(distance(d.points[s.a], d.points[s.b]));
  }
  d.blocks.push_back(std::move(triangles));
  d.blocks.push_back(std::move(lines));
  return d;
}

VtuData vtu_data_3d(const Plc3& plc, const Estimate3dResult& r, const std::vector<double>& sizing,
                    bool with_tetrahedra) {
  VtuData d;
  d.has_face_id = true;
  d.estimate = local_spacing_3d(r);
  d.sizing = sizing;
  d.sizing.resize(r.vertices.size(), 0);
  d.points.reserve(r.vertices.size());
  d.feature_kind.reserve(r.vertices.size());
  d.feature_id.reserve(r.vertices.size());
  for (const MeshVertex3& v : r.vertices) {
    d.points.push_back(v.p);
    d.feature_kind.push_back(v.kind == VertexKind3::kInputPoint        ? 0
                             : v.kind == VertexKind3::kSegmentInterior ? 1
                                                                       : 2);
    d.feature_id.push_back(static_cast<std::int64_t>(v.feature) + plc.first_id);
  }
  const std::size_t tets = with_tetrahedra ? r.tetrahedra.size() : 0;
  const std::size_t cells = r.face_triangles.size() + r.subsegments.size() + tets;
  d.subsegment_length.reserve(cells);
  d.segment_id.reserve(cells);
  d.face_id.reserve(cells);
  VtuCellBlock triangles{VtkCellType::kTriangle, 3, {}};
  triangles.connectivity.reserve(3 * r.face_triangles.size());
  for (const FaceTriangle& t : r.face_triangles) {
    triangles.connectivity.insert(triangles.connectivity.end(), t.v.begin(), t.v.end());
    d.subsegment_length.push_back(0);
    d.segment_id.push_back(-1);
    d.face_id.push_back(static_cast<std::int64_t>(t.face.value) + plc.first_id);
  }
  VtuCellBlock lines{VtkCellType::kLine, 2, {}};
  lines.connectivity.reserve(2 * r.subsegments.size());
  for (const Subsegment3& s : r.subsegments) {
    lines.connectivity.push_back(s.a);
    lines.connectivity.push_back(s.b);
    d.subsegment_length.push_back(distance(d.points[s.a], d.points[s.b]));
    d.segment_id.push_back(static_cast<std::int64_t>(s.segment.value) + plc.first_id);
    d.face_id.push_back(-1);
  }
  d.blocks.push_back(std::move(triangles));
  d.blocks.push_back(std::move(lines));
  if (with_tetrahedra) {
    VtuCellBlock tetrahedra{VtkCellType::kTetra, 4, {}};
    tetrahedra.connectivity.reserve(4 * tets);
    for (const auto& t : r.tetrahedra) {
      tetrahedra.connectivity.insert(tetrahedra.connectivity.end(), t.begin(), t.end());
    }
    d.subsegment_length.resize(cells, 0);
    d.segment_id.resize(cells, -1);
    d.face_id.resize(cells, -1);
    d.blocks.push_back(std::move(tetrahedra));
  }
  return d;
}

void write_vtu(OutputStream& stream, const VtuData& data, VtuFormat format) {
  TextStream out(stream);
  if (format == VtuFormat::kAscii) {
    AsciiWriter writer{out};
    visit_vtu(data, writer);
    out += "</VTKFile>\n";
    return;
  }
  BinarySizes sizes;
  visit_vtu(data, sizes);
  const std::size_t arrays = sizes.bytes.size();
  BinaryHeaderWriter header{out, std::vector<std::size_t>(arrays)};
  std::size_t offset = 0;
  for (std::size_t k = arrays; k-- > 0;) {
    header.offsets[k] = offset;
    offset += sizes.bytes[k];
  }
  visit_vtu(data, header);
  out += "  <AppendedData encoding=\"raw\">\n   _";
  for (std::size_t k = arrays; k-- > 0;) {
    BinaryDataWriter bytes{out.stream(), k, 0, {}};
    visit_vtu(data, bytes);
    bytes.flush();
  }
  out += "\n  </AppendedData>\n</VTKFile>\n";
}

void write_vtu_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r,
                  const std::vector<double>& sizing, VtuFormat format) {
  write_vtu(out, vtu_data_2d(plc, r, sizing), format);
}

void write_vtu_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                  const std::vector<double>& sizing, bool with_tetrahedra, VtuFormat format) {
  write_vtu(out, vtu_data_3d(plc, r, sizing, with_tetrahedra), format);
}

std::string vtu_2d(const Plc2& plc, const Estimate2dResult& r, const std::vector<double>& sizing,
                   VtuFormat format) {
  return collect_text([&](OutputStream& out) { write_vtu_2d(out, plc, r, sizing, format); });
}

std::string vtu_3d(const Plc3& plc, const Estimate3dResult& r, const std::vector<double>& sizing,
                   bool with_tetrahedra, VtuFormat format) {
  return collect_text(
      [&](OutputStream& out) { write_vtu_3d(out, plc, r, sizing, with_tetrahedra, format); });
}

}  // namespace delfs
