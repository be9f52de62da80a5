// SPDX-License-Identifier: GPL-3.0-or-later
#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "delfs/version.h"
#include "delfs/write.h"
#include "read_record.h"

namespace delfs {

namespace {

int vertex_marker(const Plc2& plc, const MeshVertex2& v) {
  if (v.kind == VertexKind::kInputPoint) {
    return plc.point_markers.empty() ? 0 : plc.point_markers[v.feature];
  }
  return plc.segments[v.feature].marker;
}

}  // namespace

std::string node_file_2d(const Plc2& plc, const Estimate2dResult& r) {
  std::string out = fmt::format("# delfs: {} vertices, input points first ({}), then inserted\n",
                                r.vertices.size(), r.input_points);
  out += fmt::format("{} 2 0 1\n", r.vertices.size());
  for (std::size_t i = 0; i < r.vertices.size(); ++i) {
    const MeshVertex2& v = r.vertices[i];
    out += fmt::format("{} {:.17g} {:.17g} {}\n", i + plc.first_id, v.p.x, v.p.y,
                       vertex_marker(plc, v));
  }
  return out;
}

std::string ele_file_2d(const Plc2& plc, const Estimate2dResult& r) {
  std::string out = fmt::format("{} 3 0\n", r.triangles.size());
  for (std::size_t i = 0; i < r.triangles.size(); ++i) {
    const auto& t = r.triangles[i];
    out += fmt::format("{} {} {} {}\n", i + plc.first_id, t[0] + plc.first_id,
                       t[1] + plc.first_id, t[2] + plc.first_id);
  }
  return out;
}

std::string edge_file_2d(const Plc2& plc, const Estimate2dResult& r) {
  std::string out = fmt::format("{} 1\n", r.subsegments.size());
  for (std::size_t i = 0; i < r.subsegments.size(); ++i) {
    const Subsegment2& s = r.subsegments[i];
    out += fmt::format("{} {} {} {}\n", i + plc.first_id, s.a + plc.first_id,
                       s.b + plc.first_id, s.segment.value + plc.first_id);
  }
  return out;
}

std::string lfs_json_2d(const Plc2& plc, const Estimate2dResult& r, const RunInfo& info) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["delfs"] = DELFS_VERSION_STRING;
  j["input"] = info.input;
  j["dimension"] = 2;
  j["algorithm"] = r.algorithm == Algorithm2d::kLfs ? "lfs" : "ruppert";
  j["status"] = run_status_name(r.status);
  j["partial"] = r.status != RunStatus::kComplete;
  if (!r.stop_message.empty()) j["stop_message"] = r.stop_message;
  j["options"] = info.command_line;
  j["read"] = read_options_record(info.read);
  j["warnings"] = warnings_record(plc.warnings, plc.source);
  j["estimate"] =
      "N(q0): distance from input point q0 to its nearest neighbour in the final Delaunay mesh";
  j["bounds"] = {{"theorem", r.algorithm == Algorithm2d::kLfs ? "Theorems 2 and 3" : "Theorem 1"},
                 {"lower", "lfs(q0)/2 <= N(q0)"},
                 {"upper", "N(q0) <= sqrt(2) lfs(q0)"}};
  j["first_id"] = plc.first_id;
  j["counts"] = {{"input_points", plc.points.size()},
                 {"input_segments", plc.segments.size()},
                 {"vertices", r.vertices.size()},
                 {"inserted", r.vertices.size() - r.input_points},
                 {"triangles", r.triangles.size()},
                 {"subsegments", r.subsegments.size()}};
  if (info.timings) {
    j["seconds"] = {{"read", info.seconds_read},
                    {"validate", info.seconds_validate},
                    {"triangulate", step_seconds(r.steps, "0")},
                    {"refine", step_seconds(r.steps, "refine")}};
  }
  ordered_json points = ordered_json::array();
  for (std::size_t i = 0; i < r.input_points; ++i) {
    ordered_json p;
    p["id"] = i + plc.first_id;
    p["x"] = plc.points[i].x;
    p["y"] = plc.points[i].y;
    p["estimate"] = r.nearest_distance[i];
    p["nearest"] = r.nearest[i] + plc.first_id;
    points.push_back(std::move(p));
  }
  j["points"] = std::move(points);
  return j.dump(1) + "\n";
}

std::string write_text_file(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return "cannot write " + path + ": " + std::strerror(errno) + ".";
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (!out) return "writing " + path + " failed: " + std::strerror(errno) + ".";
  return {};
}

}  // namespace delfs
