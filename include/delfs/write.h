// SPDX-License-Identifier: GPL-3.0-or-later
/// \file write.h
/// Output files of a run. Formats follow Triangle's (.node, .ele, .edge) so the files load
/// in Triangle's showme, meshio and anything else that reads them; numbering uses the
/// input's base (0 or 1), so input point i of the input is vertex i of the output.
/// Coordinates are written with 17 significant digits: they read back bit for bit.
#pragma once

#include <string>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/plc.h"

namespace delfs {

/// What a run was asked to do and how long its phases took (for NAME.lfs.json).
struct RunInfo {
  std::string input;               ///< input path as given
  std::string command_line;        ///< the options, for the record
  double seconds_read = 0;
  double seconds_validate = 0;
  double seconds_write = 0;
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

/// Writes `content` to `path`; on failure returns a sentence saying why.
std::string write_text_file(const std::string& path, const std::string& content);

}  // namespace delfs
