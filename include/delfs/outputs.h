// SPDX-License-Identifier: GPL-3.0-or-later
/// \file outputs.h
/// The set of files a run writes (delfs::io), as `delfs estimate` writes them: which files
/// follow from which options, their names (suffixes after DIR/NAME) and their contents
/// (write.h), and writing them into a folder. A program of its own gets the same files as
/// the command line for the same options, byte for byte.
///
/// Every file is written atomically (AtomicFileStream, output_stream.h): streamed to a
/// hidden temporary in the output folder (DIR/.NAME.SUFFIX.tmp-PID-N) and renamed onto
/// DIR/NAME.SUFFIX only once complete and closed without error. So each output name holds
/// either its previous complete file or the new complete one, never a truncated one: when
/// the disk fills up, a file size limit or an I/O error stops the write (the temporary is
/// removed, the old file stays and one sentence names the file and the reason), and when
/// the process is killed (rename(2) is atomic on POSIX). A Ctrl-C handler that calls
/// remove_temporary_outputs() before _exit leaves no temporary behind either. Files are
/// not fsync'ed: the promise is about a killed process or a full disk, not a power cut.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/picture.h"
#include "delfs/plc.h"
#include "delfs/sizing.h"
#include "delfs/write.h"

namespace delfs {

/// Which files a run writes beyond the mesh (.1.node, .1.ele/.1.face, .1.edge) and
/// NAME.lfs.json, which are always written. The defaults are the command line's.
struct OutputOptions {
  bool svg = true;            ///< NAME.svg (2D); NAME.overview.svg and per-face pictures (3D)
  bool png = true;            ///< NAME.png: the thin-spot picture (picture.h)
  bool html = true;           ///< NAME.html: the viewer (picture.h)
  bool vtu = true;            ///< NAME.vtu
  bool tets = false;          ///< 3D: NAME.vtu also holds the Delaunay tetrahedra
  bool snapshots = false;     ///< 3D: NAME.step-S.node/.edge/.face after every step
  /// NAME.vtu's encoding: binary by default (ParaView and meshio read it, and it is
  /// written several times faster), or ASCII text.
  VtuFormat vtu_format = VtuFormat::kBinary;
  std::string sizing;         ///< "" (none), "tetgen" or "gmsh": a sizing field for a mesher
  double gradation = kDefaultGradation;  ///< g of the sizing function (sizing.h)
  double size_scale = kDefaultSizeScale;  ///< the target size over the estimated lfs (sizing.h)
  double hmin = 0;                        ///< the smallest size (0: none)
  double hmax = 0;                        ///< the largest size (0: none)
  /// 3D: per-face pictures (NAME.step-S.svg, NAME.face-F.step-S.svg) only for inputs of at
  /// most this many faces.
  std::size_t picture_faces = 64;
  /// NAME.svg (2D) and NAME.overview.svg (3D) only for results of at most this many
  /// vertices: a picture of every edge of a larger mesh is tens of megabytes that no
  /// viewer shows legibly, and writing it costs more than the rest of the outputs.
  std::size_t picture_vertices = 50'000;
  /// NAME.html only for results of at most this many triangles (2D: Delaunay triangles; 3D:
  /// face triangles): the page holds 32 bytes a triangle, 64 MB at the default, which
  /// chromium opens in a few seconds.
  std::size_t viewer_triangles = 2'000'000;
};

/// The sizing knobs of the outputs (sizing.h).
inline SizeOptions size_options(const OutputOptions& o) {
  return {o.size_scale, o.hmin, o.hmax, o.gradation};
}

/// What an output file is, so that a front can count or list files without matching names.
enum class OutputKind {
  kMesh,            ///< NAME.1.node, .1.ele, .1.edge, .1.face
  kJson,            ///< NAME.lfs.json
  kVtu,             ///< NAME.vtu
  kPicture,         ///< NAME.svg (2D), NAME.overview.svg (3D)
  kStepPicture,     ///< NAME.step-S.svg: all faces after one step (3D)
  kFacePicture,     ///< NAME.face-F.step-S.svg (3D)
  kSnapshot,        ///< NAME.step-S.node/.edge/.face (3D --snapshots)
  kSizing,          ///< mesher files: .tetgen.poly, .tetgen.b.*, .1.poly, .1.area, .pos, .geo
  kThinPicture,     ///< NAME.png: the surface coloured by the estimate, the thin spots numbered
  kViewer,          ///< NAME.html: the same in a browser
};

/// One output file, not yet formatted: its name is DIR/NAME + suffix (e.g. ".1.node"), and
/// write(out) streams its bytes into `out` (write_output_files calls it). The writers of
/// run_outputs_2d / run_outputs_3d refer to the PLC and the result they were made from:
/// both must outlive every call of write. Each write may be called from another thread
/// than the caller's, and two files' writes at the same time (they share nothing mutable).
struct OutputFile {
  std::string suffix;
  OutputKind kind = OutputKind::kMesh;
  std::function<void(OutputStream&)> write;
  /// Work that write needs and that may be done ahead, on another thread (the sizing
  /// function); empty for most files. write_output_files starts it before any file, and
  /// write waits for it where it needs its result.
  std::function<void()> prepare = {};
};

/// True when the run writes its overall picture (NAME.svg, NAME.overview.svg): svg on and
/// at most picture_vertices vertices.
bool writes_overall_picture(std::size_t vertices, const OutputOptions& outputs);

/// True when the run writes NAME.html: html on and at most viewer_triangles triangles (2D:
/// Delaunay triangles; 3D: face triangles).
bool writes_viewer(std::size_t triangles, const OutputOptions& outputs);

/// 3D: true when the run writes per-face pictures (svg on and few enough faces).
bool writes_face_pictures(const Plc3& plc, const OutputOptions& outputs);

/// 3D: asks Algorithm 4 to keep what the outputs need: the per-step snapshots (snapshots or
/// per-face pictures) and the tetrahedra (the sizing function's graph includes their edges,
/// sizing.h). Leaves every other option as it is.
void request_output_data(const Plc3& plc, const OutputOptions& outputs,
                         Estimate3dOptions& options);

/// Every file of a 2D run, in the order the command line lists them, NAME.lfs.json last;
/// nothing is formatted until the files are written. `info` (copied) is recorded in the
/// JSON. `plc` and `r` must outlive the files' writes (OutputFile). `field`, when given,
/// is the sizing already computed from r and the outputs' knobs (vertex_sizing_2d); it must
/// outlive the files' writes. `spots`, when given, receives the thin spots NAME.png and
/// NAME.html number (picture.h) once either is written; it must outlive the writes.
std::vector<OutputFile> run_outputs_2d(const Plc2& plc, const Estimate2dResult& r,
                                       const OutputOptions& outputs, const RunInfo& info,
                                       const VertexSizing* field = nullptr,
                                       std::vector<PictureSpot>* spots = nullptr);
/// Every file of a 3D run, as run_outputs_2d. Per-step files need r.steps' snapshots and
/// NAME.vtu and the sizing files r.tetrahedra: run estimate_3d with options from
/// request_output_data. `field`, when given, is the sizing already computed from r and the
/// outputs' knobs (vertex_sizing_3d), and `background` the background mesh made from it
/// (background_mesh_3d, for --sizing tetgen's NAME.tetgen.b.*); both must outlive the
/// files' writes; `spots` as in run_outputs_2d.
std::vector<OutputFile> run_outputs_3d(const Plc3& plc, const Estimate3dResult& r,
                                       const OutputOptions& outputs, const RunInfo& info,
                                       const VertexSizing* field = nullptr,
                                       const BackgroundMesh3* background = nullptr,
                                       std::vector<PictureSpot>* spots = nullptr);

/// DIR/NAME for an input: NAME is the input's file name without its extension, DIR is
/// `out_dir`, or when that is empty the input's folder (as Triangle does), or ".".
std::string output_base(const std::string& input, const std::string& out_dir);

/// What writing the files did: the paths written and their kinds, in the order of the
/// files, and on failure one sentence naming the file and saying why.
struct WrittenFiles {
  std::vector<std::string> paths;
  std::vector<OutputKind> kinds;  ///< kinds[i] is the kind of paths[i]
  std::string error;  ///< empty when every file was written
  /// The stop flag ended the writing (write_output_files' `stop`): `error` is empty, the
  /// files listed were written, the others left as they were.
  bool stopped = false;
};

/// Writes `write`'s bytes to `path` atomically (see the top of this header). Returns the
/// empty string, or one sentence naming the file and the reason; an exception thrown by
/// `write` is caught and becomes that sentence.
std::string write_output_file(const std::string& path,
                              const std::function<void(OutputStream&)>& write,
                              const std::atomic<bool>* stop = nullptr);

/// Writes every file to `base` + suffix atomically (write_output_file), creating base's
/// folder first. The files' prepares are started first, then the kJson file, the others
/// in the order of `files`, and last the kVtu and kSizing files (which wait for the
/// prepared sizing), so that one worker computes the sizing while another writes the rest. With `threads` greater than 1, that many files are
/// written at a time (the files are independent); the bytes and the order of the result
/// (the order of `files`) are the same for any count. On a failure no further file is
/// started and `error` names the first failing file (in the files' order); files started
/// before it, or at the same time, may have been written, and are then listed.
/// `stop`: once it is true, no file is started and the files being written stop at their
/// next piece (OutputStream::stop_when), their temporaries removed: `stopped` is then set.
WrittenFiles write_output_files(const std::string& base, const std::vector<OutputFile>& files,
                                std::size_t threads = 1, const std::atomic<bool>* stop = nullptr);

/// Async-signal-safe: removes (unlink(2)) every temporary file that an AtomicFileStream of
/// this process has open at this moment, so that a signal handler (Ctrl-C) can clean up
/// before _exit: the output folder then holds only complete files. Allocates nothing and
/// takes no lock; room for 64 temporaries open at once (a stream beyond them still works,
/// but its temporary is not removed here) with paths of up to 4095 bytes. A stream whose
/// temporary was removed fails when committed.
void remove_temporary_outputs() noexcept;

}  // namespace delfs
