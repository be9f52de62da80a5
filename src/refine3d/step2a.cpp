// SPDX-License-Identifier: GPL-3.0-or-later
// Step 2a (Section 5): split every subsegment into fourths (Lemma 8: then
// |s| <= lfs_1(s) / (2 sqrt 2)), or into halves, the variant the paper reports to
// terminate in practice with about half the output.
#include "refine3d/steps.h"

namespace delfs::refine3d {

void step2a(StepContext& ctx) {
  Mesh3d& mesh = ctx.mesh;
  const std::vector<Subsegment3> subs = mesh.subsegments();
  auto split = [&](const Sub& s) -> VertexIndex {
    if (!ctx.may_insert(0)) return kNoVertex;
    const VertexIndex m = mesh.insert_on_segment(s, midpoint3(mesh.point(s.a), mesh.point(s.b)));
    if (m == kNoVertex) {
      ctx.precision_stop("the midpoint of a subsegment of segment " +
                         std::to_string(s.segment.value + mesh.plc().first_id));
    } else {
      ctx.inserted(0);
    }
    return m;
  };
  for (const Subsegment3& s3 : subs) {
    const Sub s{s3.a, s3.b, s3.segment};
    const VertexIndex m = split(s);
    if (m == kNoVertex) return;
    if (ctx.options.step2a == Step2aSplit::kFourths) {
      if (split(Sub{s.a, m, s.segment}) == kNoVertex) return;
      if (split(Sub{m, s.b, s.segment}) == kNoVertex) return;
    }
  }
}

}  // namespace delfs::refine3d
