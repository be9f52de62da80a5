// SPDX-License-Identifier: GPL-3.0-or-later
// The optional CGAL header of an installed delfs (delfs/cgal_sizing.h) used as a CGAL
// Mesh_3 user would: with CGAL's own kernel points. Exit 0 when the functor gives
// factor * h, 1 otherwise. Built and run by the test `package_consumer`.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <delfs/cgal_sizing.h>

#include <cstdio>
#include <vector>

int main() {
  using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  // A tetrahedron with sizes 1, 2, 3, 4 at its corners: h is linear inside it.
  const delfs::SizingField field = delfs::SizingField::from_vertices(
      3, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {1, 2, 3, 4}, 0.5);
  const delfs::CgalSizingField size(field, delfs::kCgalFacetSizePerH);
  const double at = size(Point(0.25, 0.25, 0.25), 3, 0);
  const double expected = delfs::kCgalFacetSizePerH * field.h(0.25, 0.25, 0.25);
  const bool ok = at == expected && at > 0;
  std::printf("%s: cgal_sizing.h gives facet_size %.6g at the centroid (h %.6g)\n",
              ok ? "ok" : "FAILED", at, field.h(0.25, 0.25, 0.25));
  return ok ? 0 : 1;
}
