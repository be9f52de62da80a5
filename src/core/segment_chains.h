// SPDX-License-Identifier: GPL-3.0-or-later
/// \file segment_chains.h
/// Every input segment as a chain of subsegments between consecutive mesh vertices, for
/// the 2D and the 3D meshes alike. Vertices are numbered by the mesh (input points first:
/// vertex i is input point i). A vertex inside a segment lies on that segment only (valid
/// PLC), so it has one predecessor and one successor; an input point has one end
/// subsegment per segment at it. All queries are O(1) (or O(degree) for an input point).
#pragma once

#include <cstdint>
#include <vector>

#include "core/assert.h"
#include "delfs/ids.h"
#include "delfs/plc.h"

namespace delfs {

using VertexIndex = std::uint32_t;
inline constexpr VertexIndex kNoVertex = 0xffffffffu;

/// A subsegment: vertex a nearer the input segment's first end.
struct Sub {
  VertexIndex a = kNoVertex, b = kNoVertex;
  SegmentId segment;
  bool operator==(const Sub&) const = default;
};

/// Is a vertex inside input segment `other` a 1-feature-size witness for subsegment s of
/// another segment (docs/ALGORITHMS.md §3)? Yes unless `other` is s's own segment or holds an
/// end of s; only an input-point end of s can lie on another segment (valid PLC), and
/// input points are the vertices numbered below `input_points`.
inline bool segment_point_is_1fs_witness(SegmentId other, const Segment& other_segment,
                                         const Sub& s, std::size_t input_points) {
  if (other == s.segment) return false;
  for (VertexIndex q : {s.a, s.b}) {
    if (q < input_points && (other_segment.a.value == q || other_segment.b.value == q)) return false;
  }
  return true;
}

class SegmentChains {
 public:
  SegmentChains(const std::vector<Segment>& segments, std::size_t point_count)
      : segments_(segments),
        point_segments_(point_count),
        first_(segments.size()),
        last_(segments.size()),
        prev_(point_count, kNoVertex),
        next_(point_count, kNoVertex),
        on_segment_(point_count, kNoSegment) {
    for (std::uint32_t s = 0; s < segments.size(); ++s) {
      point_segments_[segments[s].a.value].push_back(SegmentId{s});
      point_segments_[segments[s].b.value].push_back(SegmentId{s});
      first_[s] = segments[s].b.value;
      last_[s] = segments[s].a.value;
    }
  }

  std::size_t input_point_count() const { return point_segments_.size(); }
  bool is_input_point(VertexIndex v) const { return v < point_segments_.size(); }
  /// The input segments at input point q0.
  const std::vector<SegmentId>& segments_at(VertexIndex q0) const { return point_segments_[q0]; }
  const Segment& segment(SegmentId s) const { return segments_[s.value]; }

  /// Registers a new vertex that is not on any segment (3D: inside a face). Vertices must
  /// be registered in index order.
  void add_off_segment_vertex() {
    prev_.push_back(kNoVertex);
    next_.push_back(kNoVertex);
    on_segment_.push_back(kNoSegment);
  }

  /// The vertex after v along segment s (kNoVertex if v is not on s before its last end).
  VertexIndex successor(VertexIndex v, SegmentId s) const {
    if (v == segments_[s.value].a.value) return first_[s.value];
    if (v >= on_segment_.size() || on_segment_[v] != s.value) return kNoVertex;
    return next_[v];
  }

  /// Is s still a subsegment (its ends consecutive on its segment)?
  bool alive(const Sub& s) const { return s.a != kNoVertex && successor(s.a, s.segment) == s.b; }

  /// The subsegment of segment s that has input point q0 as an end.
  Sub end_sub_at(VertexIndex q0, SegmentId s) const {
    const Segment& seg = segments_[s.value];
    if (seg.a.value == q0) return Sub{q0, first_[s.value], s};
    DELFS_ASSERT(seg.b.value == q0);
    return Sub{last_[s.value], q0, s};
  }

  /// Records that new vertex m (the next index) splits alive subsegment s.
  void split(const Sub& s, VertexIndex m) {
    DELFS_ASSERT(m == prev_.size());
    prev_.push_back(s.a);
    next_.push_back(s.b);
    on_segment_.push_back(s.segment.value);
    const Segment& seg = segments_[s.segment.value];
    if (s.a == seg.a.value) first_[s.segment.value] = m; else next_[s.a] = m;
    if (s.b == seg.b.value) last_[s.segment.value] = m; else prev_[s.b] = m;
  }

  /// Calls f(Sub) for every subsegment with v as an end.
  template <class F>
  void for_each_incident_sub(VertexIndex v, F&& f) const {
    if (is_input_point(v)) {
      for (SegmentId s : point_segments_[v]) f(end_sub_at(v, s));
    } else if (on_segment_[v] != kNoSegment) {
      const SegmentId s{on_segment_[v]};
      f(Sub{prev_[v], v, s});
      f(Sub{v, next_[v], s});
    }
  }

  /// Calls f(Sub) for every subsegment of segment s, from its first end to its last.
  template <class F>
  void for_each_sub_of(SegmentId s, F&& f) const {
    VertexIndex v = segments_[s.value].a.value;
    while (v != segments_[s.value].b.value) {
      const VertexIndex w = successor(v, s);
      f(Sub{v, w, s});
      v = w;
    }
  }

  /// The segment a non-input vertex lies inside, or kNoSegment.
  std::uint32_t segment_of(VertexIndex v) const { return on_segment_[v]; }
  static constexpr std::uint32_t kNoSegment = 0xffffffffu;

 private:
  const std::vector<Segment>& segments_;
  std::vector<std::vector<SegmentId>> point_segments_;
  std::vector<VertexIndex> first_, last_;  // per segment: vertex after a / before b
  std::vector<VertexIndex> prev_, next_;   // per vertex, along its segment
  std::vector<std::uint32_t> on_segment_;  // per vertex: its segment, or kNoSegment
};

}  // namespace delfs
