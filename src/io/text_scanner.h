// SPDX-License-Identifier: GPL-3.0-or-later
/// \file text_scanner.h
/// The tokenizer shared by the text readers (Triangle, TetGen, OFF, ASCII STL).
/// These formats are line-oriented: a record is one line of whitespace-separated fields.
/// The scanner hands out records one at a time, with the 1-based line each came from,
/// after dropping `#` comments (to the end of the line) and blank lines. Lines may end in
/// LF, CRLF or a lone CR, and the last line need not end at all.
///
/// Readers stop at the first problem. The scanner reports it by throwing `ReadFailure`,
/// which carries the finished Error; every public parse function catches it at its entry
/// (see `catch_read_failure`), so no exception ever leaves the io library. This keeps
/// the readers as straight-line code that mirrors the file format.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "delfs/error.h"
#include "delfs/io.h"

namespace delfs::io_detail {

/// The Error a reader stopped with, in flight to the reader's entry point.
struct ReadFailure {
  Error error;
};

/// Parse a whole field as a decimal integer (an optional leading '+' is accepted).
/// Returns nullopt when the field is not an integer or does not fit in 64 bits.
std::optional<std::int64_t> parse_integer(std::string_view field);

/// Parse a whole field as a floating-point number, as std::from_chars does (so "nan" and
/// "inf" are accepted and kept, for validation to report with their line); an optional
/// leading '+' is accepted. Returns nullopt when the field is not a number.
std::optional<double> parse_real(std::string_view field);

/// A field quoted for a message, shortened when it is long.
std::string quote_field(std::string_view field);

/// "1 coordinate", "3 coordinates"; `plural` defaults to `singular` + "s".
std::string counted(std::size_t n, std::string_view singular, std::string_view plural = {});

/// ASCII lower-case copy, for case-insensitive keywords and extensions.
std::string to_lower(std::string_view text);

/// A path's extension in lower case (".poly", ".stl"; empty without one): the readers
/// tell formats by it.
std::string lower_extension(const std::string& path);

class TextScanner {
 public:
  /// `text` must outlive the scanner. `source` names the text in errors.
  TextScanner(std::string_view text, std::string source, const ReadLimits& limits);

  /// Move to the next record. Returns false when the text is exhausted.
  bool next();

  /// Fields of the current record (valid until the next call to `next`).
  std::size_t size() const { return fields_.size(); }
  std::string_view field(std::size_t i) const { return fields_[i]; }
  /// 1-based line of the current record.
  std::size_t line() const { return record_line_; }
  /// Lines read so far; once `next` has returned false, the number of lines in the text.
  std::size_t lines_read() const { return lines_read_; }
  /// Bytes after the current record.
  std::size_t bytes_left() const { return text_.size() - position_; }
  const std::string& source() const { return source_; }
  const ReadLimits& limits() const { return limits_; }

  /// Where `accept` puts its warnings, and whether it refuses instead (the readers'
  /// `strict` option). Without a call, `accept` refuses (nowhere to say what it did).
  void set_warnings(std::vector<InputWarning>* warnings, bool strict) {
    warnings_ = warnings;
    strict_ = strict;
  }
  bool strict() const { return strict_ || warnings_ == nullptr; }

  /// A reading habit of Triangle or TetGen that the format's letter does not allow
  /// (docs/formats.md, "What delfs accepts that Triangle and TetGen accept"). Strict: stop with
  /// `kind` and the sentence `what` (delfs's refusal before it read like the anchors).
  /// Otherwise record the warning "`what`; `done`." at `line` and go on.
  void accept(PlcError kind, std::size_t line, const std::string& what, const std::string& done,
              std::vector<std::int64_t> ids = {}) const;

  /// Stop reading with an Error of this kind at this line.
  [[noreturn]] void fail(PlcError kind, std::size_t line, std::string message,
                         std::vector<std::int64_t> ids = {}) const;
  /// Stop reading with an Error at the current record's line.
  [[noreturn]] void fail_here(PlcError kind, std::string message,
                              std::vector<std::int64_t> ids = {}) const {
    fail(kind, record_line_, std::move(message), std::move(ids));
  }

  /// Field `i` of the current record as a number. `what` names the field for the message
  /// ("the x coordinate of point 3"); it is a callable returning std::string, called only
  /// on failure so that the success path formats nothing.
  template <class What>
  double real(std::size_t i, const What& what) const {
    if (i >= fields_.size()) fail_missing("a number", what());
    if (auto value = parse_real(fields_[i])) return *value;
    fail_not("a number", what(), fields_[i]);
  }
  template <class What>
  std::int64_t integer(std::size_t i, const What& what) const {
    if (i >= fields_.size()) fail_missing("an integer", what());
    if (auto value = parse_integer(fields_[i])) return *value;
    fail_not("an integer", what(), fields_[i]);
  }
  /// As `integer`, but `fallback` when the record has no field `i` (optional fields).
  template <class What>
  std::int64_t integer_or(std::size_t i, std::int64_t fallback, const What& what) const {
    return i < fields_.size() ? integer(i, what) : fallback;
  }
  template <class What>
  double real_or(std::size_t i, double fallback, const What& what) const {
    return i < fields_.size() ? real(i, what) : fallback;
  }

  /// Field `i` as the count of the records that follow, each on its own line.
  /// `things` is a plural noun phrase ("points", "polygons of facet 3"). A count that is
  /// negative, over `limits().max_records`, or larger than the remaining bytes could hold
  /// (every record takes at least one character and a line break) is kBadCount, so that
  /// callers may reserve the count without trusting the header.
  std::size_t record_count(std::size_t i, std::string_view things) const;
  /// Field `i` as a count of items on the current line (corners of a polygon): negative
  /// or over the limit is kBadCount; the caller checks it against the fields present.
  std::size_t item_count(std::size_t i, std::string_view things) const;
  /// As above, with `things` a callable returning std::string, called only on failure.
  template <std::invocable Things>
  std::size_t item_count(std::size_t i, const Things& things) const {
    if (i < fields_.size()) {
      const auto value = parse_integer(fields_[i]);
      if (value && *value >= 0 && static_cast<std::uint64_t>(*value) <= limits_.max_records) {
        return static_cast<std::size_t>(*value);
      }
    }
    return item_count(i, std::string_view(things()));
  }
  /// Field `i` as a 0/1 flag ("boundary markers present"); absent means 0. Any other
  /// integer means "present", as Triangle and TetGen read it (`if (markers)`), with a
  /// warning; `strict` refuses it.
  bool flag_or_zero(std::size_t i, std::string_view what) const;

  /// Move to record `done + 1` of `declared` records (counted on `declared_line`), or
  /// stop with kTruncated when the text ends first.
  void next_of(std::size_t done, std::size_t declared, std::string_view things,
               std::size_t declared_line);
  /// Move to the header of a section the format requires, or stop with kTruncated.
  void next_section(std::string_view section);
  /// Stop with kTrailingData if any record is left; `last` names the final section.
  void expect_end(std::string_view last);

 private:
  [[noreturn]] void fail_missing(std::string_view expected, const std::string& what) const;
  [[noreturn]] void fail_not(std::string_view expected, const std::string& what,
                             std::string_view found) const;
  std::int64_t count_value(std::size_t i, std::string_view things) const;

  std::string_view text_;
  std::string source_;
  ReadLimits limits_;
  std::size_t position_ = 0;
  std::size_t lines_read_ = 0;
  std::size_t record_line_ = 0;
  std::vector<std::string_view> fields_;
  std::vector<InputWarning>* warnings_ = nullptr;
  bool strict_ = false;
};

/// The leading integer of the first record of `text` (the point count of a .poly or
/// .node header), or nullopt when there is no record or it does not start with one.
std::optional<std::int64_t> first_record_integer(std::string_view text);

/// Run a reader body, turning a ReadFailure into the Error it carries.
template <class Body>
auto catch_read_failure(Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (ReadFailure& failure) {
    return std::move(failure.error);
  }
}

// --- Shared by the readers ---

/// "points are numbered 1 to 29" / "there are no points", for range messages.
std::string numbering_phrase(std::string_view things, std::size_t count, int first_id);

/// Stop with kEmptyFile: the text holds no record at all.
[[noreturn]] void fail_empty(const TextScanner& in);

/// Field `i` of the current record as a reference to one of `count` points numbered
/// from `first_id`. `owner` names the record ("segment 4"); the range message reads
/// "segment 4 refers to point 31, but points are numbered 1 to 29" (kIndexOutOfRange,
/// ids {owner_id, reference}). `point`/`points` name the points ("vertex"/"vertices").
template <class Owner>
PointId point_reference(const TextScanner& in, std::size_t i, std::size_t count, int first_id,
                        const Owner& owner, std::int64_t owner_id, std::string_view point = "point",
                        std::string_view points = "points") {
  const std::int64_t value = in.integer(
      i, [&] { return std::string("a ") + std::string(point) + " number in " + owner(); });
  const std::int64_t index = value - first_id;
  if (index < 0 || static_cast<std::uint64_t>(index) >= count) {
    in.fail_here(PlcError::kIndexOutOfRange,
                 owner() + " refers to " + std::string(point) + " " + std::to_string(value) +
                     ", but " + numbering_phrase(points, count, first_id),
                 {owner_id, value});
  }
  return PointId{static_cast<std::uint32_t>(index)};
}

/// Read the corner list "n c1 ... cn" starting at field `first` of the current record:
/// n below `min_corners` is kFaceTooFewCorners, fewer than n corners listed is kSyntax,
/// a corner outside the points is kIndexOutOfRange. Fields after the corners are left
/// to the caller (markers, colours).
template <class Owner>
Polygon3 read_corner_list(const TextScanner& in, std::size_t first, std::size_t min_corners,
                          std::size_t point_count, int first_id, const Owner& owner,
                          std::int64_t owner_id, std::string_view point = "point",
                          std::string_view points = "points") {
  const std::size_t n = in.item_count(first, [&] { return "corners of " + owner(); });
  if (n < min_corners) {
    in.fail_here(PlcError::kFaceTooFewCorners,
                 n == 0
                     ? owner() + " has no corners"
                     : owner() + " has " + std::to_string(n) + (n == 1 ? " corner" : " corners") +
                           ", but needs at least " + std::to_string(min_corners),
                 {owner_id});
  }
  const std::size_t listed = in.size() - first - 1;
  if (listed < n) {
    in.fail_here(PlcError::kSyntax,
                 owner() + " declares " + std::to_string(n) + " corners but lists only " +
                     std::to_string(listed),
                 {owner_id});
  }
  Polygon3 polygon;
  polygon.line = in.line();
  polygon.corners.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    polygon.corners.push_back(
        point_reference(in, first + 1 + k, point_count, first_id, owner, owner_id, point, points));
  }
  return polygon;
}

/// Merge exact duplicate points (equal coordinates, compared exactly; -0 equals 0; a
/// non-finite point is never merged, validation reports it): every later copy is removed,
/// the segments (and, in 3D, polygon corners) that used it use the first copy, and the
/// points after it close the gap. A polygon corner repeating its predecessor after the
/// remap is dropped. Appends one warning naming the first few merges and their count,
/// about `points_file` (where the points were read). Call before `build_topology`.
void merge_duplicate_points(Plc2& plc, const std::string& points_file);
void merge_duplicate_points(Plc3& plc, const std::string& points_file);

/// Points only from a TetGen .node file (read_plc3 on a 3D .node).
Result<Plc3> read_tetgen_node(const std::string& path, const Read3Options& options);

/// NAME.ext for NAME.poly (the .node beside a .poly that declares no points).
std::string companion_path(const std::string& path, std::string_view extension);

/// Read the companion file that must hold the points of `owner`; kCannotOpen names both.
Result<std::string> read_companion(const std::string& companion, const std::string& owner);

}  // namespace delfs::io_detail
