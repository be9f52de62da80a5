// SPDX-License-Identifier: GPL-3.0-or-later
// The scene of the thin-spot pictures and the viewer (picture.h) from a run in memory: the
// surface, the estimated lfs at its vertices, the input on top and the report's spots.
#include <cmath>
#include <utility>

#include "delfs/picture.h"
#include "delfs/sizing.h"

namespace delfs {
namespace {

/// The report's spots (ranked by lfs, the default of `delfs report`) as drawn.
std::vector<PictureSpot> picture_spots(const std::vector<ThinSpot>& spots, int dimension,
                                       int first_id) {
  std::vector<PictureSpot> out;
  out.reserve(spots.size());
  for (std::size_t k = 0; k < spots.size(); ++k) {
    const ThinSpot& s = spots[k];
    PictureSpot p;
    p.rank = static_cast<int>(k + 1);
    p.location = s.reason.where;
    p.extent_lo = s.grouped ? s.extent_lo : s.reason.where;
    p.extent_hi = s.grouped ? s.extent_hi : s.reason.where;
    p.width = s.reason.value;
    p.sentence = thin_spot_sentence(s, dimension, first_id);
    out.push_back(std::move(p));
  }
  return out;
}

ThinOptions spot_options(RunStatus status) {
  ThinOptions o;
  o.ranking = ThinRanking::kLfs;
  o.complete = status == RunStatus::kComplete;
  return o;
}

/// A scene with its heading and room for its vertices.
PictureScene new_scene(int dimension, const std::string& title, std::size_t vertices) {
  PictureScene scene;
  scene.dimension = dimension;
  scene.title = title;
  scene.value_name = "estimated lfs";
  scene.vertices.reserve(vertices);
  return scene;
}

}  // namespace

PictureScene build_picture_scene_2d(const Plc2& plc, const Estimate2dResult& r,
                                    const std::vector<double>& spacing, const std::string& title) {
  PictureScene scene = new_scene(2, title, r.vertices.size());
  for (const MeshVertex2& v : r.vertices) scene.vertices.push_back({v.p.x, v.p.y, 0});
  scene.values = spacing;  // 2D: the estimate is s itself (k = 1)
  scene.values.resize(r.vertices.size(), NAN);
  const std::vector<char> inside = domain_triangles_2d(plc, r);
  for (std::size_t c = 0; c < r.triangles.size(); ++c) {
    if (inside[c]) scene.triangles.push_back(r.triangles[c]);
  }
  scene.edges.reserve(r.subsegments.size());
  for (const Subsegment2& s : r.subsegments) scene.edges.push_back({s.a, s.b});
  std::vector<char> on_segment(plc.points.size(), 0);
  for (const auto& s : plc.segments) {
    on_segment[s.a.value] = 1;
    on_segment[s.b.value] = 1;
  }
  for (std::uint32_t p = 0; p < plc.points.size() && p < r.vertices.size(); ++p) {
    if (!on_segment[p]) scene.lone_points.push_back(p);
  }
  if (r.nearest_distance.size() <= plc.points.size()) {
    scene.spots = picture_spots(
        find_thin_spots_2d(plc, r.nearest_distance, kPictureSpots, spot_options(r.status)), 2,
        plc.first_id);
  }
  return scene;
}

PictureScene build_picture_scene_3d(const Plc3& plc, const Estimate3dResult& r,
                                    const std::vector<double>& spacing, const std::string& title) {
  PictureScene scene = new_scene(3, title, r.vertices.size());
  for (const MeshVertex3& v : r.vertices) scene.vertices.push_back(v.p);
  const double k = estimate_factor_3d(r);
  scene.values.resize(r.vertices.size(), NAN);
  for (std::size_t i = 0; i < r.vertices.size() && i < spacing.size(); ++i) {
    scene.values[i] = k * spacing[i];
  }
  scene.triangles.reserve(r.face_triangles.size());
  scene.triangle_face.reserve(r.face_triangles.size());
  for (const FaceTriangle& t : r.face_triangles) {
    scene.triangles.push_back(t.v);
    scene.triangle_face.push_back(static_cast<std::int64_t>(t.face.value) + plc.first_id);
  }
  scene.edges.reserve(r.subsegments.size());
  for (const Subsegment3& s : r.subsegments) scene.edges.push_back({s.a, s.b});
  scene.spots = picture_spots(
      find_thin_spots_3d(plc, thin_items_3d(r), kPictureSpots, spot_options(r.status)), 3,
      plc.first_id);
  return scene;
}

}  // namespace delfs
