// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/text_scanner.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <type_traits>
#include <utility>

namespace delfs::io_detail {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
bool is_line_end(char c) { return c == '\n' || c == '\r'; }

// std::from_chars rejects a leading '+', which writers of these formats do emit ("+1.5e+00").
std::string_view strip_plus(std::string_view field) {
  if (field.size() > 1 && field[0] == '+' && field[1] != '-' && field[1] != '+') {
    field.remove_prefix(1);
  }
  return field;
}

}  // namespace

std::optional<std::int64_t> parse_integer(std::string_view field) {
  field = strip_plus(field);
  std::int64_t value = 0;
  const char* end = field.data() + field.size();
  auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::optional<double> parse_real(std::string_view field) {
  field = strip_plus(field);
  double value = 0;
  const char* end = field.data() + field.size();
  auto [ptr, ec] = std::from_chars(field.data(), end, value, std::chars_format::general);
  // Out of range means the magnitude overflows or underflows a double; neither is a
  // number the file can mean, so it is reported like any other unreadable field.
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::string quote_field(std::string_view field) {
  constexpr std::size_t kShown = 40;
  std::string out = "'";
  for (char c : field.substr(0, kShown)) {
    const auto byte = static_cast<unsigned char>(c);
    // Bytes outside printable ASCII are escaped so a message about binary garbage stays
    // one readable line (and valid UTF-8) on any terminal.
    if (byte < 0x20 || byte >= 0x7f) {
      out += fmt::format("\\x{:02x}", byte);
    } else {
      out += c;
    }
  }
  if (field.size() > kShown) out += "...";
  out += "'";
  return out;
}

std::string counted(std::size_t n, std::string_view singular, std::string_view plural) {
  if (n == 1) return fmt::format("1 {}", singular);
  if (plural.empty()) return fmt::format("{} {}s", n, singular);
  return fmt::format("{} {}", n, plural);
}

std::string to_lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

std::string lower_extension(const std::string& path) {
  return to_lower(std::filesystem::path(path).extension().string());
}

std::string numbering_phrase(std::string_view things, std::size_t count, int first_id) {
  if (count == 0) return fmt::format("there are no {}", things);
  return fmt::format("{} are numbered {} to {}", things, first_id,
                     static_cast<std::int64_t>(count) - 1 + first_id);
}

TextScanner::TextScanner(std::string_view text, std::string source, const ReadLimits& limits)
    : text_(text), source_(std::move(source)), limits_(limits) {
  // A UTF-8 byte order mark is not part of the first field.
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") position_ = 3;
}

bool TextScanner::next() {
  fields_.clear();
  while (position_ < text_.size()) {
    const std::size_t start = position_;
    std::size_t end = start;
    while (end < text_.size() && !is_line_end(text_[end])) ++end;
    position_ = end;
    if (position_ < text_.size()) {
      const bool crlf =
          text_[position_] == '\r' && position_ + 1 < text_.size() && text_[position_ + 1] == '\n';
      position_ += crlf ? 2 : 1;
    }
    ++lines_read_;

    std::string_view line = text_.substr(start, end - start);
    if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && is_blank(line[i])) ++i;
      const std::size_t field_start = i;
      while (i < line.size() && !is_blank(line[i])) ++i;
      if (i > field_start) fields_.push_back(line.substr(field_start, i - field_start));
    }
    if (!fields_.empty()) {
      record_line_ = lines_read_;
      return true;
    }
  }
  record_line_ = lines_read_;
  return false;
}

void TextScanner::fail(PlcError kind, std::size_t line, std::string message,
                       std::vector<std::int64_t> ids) const {
  Error error;
  error.kind = kind;
  error.file = source_;
  error.line = line;
  error.ids = std::move(ids);
  error.message = std::move(message);
  // Every message is one sentence; the readers' phrases are written without the stop.
  if (!error.message.empty() && error.message.back() != '.') error.message += '.';
  throw ReadFailure{std::move(error)};
}

void TextScanner::fail_missing(std::string_view expected, const std::string& what) const {
  fail_here(PlcError::kSyntax,
            fmt::format("expected {} for {}, but the line ends", expected, what));
}

void TextScanner::fail_not(std::string_view expected, const std::string& what,
                           std::string_view found) const {
  // A well-formed number whose magnitude a double cannot hold deserves its own reason.
  const std::string_view digits = strip_plus(found);
  double ignored = 0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, ignored, std::chars_format::general);
  const bool out_of_range = ec == std::errc::result_out_of_range && ptr == end;
  fail_here(PlcError::kSyntax,
            fmt::format("expected {} for {}, found {}{}", expected, what, quote_field(found),
                        out_of_range ? ", which is out of range" : ""));
}

std::int64_t TextScanner::count_value(std::size_t i, std::string_view things) const {
  if (i >= fields_.size()) {
    fail_here(PlcError::kSyntax,
              fmt::format("expected an integer for the number of {}, but the line ends", things));
  }
  const std::string_view field = fields_[i];
  const auto value = parse_integer(field);
  if (!value) {
    // A run of digits that does not fit in 64 bits is a count, just an absurd one.
    const std::string_view digits = strip_plus(field);
    const bool all_digits =
        !digits.empty() && digits.find_first_not_of("0123456789") == std::string_view::npos;
    if (all_digits) {
      fail_here(PlcError::kBadCount, fmt::format("the number of {} is {}, which is far too large",
                                                 things, quote_field(field)));
    }
    fail_not("an integer", fmt::format("the number of {}", things), field);
  }
  if (*value < 0) {
    fail_here(PlcError::kBadCount,
              fmt::format("the number of {} is {}, which is negative", things, *value));
  }
  if (static_cast<std::uint64_t>(*value) > limits_.max_records) {
    fail_here(PlcError::kBadCount, fmt::format("the number of {} is {}, more than the limit of {}",
                                               things, *value, limits_.max_records));
  }
  return *value;
}

std::size_t TextScanner::record_count(std::size_t i, std::string_view things) const {
  const std::int64_t value = count_value(i, things);
  // Each record is at least one character and a line break (the last may lack the
  // break), so this many bytes can hold at most (bytes + 1) / 2 records.
  const std::uint64_t most = (static_cast<std::uint64_t>(bytes_left()) + 1) / 2;
  if (static_cast<std::uint64_t>(value) > most) {
    fail_here(PlcError::kBadCount,
              fmt::format("the number of {} is {}, but the {} bytes that follow can hold at "
                          "most {} records",
                          things, value, bytes_left(), most));
  }
  return static_cast<std::size_t>(value);
}

std::size_t TextScanner::item_count(std::size_t i, std::string_view things) const {
  return static_cast<std::size_t>(count_value(i, things));
}

void TextScanner::accept(PlcError kind, std::size_t line, const std::string& what,
                         const std::string& done, std::vector<std::int64_t> ids) const {
  if (strict()) fail(kind, line, what, std::move(ids));
  warnings_->push_back({what + "; " + done + ".", line, source_});
}

bool TextScanner::flag_or_zero(std::size_t i, std::string_view what) const {
  if (i >= fields_.size()) return false;
  const std::int64_t value = integer(i, [&] { return std::string(what); });
  if (value != 0 && value != 1) {
    // Triangle and TetGen test the flag for non-zero, so 2 (or -1) means "present".
    accept(PlcError::kSyntax, record_line_, fmt::format("{} is {}, expected 0 or 1", what, value),
           "it was read as 1 (markers present), as Triangle and TetGen read any non-zero flag");
  }
  return value != 0;
}

void TextScanner::next_of(std::size_t done, std::size_t declared, std::string_view things,
                          std::size_t declared_line) {
  if (next()) return;
  fail(PlcError::kTruncated, lines_read_,
       fmt::format("file ends after {} of {} {} declared on line {}", done, declared, things,
                   declared_line));
}

void TextScanner::next_section(std::string_view section) {
  if (next()) return;
  fail(PlcError::kTruncated, lines_read_, fmt::format("file ends before the {}", section));
}

void TextScanner::expect_end(std::string_view last) {
  if (!next()) return;
  fail_here(PlcError::kTrailingData,
            fmt::format("a record follows the {}, which should end the file", last));
}

void fail_empty(const TextScanner& in) {
  in.fail(PlcError::kEmptyFile, 0,
          in.lines_read() == 0 ? "the file is empty"
                               : "the file holds no records, only blank lines and comments");
}

std::string companion_path(const std::string& path, std::string_view extension) {
  return std::filesystem::path(path).replace_extension(std::string(extension)).string();
}

Result<std::string> read_companion(const std::string& companion, const std::string& owner) {
  auto text = read_file(companion);
  if (text) return text;
  Error error = text.error();
  error.message = fmt::format(
      "{} declares no points, so they must be in this file, which "
      "cannot be opened",
      owner);
  return error;
}

namespace {

bool same_place(const Point2& p, const Point2& q) { return p.x == q.x && p.y == q.y; }
bool same_place(const Point3& p, const Point3& q) {
  return p.x == q.x && p.y == q.y && p.z == q.z;
}
bool is_finite(const Point2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }
bool is_finite(const Point3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
bool before(const Point2& p, const Point2& q) { return p.x < q.x || (p.x == q.x && p.y < q.y); }
bool before(const Point3& p, const Point3& q) {
  if (p.x != q.x) return p.x < q.x;
  if (p.y != q.y) return p.y < q.y;
  return p.z < q.z;
}

/// The merges of a point list: `remap[i]` is the new index of old point i (the first
/// copy's for a later copy); `merged` the (later copy, first copy) pairs in file order.
struct Merges {
  std::vector<std::uint32_t> remap;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> merged;
};

// Exact equality only: points are sorted by coordinates (finite ones; NaN has no place in
// an order), so equal points are neighbours and the smallest index of a run is its first
// copy. O(n log n).
template <class Point>
Merges find_merges(const std::vector<Point>& points) {
  std::vector<std::uint32_t> order;
  order.reserve(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (is_finite(points[i])) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (before(points[a], points[b])) return true;
    if (before(points[b], points[a])) return false;
    return a < b;
  });
  std::vector<std::uint32_t> first(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i) first[i] = i;
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (same_place(points[order[k]], points[order[k - 1]])) first[order[k]] = first[order[k - 1]];
  }
  Merges m;
  m.remap.resize(points.size());
  std::uint32_t kept = 0;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (first[i] == i) {
      m.remap[i] = kept++;
    } else {
      m.remap[i] = m.remap[first[i]];
      m.merged.emplace_back(i, first[i]);
    }
  }
  return m;
}

template <class T>
void drop_merged(std::vector<T>& values, const Merges& m) {
  if (values.size() != m.remap.size()) return;
  std::size_t out = 0, next_merged = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (next_merged < m.merged.size() && m.merged[next_merged].first == i) {
      ++next_merged;
      continue;
    }
    values[out++] = std::move(values[i]);
  }
  values.resize(out);
}

PointId remapped(PointId p, const Merges& m) {
  return p.value < m.remap.size() ? PointId{m.remap[p.value]} : p;
}

template <class Plc>
std::string merge_warning_text(const Plc& plc, const Merges& m, std::size_t dropped_corners) {
  constexpr std::size_t kShown = 5;
  const auto user = [&](std::uint32_t i) { return static_cast<std::int64_t>(i) + plc.first_id; };
  const auto line_of = [&](std::uint32_t i) {
    return i < plc.point_lines.size() && plc.point_lines[i] > 0
               ? fmt::format(" (line {})", plc.point_lines[i])
               : std::string();
  };
  std::string text;
  if (m.merged.size() == 1) {
    const auto [later, first] = m.merged.front();
    text = fmt::format("point {}{} is at the same place as point {}{}, so it was merged into "
                       "point {}",
                       user(later), line_of(later), user(first), line_of(first), user(first));
  } else {
    std::string list;
    for (std::size_t k = 0; k < m.merged.size() && k < kShown; ++k) {
      const auto [later, first] = m.merged[k];
      list += fmt::format("{}{} into {}", k == 0 ? "" : ", ", user(later), user(first));
    }
    if (m.merged.size() > kShown) list += fmt::format(" and {} more", m.merged.size() - kShown);
    text = fmt::format("{} points are at the same place as earlier points, so each was merged "
                       "into its first copy: {}",
                       m.merged.size(), list);
  }
  const char* uses = std::is_same_v<Plc, Plc3> ? "segments and polygons" : "segments";
  if (m.merged.size() == 1) {
    const auto [later, first] = m.merged.front();
    text += fmt::format(", as Triangle and TetGen ignore an exact duplicate vertex; {} now use "
                        "point {}",
                        uses, user(first));
    if (later + 1 < plc.points.size()) {
      text += fmt::format(", and the points after point {} are numbered one lower in messages "
                          "and outputs",
                          user(later));
    }
  } else {
    text += fmt::format(", as Triangle and TetGen ignore exact duplicate vertices; {} now use "
                        "the first copies, and later points are renumbered to close the gaps "
                        "in messages and outputs",
                        uses);
  }
  if (dropped_corners > 0) {
    text += fmt::format(" ({} polygon {} that repeated the corner before {} dropped)",
                        dropped_corners, dropped_corners == 1 ? "corner" : "corners",
                        dropped_corners == 1 ? "it was" : "them were");
  }
  return text + ".";
}

template <class Plc>
InputWarning merge_warning(const Plc& plc, const Merges& m, std::size_t dropped_corners,
                           const std::string& points_file) {
  const std::uint32_t later = m.merged.front().first;
  return {merge_warning_text(plc, m, dropped_corners),
          later < plc.point_lines.size() ? plc.point_lines[later] : 0, points_file};
}

}  // namespace

void merge_duplicate_points(Plc2& plc, const std::string& points_file) {
  const Merges m = find_merges(plc.points);
  if (m.merged.empty()) return;
  InputWarning warning = merge_warning(plc, m, 0, points_file);
  for (Segment& s : plc.segments) {
    s.a = remapped(s.a, m);
    s.b = remapped(s.b, m);
  }
  drop_merged(plc.points, m);
  drop_merged(plc.point_lines, m);
  drop_merged(plc.point_attributes, m);
  drop_merged(plc.point_markers, m);
  plc.warnings.push_back(std::move(warning));
}

void merge_duplicate_points(Plc3& plc, const std::string& points_file) {
  const Merges m = find_merges(plc.points);
  if (m.merged.empty()) return;
  for (Segment& s : plc.segments) {
    s.a = remapped(s.a, m);
    s.b = remapped(s.b, m);
  }
  std::size_t dropped = 0;
  for (Face3& face : plc.faces) {
    for (Polygon3& polygon : face.polygons) {
      std::vector<PointId>& c = polygon.corners;
      for (PointId& p : c) p = remapped(p, m);
      // A loop closed by a copy of its first corner now repeats it: drop the repeat (a
      // 1- or 2-corner polygon is a free point or segment and keeps its corners).
      if (c.size() < 3) continue;
      std::vector<PointId> kept;
      kept.reserve(c.size());
      for (PointId p : c) {
        if (kept.empty() || kept.back().value != p.value) kept.push_back(p);
      }
      while (kept.size() > 1 && kept.back().value == kept.front().value) kept.pop_back();
      dropped += c.size() - kept.size();
      c = std::move(kept);
    }
  }
  InputWarning warning = merge_warning(plc, m, dropped, points_file);
  drop_merged(plc.points, m);
  drop_merged(plc.point_lines, m);
  plc.warnings.push_back(std::move(warning));
}

std::optional<std::int64_t> first_record_integer(std::string_view text) {
  TextScanner scanner(text, std::string(), ReadLimits{});
  if (!scanner.next()) return std::nullopt;
  return parse_integer(scanner.field(0));
}

}  // namespace delfs::io_detail

namespace delfs {

std::string format_warning(const InputWarning& warning, const std::string& source) {
  const std::string& file = warning.file.empty() ? source : warning.file;
  std::string out = file;
  if (warning.line > 0) out += (out.empty() ? "line " : ":") + std::to_string(warning.line);
  if (!out.empty()) out += ": ";
  return out + warning.message;
}

}  // namespace delfs
