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
/// Ends after </UnstructuredGrid>. The values come from a Source (below): the result
/// itself, read in place, or a VtuData.
template <class Source, class Visitor>
void visit_vtu(const Source& s, Visitor& v) {
  const std::size_t n = s.points();
  std::size_t cells = 0, corners = 0;
  for (std::size_t b = 0; b < s.blocks(); ++b) {
    cells += s.block_size(b);
    corners += s.block_size(b) * s.block_corners(b);
  }
  // Every value of a point array, or of a cell array over the blocks in order.
  auto each_point = [&s, n](auto value) {
    return [&s, n, value](auto&& put, auto&&) {
      for (std::size_t i = 0; i < n; ++i) put(value(s, i));
    };
  };
  auto each_cell = [&s](auto value) {
    return [&s, value](auto&& put, auto&&) {
      for (std::size_t b = 0; b < s.blocks(); ++b) {
        for (std::size_t c = 0; c < s.block_size(b); ++c) put(value(s, b, c));
      }
    };
  };
  v.text("<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
         "  <UnstructuredGrid>\n");
  v.text(fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, cells));
  v.text("      <PointData Scalars=\"estimate\">\n");
  // The local spacing and the sizing are asked for only here, when their values are
  // written: last in the binary file, so that they may still be being computed until then.
  v.array(kFloat64, {"estimate", 0, Layout::kEightPerLine, n}, [&](auto&& put, auto&&) {
    s.need_field();
    for (std::size_t i = 0; i < n; ++i) put(s.estimate(i));
  });
  v.array(kFloat64, {"sizing", 0, Layout::kEightPerLine, n}, [&](auto&& put, auto&&) {
    s.need_field();
    for (std::size_t i = 0; i < n; ++i) put(s.sizing(i));
  });
  v.array(kInt32, {"feature_kind", 0, Layout::kEightPerLine, n},
          each_point([](const Source& x, std::size_t i) { return x.feature_kind(i); }));
  v.array(kInt64, {"feature_id", 0, Layout::kEightPerLine, n},
          each_point([](const Source& x, std::size_t i) { return x.feature_id(i); }));
  v.text("      </PointData>\n"
         "      <CellData>\n");
  v.array(kFloat64, {"subsegment_length", 0, Layout::kEightPerLine, cells},
          each_cell([](const Source& x, std::size_t b, std::size_t c) {
            return x.subsegment_length(b, c);
          }));
  v.array(kInt64, {"segment_id", 0, Layout::kEightPerLine, cells},
          each_cell([](const Source& x, std::size_t b, std::size_t c) { return x.segment_id(b, c); }));
  if (s.has_face_id()) {
    v.array(kInt64, {"face_id", 0, Layout::kEightPerLine, cells},
            each_cell([](const Source& x, std::size_t b, std::size_t c) { return x.face_id(b, c); }));
  }
  v.text("      </CellData>\n"
         "      <Points>\n");
  v.array(kFloat64, {nullptr, 3, Layout::kRows, 3 * n}, [&](auto&& put, auto&& end_row) {
    for (std::size_t i = 0; i < n; ++i) {
      const Point3 p = s.point(i);
      put(p.x);
      put(p.y);
      put(p.z);
      end_row();
    }
  });
  v.text("      </Points>\n"
         "      <Cells>\n");
  v.array(kInt64, {"connectivity", 0, Layout::kRows, corners}, [&](auto&& put, auto&& end_row) {
    for (std::size_t b = 0; b < s.blocks(); ++b) {
      const std::size_t k = s.block_corners(b);
      for (std::size_t c = 0; c < s.block_size(b); ++c) {
        for (std::size_t j = 0; j < k; ++j) put(static_cast<std::int64_t>(s.corner(b, c, j)));
        end_row();
      }
    }
  });
  v.array(kInt64, {"offsets", 0, Layout::kEightPerLine, cells}, [&](auto&& put, auto&&) {
    std::int64_t offset = 0;
    for (std::size_t b = 0; b < s.blocks(); ++b) {
      for (std::size_t c = 0; c < s.block_size(b); ++c) {
        offset += static_cast<std::int64_t>(s.block_corners(b));
        put(offset);
      }
    }
  });
  v.array(kUInt8, {"types", 0, Layout::kEightPerLine, cells}, [&](auto&& put, auto&&) {
    for (std::size_t b = 0; b < s.blocks(); ++b) {
      const auto type = static_cast<std::uint8_t>(s.block_type(b));
      for (std::size_t c = 0; c < s.block_size(b); ++c) put(type);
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
        out.put(real(x));
      } else {
        out.put(static_cast<std::int64_t>(x));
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
  static constexpr std::size_t kChunk = std::size_t{1} << 20;
  OutputStream& out;
  std::size_t target = 0;
  std::size_t index = 0;
  std::vector<char> chunk = std::vector<char>(kChunk);
  std::size_t used = 0;
  void text(std::string_view) {}
  template <class T>
  void put(T x) {
    if (used + sizeof(T) > kChunk) flush();
    char* at = chunk.data() + used;
    std::memcpy(at, &x, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(at, at + sizeof(T));
    used += sizeof(T);
  }
  void flush() {
    out.write(std::string_view(chunk.data(), used));
    used = 0;
  }
  template <class T, class ForValues>
  void array(VtkType<T>, const ArrayTag& tag, ForValues&& for_values) {
    if (index++ != target) return;
    put(static_cast<std::uint64_t>(tag.values * sizeof(T)));
    for_values([&](T x) { put(x); }, [] {});
  }
};

using vec3::distance;

// --- Sources: what visit_vtu reads. A source has points() and, for a point i, point(i),
// estimate(i), sizing(i), feature_kind(i), feature_id(i); blocks() cell blocks, each with
// block_type(b), block_corners(b), block_size(b), and for its cell c corner(b, c, j),
// subsegment_length(b, c), segment_id(b, c), face_id(b, c); has_face_id(). ---

/// A result read in place, with its local spacing and sizing (missing values: 0), which
/// `field` gives when need_field() is first called.
template <class Result>
struct ResultSource {
  const Result& r;
  const VtuField& field;
  int first_id;
  mutable const VertexSizing* f = nullptr;
  void need_field() const {
    if (f == nullptr) f = &field();
  }
  std::size_t points() const { return r.vertices.size(); }
  double estimate(std::size_t i) const { return i < f->spacing.size() ? f->spacing[i] : 0.0; }
  double sizing(std::size_t i) const { return i < f->sizing.size() ? f->sizing[i] : 0.0; }
  std::int64_t feature_id(std::size_t i) const {
    return static_cast<std::int64_t>(r.vertices[i].feature) + first_id;
  }
  double length(std::uint32_t a, std::uint32_t b) const {
    return distance(point_of(r.vertices[a]), point_of(r.vertices[b]));
  }
  static Point3 point_of(const MeshVertex2& v) { return {v.p.x, v.p.y, 0}; }
  static Point3 point_of(const MeshVertex3& v) { return v.p; }
  Point3 point(std::size_t i) const { return point_of(r.vertices[i]); }
};

/// 2D: the Delaunay triangles, then the subsegments (VTK_LINE).
struct Source2d : ResultSource<Estimate2dResult> {
  bool has_face_id() const { return false; }
  std::int32_t feature_kind(std::size_t i) const {
    return r.vertices[i].kind == VertexKind::kInputPoint ? 0 : 1;
  }
  std::size_t blocks() const { return 2; }
  VtkCellType block_type(std::size_t b) const {
    return b == 0 ? VtkCellType::kTriangle : VtkCellType::kLine;
  }
  std::size_t block_corners(std::size_t b) const { return b == 0 ? 3 : 2; }
  std::size_t block_size(std::size_t b) const {
    return b == 0 ? r.triangles.size() : r.subsegments.size();
  }
  std::uint32_t corner(std::size_t b, std::size_t c, std::size_t j) const {
    if (b == 0) return r.triangles[c][j];
    return j == 0 ? r.subsegments[c].a : r.subsegments[c].b;
  }
  double subsegment_length(std::size_t b, std::size_t c) const {
    return b == 1 ? length(r.subsegments[c].a, r.subsegments[c].b) : 0.0;
  }
  std::int64_t segment_id(std::size_t b, std::size_t c) const {
    return b == 1 ? static_cast<std::int64_t>(r.subsegments[c].segment.value) + first_id : -1;
  }
  std::int64_t face_id(std::size_t, std::size_t) const { return -1; }
};

/// 3D: the face triangles, the subsegments and, with_tetrahedra, the tetrahedra.
struct Source3d : ResultSource<Estimate3dResult> {
  bool with_tetrahedra;
  bool has_face_id() const { return true; }
  std::int32_t feature_kind(std::size_t i) const {
    const VertexKind3 k = r.vertices[i].kind;
    return k == VertexKind3::kInputPoint ? 0 : k == VertexKind3::kSegmentInterior ? 1 : 2;
  }
  std::size_t blocks() const { return with_tetrahedra ? 3 : 2; }
  VtkCellType block_type(std::size_t b) const {
    return b == 0 ? VtkCellType::kTriangle : b == 1 ? VtkCellType::kLine : VtkCellType::kTetra;
  }
  std::size_t block_corners(std::size_t b) const { return b == 0 ? 3 : b == 1 ? 2 : 4; }
  std::size_t block_size(std::size_t b) const {
    return b == 0 ? r.face_triangles.size() : b == 1 ? r.subsegments.size() : r.tetrahedra.size();
  }
  std::uint32_t corner(std::size_t b, std::size_t c, std::size_t j) const {
    if (b == 0) return r.face_triangles[c].v[j];
    if (b == 1) return j == 0 ? r.subsegments[c].a : r.subsegments[c].b;
    return r.tetrahedra[c][j];
  }
  double subsegment_length(std::size_t b, std::size_t c) const {
    return b == 1 ? length(r.subsegments[c].a, r.subsegments[c].b) : 0.0;
  }
  std::int64_t segment_id(std::size_t b, std::size_t c) const {
    return b == 1 ? static_cast<std::int64_t>(r.subsegments[c].segment.value) + first_id : -1;
  }
  std::int64_t face_id(std::size_t b, std::size_t c) const {
    return b == 0 ? static_cast<std::int64_t>(r.face_triangles[c].face.value) + first_id : -1;
  }
};

/// A VtuData's arrays.
struct DataSource {
  const VtuData& d;
  std::vector<std::size_t> first_cell;  // of each block, in the cell arrays
  explicit DataSource(const VtuData& data) : d(data) {
    std::size_t k = 0;
    for (const VtuCellBlock& b : d.blocks) {
      first_cell.push_back(k);
      k += b.size();
    }
  }
  void need_field() const {}
  std::size_t points() const { return d.points.size(); }
  Point3 point(std::size_t i) const { return d.points[i]; }
  double estimate(std::size_t i) const { return d.estimate[i]; }
  double sizing(std::size_t i) const { return d.sizing[i]; }
  std::int32_t feature_kind(std::size_t i) const { return d.feature_kind[i]; }
  std::int64_t feature_id(std::size_t i) const { return d.feature_id[i]; }
  bool has_face_id() const { return d.has_face_id; }
  std::size_t blocks() const { return d.blocks.size(); }
  VtkCellType block_type(std::size_t b) const { return d.blocks[b].type; }
  std::size_t block_corners(std::size_t b) const { return d.blocks[b].corners; }
  std::size_t block_size(std::size_t b) const { return d.blocks[b].size(); }
  std::uint32_t corner(std::size_t b, std::size_t c, std::size_t j) const {
    return d.blocks[b].connectivity[c * d.blocks[b].corners + j];
  }
  double subsegment_length(std::size_t b, std::size_t c) const {
    return d.subsegment_length[first_cell[b] + c];
  }
  std::int64_t segment_id(std::size_t b, std::size_t c) const {
    return d.segment_id[first_cell[b] + c];
  }
  std::int64_t face_id(std::size_t b, std::size_t c) const { return d.face_id[first_cell[b] + c]; }
};

/// The arrays of a source, as a VtuData.
template <class Source>
VtuData collect(const Source& s) {
  VtuData d;
  const std::size_t n = s.points();
  s.need_field();
  for (std::size_t i = 0; i < n; ++i) {
    d.points.push_back(s.point(i));
    d.estimate.push_back(s.estimate(i));
    d.sizing.push_back(s.sizing(i));
    d.feature_kind.push_back(s.feature_kind(i));
    d.feature_id.push_back(s.feature_id(i));
  }
  d.has_face_id = s.has_face_id();
  for (std::size_t b = 0; b < s.blocks(); ++b) {
    VtuCellBlock block{s.block_type(b), s.block_corners(b), {}};
    for (std::size_t c = 0; c < s.block_size(b); ++c) {
      for (std::size_t j = 0; j < block.corners; ++j) block.connectivity.push_back(s.corner(b, c, j));
      d.subsegment_length.push_back(s.subsegment_length(b, c));
      d.segment_id.push_back(s.segment_id(b, c));
      if (d.has_face_id) d.face_id.push_back(s.face_id(b, c));
    }
    d.blocks.push_back(std::move(block));
  }
  return d;
}

template <class Source>
void write_source(OutputStream& stream, const Source& source, VtuFormat format) {
  TextStream out(stream);
  if (format == VtuFormat::kAscii) {
    AsciiWriter writer{out};
    visit_vtu(source, writer);
    out += "</VTKFile>\n";
    return;
  }
  BinarySizes sizes;
  visit_vtu(source, sizes);
  const std::size_t arrays = sizes.bytes.size();
  BinaryHeaderWriter header{out, std::vector<std::size_t>(arrays)};
  std::size_t offset = 0;
  for (std::size_t k = arrays; k-- > 0;) {
    header.offsets[k] = offset;
    offset += sizes.bytes[k];
  }
  visit_vtu(source, header);
  out += "  <AppendedData encoding=\"raw\">\n   _";
  for (std::size_t k = arrays; k-- > 0;) {
    BinaryDataWriter bytes{out.stream(), k};
    visit_vtu(source, bytes);
    bytes.flush();
  }
  out += "\n  </AppendedData>\n</VTKFile>\n";
}

}  // namespace

std::size_t VtuData::cell_count() const {
  std::size_t n = 0;
  for (const VtuCellBlock& b : blocks) n += b.size();
  return n;
}

VtuData vtu_data_with_field_2d(const Plc2& plc, const Estimate2dResult& r, const VertexSizing& f) {
  const VtuField field = [&f]() -> const VertexSizing& { return f; };
  return collect(Source2d{{r, field, plc.first_id}});
}

VtuData vtu_data_with_field_3d(const Plc3& plc, const Estimate3dResult& r, const VertexSizing& f,
                    bool with_tetrahedra) {
  const VtuField field = [&f]() -> const VertexSizing& { return f; };
  return collect(Source3d{{r, field, plc.first_id}, with_tetrahedra});
}

VtuData vtu_data_2d(const Plc2& plc, const Estimate2dResult& r, const std::vector<double>& sizing) {
  return vtu_data_with_field_2d(plc, r, VertexSizing{local_spacing_2d(r), sizing});
}

VtuData vtu_data_3d(const Plc3& plc, const Estimate3dResult& r, const std::vector<double>& sizing,
                    bool with_tetrahedra) {
  return vtu_data_with_field_3d(plc, r, VertexSizing{local_spacing_3d(r), sizing}, with_tetrahedra);
}

void write_vtu(OutputStream& out, const VtuData& data, VtuFormat format) {
  write_source(out, DataSource(data), format);
}

void write_vtu_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r,
                  const VtuField& field, VtuFormat format) {
  write_source(out, Source2d{{r, field, plc.first_id}}, format);
}

void write_vtu_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                  const VtuField& field, bool with_tetrahedra, VtuFormat format) {
  write_source(out, Source3d{{r, field, plc.first_id}, with_tetrahedra}, format);
}

void write_vtu_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r,
                  const VertexSizing& field, VtuFormat format) {
  write_vtu_2d(out, plc, r, VtuField([&field]() -> const VertexSizing& { return field; }), format);
}

void write_vtu_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                  const VertexSizing& field, bool with_tetrahedra, VtuFormat format) {
  write_vtu_3d(out, plc, r, VtuField([&field]() -> const VertexSizing& { return field; }),
               with_tetrahedra, format);
}

void write_vtu_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r,
                  const std::vector<double>& sizing, VtuFormat format) {
  write_vtu_2d(out, plc, r, VertexSizing{local_spacing_2d(r), sizing}, format);
}

void write_vtu_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                  const std::vector<double>& sizing, bool with_tetrahedra, VtuFormat format) {
  write_vtu_3d(out, plc, r, VertexSizing{local_spacing_3d(r), sizing}, with_tetrahedra, format);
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
