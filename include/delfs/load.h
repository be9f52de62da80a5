// SPDX-License-Identifier: GPL-3.0-or-later
/// \file load.h
/// The front door (delfs::io): one call reads a PLC file, merges coplanar faces when asked,
/// builds the 3D topology and validates, so that a PLC it returns can go straight into
/// `estimate_2d` / `estimate_3d` (their precondition). The command line's estimate, check
/// and report and the benchmark program all read their input through here.
///
///     delfs::Result<delfs::Plc3> plc = delfs::load_plc3("part.stl", {.merge_coplanar = true});
///     if (!plc) { std::fprintf(stderr, "%s\n", delfs::format_error(plc.error()).c_str()); ... }
///     delfs::Result<delfs::Estimate3dResult> r = delfs::estimate_3d(*plc);
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "delfs/error.h"
#include "delfs/io.h"
#include "delfs/plc.h"
#include "delfs/validate.h"

namespace delfs {

/// How a PLC file is read. The same fields are recorded in NAME.lfs.json ("read") so that
/// `delfs report` reads the input again exactly as `estimate` did.
struct ReadOptions {
  ReadLimits limits;
  /// STL: vertices closer than this (absolute, model units) are welded into one point;
  /// 0 welds only exactly equal coordinates (`--weld-tolerance`).
  double stl_weld_tolerance = 0;
  /// 3D: merge adjacent coplanar faces (within `planarity_tolerance`) into one face before
  /// validation, dropping the points left bounding nothing (inside a merged face, or
  /// between two collinear segments on its boundary), with a warning (`--merge-coplanar`;
  /// meant for OFF and STL, which triangulate their faces; merge_coplanar_faces in
  /// validate.h).
  bool merge_coplanar = false;
  /// Refuse what Triangle and TetGen accept and the readers would only warn about
  /// (duplicate points, marker flags other than 0 or 1, facets of free segments...: docs/formats.md,
  /// "What delfs accepts that Triangle and TetGen accept") (`--strict`).
  bool strict = false;
  /// 3D: a face is accepted as planar when each of its points lies within this distance of
  /// its plane, relative to the face's size (`--planarity-tolerance`; 0: exactly planar
  /// only; docs/ALGORITHMS.md §7, validate.h). Merging coplanar faces uses it too.
  double planarity_tolerance = kDefaultPlanarityTolerance;
};

/// Seconds a load took, split as the JSON's "seconds" field reports them.
struct LoadTimes {
  double seconds_read = 0;      ///< reading the file (and, 3D, merging coplanar faces)
  double seconds_validate = 0;  ///< validation
};

/// Reads a 2D PLC (Triangle .poly or .node, by extension) and validates it.
/// Errors: every reader error (file, line, ids) and every validation error (validate.h).
Result<Plc2> load_plc2(const std::string& path, const ReadOptions& options = {},
                       LoadTimes* times = nullptr);

/// Reads a 3D PLC (TetGen .poly/.smesh, OFF, STL, by extension), merges coplanar faces when
/// `options.merge_coplanar`, builds its topology and validates it.
Result<Plc3> load_plc3(const std::string& path, const ReadOptions& options = {},
                       LoadTimes* times = nullptr);

/// The edges of a surface read from OFF or STL (told by the extension of `plc.source`)
/// that lie on fewer than two of its faces: empty when the surface closes a volume, and
/// for every PLC of another format (a TetGen .poly or .smesh need not bound a volume: the
/// paper's examples do not). `load_plc3` warns when there are some, after validation:
/// a volume mesher given the sizing files of such a surface meshes the box around it.
std::vector<SegmentId> open_surface_edges(const Plc3& plc);

/// "the surface does not close a volume: N of its M edges lie on one face only, the first
/// from (x, y, z) to (x, y, z)", for a non-empty answer of open_surface_edges.
std::string open_surface_sentence(const Plc3& plc, const std::vector<SegmentId>& open);

/// `--strict`'s refusal (kOpenSurface, naming the first open edge's points) to write
/// sizing files for a volume mesher of an OFF or STL surface that does not close a
/// volume; nullopt for a closed surface or another format. `execute` asks it when the
/// plan is strict and asks for sizing files.
std::optional<Error> open_surface_error(const Plc3& plc);

/// A PLC of either dimension.
using AnyPlc = std::variant<Plc2, Plc3>;

/// detect_dimension (io.h), then load_plc2 or load_plc3.
Result<AnyPlc> load_plc(const std::string& path, const ReadOptions& options = {},
                        LoadTimes* times = nullptr);

}  // namespace delfs
