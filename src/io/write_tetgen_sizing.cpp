// SPDX-License-Identifier: GPL-3.0-or-later
// The TetGen files of `--sizing tetgen` (3D): the input PLC as NAME.tetgen.poly, and a
// background mesh NAME.tetgen.b.node/.b.ele/.b.mtr carrying h, which `tetgen -pqm
// NAME.tetgen.poly` reads (TetGen's -m takes the .b.* files of the input's base name).
//
// TetGen meshes the input as given, with its own vertices: only the sizes come from delfs.
// The refined PLC (every final vertex and face triangle) would make TetGen keep all of
// delfs's fine vertices, and with them millions of tetrahedra on a part TetGen alone
// meshes with a few thousand.
#include <fmt/format.h>

#include "core/face_incidence.h"
#include "delfs/sizing.h"
#include "delfs/write.h"
#include "io/text_stream.h"

namespace delfs {

void write_tetgen_sizing_poly_3d(OutputStream& stream, const Plc3& plc) {
  const bool boxed = !plc_encloses_volume(plc);
  // The PLC TetGen meshes: the input, each free segment as a facet of its own (a .poly
  // facet may be a 2-corner polygon), and, for an input that does not close a volume, the
  // box's six sides (marker -1).
  Plc3 mesh = plc;
  const FaceIncidence faces = face_incidence(plc);
  for (std::size_t s = 0; s < plc.segments.size(); ++s) {
    if (!faces.of_segment[s].empty()) continue;
    Face3 f;
    f.polygons.push_back({{plc.segments[s].a, plc.segments[s].b}});
    f.segments.push_back(SegmentId{static_cast<std::uint32_t>(s)});
    mesh.faces.push_back(std::move(f));
  }
  if (boxed) {
    const std::uint32_t first = static_cast<std::uint32_t>(mesh.points.size());
    for (const Point3& c : mesher_box_corners(plc)) mesh.points.push_back(c);
    for (const auto& side : kMesherBoxSides) {
      Face3 f;
      f.marker = -1;
      Polygon3 polygon;
      for (int k : side) polygon.corners.push_back(PointId{first + static_cast<std::uint32_t>(k)});
      f.polygons.push_back(std::move(polygon));
      mesh.faces.push_back(std::move(f));
    }
  }
  TextStream out(stream);
  out += tetgen_poly_text(
      mesh, boxed ? "delfs: the input PLC for `tetgen -pqm` (sizes: the .b.node/.b.ele/.b.mtr "
                    "background mesh); it does not close a volume, so it lies in an enclosing "
                    "box (points " + std::to_string(plc.points.size() + 1) + "-" +
                    std::to_string(plc.points.size() + 8) + ", facets marked -1)"
                  : "delfs: the input PLC for `tetgen -pqm` (sizes: the .b.node/.b.ele/.b.mtr "
                    "background mesh)");
}

void write_tetgen_background_node_3d(OutputStream& stream, const BackgroundMesh3& b) {
  TextStream out(stream);
  out.format("# delfs: background mesh of the sizing: the final vertices{}\n",
             b.boxed ? ", then the 8 box corners" : "");
  out.format("{} 3 0 0\n", b.points.size());
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    const Point3& p = b.points[i];
    out.format("{} {} {} {}\n", i + 1, real(p.x), real(p.y), real(p.z));
  }
}

void write_tetgen_background_ele_3d(OutputStream& stream, const BackgroundMesh3& b) {
  TextStream out(stream);
  out.format("# delfs: {}\n", b.boxed ? "the Delaunay tetrahedra of the vertices and the box corners"
                                      : "delfs's final Delaunay tetrahedra");
  out.format("{} 4 0\n", b.tetrahedra.size());
  for (std::size_t i = 0; i < b.tetrahedra.size(); ++i) {
    const auto& t = b.tetrahedra[i];
    out.format("{} {} {} {} {}\n", i + 1, t[0] + 1, t[1] + 1, t[2] + 1, t[3] + 1);
  }
}

void write_tetgen_background_mtr_3d(OutputStream& stream, const BackgroundMesh3& b) {
  TextStream out(stream);
  out.format("{} 1\n", b.points.size());
  for (double h : b.sizing) out.format("{}\n", real(h));
}

std::string tetgen_sizing_poly_3d(const Plc3& plc) {
  return collect_text([&](OutputStream& out) { write_tetgen_sizing_poly_3d(out, plc); });
}
std::string tetgen_background_node_3d(const BackgroundMesh3& b) {
  return collect_text([&](OutputStream& out) { write_tetgen_background_node_3d(out, b); });
}
std::string tetgen_background_ele_3d(const BackgroundMesh3& b) {
  return collect_text([&](OutputStream& out) { write_tetgen_background_ele_3d(out, b); });
}
std::string tetgen_background_mtr_3d(const BackgroundMesh3& b) {
  return collect_text([&](OutputStream& out) { write_tetgen_background_mtr_3d(out, b); });
}

}  // namespace delfs
