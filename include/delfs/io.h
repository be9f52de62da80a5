// SPDX-License-Identifier: GPL-3.0-or-later
/// \file io.h
/// Readers for the PLC formats users have: Triangle .poly/.node (2D), TetGen .poly/.smesh,
/// OFF and STL (3D). Readers check syntax, counts and ids; geometry is checked by
/// `validate` (validate.h). Every failure is an Error with file, line and ids.
/// Readers never allocate from a count in a header before the records are there: a
/// header claiming 10^12 records in a 1 kB file is an Error, not an allocation.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "delfs/error.h"
#include "delfs/plc.h"

namespace delfs {

/// Which kind of PLC a file holds.
enum class InputDimension { k2, k3 };

/// Decide from the extension and, for .poly/.node, the dimension field of the first
/// record: .poly/.node with dimension 2 are 2D (Triangle), with 3 are 3D (TetGen);
/// .smesh, .off, .stl are 3D. A .poly whose first record is a bare "0" (no points, no
/// dimension) takes the dimension from the header of NAME.node beside it, as TetGen and
/// Triangle read their points from there.
Result<InputDimension> detect_dimension(const std::string& path);

/// Limits that keep hostile input from exhausting the machine.
struct ReadLimits {
  std::size_t max_records = 50'000'000;  ///< points, segments, faces, corners: each count
};

/// Options for the 2D readers.
struct Read2Options {
  ReadLimits limits;
  /// Refuse what Triangle accepts with a warning (exact duplicate points, a marker flag
  /// other than 0 or 1): the readers then stop with an Error instead, as delfs did before
  /// it read like Triangle (docs/formats.md, "What delfs accepts that Triangle and TetGen accept").
  bool strict = false;
};

/// Triangle .poly. When its node section declares 0 points, the points are read from
/// NAME.node beside it (as Triangle does). Comments (#), blank lines, CRLF, a missing final
/// newline, 0- or 1-based ids, attributes, boundary markers, holes and regions are handled.
/// Unless `strict`: a marker flag other than 0 or 1 means "markers present", and exact
/// duplicate points are merged into their first copy (segments remapped, later points
/// renumbered), each with a warning in `Plc2::warnings`.
Result<Plc2> read_triangle_poly(const std::string& path, const Read2Options& options);
Result<Plc2> read_triangle_poly(const std::string& path, const ReadLimits& limits = {});
/// Triangle .node: points only.
Result<Plc2> read_triangle_node(const std::string& path, const Read2Options& options);
Result<Plc2> read_triangle_node(const std::string& path, const ReadLimits& limits = {});
/// Either of the above by extension.
Result<Plc2> read_plc2(const std::string& path, const Read2Options& options);
Result<Plc2> read_plc2(const std::string& path, const ReadLimits& limits = {});

/// Parse from memory (tests, fuzzing). `source` names the text in messages.
/// `node_text` is the content of the companion .node (may be empty).
Result<Plc2> parse_triangle_poly(std::string_view text, const std::string& source,
                                 std::string_view node_text, const std::string& node_source,
                                 const Read2Options& options);
Result<Plc2> parse_triangle_poly(std::string_view text, const std::string& source,
                                 std::string_view node_text = {},
                                 const std::string& node_source = {},
                                 const ReadLimits& limits = {});
Result<Plc2> parse_triangle_node(std::string_view text, const std::string& source,
                                 const Read2Options& options);
Result<Plc2> parse_triangle_node(std::string_view text, const std::string& source,
                                 const ReadLimits& limits = {});

/// Options for 3D readers.
struct Read3Options {
  ReadLimits limits;
  /// STL: vertices closer than this (absolute, in model units) are welded into one
  /// point. 0 welds only exactly equal coordinates.
  double stl_weld_tolerance = 0.0;
  /// Refuse what TetGen accepts with a warning (exact duplicate points, a marker flag other
  /// than 0 or 1, polygon corners continued on the next lines, facets of only 1- or
  /// 2-corner polygons, records after the declared regions): the readers then stop with
  /// an Error instead (docs/formats.md, "What delfs accepts that Triangle and TetGen accept").
  bool strict = false;
};

/// TetGen .poly (part 1 nodes, may be empty with NAME.node beside it; part 2 facets with
/// polygons and hole points; part 3 volume holes; part 4 regions). Node ids are taken by
/// position (TetGen reads only the first id), base from the first id. Unless `strict`, as
/// TetGen does and each with a warning in `Plc3::warnings`: a polygon's corner list may
/// run over several lines; a facet whose polygons all have 1 or 2 corners gives free
/// points and free segments (the facet itself is dropped, later facets renumbered);
/// records after the declared regions are ignored; exact duplicate points are merged
/// into their first copy (polygons remapped, later points renumbered). OFF readers
/// merge duplicate points the same way.
Result<Plc3> read_tetgen_poly(const std::string& path, const Read3Options& options = {});
/// TetGen .smesh: like .poly but each facet is one line "n c1 ... cn [marker]".
Result<Plc3> read_tetgen_smesh(const std::string& path, const Read3Options& options = {});
/// OFF (and COFF/NOFF headers): each polygon becomes a face, its edges segments.
Result<Plc3> read_off(const std::string& path, const Read3Options& options = {});
/// STL, ASCII or binary (told apart by content, not by the word "solid"): each triangle a
/// face; vertices welded.
Result<Plc3> read_stl(const std::string& path, const Read3Options& options = {});
/// Any of the above by extension (.poly, .smesh, .off, .stl; case-insensitive).
Result<Plc3> read_plc3(const std::string& path, const Read3Options& options = {});

Result<Plc3> parse_tetgen_poly(std::string_view text, const std::string& source,
                               std::string_view node_text = {},
                               const std::string& node_source = {},
                               const Read3Options& options = {});
Result<Plc3> parse_tetgen_smesh(std::string_view text, const std::string& source,
                                const Read3Options& options = {});
Result<Plc3> parse_off(std::string_view text, const std::string& source,
                       const Read3Options& options = {});
Result<Plc3> parse_stl(std::string_view bytes, const std::string& source,
                       const Read3Options& options = {});

/// "FILE:LINE: MESSAGE" for a reader's warning (FILE is `source` unless the warning names
/// its own file; no ":LINE" when the line is 0).
std::string format_warning(const InputWarning& warning, const std::string& source);

/// Read a whole file into memory; Error kCannotOpen when it cannot.
Result<std::string> read_file(const std::string& path);

}  // namespace delfs
