// SPDX-License-Identifier: GPL-3.0-or-later
// Step 2b (Section 5): estimate lfs on all segments. Face triangles first (any order; we
// take them first in, first out), then segments, longest first.
// - A segment s is unacceptable when an end q of a segment in Spind(s) has a Delaunay
//   neighbour p with |q - p| < |s| that is an lfs witness or a 1-fs witness for s (the
//   paper says an end of s; see steps.h for why the spindle), or when s is an end segment
//   at least 1.5 times as long as another end segment at its input point (ours: the end
//   segments at an input point keep one length; see longer_than_spindle); split at its
//   midpoint.
// - A triangle t of face f is unacceptable when a vertex q of t has a Delaunay neighbour p
//   not on f with |p - q| < 2 R_t; split at its circumcentre c unless that is unsafe: c
//   would have a Delaunay neighbour q that is an end of a subsegment s of f with
//   |c - q| < |s| (or c falls outside f or across a constraint). Unsafe triangles are
//   dropped from the queue, not split.
// Lemma 10: min(fs_1/16, lfs/4) <= |s| throughout; Lemmas 11, 12: the upper bounds after.
#include <algorithm>
#include <deque>
#include <limits>
#include <optional>

#include "core/assert.h"
#include "refine3d/steps.h"

namespace delfs::refine3d {

bool step2b_segment_unacceptable(const Mesh3d& mesh, const Sub& s, std::vector<VertexIndex>& scratch) {
  return longer_than_spindle(mesh, s) || spindle_sees_witness(mesh, s, scratch, [&](VertexIndex p) {
    return is_lfs_witness(mesh, p, s) || is_1fs_witness(mesh, p, s);
  });
}

int OffFaceBounds::slot(const Mesh3d& mesh, VertexIndex v, FaceId f) {
  switch (mesh.kind(v)) {
    case VertexKind3::kFaceInterior: return 0;  // its one face is f
    case VertexKind3::kSegmentInterior: {
      const auto& faces = mesh.faces_of_segment(SegmentId{mesh.feature(v)});
      if (faces.size() > 2) return -1;
      for (std::size_t i = 0; i < faces.size(); ++i) {
        if (faces[i] == f) return static_cast<int>(i);
      }
      return -1;
    }
    case VertexKind3::kInputPoint: return -1;
  }
  return -1;
}

void OffFaceBounds::inserted(const Mesh3d& mesh, VertexIndex m, const std::vector<VertexIndex>& neighbours) {
  for (VertexIndex v : neighbours) {
    if (v >= lower_.size()) continue;
    double squared = -1;  // |m - v|^2's lower bound, computed when first needed
    for (int i = 0; i < 2; ++i) {
      const double known = lower_[v][i];
      if (known == kUnknown) continue;
      const FaceId f = mesh.kind(v) == VertexKind3::kFaceInterior
                           ? FaceId{mesh.feature(v)}
                           : mesh.faces_of_segment(SegmentId{mesh.feature(v)})[static_cast<std::size_t>(i)];
      if (mesh.on_face(m, f)) continue;
      if (squared < 0) squared = squared_distance_lower_bound(mesh.point(m), mesh.point(v));
      lower_[v][i] = std::min(known, squared);
    }
  }
}

bool step2b_triangle_unacceptable(const Mesh3d& mesh, FaceId f, const std::array<VertexIndex, 3>& t,
                                  std::vector<VertexIndex>& scratch, OffFaceBounds* bounds) {
  const CPoint3& a = mesh.point(t[0]);
  const CPoint3& b = mesh.point(t[1]);
  const CPoint3& c = mesh.point(t[2]);
  double squared_diameter = -1;  // an upper bound on (2 R_t)^2, computed when first needed
  for (VertexIndex q : t) {
    // Input points are always walked around (they keep no bound).
    const int slot = bounds != nullptr ? OffFaceBounds::slot(mesh, q, f) : -1;
    const bool bounded = slot >= 0;
    if (bounded) {
      const double known = bounds->get(q, slot);
      if (known == std::numeric_limits<double>::infinity()) continue;  // no neighbour off f
      if (known != OffFaceBounds::kUnknown) {
        if (squared_diameter < 0) squared_diameter = squared_circumdiameter_upper_bound(a, b, c);
        if (known >= squared_diameter) continue;  // no neighbour off f is that close
      }
    }
    mesh.neighbours(q, scratch);
    double nearest = std::numeric_limits<double>::infinity();
    for (VertexIndex p : scratch) {
      if (mesh.on_face(p, f)) continue;
      if (closer_than_circumdiameter(mesh.point(p), mesh.point(q), a, b, c)) return true;
      if (bounded) nearest = std::min(nearest, squared_distance_lower_bound(mesh.point(p), mesh.point(q)));
    }
    if (bounded) bounds->set(q, slot, nearest);
  }
  return false;
}

namespace {

/// The safety rule at one vertex q: a subsegment s of face f at q with |c - q| < |s|.
bool encroaches_at(const Mesh3d& mesh, FaceId f, const CPoint3& c, VertexIndex q) {
  bool unsafe = false;
  mesh.chains().for_each_incident_sub(q, [&](const Sub& s) {
    if (unsafe) return;
    const auto& faces = mesh.faces_of_segment(s.segment);
    if (std::find(faces.begin(), faces.end(), f) == faces.end()) return;
    if (closer_than(c, mesh.point(q), mesh.point(s.a), mesh.point(s.b))) unsafe = true;
  });
  return unsafe;
}

}  // namespace

bool step2b_triangle_safe(const Mesh3d& mesh, FaceId f, FaceMesh::FaceHandle t, const CPoint3& c,
                          FaceCandidate& candidate, std::vector<VertexIndex>& scratch, VertexIndex* witness) {
  if (witness != nullptr) *witness = kNoVertex;
  const FaceMesh& fm = mesh.face_mesh(f);
  candidate.point = c;
  candidate.plane = fm.to_plane(c);
  candidate.spot = fm.locate_visible(candidate.plane, t);
  if (!candidate.spot) return false;  // outside f, across or on a constraint, or on a vertex
  candidate.where = mesh.locate(c, t->vertex(0)->info());
  if (candidate.where.type == Delaunay3::VERTEX) return false;
  mesh.future_neighbours(c, candidate.where, scratch, candidate.zone);
  for (VertexIndex q : scratch) {
    if (encroaches_at(mesh, f, c, q)) {
      if (witness != nullptr) *witness = q;
      return false;
    }
  }
  return true;
}

bool step2b_still_unsafe_at(const Mesh3d& mesh, FaceId f, const CPoint3& c, VertexIndex q) {
  return encroaches_at(mesh, f, c, q) && mesh.in_conflict_zone(q, c);
}

namespace {

struct TriangleKey {
  std::uint32_t face;
  std::array<VertexIndex, 3> v;  // sorted
  bool operator==(const TriangleKey&) const = default;
};

TriangleKey key_of(FaceId f, FaceMesh::FaceHandle t) {
  std::array<VertexIndex, 3> v = {t->vertex(0)->info(), t->vertex(1)->info(), t->vertex(2)->info()};
  std::sort(v.begin(), v.end());
  return TriangleKey{f.value, v};
}

FaceMesh::VertexHandle handle_in(const Mesh3d& mesh, VertexIndex v, FaceId f) {
  for (const auto& [g, h] : mesh.face_handles(v)) {
    if (g == f) return h;
  }
  return FaceMesh::VertexHandle();
}

/// Step 2b's first level: face triangles, first in first out, split at their circumcentre
/// unless that is unsafe (then dropped).
class Step2bTriangles {
 public:
  using Element = TriangleKey;
  using Candidate = FaceCandidate;

  Step2bTriangles(Mesh3d& mesh, Step2bProbe& probe, std::size_t& unsafe_count)
      : mesh_(mesh), probe_(probe), unsafe_(unsafe_count) {}

  /// Every face triangle inside its face, tested in full.
  bool scan(refine::RunControl& run) {
    for (std::uint32_t f = 0; f < mesh_.face_count(); ++f) {
      const FaceCdt2& cdt = mesh_.face_mesh(FaceId{f}).cdt();
      for (auto t = cdt.finite_faces_begin(); t != cdt.finite_faces_end(); ++t) {
        if (!run.poll(mesh_.vertex_count())) return false;
        if (FaceMesh::inside(t)) offer(FaceId{f}, t);
      }
    }
    return true;
  }

  bool empty() const { return queue_.empty(); }
  std::size_t queued() const { return queue_.size(); }
  std::size_t vertex_count() const { return mesh_.vertex_count(); }
  Element pop() {
    const TriangleKey k = queue_.front();
    queue_.pop_front();
    return k;
  }
  /// Still a triangle of its face (not split since it was queued), and unacceptable.
  bool is_unacceptable(const Element& k) {
    const FaceId f{k.face};
    const auto ha = handle_in(mesh_, k.v[0], f), hb = handle_in(mesh_, k.v[1], f),
               hc = handle_in(mesh_, k.v[2], f);
    if (!mesh_.face_mesh(f).find_triangle(ha, hb, hc, triangle_)) return false;
    triangle_->info().queued = false;  // out of the queue
    return step2b_triangle_unacceptable(mesh_, f, k.v, scratch_, &bounds_);
  }
  /// The safety rule, at the circumcentre of the triangle is_unacceptable found: a safe
  /// one, with where it goes and its conflict zone, for insert().
  std::optional<Candidate> veto(const Element& k) {
    // In the face's own plane (exactly planar faces: the 3D circumcentre; near-planar ones:
    // the 2D circumcentre lifted into the face's plane, docs/ALGORITHMS.md §7).
    const CPoint3 c = mesh_.face_mesh(FaceId{k.face}).circumcentre(triangle_, mesh_.point(k.v[0]),
                                                                   mesh_.point(k.v[1]), mesh_.point(k.v[2]));
    // Still unsafe for the reason it was last dropped: the same answer, found locally.
    FaceTriangleInfo& info = triangle_->info();
    const VertexIndex last = info.unsafe_at();
    if (last != kNoVertex && probe_.witness_reuse && step2b_still_unsafe_at(mesh_, FaceId{k.face}, c, last)) {
      ++probe_.witness_hits;
      return std::nullopt;
    }
    // The zone's vectors are the last candidate's, reused for their capacity.
    Candidate candidate;
    candidate.zone = std::move(spare_zone_);
    VertexIndex witness = kNoVertex;
    const bool safe = step2b_triangle_safe(mesh_, FaceId{k.face}, triangle_, c, candidate, scratch_, &witness);
    info.set_unsafe_at(witness);
    if (!safe) {
      spare_zone_ = std::move(candidate.zone);
      return std::nullopt;
    }
    return candidate;
  }
  void dropped(const Element&) { ++unsafe_; }
  VertexIndex insert(const Element& k, Candidate&& c) {
    const VertexIndex m = mesh_.insert_in_face(FaceId{k.face}, c.point, c.where, c.zone, c.plane, c.spot);
    spare_zone_ = std::move(c.zone);
    return m;
  }
  std::string describe(const Element& k) const {
    return "the circumcentre of a triangle of face " + std::to_string(k.face + mesh_.plc().first_id);
  }

  /// After inserting m (by either level): the new face triangles (all have m as a corner)
  /// are tested in full; every other triangle can only have become unacceptable through
  /// its corners' one new Delaunay neighbour, m, so it is tested against m alone.
  void on_insert(VertexIndex m) {
    // First the bounds of m's neighbours (m is the one neighbour each of them gained:
    // docs/ALGORITHMS.md §8).
    mesh_.neighbours(m, near_);
    bounds_.inserted(mesh_, m, near_);
    // Plain pairs, not structured bindings: clang 14 (the fuzz build) cannot capture those.
    for (const auto& fh : mesh_.face_handles(m)) {
      const FaceId f = fh.first;
      const FaceMesh::VertexHandle h = fh.second;
      mesh_.face_mesh(f).for_each_inside_triangle_at(h, [&](FaceMesh::FaceHandle t) { offer(f, t); });
    }
    const CPoint3& pm = mesh_.point(m);
    for (VertexIndex v : near_) {
      const CPoint3& pv = mesh_.point(v);
      for (const auto& fh : mesh_.face_handles(v)) {
        const FaceId f = fh.first;
        const FaceMesh::VertexHandle h = fh.second;
        if (mesh_.on_face(m, f)) continue;
        mesh_.face_mesh(f).for_each_inside_triangle_at(h, [&](FaceMesh::FaceHandle t) {
          if (closer_than_circumdiameter(pm, pv, mesh_.point(t->vertex(0)->info()),
                                         mesh_.point(t->vertex(1)->info()),
                                         mesh_.point(t->vertex(2)->info()))) {
            push(f, t);
          }
        });
      }
    }
  }

 private:
  void push(FaceId f, FaceMesh::FaceHandle t) {
    if (t->info().queued) return;
    t->info().queued = true;
    queue_.push_back(key_of(f, t));
  }
  void offer(FaceId f, FaceMesh::FaceHandle t) {
    if (t->info().queued) return;
    if (step2b_triangle_unacceptable(mesh_, f, key_of(f, t).v, scratch_, &bounds_)) push(f, t);
  }

  Mesh3d& mesh_;
  Step2bProbe& probe_;
  std::size_t& unsafe_;
  // Each queued triangle once: its record's `queued` flag (face_mesh.h) says it is in
  // the queue, an O(1) test with no hash table (which cost a tenth of Step 2b's time).
  // A triangle destroyed while queued stays in the deque and is skipped when popped.
  std::deque<TriangleKey> queue_;
  OffFaceBounds bounds_;
  std::vector<VertexIndex> scratch_, near_;
  FaceMesh::FaceHandle triangle_;  // the triangle is_unacceptable found, for veto()
  ConflictZone spare_zone_;
};

/// Step 2b's second level: subsegments, longest first, split at their midpoint (always
/// safe: no veto).
class Step2bSegments : public MidpointLevel {
 public:
  explicit Step2bSegments(Mesh3d& mesh) : MidpointLevel(mesh) {}

  /// Every subsegment, tested in full.
  bool scan(refine::RunControl& run) {
    return scan_subsegments(mesh_, run, [&](const Sub& sub) { offer(sub); });
  }

  bool is_unacceptable(const Element& e) {
    return mesh_.chains().alive(e.sub) && step2b_segment_unacceptable(mesh_, e.sub, scratch_);
  }

  /// After inserting m (by either level): the new subsegments (at m) and the spindles a
  /// split end segment changed are tested in full; every other subsegment can only have
  /// become unacceptable through m, a new Delaunay neighbour of the ends of its spindle,
  /// so it is tested against m alone.
  void on_insert(VertexIndex m) {
    mesh_.neighbours(m, near_);
    const SegmentChains& chains = mesh_.chains();
    chains.for_each_incident_sub(m, [&](const Sub& s) { offer(s); });
    // A split end segment at q0 changes the spindle of every end segment at q0.
    chains.for_each_incident_sub(m, [&](const Sub& half) {
      for (VertexIndex q0 : {half.a, half.b}) {
        if (mesh_.is_input_point(q0)) chains.for_each_incident_sub(q0, [&](const Sub& s) { offer(s); });
      }
    });
    const CPoint3& pm = mesh_.point(m);
    for (VertexIndex v : near_) {
      const CPoint3& pv = mesh_.point(v);
      for_each_spindle_reaching(mesh_, v, [&](const Sub& s) {
        if (closer_than(pv, pm, mesh_.point(s.a), mesh_.point(s.b)) &&
            (is_lfs_witness(mesh_, m, s) || is_1fs_witness(mesh_, m, s))) {
          queue_.push(s);
        }
      });
    }
  }

 private:
  void offer(const Sub& s) {
    if (mesh_.chains().alive(s) && step2b_segment_unacceptable(mesh_, s, scratch_)) queue_.push(s);
  }

  std::vector<VertexIndex> scratch_, near_;
};

}  // namespace

void step2b(StepContext& ctx) {
  Step2bTriangles triangles(*ctx.mesh, ctx.step2b, ctx.result.unsafe_triangles);
  Step2bSegments segments(*ctx.mesh);
  refine::refine(ctx.run, triangles, segments);  // triangles first
}

}  // namespace delfs::refine3d
