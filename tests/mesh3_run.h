// SPDX-License-Identifier: GPL-3.0-or-later
/// \file mesh3_run.h
/// CGAL Mesh_3 on a polyhedral part with sharp features, sized by delfs or by a constant,
/// and the figures the test (tests/mesh3_test.cpp) and the comparison
/// (bench/mesh3_bench.cpp) look at. Header-only on purpose: each of the two programs is one
/// translation unit instantiating Mesh_3 once (it is slow to compile).
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_polyhedron_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/make_mesh_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "delfs/cgal_sizing.h"
#include "delfs/sizing.h"

namespace delfs_mesh3 {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Mesh_polyhedron_3<Kernel>::type;
using Domain = CGAL::Polyhedral_mesh_domain_with_features_3<Kernel>;
using Triangulation =
    CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation, Domain::Corner_index,
                                                     Domain::Curve_index>;
using Criteria = CGAL::Mesh_criteria_3<Triangulation>;

/// The part of an OFF file as a closed triangle mesh (polygons split into triangles), or
/// nothing when the file cannot be read as a closed surface.
inline std::optional<Polyhedron> read_closed_polyhedron(const std::string& off_path) {
  std::ifstream in(off_path);
  Polyhedron p;
  if (!(in >> p) || p.empty() || !CGAL::is_closed(p)) return std::nullopt;
  if (!CGAL::is_triangle_mesh(p)) CGAL::Polygon_mesh_processing::triangulate_faces(p);
  return p;
}

/// The domain of a closed part with its sharp edges (dihedral angle below CGAL's default
/// 60 degrees of turn) as the 1D features Mesh_3 protects.
inline std::unique_ptr<Domain> featured_domain(const Polyhedron& p) {
  auto domain = std::make_unique<Domain>(p);
  domain->detect_features();
  return domain;
}

/// What one Mesh_3 run gave.
struct Mesh3Figures {
  double seconds = 0;                ///< wall time of make_mesh_3
  std::size_t vertices = 0;          ///< vertices of the triangulation (all are the mesh's)
  std::size_t cells = 0;             ///< tetrahedra in the complex
  std::size_t facets = 0;            ///< boundary facets in the complex
  std::size_t protected_edges = 0;   ///< edges of the 1D complex (the protected features)
  double shortest_protected = 0;     ///< shortest protected edge, model units
  double longest_protected = 0;
  /// Protected edge length over the reference size at its midpoint (h for delfs's field,
  /// the constant otherwise): the smallest and largest ratio.
  double min_ratio = std::numeric_limits<double>::infinity();
  double max_ratio = 0;
};

/// make_mesh_3 with edge_size = size, facet_size = kCgalFacetSizePerH size and cell_size =
/// kCgalCellSizePerH size, where Size is a constant (double) or delfs::CgalSizingField;
/// facet angle 25 degrees, radius-edge ratio 3, no perturbation or exudation (CGAL's
/// optimisers move vertices and cost time; the comparison is about the sizes).
/// reference(x, y, z) is the size the protected edges are compared to.
template <class Size, class Reference>
Mesh3Figures run_mesh3(const Domain& domain, const Size& edge, const Size& facet,
                       const Size& cell, double facet_distance, const Reference& reference) {
  namespace p = CGAL::parameters;
  const Criteria criteria(p::edge_size = edge, p::facet_angle = 25, p::facet_size = facet,
                          p::facet_distance = facet_distance, p::cell_radius_edge_ratio = 3,
                          p::cell_size = cell);
  const auto start = std::chrono::steady_clock::now();
  const C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, p::no_perturb(), p::no_exude());
  Mesh3Figures f;
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Triangulation& tr = c3t3.triangulation();
  f.vertices = tr.number_of_vertices();
  f.cells = c3t3.number_of_cells_in_complex();
  f.facets = c3t3.number_of_facets_in_complex();
  f.shortest_protected = std::numeric_limits<double>::infinity();
  for (auto e = c3t3.edges_in_complex_begin(); e != c3t3.edges_in_complex_end(); ++e) {
    const auto a = tr.point(e->first, e->second).point();
    const auto b = tr.point(e->first, e->third).point();
    const double length = std::sqrt(CGAL::squared_distance(a, b));
    const double size = reference((a.x() + b.x()) / 2, (a.y() + b.y()) / 2, (a.z() + b.z()) / 2);
    ++f.protected_edges;
    f.shortest_protected = std::min(f.shortest_protected, length);
    f.longest_protected = std::max(f.longest_protected, length);
    f.min_ratio = std::min(f.min_ratio, length / size);
    f.max_ratio = std::max(f.max_ratio, length / size);
  }
  return f;
}

/// Mesh_3 sized by delfs's field.
inline Mesh3Figures run_mesh3_delfs(const Domain& domain, const delfs::SizingField& field,
                                    double facet_distance) {
  const delfs::CgalSizingField edge(field);
  const delfs::CgalSizingField facet(field, delfs::kCgalFacetSizePerH);
  const delfs::CgalSizingField cell(field, delfs::kCgalCellSizePerH);
  return run_mesh3(domain, edge, facet, cell, facet_distance,
                   [&field](double x, double y, double z) { return field.h(x, y, z); });
}

/// Mesh_3 with one constant size h everywhere.
inline Mesh3Figures run_mesh3_constant(const Domain& domain, double h, double facet_distance) {
  return run_mesh3(domain, h, delfs::kCgalFacetSizePerH * h, delfs::kCgalCellSizePerH * h,
                   facet_distance, [h](double, double, double) { return h; });
}

}  // namespace delfs_mesh3
