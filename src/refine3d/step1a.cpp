// SPDX-License-Identifier: GPL-3.0-or-later
// Step 1a (Section 5): split every segment at each input point q0 at distance N(q0)/3
// from q0, with every N(q0) taken from the Step 0 mesh before anything is inserted. After
// it, N(q0) = lfs_0(q0)/3, adjacent segments cannot encroach each other, and end segments
// of different input points are at least as far apart as they are long.
#include <cmath>
#include <string>
#include <vector>

#include "core/nearest.h"
#include "refine3d/steps.h"

namespace delfs::refine3d {

CPoint3 step1a_point(const CPoint3& q0, const CPoint3& far, double n_q0) {
  const double dx = far.x() - q0.x(), dy = far.y() - q0.y(), dz = far.z() - q0.z();
  const double t = (n_q0 / 3) / std::sqrt(dx * dx + dy * dy + dz * dz);
  return CPoint3(q0.x() + t * dx, q0.y() + t * dy, q0.z() + t * dz);
}

namespace {

/// Step 1a as a level: its splits are all known before the first insertion (one per end of
/// every segment, at N(q0)/3), so its queue is that list, in input-point order.
class Step1aLevel {
 public:
  struct Element {
    VertexIndex q0;
    SegmentId segment;
  };

  explicit Step1aLevel(Mesh3d& mesh) : mesh_(mesh), n_(mesh.plc().points.size()) {}

  /// N(q0) for every input point from the Step 0 mesh, all before anything is inserted;
  /// then one split for each segment at each of its input points.
  bool scan(refine::RunControl& run) {
    std::vector<VertexIndex> nb;
    for (VertexIndex q = 0; q < n_.size(); ++q) {
      if (!run.poll(mesh_.vertex_count())) return false;
      mesh_.neighbours(q, nb);
      n_[q] = std::sqrt(nearest_neighbour(mesh_, q, [&](auto&& f) {
                          for (VertexIndex p : nb) f(p);
                        }).squared_distance);
      for (SegmentId s : mesh_.chains().segments_at(q)) splits_.push_back(Element{q, s});
    }
    return true;
  }

  bool empty() const { return next_ == splits_.size(); }
  std::size_t queued() const { return splits_.size() - next_; }
  std::size_t vertex_count() const { return mesh_.vertex_count(); }
  Element pop() { return splits_[next_++]; }
  // Every end segment is split once (no re-test: is_unacceptable's default, true), and
  // every split is safe (no veto).
  VertexIndex insert(const Element& e) {
    const Segment& seg = mesh_.plc().segments[e.segment.value];
    const VertexIndex far = seg.a.value == e.q0 ? seg.b.value : seg.a.value;
    const Sub end = mesh_.chains().end_sub_at(e.q0, e.segment);
    return mesh_.insert_on_segment(end, step1a_point(mesh_.point(e.q0), mesh_.point(far), n_[e.q0]));
  }
  std::string describe(const Element& e) const {
    return "a Step 1a split point of segment " + std::to_string(e.segment.value + mesh_.plc().first_id);
  }
  // The split points are fixed in advance: an insertion queues nothing (no after_insertion).

 private:
  Mesh3d& mesh_;
  std::vector<double> n_;
  std::vector<Element> splits_;
  std::size_t next_ = 0;
};

}  // namespace

void step1a(StepContext& ctx) {
  Step1aLevel level(*ctx.mesh);
  refine::refine(ctx.run, level);
}

}  // namespace delfs::refine3d
