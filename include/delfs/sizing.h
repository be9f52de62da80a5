// SPDX-License-Identifier: GPL-3.0-or-later
/// \file sizing.h
/// A mesh sizing function derived from an lfs estimate, for meshers (TetGen's .mtr,
/// gmsh's background mesh) and for ParaView.
///
/// Definition (README, "Sizing function"). Let G be the graph of the final mesh: the edges
/// of its Delaunay triangles (2D) or tetrahedra (3D), together with every subsegment and
/// every face-triangle edge (so that G is defined even when the Delaunay mesh is flat).
/// 1. The local spacing s(v) at every final vertex v:
///    - 2D: the distance from v to its nearest neighbour in G (for an input point q0 this
///      is N(q0), the estimate of Theorems 1-3);
///    - 3D: for a vertex on an input segment (inside one, or an input point that ends one)
///      the length of its shortest incident subsegment (what Theorems 4-5 bound); for any
///      other vertex its nearest-neighbour distance in G.
/// 2. The sizing h(v) = min over all vertices u of s(u) + g d(u, v), with d the
///    shortest-path distance in G (edge weight = Euclidean length) and g > 0 the
///    gradation: the largest function that is at most s and g-Lipschitz along G.
/// Values are distances in model units, never squared.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/plc.h"

namespace delfs {

/// Gradation g of the sizing function when none is given.
inline constexpr double kDefaultGradation = 0.5;

/// The local spacing and the sizing of one result, computed from one graph.
struct SizingField {
  std::vector<double> spacing;  ///< s(v), index = vertex index
  std::vector<double> sizing;   ///< h(v), index = vertex index
};

/// s and h of a 2D result (one graph, where local_spacing_2d and sizing_2d build one
/// each). Precondition: gradation > 0.
SizingField sizing_field_2d(const Estimate2dResult& r, double gradation = kDefaultGradation);
/// s and h of a 3D result (keep_tetrahedra for the full graph).
SizingField sizing_field_3d(const Estimate3dResult& r, double gradation = kDefaultGradation);

/// s(v) for every final vertex of a 2D result (index = vertex index).
std::vector<double> local_spacing_2d(const Estimate2dResult& r);
/// s(v) for every final vertex of a 3D result. Uses r.tetrahedra when they were kept
/// (Estimate3dOptions::keep_tetrahedra); without them, nearest neighbours off the
/// segments are taken over the face triangles and subsegments only.
std::vector<double> local_spacing_3d(const Estimate3dResult& r);

/// h(v) for every final vertex of a 2D result. Precondition: gradation > 0.
std::vector<double> sizing_2d(const Estimate2dResult& r, double gradation = kDefaultGradation);
/// h(v) for every final vertex of a 3D result (keep_tetrahedra for the full graph).
std::vector<double> sizing_3d(const Estimate3dResult& r, double gradation = kDefaultGradation);

/// The g-Lipschitz extension of a sizing to a point x that is not a vertex:
/// min over vertices u of h(u) + g |u - x| (used for the bounding-box corners of the
/// TetGen and gmsh files). Linear in the number of vertices.
double sizing_at(const std::vector<Point3>& vertices, const std::vector<double>& h,
                 double gradation, const Point3& x);

}  // namespace delfs
