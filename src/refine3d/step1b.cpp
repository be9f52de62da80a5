// SPDX-License-Identifier: GPL-3.0-or-later
// Step 1b (Section 5): estimate fs_1 on all segments. Longest first; s is unacceptable
// when an end q of a segment in Spind(s) has a Delaunay neighbour p with |q - p| < |s|
// that is a 1-fs witness for s (the paper writes "witness for q"; it means s), or (ours)
// when s is an end segment at least 1.5 times as long as another end segment at its input
// point (longer_than_spindle: they start equal and the proofs need them equal). Split at
// the midpoint. Lemma 6: |s| >= fs_1(s)/4 throughout; Lemma 7: |s| <= sqrt(2) fs_1(s) after.
#include <string>
#include <vector>

#include "refine3d/steps.h"

namespace delfs::refine3d {

bool step1b_unacceptable(const Mesh3d& mesh, const Sub& s, std::vector<VertexIndex>& scratch) {
  return longer_than_spindle(mesh, s) ||
         spindle_sees_witness(mesh, s, scratch, [&](VertexIndex p) { return is_1fs_witness(mesh, p, s); });
}

namespace {

/// Step 1b as a level: subsegments, longest first; every split is safe (no veto).
class Step1bLevel : public MidpointLevel {
 public:
  explicit Step1bLevel(Mesh3d& mesh) : MidpointLevel(mesh), chains_(mesh.chains()) {}

  /// Every subsegment after Step 1a, tested in full.
  bool scan(refine::RunControl& run) {
    return scan_subsegments(mesh_, run, [&](const Sub& sub) { offer_full(sub); });
  }

  bool is_unacceptable(const Element& e) {
    return chains_.alive(e.sub) && step1b_unacceptable(mesh_, e.sub, scratch_);
  }
  /// After an insertion only three things change: the two new halves (tested in full),
  /// the spindles of the end segments at an input point whose end segment was split
  /// (tested in full), and the neighbours of the new vertex m, which gained m and nothing
  /// else. For those, m is the only new candidate p, so the test is against m alone.
  void after_insertion(const Element& e, VertexIndex m) {
    offer_full(Sub{e.sub.a, m, e.sub.segment});
    offer_full(Sub{m, e.sub.b, e.sub.segment});
    for (VertexIndex q0 : {e.sub.a, e.sub.b}) {
      if (mesh_.is_input_point(q0)) chains_.for_each_incident_sub(q0, [&](const Sub& s) { offer_full(s); });
    }
    mesh_.neighbours(m, near_);
    const CPoint3& pm = mesh_.point(m);
    for (VertexIndex v : near_) {
      const CPoint3& pv = mesh_.point(v);
      for_each_spindle_reaching(mesh_, v, [&](const Sub& s) {
        if (closer_than(pv, pm, mesh_.point(s.a), mesh_.point(s.b)) && is_1fs_witness(mesh_, m, s)) {
          queue_.push(s);
        }
      });
    }
  }

 private:
  void offer_full(const Sub& s) {
    if (chains_.alive(s) && step1b_unacceptable(mesh_, s, scratch_)) queue_.push(s);
  }

  const SegmentChains& chains_;
  std::vector<VertexIndex> scratch_, near_;
};

}  // namespace

void step1b(StepContext& ctx) {
  Step1bLevel level(*ctx.mesh);
  refine::refine(ctx.run, level);
}

}  // namespace delfs::refine3d
