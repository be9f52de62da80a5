// SPDX-License-Identifier: GPL-3.0-or-later
/// \file write.h
/// Output files of a run. Formats follow Triangle's (.node, .ele, .edge) so the files load
/// in Triangle's showme, meshio and anything else that reads them; numbering uses the
/// input's base (0 or 1), so input point i of the input is vertex i of the output.
/// Coordinates are written with 17 significant digits: they read back bit for bit.
#pragma once

#include <string>
#include <vector>

#include "delfs/check.h"
#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/load.h"
#include "delfs/plc.h"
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
  double seconds_write = 0;
  /// Write the "seconds" fields into NAME.lfs.json. They differ from run to run, so the
  /// command line leaves them out unless asked (`--timings`): its outputs are then
  /// byte-identical for the same input and options.
  bool timings = true;
};

/// NAME.1.node: "<n> 2 0 1", then "id x y marker" for every final vertex. The marker is
/// the input point's marker (when the input had markers), and an inserted vertex carries
/// its segment's marker, as Triangle does.
std::string node_file_2d(const Plc2& plc, const Estimate2dResult& r);
/// NAME.1.ele: "<t> 3 0", then "id a b c" (counter-clockwise).
std::string ele_file_2d(const Plc2& plc, const Estimate2dResult& r);
/// NAME.1.edge: "<e> 1", then "id a b marker" with marker = the input segment's id.
std::string edge_file_2d(const Plc2& plc, const Estimate2dResult& r);
/// NAME.lfs.json: per input point its coordinates, N(q0) and nearest vertex; run figures.
std::string lfs_json_2d(const Plc2& plc, const Estimate2dResult& r, const RunInfo& info);
/// NAME.svg: the final mesh as in the paper's figures (input points black, inserted points
/// white, input segments bold, Delaunay edges thin).
std::string svg_2d(const Plc2& plc, const Estimate2dResult& r);

// --- 3D (Algorithm 4) ---
/// A 3D PLC as TetGen .poly text (1-based), with `title` as a comment header (one comment
/// line per line of it): how `delfs example` writes the paper's examples (examples.h).
/// Coordinates with 17 significant digits; a segment that lies in no face cannot be
/// written in a .poly and is named in a comment instead.
std::string tetgen_poly_text(const Plc3& plc, const std::string& title);
/// NAME.1.node: "<n> 3 0 1", then "id x y z marker" for every vertex in [0, count) (count 0:
/// all vertices). The marker says where the vertex lives: 0 an input point, 1 inside an
/// input segment, 2 inside an input face (the JSON names which one).
std::string node_file_3d(const Plc3& plc, const Estimate3dResult& r, std::size_t count = 0);
/// NAME.1.edge: "<e> 1", then "id a b marker", marker = input segment id (file numbering).
std::string edge_file_3d(const Plc3& plc, const std::vector<Subsegment3>& subsegments);
/// NAME.1.face: "<t> 1", then "id a b c marker", marker = input face id (file numbering),
/// TetGen's .face format.
std::string face_file_3d(const Plc3& plc, const std::vector<FaceTriangle>& triangles);
/// NAME.lfs.json for a 3D run: for every subsegment its ends, length, input segment and
/// whether it is an end segment; for every input point N(q0); the vertex count and
/// seconds after each step; the options; status (partial or not).
std::string lfs_json_3d(const Plc3& plc, const Estimate3dResult& r, const RunInfo& info);
/// One face's triangulation after one step, as in the paper's Figures 23-29: the face in
/// its own plane, input points black, inserted points white, segments bold.
std::string svg_face_3d(const Plc3& plc, const Estimate3dResult& r, const StepSnapshot& step,
                        FaceId face);
/// All faces of one step on one page (a grid of the per-face pictures, labelled).
std::string svg_faces_page_3d(const Plc3& plc, const Estimate3dResult& r,
                              const StepSnapshot& step);
/// A 3D overview: an oblique projection of the final face triangulations and
/// subsegments, hidden-line free (painter's order), input points black.
std::string svg_overview_3d(const Plc3& plc, const Estimate3dResult& r);

// --- `delfs check --plot` ---
/// The ratio N(q0)/lfs(q0) of every input point against lfs(q0), log axes, with the bounds
/// 1/2 and sqrt(2) as dashed lines; one marker (class "item") per point, red (class
/// "item fail") where a bound fails.
std::string ratio_plot_svg_2d(const CheckReport2d& report);
/// Two panels: |s|/fs_1(s) against fs_1(s) (bounds 1/16, sqrt(2)) and |s|/lfs(s) against
/// lfs(s) (bounds 1/4, 5/3), one marker per subsegment in each; red where Theorem 5's bound
/// of that panel fails or both of Theorem 4's lower bounds fail.
std::string ratio_plot_svg_3d(const CheckReport3d& report);

// --- ParaView / meshio and mesher sizing files (src/io/vtu.cpp, src/io/sizing_files.cpp) ---
/// NAME.vtu: VTK XML UnstructuredGrid, ASCII. Points: every final vertex (z = 0 in 2D).
/// Point data: "estimate" = the local spacing s(v) of sizing.h (N(q0) at a 2D input
/// point), "sizing" = `sizing` (h(v)), "feature_kind" (0 input point, 1 inside a segment,
/// 2 inside a face), "feature_id" (that feature's id, file numbering). Cells: the Delaunay
/// triangles then the subsegments (VTK_LINE). Cell data: "subsegment_length" (0 for
/// triangles), "segment_id" (file numbering; -1 for triangles).
std::string vtu_2d(const Plc2& plc, const Estimate2dResult& r, const std::vector<double>& sizing);
/// NAME.vtu, 3D: cells are the face triangles (cell data "face_id"), the subsegments
/// ("segment_id", "subsegment_length") and, with `with_tetrahedra`, r.tetrahedra
/// (VTK_TETRA); ids not applying to a cell are -1, the length 0.
std::string vtu_3d(const Plc3& plc, const Estimate3dResult& r, const std::vector<double>& sizing,
                   bool with_tetrahedra = true);
/// True when the input has a face and every input segment borders two faces or more; the
/// TetGen and gmsh files of other inputs add an enclosing box (README, "Sizing function").
bool plc_encloses_volume(const Plc3& plc);
/// NAME.1.smesh for TetGen: nodes = every final vertex (then the 8 box corners when the
/// input is not closed), facets = the final face triangles (marker = face id, file
/// numbering), the subsegments of free segments, and the box sides (marker -1).
std::string tetgen_smesh_3d(const Plc3& plc, const Estimate3dResult& r);
/// NAME.1.mtr for TetGen (-m): "<n> 1" then the size at every node of the .smesh.
std::string tetgen_mtr_3d(const Plc3& plc, const Estimate3dResult& r,
                          const std::vector<double>& sizing, double gradation);
/// NAME.1.poly (2D), Triangle's format: the refined PLC. Vertices = every final vertex, as
/// in NAME.1.node (same text: "<n> 2 0 1", "id x y marker"); segments = the subsegments,
/// "id a b marker" with marker = the input segment's id (file numbering, as NAME.1.edge);
/// then the input's holes ("id x y") and regions ("id x y attribute max_area").
std::string triangle_poly_2d(const Plc2& plc, const Estimate2dResult& r);
/// NAME.1.mtr (2D), TetGen's .mtr format: "<n> 1" then sizing[v] (h(v), model units) at
/// every vertex, in the order of NAME.1.node. Precondition: sizing has one value per vertex.
std::string tetgen_mtr_2d(const Estimate2dResult& r, const std::vector<double>& sizing);
/// NAME.1.area for `triangle -ra`: "<t>" then "id max_area" for every triangle of
/// NAME.1.ele (same ids), max_area = (sqrt(3)/4) h^2 with h the smallest sizing at its
/// three corners: the area of an equilateral triangle of side h (an area, squared units).
std::string triangle_area_2d(const Plc2& plc, const Estimate2dResult& r,
                             const std::vector<double>& sizing);
/// NAME.pos for `gmsh -bgm`: the sizing on the final Delaunay triangles (ST, z = 0).
std::string gmsh_pos_2d(const Estimate2dResult& r, const std::vector<double>& sizing);
/// NAME.pos for `gmsh -bgm`: the sizing on r.tetrahedra (SS; keep_tetrahedra).
std::string gmsh_pos_3d(const Estimate3dResult& r, const std::vector<double>& sizing);
/// NAME.geo (2D): a rectangle around the input with every input point and segment
/// embedded; point sizes from `sizing` (box corners: its g-Lipschitz extension).
std::string gmsh_geo_2d(const Plc2& plc, const Estimate2dResult& r,
                        const std::vector<double>& sizing, double gradation);
/// NAME.geo (3D): points, lines (input segments), curve loops and plane surfaces (faces),
/// and the volume they close, or, for an input that does not close a volume, a box
/// volume with the faces, free segments and free points embedded in it.
std::string gmsh_geo_3d(const Plc3& plc, const Estimate3dResult& r,
                        const std::vector<double>& sizing, double gradation);

/// Writes `content` to `path`; on failure returns a sentence saying why.
std::string write_text_file(const std::string& path, const std::string& content);

}  // namespace delfs
