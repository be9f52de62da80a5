// SPDX-License-Identifier: GPL-3.0-or-later
/// \file steps.h
/// Algorithm 4's steps (Section 5), one file each, listed once (kSteps) and run in that
/// order by estimate_3d.cpp, and the rules they decide with, exposed for unit tests. Each
/// step after Step 0 is one or two refinement levels (core/refinement.h) driven by the one
/// engine, `refine::refine`. Every rule is decided from labels and exact predicates on the
/// current mesh; every re-queue is local to the inserted vertex.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "delfs/estimate_3d.h"
#include "core/longest_first.h"
#include "core/refinement.h"
#include "core/run_steps.h"
#include "refine3d/mesh_3d.h"

namespace delfs::refine3d {

/// Step 2b's switch and counter, for tests: with `witness_reuse`, a dropped triangle
/// tested again is first tested at the vertex that made it unsafe
/// (FaceTriangleInfo::unsafe_at, step2b_still_unsafe_at); without it every test is a full
/// one (the mesh must be the same). `witness_hits` counts the tests the witness answered.
struct Step2bProbe {
  bool witness_reuse = true;
  std::size_t witness_hits = 0;
};

/// What a step needs from the driver: the input, the options, the result being built, the
/// run control shared by all steps, and the mesh, which Step 0 makes and every later step
/// refines (core/run_steps.h). The time limit counts from the end of Step 0 (docs/cli.md:
/// "seconds of refinement").
struct StepContext : refine::RunContext<Plc3, Estimate3dOptions, Estimate3dResult, Mesh3d> {
  using RunContext::RunContext;
  Step2bProbe step2b;  ///< for tests
};

// Witness tests (docs/ALGORITHMS.md §3), from labels only.
/// p lies on a point or segment disjoint from subsegment s itself.
bool is_1fs_witness(const Mesh3d& mesh, VertexIndex p, const Sub& s);
/// Some feature holding p is disjoint from s's input segment S.
bool is_lfs_witness(const Mesh3d& mesh, VertexIndex p, const Sub& s);

/// Offers every subsegment, segment by segment and along each, to `offer` (a level's
/// first scan), polling `run` before each: false when it says stop.
template <class Offer>
bool scan_subsegments(const Mesh3d& mesh, refine::RunControl& run, Offer&& offer) {
  bool going = true;
  for (std::uint32_t s = 0; going && s < mesh.plc().segments.size(); ++s) {
    mesh.chains().for_each_sub_of(SegmentId{s}, [&](const Sub& sub) {
      if (going) going = run.poll(mesh.vertex_count());
      if (going) offer(sub);
    });
  }
  return going;
}

/// Calls f(Sub) for every member of Spind(s): s, and for each input-point end q0 of s
/// every end subsegment at q0.
template <class F>
void for_each_in_spindle(const Mesh3d& mesh, const Sub& s, F&& f) {
  f(s);
  for (VertexIndex q0 : {s.a, s.b}) {
    if (!mesh.is_input_point(q0)) continue;
    for (SegmentId t : mesh.chains().segments_at(q0)) {
      const Sub e = mesh.chains().end_sub_at(q0, t);
      if (!(e == s)) f(e);
    }
  }
}

/// Calls f(Sub) for every subsegment s such that v is an end of a member of Spind(s):
/// the subsegments at v, and, for each of those that is an end segment at an input point
/// q0, every end subsegment at q0. These are the subsegments whose spindle rule can see a
/// new Delaunay neighbour of v. A subsegment may be reported more than once.
template <class F>
void for_each_spindle_reaching(const Mesh3d& mesh, VertexIndex v, F&& f) {
  mesh.chains().for_each_incident_sub(v, [&](const Sub& t) {
    f(t);
    for (VertexIndex q0 : {t.a, t.b}) {
      if (!mesh.is_input_point(q0)) continue;
      mesh.chains().for_each_incident_sub(q0, [&](const Sub& e) {
        if (!(e == t)) f(e);
      });
    }
  });
}

/// Does an end q of a member of Spind(s) have a Delaunay neighbour p with |q - p| < |s|
/// for which `witness(p)` holds? The shared shape of Step 1b's and Step 2b's segment rules.
template <class Witness>
bool spindle_sees_witness(const Mesh3d& mesh, const Sub& s, std::vector<VertexIndex>& scratch,
                          Witness&& witness) {
  const CPoint3& a = mesh.point(s.a);
  const CPoint3& b = mesh.point(s.b);
  bool found = false;
  for_each_in_spindle(mesh, s, [&](const Sub& member) {
    for (VertexIndex q : {member.a, member.b}) {
      if (found) return;
      mesh.neighbours(q, scratch);
      for (VertexIndex p : scratch) {
        if (closer_than(mesh.point(q), mesh.point(p), a, b) && witness(p)) {
          found = true;
          return;
        }
      }
    }
  });
  return found;
}

/// Is end segment s at least 1.5 times as long as another member of its spindle? The end
/// segments at an input point start with one length (Step 1a splits them all at N(q0)/3)
/// and the proofs of Lemmas 7 and 12 need them to keep it ("adjacent segments have the
/// same length"); a witness seen by one end segment and not by another (Step 2b's lfs
/// witnesses on faces) would split them apart. Since their lengths are that common length
/// over powers of two (up to rounding), 1.5 separates "equal" from "twice as long". See
/// docs/algorithm.md, "Notes on the algorithm" (casting.off).
bool longer_than_spindle(const Mesh3d& mesh, const Sub& s);

/// Step 1a's split point on the segment from input point q0 towards its other end `far`:
/// at distance N(q0)/3 from q0.
CPoint3 step1a_point(const CPoint3& q0, const CPoint3& far, double n_q0);

/// Step 1b: an end q of a segment in Spind(s) has a Delaunay neighbour p with
/// |q - p| < |s| that is a 1-fs witness for s.
bool step1b_unacceptable(const Mesh3d& mesh, const Sub& s, std::vector<VertexIndex>& scratch);

/// Step 2b, segments: an end q of a segment in Spind(s) has a Delaunay neighbour p with
/// |q - p| < |s| that is an lfs witness or a 1-fs witness for s. The paper states this
/// rule with the ends of s alone; we use the spindle as in Step 1b, so that the end
/// segments at an input point are split together and keep equal lengths, which the proof
/// of Lemma 12 relies on (docs/algorithm.md, "Notes on the algorithm").
bool step2b_segment_unacceptable(const Mesh3d& mesh, const Sub& s, std::vector<VertexIndex>& scratch);

/// Step 2b's memory of how far a vertex is from everything off one of its faces: per vertex
/// inside a face (its face) or inside a segment of at most two faces (each of them), a lower
/// bound on the squared distance to its nearest Delaunay neighbour not on that face
/// (`kUnknown` until a walk around the vertex sets it). An insertion only adds one
/// neighbour to a vertex, the new vertex m (every new Delaunay edge ends at m), so after
/// `inserted(m, neighbours of m)` every bound still holds. It decides nothing:
/// step2b_triangle_unacceptable skips a corner's walk only when no neighbour that far can be
/// within 2 R_t (interval arithmetic), which is the walk's own answer.
class OffFaceBounds {
 public:
  static constexpr double kUnknown = -1;
  /// Which of v's bounds is for face f: 0 or 1, or -1 when v keeps none for f (input
  /// points, and vertices of segments on more than two faces).
  static int slot(const Mesh3d& mesh, VertexIndex v, FaceId f);
  double get(VertexIndex v, int slot) const { return v < lower_.size() ? lower_[v][slot] : kUnknown; }
  void set(VertexIndex v, int slot, double squared_lower) {
    if (v >= lower_.size()) lower_.resize(v + 1, {kUnknown, kUnknown});
    lower_[v][slot] = squared_lower;
  }
  /// After inserting m, whose Delaunay neighbours are `neighbours`.
  void inserted(const Mesh3d& mesh, VertexIndex m, const std::vector<VertexIndex>& neighbours);

 private:
  std::vector<std::array<double, 2>> lower_;
};

/// Step 2b, triangles: a vertex q of t (in face f) has a Delaunay neighbour p not on f with
/// |p - q| < 2 R_t. With `bounds`, corners inside f whose bound rules every off-face
/// neighbour out are not walked around, and a full walk sets the corner's bound.
bool step2b_triangle_unacceptable(const Mesh3d& mesh, FaceId f, const std::array<VertexIndex, 3>& t,
                                  std::vector<VertexIndex>& scratch, OffFaceBounds* bounds = nullptr);

/// Where Step 2b would insert a point inside face f, as its safety test found it: the
/// point, its location in the 3D mesh, its conflict zone there (which the insertion
/// fills) and its place in the face's mesh. It goes from the test to the insertion as a
/// value (as CGAL's mesher levels pass a point and its zone), valid while the mesh does
/// not change.
struct FaceCandidate {
  CPoint3 point;
  Location3 where;
  ConflictZone zone;
  CPoint2 plane;
  FaceMesh::Spot spot;
};

/// Step 2b's safety rule for triangle t of face f with circumcentre c (3D): unsafe when c
/// falls outside the face or across a constraint (docs/ALGORITHMS.md §5.2), onto a vertex, or
/// when a vertex of its future conflict zone is an end q of a subsegment s of f with
/// |c - q| < |s|. `candidate` gets c and what the test found: when safe, where to insert
/// it (Mesh3d::insert_in_face); when unsafe by the last rule, `*witness` is that q (else
/// kNoVertex).
bool step2b_triangle_safe(const Mesh3d& mesh, FaceId f, FaceMesh::FaceHandle t, const CPoint3& c,
                          FaceCandidate& candidate, std::vector<VertexIndex>& scratch,
                          VertexIndex* witness = nullptr);

/// Is the circumcentre c of a triangle of face f still unsafe by the safety rule's last
/// reason, vertex q (its `witness`): q in c's conflict zone, with a subsegment s of f at q
/// and |c - q| < |s|? If so, step2b_triangle_safe would say unsafe too (it tests every
/// vertex of that zone, q among them, unless it stops earlier, unsafe for another reason).
bool step2b_still_unsafe_at(const Mesh3d& mesh, FaceId f, const CPoint3& c, VertexIndex q);

/// Step 0: makes ctx.mesh (the meshes of the input points); a face its rounded plane
/// would lose stops the run (a precision stop).
void step0(StepContext& ctx);
void step1a(StepContext& ctx);
void step1b(StepContext& ctx);
void step2a(StepContext& ctx);
void step2b(StepContext& ctx);

/// Algorithm 4's steps in the order they run (Section 5): the one list of them, which the
/// driver (Algorithm4, estimate_3d.cpp) and the tests run.
inline constexpr std::array<refine::Step<StepContext>, 5> kSteps = {{{"0", "Step 0", step0},
                                                                     {"1a", "Step 1a", step1a},
                                                                     {"1b", "Step 1b", step1b},
                                                                     {"2a", "Step 2a", step2a},
                                                                     {"2b", "Step 2b", step2b}}};

/// The midpoint of two points, rounded.
inline CPoint3 midpoint3(const CPoint3& a, const CPoint3& b) {
  return CPoint3((a.x() + b.x()) / 2, (a.y() + b.y()) / 2, (a.z() + b.z()) / 2);
}

/// The action of every subsegment level (Steps 1b, 2a, 2b): insert the midpoint of s
/// (kNoVertex when it rounds onto a vertex), and how a precision stop names it.
inline VertexIndex insert_midpoint(Mesh3d& mesh, const Sub& s) {
  return mesh.insert_on_segment(s, midpoint3(mesh.point(s.a), mesh.point(s.b)));
}
inline std::string describe_midpoint(const Mesh3d& mesh, const Sub& s) {
  return "the midpoint of a subsegment of segment " + std::to_string(s.segment.value + mesh.plc().first_id);
}

/// A longest-first subsegment level that splits at the midpoint, always safe (Steps 1b and
/// 2b): the queue half and the action; a step adds its rule and its re-queue.
class MidpointLevel : public LongestFirstLevel<Mesh3d> {
 public:
  using LongestFirstLevel::LongestFirstLevel;
  VertexIndex insert(const Element& e) { return insert_midpoint(mesh_, e.sub); }
  std::string describe(const Element& e) const { return describe_midpoint(mesh_, e.sub); }
};

}  // namespace delfs::refine3d
