// SPDX-License-Identifier: GPL-3.0-or-later
// Output files of a 3D run (Algorithm 4): TetGen's .node, .edge and .face formats, so
// that TetGen's tools, meshio and ParaView read them, and NAME.lfs.json with the
// per-subsegment lengths that Theorems 4 and 5 bound.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "delfs/version.h"
#include "delfs/write.h"
#include "io/json_stream.h"
#include "io/text_stream.h"
#include "read_record.h"

namespace delfs {

namespace {

/// Where a vertex lives, as the .node marker: 0 an input point, 1 inside an input
/// segment, 2 inside an input face.
int vertex_marker(const MeshVertex3& v) {
  switch (v.kind) {
    case VertexKind3::kInputPoint: return 0;
    case VertexKind3::kSegmentInterior: return 1;
    case VertexKind3::kFaceInterior: return 2;
  }
  return 0;
}

const char* step2a_name(Step2aSplit split) {
  return split == Step2aSplit::kFourths ? "fourths" : "halves";
}

}  // namespace

void write_node_file_3d(OutputStream& stream, const Plc3& plc, const Estimate3dResult& r,
                        std::size_t count) {
  const std::size_t n = count == 0 ? r.vertices.size() : std::min(count, r.vertices.size());
  TextStream out(stream);
  out.format("# delfs: {} vertices, input points first ({}), then inserted\n", n,
             std::min(r.input_points, n));
  out.format("{} 3 0 1\n", n);
  for (std::size_t i = 0; i < n; ++i) {
    const MeshVertex3& v = r.vertices[i];
    out.put(Line().put(i + plc.first_id).put(' ').put(real(v.p.x)).put(' ').put(real(v.p.y))
                .put(' ').put(real(v.p.z)).put(' ').put(vertex_marker(v)).put('\n'));
  }
}

void write_edge_file_3d(OutputStream& stream, const Plc3& plc,
                        const std::vector<Subsegment3>& subsegments) {
  TextStream out(stream);
  out.format("{} 1\n", subsegments.size());
  for (std::size_t i = 0; i < subsegments.size(); ++i) {
    const Subsegment3& s = subsegments[i];
    out.put(Line().put(i + plc.first_id).put(' ').put(s.a + plc.first_id).put(' ')
                .put(s.b + plc.first_id).put(' ').put(s.segment.value + plc.first_id).put('\n'));
  }
}

void write_face_file_3d(OutputStream& stream, const Plc3& plc,
                        const std::vector<FaceTriangle>& triangles) {
  TextStream out(stream);
  out.format("{} 1\n", triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const FaceTriangle& t = triangles[i];
    out.put(Line().put(i + plc.first_id).put(' ').put(t.v[0] + plc.first_id).put(' ')
                .put(t.v[1] + plc.first_id).put(' ').put(t.v[2] + plc.first_id).put(' ')
                .put(t.face.value + plc.first_id).put('\n'));
  }
}

void write_lfs_json_3d(OutputStream& stream, const Plc3& plc, const Estimate3dResult& r,
                       const RunInfo& info) {
  using nlohmann::ordered_json;
  TextStream out(stream);
  JsonObjectStream j(out);
  j.field("delfs", DELFS_VERSION_STRING);
  j.field("input", info.input);
  j.field("dimension", 3);
  j.field("algorithm", "4");
  j.field("status", run_status_name(r.status));
  j.field("partial", r.status != RunStatus::kComplete);
  if (!r.stop_message.empty()) j.field("stop_message", r.stop_message);
  if (!r.stopped_in_step.empty()) j.field("stopped_in_step", r.stopped_in_step);
  j.field("options", info.command_line);
  if (!info.plan_json.empty()) j.field("plan", plan_record(info.plan_json));
  j.field("read", read_options_record(info.read));
  j.field("warnings", warnings_record(plc.warnings, plc.source));
  j.field("estimate",
          "|s| for every subsegment s of the final mesh; N(q0): distance from input point q0 to "
          "its nearest neighbour in the final mesh");
  j.field("bounds", {{"theorem", "Theorems 4 and 5"},
                     {"lower", "min(fs_1(s)/16, lfs(s)/4) <= |s|"},
                     {"upper", "|s| <= min(sqrt(2) fs_1(s), 5/3 lfs(s))"}});
  // Faces planar only up to rounding (docs/formats.md, "Faces that are planar up to rounding"):
  // the bounds hold for the faces' planes, so up to this deviation (times the face's size).
  const Planarity planar = planarity(plc);
  ordered_json planarity_json = {{"tolerance", info.read.planarity_tolerance},
                                 {"faces_off_plane", planar.faces_off_plane},
                                 {"worst_relative_deviation", planar.worst_deviation}};
  planarity_json["face"] = planar.face >= 0 ? ordered_json(planar.face) : ordered_json(nullptr);
  planarity_json["point"] = planar.point >= 0 ? ordered_json(planar.point) : ordered_json(nullptr);
  j.field("planarity", planarity_json);
  j.field("first_id", plc.first_id);
  j.field("counts", {{"input_points", plc.points.size()},
                     {"input_segments", plc.segments.size()},
                     {"input_faces", plc.faces.size()},
                     {"vertices", r.vertices.size()},
                     {"inserted", r.vertices.size() - std::min(r.input_points, r.vertices.size())},
                     {"subsegments", r.subsegments.size()},
                     {"face_triangles", r.face_triangles.size()},
                     {"unsafe_triangles", r.unsafe_triangles}});
  const double seconds_refine = total_seconds(r.steps);
  if (info.timings) {
    j.field("seconds", {{"read", info.seconds_read},
                        {"validate", info.seconds_validate},
                        {"refine", seconds_refine}});
  }
  j.field("step2a", step2a_name(r.step2a));
  j.array_field("steps", r.steps.size(), [&](std::size_t i) {
    const StepSnapshot& step = r.steps[i];
    ordered_json s = {
        {"step", step.step}, {"vertices", step.vertices}, {"inserted", step.inserted}};
    if (info.timings) s["seconds"] = step.seconds;
    return s;
  });
  j.flat_array_field("points", std::min(r.input_points, plc.points.size()),
                     [&](std::size_t i, auto& p) {
                       p.field("id", i + plc.first_id);
                       p.field("x", plc.points[i].x);
                       p.field("y", plc.points[i].y);
                       p.field("z", plc.points[i].z);
                       // A run that stopped early may not have measured every point.
                       if (i < r.nearest_distance.size()) {
                         p.field("estimate", r.nearest_distance[i]);
                       } else {
                         p.field("estimate", nullptr);
                       }
                     });
  j.flat_array_field("subsegments", r.subsegments.size(), [&](std::size_t i, auto& e) {
    const Subsegment3& s = r.subsegments[i];
    const Point3& a = r.vertices[s.a].p;
    const Point3& b = r.vertices[s.b].p;
    const double dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
    e.field("segment", s.segment.value + plc.first_id);
    e.field("a", s.a + plc.first_id);
    e.field("b", s.b + plc.first_id);
    e.field("length", std::sqrt(dx * dx + dy * dy + dz * dz));
    // An end segment has an input point as an end (Section 5, Step 2a).
    e.field("end_segment", is_end_segment(s.a, s.b, r.input_points));
  });
  j.close();
  out += '\n';
}

std::string node_file_3d(const Plc3& plc, const Estimate3dResult& r, std::size_t count) {
  return collect_text([&](OutputStream& out) { write_node_file_3d(out, plc, r, count); });
}
std::string edge_file_3d(const Plc3& plc, const std::vector<Subsegment3>& subsegments) {
  return collect_text([&](OutputStream& out) { write_edge_file_3d(out, plc, subsegments); });
}
std::string face_file_3d(const Plc3& plc, const std::vector<FaceTriangle>& triangles) {
  return collect_text([&](OutputStream& out) { write_face_file_3d(out, plc, triangles); });
}
std::string lfs_json_3d(const Plc3& plc, const Estimate3dResult& r, const RunInfo& info) {
  return collect_text([&](OutputStream& out) { write_lfs_json_3d(out, plc, r, info); });
}

}  // namespace delfs
