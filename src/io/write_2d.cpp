// SPDX-License-Identifier: GPL-3.0-or-later
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "delfs/version.h"
#include "delfs/write.h"
#include "io/json_stream.h"
#include "io/text_stream.h"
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

void write_node_file_2d(OutputStream& stream, const Plc2& plc, const Estimate2dResult& r) {
  TextStream out(stream);
  out.format("# delfs: {} vertices, input points first ({}), then inserted\n", r.vertices.size(),
             r.input_points);
  out.format("{} 2 0 1\n", r.vertices.size());
  for (std::size_t i = 0; i < r.vertices.size(); ++i) {
    const MeshVertex2& v = r.vertices[i];
    out.put(Line().put(i + plc.first_id).put(' ').put(real(v.p.x)).put(' ').put(real(v.p.y))
                .put(' ').put(vertex_marker(plc, v)).put('\n'));
  }
}

void write_ele_file_2d(OutputStream& stream, const Plc2& plc, const Estimate2dResult& r) {
  TextStream out(stream);
  out.format("{} 3 0\n", r.triangles.size());
  for (std::size_t i = 0; i < r.triangles.size(); ++i) {
    const auto& t = r.triangles[i];
    out.put(Line().put(i + plc.first_id).put(' ').put(t[0] + plc.first_id).put(' ')
                .put(t[1] + plc.first_id).put(' ').put(t[2] + plc.first_id).put('\n'));
  }
}

void write_edge_file_2d(OutputStream& stream, const Plc2& plc, const Estimate2dResult& r) {
  TextStream out(stream);
  out.format("{} 1\n", r.subsegments.size());
  for (std::size_t i = 0; i < r.subsegments.size(); ++i) {
    const Subsegment2& s = r.subsegments[i];
    out.put(Line().put(i + plc.first_id).put(' ').put(s.a + plc.first_id).put(' ')
                .put(s.b + plc.first_id).put(' ').put(s.segment.value + plc.first_id).put('\n'));
  }
}

void write_lfs_json_2d(OutputStream& stream, const Plc2& plc, const Estimate2dResult& r,
                       const RunInfo& info) {
  using nlohmann::ordered_json;
  TextStream out(stream);
  JsonObjectStream j(out);
  j.field("delfs", DELFS_VERSION_STRING);
  j.field("input", info.input);
  j.field("dimension", 2);
  j.field("algorithm", r.algorithm == Algorithm2d::kLfs ? "lfs" : "ruppert");
  j.field("status", run_status_name(r.status));
  j.field("partial", r.status != RunStatus::kComplete);
  if (!r.stop_message.empty()) j.field("stop_message", r.stop_message);
  j.field("options", info.command_line);
  if (!info.plan_json.empty()) j.field("plan", plan_record(info.plan_json));
  j.field("read", read_options_record(info.read));
  j.field("warnings", warnings_record(plc.warnings, plc.source));
  j.field(
      "estimate",
      "N(q0): distance from input point q0 to its nearest neighbour in the final Delaunay mesh");
  j.field("bounds",
          {{"theorem", r.algorithm == Algorithm2d::kLfs ? "Theorems 2 and 3" : "Theorem 1"},
           {"lower", "lfs(q0)/2 <= N(q0)"},
           {"upper", "N(q0) <= sqrt(2) lfs(q0)"}});
  j.field("first_id", plc.first_id);
  j.field("counts", {{"input_points", plc.points.size()},
                     {"input_segments", plc.segments.size()},
                     {"vertices", r.vertices.size()},
                     {"inserted", r.vertices.size() - r.input_points},
                     {"triangles", r.triangles.size()},
                     {"subsegments", r.subsegments.size()}});
  if (info.timings) {
    j.field("seconds", {{"read", info.seconds_read},
                        {"validate", info.seconds_validate},
                        {"triangulate", step_seconds(r.steps, "0")},
                        {"refine", step_seconds(r.steps, "refine")}});
  }
  j.flat_array_field("points", r.input_points, [&](std::size_t i, auto& p) {
    p.field("id", i + plc.first_id);
    p.field("x", plc.points[i].x);
    p.field("y", plc.points[i].y);
    p.field("estimate", r.nearest_distance[i]);
    p.field("nearest", r.nearest[i] + plc.first_id);
  });
  j.close();
  out += '\n';
}

std::string node_file_2d(const Plc2& plc, const Estimate2dResult& r) {
  return collect_text([&](OutputStream& out) { write_node_file_2d(out, plc, r); });
}
std::string ele_file_2d(const Plc2& plc, const Estimate2dResult& r) {
  return collect_text([&](OutputStream& out) { write_ele_file_2d(out, plc, r); });
}
std::string edge_file_2d(const Plc2& plc, const Estimate2dResult& r) {
  return collect_text([&](OutputStream& out) { write_edge_file_2d(out, plc, r); });
}
std::string lfs_json_2d(const Plc2& plc, const Estimate2dResult& r, const RunInfo& info) {
  return collect_text([&](OutputStream& out) { write_lfs_json_2d(out, plc, r, info); });
}

}  // namespace delfs
