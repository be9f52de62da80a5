// SPDX-License-Identifier: GPL-3.0-or-later
// CGAL Mesh_3 sized by delfs (include/delfs/cgal_sizing.h): make_mesh_3 run for real on a
// real CAD part with its sharp edges protected, and the protected edges checked against h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "delfs/cgal_sizing.h"
#include "delfs/error.h"
#include "delfs/estimate_3d.h"
#include "delfs/load.h"
#include "delfs/sizing.h"
#include "mesh3_run.h"
#include "test_data.h"

namespace {

using delfs_mesh3::Triangulation;

// The functor is what Mesh_3's criteria accept as a field (not as a constant).
static_assert(CGAL::Mesh_3::Is_mesh_domain_field_3<Triangulation, delfs::CgalSizingField>::value);

// joint.off (CGAL's CAD "joint", 221 vertices, sharp 90-degree edges; SOURCES.md), with
// its coplanar triangles merged: delfs's estimate takes seconds in Release (unmerged, the
// input triangulation's slivers set lfs and it takes minutes).
struct JointField {
  delfs::SizingField field;
  std::string path;
};

std::optional<JointField> joint_field() {
  const std::string path = delfs_test::data_dir() + "/3d/joint.off";
  delfs::ReadOptions ro;
  ro.merge_coplanar = true;
  const delfs::Result<delfs::Plc3> plc = delfs::load_plc3(path, ro);
  if (!plc) {
    ADD_FAILURE() << delfs::format_error(plc.error());
    return std::nullopt;
  }
  delfs::Estimate3dOptions eo;
  eo.keep_tetrahedra = true;  // h over the whole graph, as NAME.vtu's sizing
  const delfs::Result<delfs::Estimate3dResult> r = delfs::estimate_3d(*plc, eo);
  if (!r || r->status != delfs::RunStatus::kComplete) {
    ADD_FAILURE() << "the estimate of " << path << " did not complete";
    return std::nullopt;
  }
  // The smallest size 0.04 (1/40 of the bounding-box diagonal) keeps Mesh_3 to a second or
  // two (also under the sanitizers): without it, h goes down to 1e-4 at the part's thinnest
  // spots and Mesh_3 makes 200,000 vertices in over a minute (bench/mesh3_bench.cpp).
  delfs::SizeOptions so;
  so.hmin = 0.04;
  return JointField{delfs::SizingField::from_3d(*r, so), path};
}
// Points across and beyond the part's bounding box, queried first from four threads at
// once on a field never queried before (as Parallel_tag meshing would; the first queries
// build the point location), then serially: the same values, each factor * h.
void expect_thread_safe(const delfs::SizingField& field) {
  const delfs::CgalSizingField size(field, 0.5);
  std::vector<delfs_mesh3::Kernel::Point_3> points;
  for (int i = 0; i < 4000; ++i) {
    points.emplace_back(-0.6 + 1.2 * ((i * 37) % 101) / 100.0, -0.6 + 1.2 * ((i * 53) % 97) / 96.0,
                        -0.6 + 1.2 * ((i * 71) % 89) / 88.0);
  }
  const Triangulation::Vertex::Index index{};
  std::vector<double> parallel(points.size());
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < points.size(); i += 4) parallel[i] = size(points[i], 2, index);
    });
  }
  for (std::thread& t : threads) t.join();
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double serial = size(points[i], 3, index);
    const double expected = 0.5 * field.h(points[i].x(), points[i].y(), points[i].z());
    if (!(serial > 0) || serial != expected || parallel[i] != serial) ++wrong;
  }
  EXPECT_EQ(wrong, 0u) << "of " << points.size() << " queries";
}

TEST(CgalMesh3RealFile, ProtectedEdgesFollowDelfsSizeOnJoint) {
  DELFS_NEEDS_REAL_FILES();
  const std::optional<JointField> j = joint_field();
  ASSERT_TRUE(j.has_value());
  const delfs::SizingField& field = j->field;
  expect_thread_safe(field);
  const std::vector<double>& hv = field.vertex_sizing();
  const double h_min = *std::min_element(hv.begin(), hv.end());
  const double h_max = *std::max_element(hv.begin(), hv.end());

  const auto polyhedron = delfs_mesh3::read_closed_polyhedron(j->path);
  ASSERT_TRUE(polyhedron.has_value()) << j->path;
  const auto domain = delfs_mesh3::featured_domain(*polyhedron);
  // Facets within 1/100 of the bounding-box diagonal (1.57) of the part's surface.
  const double facet_distance = 1.5726 / 100;
  const delfs_mesh3::Mesh3Figures f = delfs_mesh3::run_mesh3_delfs(*domain, field, facet_distance);
  std::printf("joint: h in [%.4g, %.4g]; %zu vertices, %zu cells, %zu protected edges, "
              "lengths [%.4g, %.4g], length/h(mid) in [%.3f, %.3f], %.2f s\n",
              h_min, h_max, f.vertices, f.cells, f.protected_edges, f.shortest_protected,
              f.longest_protected, f.min_ratio, f.max_ratio, f.seconds);

  // The part's sharp edges are protected (the 1D complex is not empty) ...
  EXPECT_GT(f.protected_edges, 100u);
  // ... by edges about as long as the field asks. CGAL's edge_size bounds the distance
  // between consecutive protecting balls, but Mesh_3 5.5 samples the field only at the
  // curves' corners and at a few midpoints and interpolates linearly in between
  // (Protect_edges_sizing_field::insert_balls), so an edge may be longer than h at its
  // midpoint where h dips between samples, and shorter where h rises. Measured on this part
  // (Mesh_3 5.5.1, hmin 0.04): length / h(midpoint) in [0.227, 1.188] (with hmin 0.02, where
  // h varies more, [0.18, 1.69]).
  EXPECT_LE(f.max_ratio, 1.3);
  EXPECT_GE(f.min_ratio, 0.15);
  // A real volume mesh, neither a handful of tetrahedra nor a runaway refinement (measured:
  // 11,327 vertices, 54,822 tetrahedra).
  EXPECT_GT(f.cells, 5000u);
  EXPECT_LT(f.vertices, 50000u);
}

}  // namespace
