// SPDX-License-Identifier: GPL-3.0-or-later
/// \file write.h
/// Output files of a run. Formats follow Triangle's (.node, .ele, .edge) so the files load
/// in Triangle's showme, meshio and anything else that reads them; numbering uses the
/// input's base (0 or 1), so input point i of the input is vertex i of the output.
/// Coordinates are written with 17 significant digits: they read back bit for bit.
///
/// Every writer comes in two forms that write the same bytes: `write_X(OutputStream&, ...)`
/// streams the file into a sink (output_stream.h: a file written atomically, say) without
/// holding it in memory, and `X(...)` returns it as a string.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "delfs/check.h"
#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/load.h"
#include "delfs/output_stream.h"
#include "delfs/sizing.h"
#include "delfs/plc.h"
#include "delfs/sizing.h"
#include "delfs/validate.h"

namespace delfs {

/// What a run was asked to do and how long its phases took (for NAME.lfs.json).
struct RunInfo {
  std::string input;               ///< input path as given
  std::string command_line;        ///< the options, for the record
  /// How the input was read: written as the JSON's "read" record, which `delfs report`
  /// uses to read the input again the same way.
  ReadOptions read;
  double seconds_read = 0;
  double seconds_validate = 0;
  /// Write the "seconds" fields into NAME.lfs.json. They differ from run to run, so the
  /// command line leaves them out unless asked (`--timings`): its outputs are then
  /// byte-identical for the same input and options.
  bool timings = true;
  /// The run's plan (run_plan.h) as JSON text: when not empty, NAME.lfs.json holds it as
  /// its "plan" object, right after "options" (text that is not JSON becomes a string).
  std::string plan_json;
};

/// NAME.1.node: "<n> 2 0 1", then "id x y marker" for every final vertex. The marker is
/// the input point's marker (when the input had markers), and an inserted vertex carries
/// its segment's marker, as Triangle does.
void write_node_file_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r);
std::string node_file_2d(const Plc2& plc, const Estimate2dResult& r);
/// NAME.1.ele: "<t> 3 0", then "id a b c" (counter-clockwise).
void write_ele_file_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r);
std::string ele_file_2d(const Plc2& plc, const Estimate2dResult& r);
/// NAME.1.edge: "<e> 1", then "id a b marker" with marker = the input segment's id.
void write_edge_file_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r);
std::string edge_file_2d(const Plc2& plc, const Estimate2dResult& r);
/// NAME.lfs.json: per input point its coordinates, N(q0) and nearest vertex; run figures.
void write_lfs_json_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r,
                       const RunInfo& info);
std::string lfs_json_2d(const Plc2& plc, const Estimate2dResult& r, const RunInfo& info);
/// NAME.svg: the final mesh as in the paper's figures (input points black, inserted points
/// white, input segments bold, Delaunay edges thin).
void write_svg_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r);
std::string svg_2d(const Plc2& plc, const Estimate2dResult& r);

// --- 3D (Algorithm 4) ---
/// A 3D PLC as TetGen .poly text, with `title` as a comment header (one comment
/// line per line of it): how `delfs example` writes the paper's examples (examples.h).
/// Coordinates with 17 significant digits; a segment that lies in no face is written as
/// TetGen writes one, a facet of one two-corner polygon, after the faces. Numbered from
/// `first_id` (0 or 1).
std::string tetgen_poly_text(const Plc3& plc, const std::string& title, int first_id = 1);
/// A 2D PLC as Triangle .poly text in its own numbering (first_id), with `title` as a
/// comment header: points (17 significant digits, attributes and markers as read),
/// segments with their markers, holes and regions. How Python's Result.write() saves a PLC
/// built from arrays, so that `delfs report` can read it back.
std::string triangle_poly_text(const Plc2& plc, const std::string& title);
/// NAME.1.node: "<n> 3 0 1", then "id x y z marker" for every vertex in [0, count) (count 0:
/// all vertices). The marker says where the vertex lives: 0 an input point, 1 inside an
/// input segment, 2 inside an input face (the JSON names which one).
void write_node_file_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                        std::size_t count = 0);
std::string node_file_3d(const Plc3& plc, const Estimate3dResult& r, std::size_t count = 0);
/// NAME.1.edge: "<e> 1", then "id a b marker", marker = input segment id (file numbering).
void write_edge_file_3d(OutputStream& out, const Plc3& plc,
                        const std::vector<Subsegment3>& subsegments);
std::string edge_file_3d(const Plc3& plc, const std::vector<Subsegment3>& subsegments);
/// NAME.1.face: "<t> 1", then "id a b c marker", marker = input face id (file numbering),
/// TetGen's .face format.
void write_face_file_3d(OutputStream& out, const Plc3& plc,
                        const std::vector<FaceTriangle>& triangles);
std::string face_file_3d(const Plc3& plc, const std::vector<FaceTriangle>& triangles);
/// NAME.lfs.json for a 3D run: for every subsegment its ends, length, input segment and
/// whether it is an end segment; for every input point N(q0); the vertex count and
/// seconds after each step; the options; status (partial or not).
void write_lfs_json_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                       const RunInfo& info);
std::string lfs_json_3d(const Plc3& plc, const Estimate3dResult& r, const RunInfo& info);
/// One face's triangulation after one step, as in the paper's Figures 23-29: the face in
/// its own plane, input points black, inserted points white, segments bold.
void write_svg_face_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                       const StepSnapshot& step, FaceId face);
std::string svg_face_3d(const Plc3& plc, const Estimate3dResult& r, const StepSnapshot& step,
                        FaceId face);
/// All faces of one step on one page (a grid of the per-face pictures, labelled).
void write_svg_faces_page_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                             const StepSnapshot& step);
std::string svg_faces_page_3d(const Plc3& plc, const Estimate3dResult& r,
                              const StepSnapshot& step);
/// A 3D overview: an oblique projection of the final face triangulations and
/// subsegments, hidden-line free (painter's order), input points black.
void write_svg_overview_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r);
std::string svg_overview_3d(const Plc3& plc, const Estimate3dResult& r);

// --- `delfs check --plot` ---
/// The ratio N(q0)/lfs(q0) of every input point against lfs(q0), log axes, with the bounds
/// 1/2 and sqrt(2) as dashed lines; one marker (class "item") per point, red (class
/// "item fail") where a bound fails.
void write_ratio_plot_svg_2d(OutputStream& out, const CheckReport2d& report);
std::string ratio_plot_svg_2d(const CheckReport2d& report);
/// Two panels: |s|/fs_1(s) against fs_1(s) (bounds 1/16, sqrt(2)) and |s|/lfs(s) against
/// lfs(s) (bounds 1/4, 5/3), one marker per subsegment in each; red where Theorem 5's bound
/// of that panel fails or both of Theorem 4's lower bounds fail.
void write_ratio_plot_svg_3d(OutputStream& out, const CheckReport3d& report);
std::string ratio_plot_svg_3d(const CheckReport3d& report);

// --- ParaView / meshio and mesher sizing files (src/io/vtu.cpp, src/io/sizing_files.cpp) ---
/// NAME.vtu's encoding. Both hold the same arrays, with the same names, types and order,
/// and read back to the same values bit for bit (doubles included).
enum class VtuFormat {
  kAscii,  ///< every value as text ({:.17g} for doubles), one DataArray after the other
  /// The arrays' bytes after the XML (`<AppendedData encoding="raw">`, header_type UInt64,
  /// little-endian): no number is formatted, so it is written several times faster.
  kBinary,
};

/// VTK cell type numbers (vtkCellType.h) of the cells NAME.vtu holds.
enum class VtkCellType : std::uint8_t { kLine = 3, kTriangle = 5, kTetra = 10 };

/// Cells of one type, in the order NAME.vtu lists them.
struct VtuCellBlock {
  VtkCellType type = VtkCellType::kTriangle;
  std::size_t corners = 3;                  ///< vertices per cell: 2, 3 or 4
  std::vector<std::uint32_t> connectivity;  ///< `corners` indices into points per cell (0-based)
  std::size_t size() const { return corners == 0 ? 0 : connectivity.size() / corners; }
};

/// Everything NAME.vtu holds, as arrays (write_vtu writes them; Python's to_meshio builds
/// its fields from them). Points: every final vertex (z = 0 in 2D), indices as in
/// NAME.1.node less the input's base. Point data, one value per point: "estimate" = the
/// local spacing s(v) of sizing.h (N(q0) at a 2D input point), "sizing" = h(v),
/// "feature_kind" (0 input point, 1 inside a segment, 2 inside a face), "feature_id" (that
/// feature's id, file numbering). Cells: `blocks` in order (a block may be empty). Cell data,
/// one value per cell over the blocks in order: "subsegment_length" (0 where not a
/// subsegment), "segment_id" (file numbering; -1 where not a subsegment), and in 3D
/// "face_id" (-1 where not a face triangle).
struct VtuData {
  std::vector<Point3> points;
  std::vector<double> estimate, sizing;
  std::vector<std::int32_t> feature_kind;
  std::vector<std::int64_t> feature_id;
  std::vector<VtuCellBlock> blocks;
  std::vector<double> subsegment_length;
  std::vector<std::int64_t> segment_id;
  bool has_face_id = false;  ///< 3D: the file has a "face_id" array (face_id below)
  std::vector<std::int64_t> face_id;
  std::size_t cell_count() const;
};

/// The arrays of a 2D NAME.vtu: cells are the Delaunay triangles, then the subsegments
/// (VTK_LINE). `sizing` is h(v) (sizing.h); missing values are 0.
VtuData vtu_data_2d(const Plc2& plc, const Estimate2dResult& r, const std::vector<double>& sizing);
/// The arrays of a 3D NAME.vtu: cells are the face triangles (cell data "face_id"), the
/// subsegments ("segment_id", "subsegment_length") and, with `with_tetrahedra`,
/// r.tetrahedra (VTK_TETRA).
VtuData vtu_data_3d(const Plc3& plc, const Estimate3dResult& r, const std::vector<double>& sizing,
                    bool with_tetrahedra = true);
/// The same with the local spacing given too (a VertexSizing already computed).
VtuData vtu_data_with_field_2d(const Plc2& plc, const Estimate2dResult& r, const VertexSizing& field);
VtuData vtu_data_with_field_3d(const Plc3& plc, const Estimate3dResult& r, const VertexSizing& field,
                    bool with_tetrahedra);
/// NAME.vtu: VTK XML UnstructuredGrid of `data`, which ParaView and meshio read.
void write_vtu(OutputStream& out, const VtuData& data, VtuFormat format);
/// NAME.vtu of a 2D or 3D run: the arrays of vtu_data_2d / vtu_data_3d, read from the
/// result as they are written (no copy of them is made). `field` gives "estimate" and
/// "sizing"; the overloads with `sizing` only compute the local spacing themselves. A
/// VtuField is called once, when those two arrays are written: in the binary file after
/// every other array, so that another thread may still be computing them until then.
using VtuField = std::function<const VertexSizing&()>;
void write_vtu_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r,
                  const VtuField& field, VtuFormat format);
void write_vtu_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                  const VtuField& field, bool with_tetrahedra, VtuFormat format);
void write_vtu_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r,
                  const VertexSizing& field, VtuFormat format);
void write_vtu_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                  const VertexSizing& field, bool with_tetrahedra, VtuFormat format);
void write_vtu_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r,
                  const std::vector<double>& sizing, VtuFormat format);
void write_vtu_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                  const std::vector<double>& sizing, bool with_tetrahedra, VtuFormat format);
std::string vtu_2d(const Plc2& plc, const Estimate2dResult& r, const std::vector<double>& sizing,
                   VtuFormat format = VtuFormat::kAscii);
std::string vtu_3d(const Plc3& plc, const Estimate3dResult& r, const std::vector<double>& sizing,
                   bool with_tetrahedra = true, VtuFormat format = VtuFormat::kAscii);
/// NAME.tetgen.poly (3D `--sizing tetgen`): the input PLC as TetGen .poly
/// (tetgen_poly_text), each free segment as a facet of its own, and for an input that does
/// not close a volume (plc_encloses_volume) the 8 box corners (mesher_box_corners) after
/// the input points and the box's 6 sides as facets of marker -1.
void write_tetgen_sizing_poly_3d(OutputStream& out, const Plc3& plc);
std::string tetgen_sizing_poly_3d(const Plc3& plc);
/// NAME.tetgen.b.node, .b.ele, .b.mtr: the background mesh of `tetgen -pqm` (1-based):
/// "<n> 3 0 0" and "id x y z"; "<t> 4 0" and "id a b c d"; "<n> 1" and h at every node.
void write_tetgen_background_node_3d(OutputStream& out, const BackgroundMesh3& b);
std::string tetgen_background_node_3d(const BackgroundMesh3& b);
void write_tetgen_background_ele_3d(OutputStream& out, const BackgroundMesh3& b);
std::string tetgen_background_ele_3d(const BackgroundMesh3& b);
void write_tetgen_background_mtr_3d(OutputStream& out, const BackgroundMesh3& b);
std::string tetgen_background_mtr_3d(const BackgroundMesh3& b);
/// NAME.1.poly (2D), Triangle's format: the refined PLC. Vertices = every final vertex, as
/// in NAME.1.node (same text: "<n> 2 0 1", "id x y marker"); segments = the subsegments,
/// "id a b marker" with marker = the input segment's id (file numbering, as NAME.1.edge);
/// then the input's holes ("id x y") and regions ("id x y attribute max_area").
void write_triangle_poly_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r);
std::string triangle_poly_2d(const Plc2& plc, const Estimate2dResult& r);
/// NAME.1.mtr (2D), TetGen's .mtr format: "<n> 1" then sizing[v] (h(v), model units) at
/// every vertex, in the order of NAME.1.node. Precondition: sizing has one value per vertex.
void write_tetgen_mtr_2d(OutputStream& out, const Estimate2dResult& r,
                         const std::vector<double>& sizing);
std::string tetgen_mtr_2d(const Estimate2dResult& r, const std::vector<double>& sizing);
/// NAME.1.area for `triangle -ra`: "<t>" then "id max_area" for every triangle of
/// NAME.1.ele (same ids), max_area = (sqrt(3)/4) h^2 with h the smallest sizing at its
/// three corners: the area of an equilateral triangle of side h (an area, squared units).
void write_triangle_area_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r,
                            const std::vector<double>& sizing);
std::string triangle_area_2d(const Plc2& plc, const Estimate2dResult& r,
                             const std::vector<double>& sizing);
/// NAME.pos for `gmsh -bgm`: the sizing on the final Delaunay triangles (ST, z = 0).
void write_gmsh_pos_2d(OutputStream& out, const Estimate2dResult& r,
                       const std::vector<double>& sizing);
std::string gmsh_pos_2d(const Estimate2dResult& r, const std::vector<double>& sizing);
/// NAME.pos for `gmsh -bgm`: the sizing on r.tetrahedra (SS; keep_tetrahedra).
void write_gmsh_pos_3d(OutputStream& out, const Estimate3dResult& r,
                       const std::vector<double>& sizing);
std::string gmsh_pos_3d(const Estimate3dResult& r, const std::vector<double>& sizing);
/// True when the input's segments bound a region that Triangle's -p meshes (a bounded
/// face holding no hole point); otherwise NAME.geo falls back to a rectangle.
bool plc_bounds_region_2d(const Plc2& plc);
/// NAME.geo (2D): the domain Triangle's -p meshes for this input (the bounded faces of
/// the input segments that hold no hole point), one Plane Surface per face with its holes
/// as curve loops, dangling segments and free points embedded; points and lines keep the
/// input ids (+1). The points carry no size and the .geo sets Mesh.MeshSizeFromPoints and
/// Mesh.MeshSizeExtendFromBoundary to 0: NAME.pos (-bgm) alone sets the size, and gmsh
/// without it makes its default mesh of the domain. An input whose segments bound no region gets a
/// rectangle around it with every point and segment embedded (box corners: the sizing's
/// g-Lipschitz extension).
void write_gmsh_geo_2d(OutputStream& out, const Plc2& plc, const Estimate2dResult& r,
                       const std::vector<double>& sizing, double gradation);
std::string gmsh_geo_2d(const Plc2& plc, const Estimate2dResult& r,
                        const std::vector<double>& sizing, double gradation);
/// NAME.geo (3D): points, lines (input segments), curve loops and plane surfaces (faces),
/// and the volume they close, or, for an input that does not close a volume, a box
/// volume with the faces, free segments and free points embedded in it.
void write_gmsh_geo_3d(OutputStream& out, const Plc3& plc, const Estimate3dResult& r,
                       const std::vector<double>& sizing, double gradation);
std::string gmsh_geo_3d(const Plc3& plc, const Estimate3dResult& r,
                        const std::vector<double>& sizing, double gradation);

/// Writes `content` to `path` atomically (AtomicFileStream: the old file, if any, stays
/// until the new one is complete); on failure returns one sentence naming the file and
/// the reason.
std::string write_text_file(const std::string& path, const std::string& content);

}  // namespace delfs
