// SPDX-License-Identifier: GPL-3.0-or-later
/// \file cgal_sizing.h
/// delfs's size h as a sizing field of CGAL's 3D mesh generator (Mesh_3): a model of CGAL's
/// concept MeshDomainField_3, for `make_mesh_3`'s criteria `edge_size`, `facet_size` and
/// `cell_size`.
///
/// This is the ONE public header of delfs that includes CGAL, and it is optional: no other
/// header includes it (delfs.h does not), so programs that do not mesh with CGAL need no
/// CGAL headers. A program that includes it finds CGAL itself (`find_package(CGAL)`, link
/// `CGAL::CGAL`), as it does to call `make_mesh_3` anyway.
///
/// Usage (docs/meshers.md, "Meshing with CGAL Mesh_3"):
/// \code
///   delfs::Estimate3dOptions eo;  eo.keep_tetrahedra = true;  // h over the full graph
///   auto r = delfs::estimate_3d(plc, eo);
///   const delfs::SizingField field = delfs::SizingField::from_3d(*r);  // must outlive meshing
///   namespace p = CGAL::parameters;
///   CGAL::Mesh_criteria_3<Tr> criteria(
///       p::edge_size = delfs::CgalSizingField(field),
///       p::facet_size = delfs::CgalSizingField(field, delfs::kCgalFacetSizePerH),
///       p::cell_size = delfs::CgalSizingField(field, delfs::kCgalCellSizePerH),
///       p::facet_angle = 25, p::facet_distance = ..., p::cell_radius_edge_ratio = 3);
/// \endcode
///
/// What the criteria mean (CGAL's manual, Mesh_criteria_3): `edge_size` bounds the distance
/// between consecutive protecting-ball centres on a sharp feature, that is the length of the
/// feature's edges, so h itself; `facet_size` bounds the radius of a boundary facet's surface
/// Delaunay ball and `cell_size` a tetrahedron's circumradius. For a facet or a tetrahedron
/// whose edges are h long, those radii are h/sqrt(3) (equilateral triangle) and
/// h sqrt(3/8) (regular tetrahedron): the factors below.
///
/// Thread safety: operator() is const and only calls SizingField::h, which is thread-safe,
/// so the functor may be used with `CGAL::Parallel_tag` (TBB) meshing.
#pragma once

#include <CGAL/number_utils.h>

#include "delfs/sizing.h"

namespace delfs {

/// `facet_size` per unit of h: the circumradius of an equilateral triangle of side 1.
inline constexpr double kCgalFacetSizePerH = 0.57735026918962576;  // 1/sqrt(3)
/// `cell_size` per unit of h: the circumradius of a regular tetrahedron of edge 1.
inline constexpr double kCgalCellSizePerH = 0.61237243569579452;  // sqrt(3/8)

/// factor * h(p) at any point p, for Mesh_3's criteria. Cheap to copy (CGAL copies it into
/// each criterion): it refers to the SizingField, which the caller keeps alive for as long
/// as the criteria are used. The dimension and index CGAL passes (the feature holding p)
/// are not used: h already depends on the part's features through the estimate.
class CgalSizingField {
 public:
  /// Preconditions: field is a 3D field (SizingField::from_3d or from_vertices(3, ...));
  /// factor > 0.
  explicit CgalSizingField(const SizingField& field, double factor = 1.0)
      : field_(&field), factor_(factor) {}

  /// factor * h(p), model units (> 0: h >= the smallest vertex size, which is positive).
  /// Point is the triangulation's bare point (any CGAL kernel's Point_3); the result
  /// converts to the kernel's FT.
  template <class Point, class Index>
  double operator()(const Point& p, int /*dimension*/, const Index& /*index*/) const {
    return factor_ * field_->h(CGAL::to_double(p.x()), CGAL::to_double(p.y()),
                               CGAL::to_double(p.z()));
  }

  const SizingField& field() const { return *field_; }
  double factor() const { return factor_; }

 private:
  const SizingField* field_;
  double factor_;
};

}  // namespace delfs
