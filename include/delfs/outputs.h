// SPDX-License-Identifier: GPL-3.0-or-later
/// \file outputs.h
/// The set of files a run writes (delfs::io), as `delfs estimate` writes them: which files
/// follow from which options, their names (suffixes after DIR/NAME) and their contents
/// (write.h), and writing them into a folder. A program of its own gets the same files as
/// the command line for the same options, byte for byte.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/plc.h"
#include "delfs/sizing.h"
#include "delfs/write.h"

namespace delfs {

/// Which files a run writes beyond the mesh (.1.node, .1.ele/.1.face, .1.edge) and
/// NAME.lfs.json, which are always written. The defaults are the command line's.
struct OutputOptions {
  bool svg = true;            ///< NAME.svg (2D); NAME.overview.svg and per-face pictures (3D)
  bool vtu = true;            ///< NAME.vtu
  bool tets = false;          ///< 3D: NAME.vtu also holds the Delaunay tetrahedra
  bool snapshots = false;     ///< 3D: NAME.step-S.node/.edge/.face after every step
  std::string sizing;         ///< "" (none), "tetgen" or "gmsh": a sizing field for a mesher
  double gradation = kDefaultGradation;  ///< g of the sizing function (sizing.h)
  /// 3D: per-face pictures (NAME.step-S.svg, NAME.face-F.step-S.svg) only for inputs of at
  /// most this many faces.
  std::size_t picture_faces = 64;
};

/// What an output file is, so that a front can count or list files without matching names.
enum class OutputKind {
  kMesh,            ///< NAME.1.node, .1.ele, .1.edge, .1.face
  kJson,            ///< NAME.lfs.json
  kVtu,             ///< NAME.vtu
  kPicture,         ///< NAME.svg (2D), NAME.overview.svg (3D)
  kStepPicture,     ///< NAME.step-S.svg: all faces after one step (3D)
  kFacePicture,     ///< NAME.face-F.step-S.svg (3D)
  kSnapshot,        ///< NAME.step-S.node/.edge/.face (3D --snapshots)
  kSizing,          ///< mesher files: .1.mtr, .1.smesh, .1.poly, .1.area, .pos, .geo
};

/// One output file: its name is DIR/NAME + suffix (e.g. ".1.node").
struct OutputFile {
  std::string suffix;
  std::string content;
  OutputKind kind = OutputKind::kMesh;
};

/// 3D: true when the run writes per-face pictures (svg on and few enough faces).
bool writes_face_pictures(const Plc3& plc, const OutputOptions& outputs);

/// 3D: asks Algorithm 4 to keep what the outputs need: the per-step snapshots (snapshots or
/// per-face pictures) and the tetrahedra (the sizing function's graph includes their edges,
/// sizing.h). Leaves every other option as it is.
void request_output_data(const Plc3& plc, const OutputOptions& outputs,
                         Estimate3dOptions& options);

/// Every file of a 2D run, in the order the command line writes them, NAME.lfs.json last.
/// `info` is recorded in the JSON (its seconds_write is measured here).
std::vector<OutputFile> run_outputs_2d(const Plc2& plc, const Estimate2dResult& r,
                                       const OutputOptions& outputs, const RunInfo& info);
/// Every file of a 3D run. Per-step files need r.steps' snapshots and NAME.vtu and the
/// sizing files r.tetrahedra: run estimate_3d with options from request_output_data.
std::vector<OutputFile> run_outputs_3d(const Plc3& plc, const Estimate3dResult& r,
                                       const OutputOptions& outputs, const RunInfo& info);

/// DIR/NAME for an input: NAME is the input's file name without its extension, DIR is
/// `out_dir`, or when that is empty the input's folder (as Triangle does), or ".".
std::string output_base(const std::string& input, const std::string& out_dir);

/// What writing the files did: the paths written, in order, and on failure one sentence
/// saying why (the files after the failing one are not written).
struct WrittenFiles {
  std::vector<std::string> paths;
  std::vector<OutputKind> kinds;  ///< each path's kind
  std::string error;  ///< empty when every file was written
};

/// Removes the temporary files of outputs being written right now. Async-signal-safe: a
/// Ctrl-C handler calls it before _exit.
void remove_temporary_outputs();

/// Writes every file to `base` + suffix, creating base's folder first.
WrittenFiles write_output_files(const std::string& base, const std::vector<OutputFile>& files,
                                unsigned threads = 1);

}  // namespace delfs
