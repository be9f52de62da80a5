// SPDX-License-Identifier: GPL-3.0-or-later
// Step 2a (Section 5): split every subsegment into fourths (Lemma 8: then
// |s| <= lfs_1(s) / (2 sqrt 2)), or into halves, the variant the paper reports to
// terminate in practice with about half the output.
#include <deque>
#include <string>

#include "refine3d/steps.h"

namespace delfs::refine3d {

namespace {

/// Step 2a as a level: every subsegment after Step 1b, each split into halves and, for
/// fourths, its two halves split again right after it (in that order: first half first).
class Step2aLevel {
 public:
  struct Element {
    Sub sub;
    int splits;  ///< 2: split and split both halves again; 1: split once
  };

  Step2aLevel(Mesh3d& mesh, Step2aSplit split) : mesh_(mesh), depth_(split == Step2aSplit::kFourths ? 2 : 1) {}

  bool scan(refine::RunControl&) {
    for (const Subsegment3& s : mesh_.subsegments()) queue_.push_back(Element{Sub{s.a, s.b, s.segment}, depth_});
    return true;
  }

  bool empty() const { return queue_.empty(); }
  std::size_t queued() const { return queue_.size(); }
  std::size_t vertex_count() const { return mesh_.vertex_count(); }
  Element pop() {
    const Element e = queue_.front();
    queue_.pop_front();
    return e;
  }
  // Every subsegment is split (no re-test: is_unacceptable's default, true), and every
  // split is safe (no veto).
  VertexIndex insert(const Element& e) { return insert_midpoint(mesh_, e.sub); }
  std::string describe(const Element& e) const { return describe_midpoint(mesh_, e.sub); }
  void after_insertion(const Element& e, VertexIndex m) {
    if (e.splits < 2) return;
    queue_.push_front(Element{Sub{m, e.sub.b, e.sub.segment}, e.splits - 1});
    queue_.push_front(Element{Sub{e.sub.a, m, e.sub.segment}, e.splits - 1});
  }

 private:
  Mesh3d& mesh_;
  int depth_;
  std::deque<Element> queue_;
};

}  // namespace

void step2a(StepContext& ctx) {
  Step2aLevel level(*ctx.mesh, ctx.options.step2a);
  refine::refine(ctx.run, level);
}

}  // namespace delfs::refine3d
