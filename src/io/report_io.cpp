// SPDX-License-Identifier: GPL-3.0-or-later
// The thin-feature report read back from NAME.lfs.json, and its table and JSON texts
// (report.h). The finding itself is in src/oracle/report.cpp.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "delfs/io.h"
#include "delfs/load.h"
#include "delfs/report.h"
#include "delfs/run_plan.h"
#include "delfs/version.h"

namespace delfs {
namespace {

using nlohmann::json;

const char* kind_name(FeatureRef::Kind kind) {
  switch (kind) {
    case FeatureRef::Kind::kPoint: return "point";
    case FeatureRef::Kind::kSegment: return "segment";
    case FeatureRef::Kind::kFace: return "face";
  }
  return "feature";
}

const char* measure_name(ThinMeasure m) { return m == ThinMeasure::kFs1 ? "fs_1" : "lfs"; }

std::string coordinates(const Point3& p, int dimension) {
  if (dimension == 2) return fmt::format("({:.6g}, {:.6g})", p.x, p.y);
  return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x, p.y, p.z);
}

Error json_error(const std::string& path, const std::string& message) {
  return Error{PlcError::kSyntax, path, 0, {}, message};
}

/// Old result files (before the "read" record): the options `estimate` recorded that change
/// how the input is read, taken from the saved command line: the words after
/// --merge-coplanar, --weld-tolerance (also in the --weld-tolerance=T spelling) and
/// --strict.
ReadOptions read_options_from_command_line(const std::string& command_line) {
  ReadOptions options;
  std::istringstream words(command_line);
  std::string word;
  while (words >> word) {
    if (word == "--merge-coplanar") {
      options.merge_coplanar = true;
    } else if (word == "--strict") {
      options.strict = true;
    } else if (word == "--weld-tolerance") {
      std::string value;
      if (words >> value) options.stl_weld_tolerance = std::strtod(value.c_str(), nullptr);
    } else if (word.rfind("--weld-tolerance=", 0) == 0) {
      options.stl_weld_tolerance = std::strtod(word.c_str() + 17, nullptr);
    }
  }
  return options;
}

/// How `estimate` read the input: the "read" record's fields (read_record.h), or, in a file
/// written before that record existed, the saved command line. A field missing from the
/// record keeps its default; one of the wrong type is an error.
Result<ReadOptions> recorded_read_options(const json& j, const std::string& json_path) {
  // The "read" record; in a file without one, the run plan's (run_plan.h: both are written
  // from the one plan), or in a file older than both, the saved command line.
  const auto record = j.find("read");
  if (record == j.end()) {
    if (const auto plan = j.find("plan"); plan != j.end()) {
      Result<RunPlan> p = plan_from_json(plan->dump(), json_path);
      if (!p) return p.error();
      return p->read;
    }
    return read_options_from_command_line(j.value("options", std::string()));
  }
  const Error bad = json_error(json_path,
                               "has a \"read\" record that is not {\"merge_coplanar\": true|false, "
                               "\"weld_tolerance\": number, \"strict\": true|false, "
                               "\"planarity_tolerance\": number}; give the NAME.lfs.json that "
                               "delfs estimate wrote.");
  if (!record->is_object()) return bad;
  ReadOptions options;
  auto flag = [&](const char* key, bool& out) {
    const auto it = record->find(key);
    if (it == record->end()) return true;
    if (!it->is_boolean()) return false;
    out = it->get<bool>();
    return true;
  };
  auto number = [&](const char* key, double& out) {
    const auto it = record->find(key);
    if (it == record->end()) return true;
    if (!it->is_number() || !std::isfinite(it->get<double>()) || it->get<double>() < 0) return false;
    out = it->get<double>();
    return true;
  };
  if (!flag("merge_coplanar", options.merge_coplanar) || !flag("strict", options.strict) ||
      !number("weld_tolerance", options.stl_weld_tolerance) ||
      !number("planarity_tolerance", options.planarity_tolerance)) {
    return bad;
  }
  return options;
}

/// The input as recorded (relative to where estimate ran), or failing that the file of that
/// name beside the JSON (where estimate writes by default).
std::string locate_input(const std::string& recorded, const std::string& json_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(recorded, ec)) return recorded;
  const fs::path beside = fs::path(json_path).parent_path() / fs::path(recorded).filename();
  if (fs::exists(beside, ec)) return beside.string();
  return recorded;
}

/// DIR/NAME of a result: NAME.lfs.json without ".lfs.json" (any other name without its
/// extension).
std::string result_base(const std::string& json_path) {
  const std::string suffix = ".lfs.json";
  if (json_path.size() > suffix.size() &&
      json_path.compare(json_path.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return json_path.substr(0, json_path.size() - suffix.size());
  }
  const std::filesystem::path p(json_path);
  return (p.parent_path() / p.stem()).string();
}

/// Reads an unsigned id field; false when it is missing or not a non-negative integer.
bool read_id(const json& record, const char* key, std::int64_t& out) {
  const auto it = record.find(key);
  if (it == record.end() || !it->is_number_integer()) return false;
  out = it->get<std::int64_t>();
  return true;
}

/// What the report's search may assume of the result: complete unless it says it is partial.
ThinOptions thin_options(const json& j, ThinRanking ranking) {
  ThinOptions o;
  o.ranking = ranking;
  const auto partial = j.find("partial");
  o.complete = !(partial != j.end() && partial->is_boolean() && partial->get<bool>());
  return o;
}

Result<ThinReport> report_2d(ThinReport report, const json& j, std::size_t top,
                             const ReadOptions& read) {
  Result<Plc2> plc = load_plc2(report.input, read);
  if (!plc) return plc.error();
  const json& points = j.at("points");
  std::vector<double> estimates(plc->points.size(), INFINITY);
  for (const json& p : points) {
    std::int64_t id = 0;
    if (!read_id(p, "id", id) || id - plc->first_id < 0 ||
        id - plc->first_id >= static_cast<std::int64_t>(plc->points.size())) {
      return json_error(report.json_path,
                        fmt::format("a point record's id does not name a point of {}.", report.input));
    }
    const auto e = p.find("estimate");
    if (e != p.end() && e->is_number()) estimates[id - plc->first_id] = e->get<double>();
  }
  report.first_id = plc->first_id;
  report.items = points.size();
  report.spots = find_thin_spots_2d(*plc, estimates, top, thin_options(j, report.ranking));
  return report;
}

Result<ThinReport> report_3d(ThinReport report, const json& j, std::size_t top,
                             const ReadOptions& read) {
  Result<Plc3> plc = load_plc3(report.input, read);
  if (!plc) return plc.error();
  const std::int64_t base = plc->first_id;
  // The subsegments' ends are vertices of NAME.1.node, written beside NAME.lfs.json with
  // 17 significant digits: read exactly as written, they are the run's own coordinates.
  const std::string node_path = result_base(report.json_path) + ".1.node";
  Read3Options exact;
  exact.strict = true;
  Result<Plc3> nodes = read_plc3(node_path, exact);
  if (!nodes) {
    return json_error(report.json_path,
                      fmt::format("needs the result's vertices in {}, written beside it by delfs "
                                  "estimate, and cannot read them: {}",
                                  node_path, nodes.error().message));
  }
  const std::int64_t vertex_count = static_cast<std::int64_t>(nodes->points.size());
  if (nodes->first_id != base) {
    return json_error(report.json_path,
                      fmt::format("numbers from {} but {} from {}; give the files of one run.", base,
                                  node_path, nodes->first_id));
  }
  std::vector<ThinItem3> items;
  for (const json& e : j.at("subsegments")) {
    std::int64_t segment = 0, a = 0, b = 0;
    if (!read_id(e, "segment", segment) || !read_id(e, "a", a) || !read_id(e, "b", b) ||
        segment - base < 0 || segment - base >= static_cast<std::int64_t>(plc->segments.size()) ||
        a - base < 0 || a - base >= vertex_count || b - base < 0 || b - base >= vertex_count) {
      return json_error(report.json_path,
                        fmt::format("a subsegment record does not name a segment of {} and two "
                                    "vertices of {}.",
                                    report.input, node_path));
    }
    ThinItem3 item;
    item.a = nodes->points[a - base];
    item.b = nodes->points[b - base];
    item.segment = SegmentId{static_cast<std::uint32_t>(segment - base)};
    item.end_segment = e.value("end_segment", false);
    items.push_back(item);
  }
  report.first_id = plc->first_id;
  report.items = items.size();
  report.spots = find_thin_spots_3d(*plc, items, top, thin_options(j, report.ranking));
  return report;
}

}  // namespace

std::string feature_name(const FeatureRef& feature, int first_id) {
  return fmt::format("{} {}", kind_name(feature.kind), feature.id + first_id);
}

/// "; fs_1 0.0003 (segment 40 and point 7) is smaller", or nothing when lfs is the smaller.
std::string fs_1_note(const ThinSpot& spot, int first_id) {
  if (spot.measure != ThinMeasure::kFs1) return {};
  return fmt::format("; fs_1 {:.6g} ({} and {}) is smaller", spot.fs_1.value,
                     feature_name(spot.fs_1.first, first_id),
                     feature_name(spot.fs_1.second, first_id));
}

/// "over 3 along x" for a spot whose attaining points spread over more than its width,
/// else nothing.
std::string extent_words(const ThinSpot& spot, int dimension) {
  const double dx = spot.extent_hi.x - spot.extent_lo.x, dy = spot.extent_hi.y - spot.extent_lo.y,
               dz = dimension == 3 ? spot.extent_hi.z - spot.extent_lo.z : 0.0;
  const double longest = std::max({dx, dy, dz});
  if (!(longest > spot.reason.value)) return {};
  const char* axis = longest == dx ? "x" : longest == dy ? "y" : "z";
  return fmt::format(", over {:.6g} along {} (from {} to {})", longest, axis,
                     coordinates(spot.extent_lo, dimension), coordinates(spot.extent_hi, dimension));
}

/// "; facets of one curve, not a wall or gap" for a spot between facets (ThinSpot::facets).
std::string facets_note(const ThinSpot& spot, int dimension) {
  if (!spot.facets) return {};
  return dimension == 2 ? "; facets of one curve, not a wall or gap"
                        : "; facets of one curved surface, not a wall or gap";
}

/// "between face 12 and face 40", or "within face 12" when both of the lifted pair are one
/// feature (two parts of one non-convex face, or the ends of one short segment).
std::string between_words(const ThinSpot& spot, int first_id) {
  if (spot.between_first == spot.between_second) {
    return "within " + feature_name(spot.between_first, first_id);
  }
  return fmt::format("between {} and {}", feature_name(spot.between_first, first_id),
                     feature_name(spot.between_second, first_id));
}

std::string thin_spot_sentence(const ThinSpot& spot, int dimension, int first_id) {
  if (spot.grouped) {
    return fmt::format("{}, width {:.6g} near {}{}{}", between_words(spot, first_id),
                       spot.reason.value, coordinates(spot.reason.where, dimension),
                       extent_words(spot, dimension), facets_note(spot, dimension));
  }
  return fmt::format("{} and {}, lfs {:.6g} near {}{}", feature_name(spot.reason.first, first_id),
                     feature_name(spot.reason.second, first_id), spot.reason.value,
                     coordinates(spot.reason.where, dimension), fs_1_note(spot, first_id));
}

std::string smallest_estimates_table(const std::vector<ThinSpot>& spots, int dimension,
                                     int first_id) {
  std::string out = fmt::format("  {:>4}  {:<12} {}\n", "rank", dimension == 2 ? "N(q0)" : "|s|", "near");
  for (std::size_t k = 0; k < spots.size(); ++k) {
    const ThinSpot& s = spots[k];
    const std::string item =
        dimension == 2 ? fmt::format("at point {}", s.item + first_id)
                       : fmt::format("on segment {}", s.segment.value + first_id);
    out += fmt::format("  {:>4}  {:<12.6g} {} ({}{})\n", k + 1, s.estimate,
                       coordinates(s.location, dimension), item,
                       s.merged > 0 ? fmt::format(", {} more nearby", s.merged) : "");
  }
  return out;
}

std::string thin_spots_table(const std::vector<ThinSpot>& spots, int dimension, int first_id) {
  if (!spots.empty() && spots.front().grouped) {
    // Ranked by lfs: one row per wall or gap.
    std::string out = fmt::format("  {:>4}  {:<12} {:<38} {:<34} {}\n", "rank", "width (lfs)",
                                  "features", "near", "extent");
    for (std::size_t k = 0; k < spots.size(); ++k) {
      const ThinSpot& s = spots[k];
      const std::string pair = between_words(s, first_id);
      std::string extent = extent_words(s, dimension);
      extent = extent.empty() ? "-" : extent.substr(2);
      out += fmt::format("  {:>4}  {:<12.6g} {:<38} {:<34} {} ({} item{}{})\n", k + 1, s.reason.value,
                         pair, coordinates(s.reason.where, dimension), extent, s.merged + 1,
                         s.merged == 0 ? "" : "s", s.facets ? "; facets, not a wall" : "");
    }
    return out;
  }
  std::string out = fmt::format("  {:>4}  {:<12} {:<12} {:<30} {}\n", "rank",
                                dimension == 2 ? "N(q0)" : "|s|", "lfs", "input features", "near");
  bool angles = false;
  for (std::size_t k = 0; k < spots.size(); ++k) {
    const ThinSpot& s = spots[k];
    if (s.measure == ThinMeasure::kFs1 && !angles) {
      angles = true;
      out += "  short because of an input angle (fs_1 below lfs), not a wall or gap:\n";
    }
    const std::string pair = fmt::format("{} and {}", feature_name(s.reason.first, first_id),
                                         feature_name(s.reason.second, first_id));
    const std::string item =
        dimension == 2 ? fmt::format("at point {}", s.item + first_id)
                       : fmt::format("on segment {}", s.segment.value + first_id);
    out += fmt::format("  {:>4}  {:<12.6g} {:<12.6g} {:<30} {} ({}{}){}\n", k + 1, s.estimate,
                       s.reason.value, pair, coordinates(s.reason.where, dimension), item,
                       s.merged > 0 ? fmt::format(", {} more nearby", s.merged) : "",
                       fs_1_note(s, first_id));
  }
  return out;
}

std::string thin_report_json(const ThinReport& report) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["delfs"] = DELFS_VERSION_STRING;
  j["result"] = report.json_path;
  j["input"] = report.input;
  j["dimension"] = report.dimension;
  j["first_id"] = report.first_id;
  j["items"] = report.items;
  j["ranked_by"] = report.ranking == ThinRanking::kLfs ? "lfs" : "estimate";
  j["estimate"] = report.dimension == 2 ? "N(q0) at an input point" : "|s| of a subsegment";
  auto point = [&](const Point3& p) {
    ordered_json a = ordered_json::array({p.x, p.y});
    if (report.dimension == 3) a.push_back(p.z);
    return a;
  };
  auto feature = [&](const FeatureRef& f) {
    return ordered_json{{"kind", kind_name(f.kind)}, {"id", f.id + report.first_id}};
  };
  ordered_json spots = ordered_json::array();
  for (std::size_t k = 0; k < report.spots.size(); ++k) {
    const ThinSpot& s = report.spots[k];
    ordered_json o;
    o["rank"] = k + 1;
    if (report.dimension == 2) {
      o["point"] = s.item + report.first_id;
    } else {
      o["subsegment"] = s.item + report.first_id;
      o["segment"] = s.segment.value + report.first_id;
      o["end_segment"] = s.end_segment;
    }
    o["location"] = point(s.location);
    o["estimate"] = s.estimate;
    o["measure"] = measure_name(s.measure);
    o["feature_size"] = s.measure == ThinMeasure::kFs1 ? s.fs_1.value : s.reason.value;
    o["lfs"] = s.reason.value;
    o["first"] = feature(s.reason.first);
    o["second"] = feature(s.reason.second);
    o["where"] = point(s.reason.where);
    if (s.grouped) {
      o["between"] = ordered_json::array({feature(s.between_first), feature(s.between_second)});
      o["width"] = s.reason.value;
      o["extent"] = {{"from", point(s.extent_lo)}, {"to", point(s.extent_hi)}};
      o["facets"] = s.facets;
    }
    if (report.dimension == 3 && !s.grouped) {
      o["fs_1"] = {{"value", s.fs_1.value},
                   {"first", feature(s.fs_1.first)},
                   {"second", feature(s.fs_1.second)},
                   {"where", point(s.fs_1.where)}};
    }
    o["merged"] = s.merged;
    o["sentence"] = thin_spot_sentence(s, report.dimension, report.first_id);
    spots.push_back(std::move(o));
  }
  j["spots"] = std::move(spots);
  return j.dump(1) + "\n";
}

Result<ThinReport> thin_report_from_json(const std::string& json_path, std::size_t top,
                                         ThinRanking ranking) {
  Result<std::string> text = read_file(json_path);
  if (!text) return text.error();
  const json j = json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    return json_error(json_path, "is not JSON; give the NAME.lfs.json that delfs estimate wrote.");
  }
  const auto input = j.find("input");
  const auto dimension = j.find("dimension");
  if (input == j.end() || !input->is_string() || dimension == j.end() ||
      !dimension->is_number_integer() ||
      (*dimension != 2 && *dimension != 3) || !j.contains(*dimension == 2 ? "points" : "subsegments")) {
    return json_error(json_path,
                      "has no input, dimension and points or subsegments; give the NAME.lfs.json "
                      "that delfs estimate wrote.");
  }
  ThinReport report;
  report.json_path = json_path;
  report.input = locate_input(input->get<std::string>(), json_path);
  {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(report.input, ec)) {
      return Error{PlcError::kCannotOpen, json_path, 0, {},
                   fmt::format("names its input {}, which is not a file here nor beside the "
                               "result; the report re-reads the input, so put it back (or "
                               "estimate again from a file).",
                               input->get<std::string>())};
    }
  }
  report.dimension = dimension->get<int>();
  report.ranking = ranking;
  const Result<ReadOptions> read = recorded_read_options(j, json_path);
  if (!read) return read.error();
  try {
    if (report.dimension == 2) return report_2d(std::move(report), j, top, *read);
    return report_3d(std::move(report), j, top, *read);
  } catch (const json::exception&) {
    return json_error(json_path, "has a points or subsegments section that is not a list of "
                                 "records; give the NAME.lfs.json that delfs estimate wrote.");
  }
}

}  // namespace delfs
