// SPDX-License-Identifier: GPL-3.0-or-later
/// \file same_result.h
/// Field-by-field comparison of two results of one run (2D or 3D): the same vertices
/// (points and labels), subsegments and N(q0), bit for bit. For tests that produce one
/// result two ways (finish() and finish_and_release()).
#pragma once

#include <gtest/gtest.h>

#include <cstddef>


namespace delfs::testing {

template <class Result>
void expect_same_result(const Result& a, const Result& b) {
  EXPECT_EQ(a.status, b.status);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    ASSERT_EQ(a.vertices[i].p.x, b.vertices[i].p.x) << "vertex " << i;
    ASSERT_EQ(a.vertices[i].p.y, b.vertices[i].p.y) << "vertex " << i;
    if constexpr (requires { a.vertices[i].p.z; }) {
      ASSERT_EQ(a.vertices[i].p.z, b.vertices[i].p.z) << "vertex " << i;
    }
    ASSERT_EQ(a.vertices[i].kind, b.vertices[i].kind) << "vertex " << i;
    ASSERT_EQ(a.vertices[i].feature, b.vertices[i].feature) << "vertex " << i;
  }
  ASSERT_EQ(a.subsegments.size(), b.subsegments.size());
  for (std::size_t i = 0; i < a.subsegments.size(); ++i) {
    ASSERT_EQ(a.subsegments[i].a, b.subsegments[i].a) << "subsegment " << i;
    ASSERT_EQ(a.subsegments[i].b, b.subsegments[i].b) << "subsegment " << i;
    ASSERT_EQ(a.subsegments[i].segment, b.subsegments[i].segment) << "subsegment " << i;
  }
  EXPECT_EQ(a.input_points, b.input_points);
  EXPECT_EQ(a.nearest_distance, b.nearest_distance);
  EXPECT_EQ(a.nearest, b.nearest);
  EXPECT_EQ(a.steps.size(), b.steps.size());
}

}  // namespace delfs::testing
