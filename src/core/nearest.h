// SPDX-License-Identifier: GPL-3.0-or-later
/// \file nearest.h
/// N(q0), the distance from an input point to its nearest vertex, for the 2D and 3D meshes
/// (their results, and Step 1a's split points): the nearest neighbour of a vertex is
/// always one of its Delaunay neighbours, so only those are looked at.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>

#include "core/predicates.h"
#include "core/segment_chains.h"  // VertexIndex, kNoVertex

namespace delfs {

/// A vertex's nearest neighbour: its squared distance and its index.
struct Nearest {
  double squared_distance = std::numeric_limits<double>::infinity();
  VertexIndex vertex = kNoVertex;
};

/// The nearest to vertex q of the vertices `for_each_neighbour(f)` lists (it calls f(p)
/// for each of q's Delaunay neighbours p); ties go to the smallest index.
template <class Mesh, class ForEachNeighbour>
Nearest nearest_neighbour(const Mesh& mesh, VertexIndex q, ForEachNeighbour&& for_each_neighbour) {
  Nearest best;
  const auto& at = mesh.point(q);
  for_each_neighbour([&](VertexIndex p) {
    const double d2 = CGAL::squared_distance(at, mesh.point(p));
    if (d2 < best.squared_distance || (d2 == best.squared_distance && p < best.vertex)) best = Nearest{d2, p};
  });
  return best;
}

/// N(q0) and the vertex attaining it for every input point (vertices [0, input_points)),
/// into a result's `input_points`, `nearest_distance` (not squared) and `nearest`.
/// `for_each_neighbour(q, f)` calls f(p) for each Delaunay neighbour p of q.
template <class Mesh, class Result, class ForEachNeighbour>
void export_nearest(const Mesh& mesh, std::size_t input_points, Result& out, ForEachNeighbour&& for_each_neighbour) {
  out.input_points = input_points;
  out.nearest_distance.assign(input_points, std::numeric_limits<double>::infinity());
  out.nearest.assign(input_points, kNoVertex);
  for (VertexIndex q = 0; q < input_points; ++q) {
    const Nearest n = nearest_neighbour(mesh, q, [&](auto&& f) { for_each_neighbour(q, f); });
    out.nearest_distance[q] = std::sqrt(n.squared_distance);
    out.nearest[q] = n.vertex;
  }
}

}  // namespace delfs
