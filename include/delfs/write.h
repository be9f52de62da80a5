// SPDX-License-Identifier: GPL-3.0-or-later
/// \file write.h
/// Output files of a run. Formats follow Triangle's (.node, .ele, .edge) so the files load
/// in Triangle's showme, meshio and anything else that reads them; numbering uses the
/// input's base (0 or 1), so input point i of the input is vertex i of the output.
/// Coordinates are written with 17 significant digits: they read back bit for bit.
#pragma once

#include <string>

#include "delfs/estimate_2d.h"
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

/// Writes `content` to `path`; on failure returns a sentence saying why.
std::string write_text_file(const std::string& path, const std::string& content);

}  // namespace delfs
