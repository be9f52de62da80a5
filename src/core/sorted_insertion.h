// SPDX-License-Identifier: GPL-3.0-or-later
/// \file sorted_insertion.h
/// Step 0's insertion of the input points, as CGAL's range insertion makes it
/// (Delaunay_triangulation_2 and _3 ::insert(first, last) of (point, index) pairs, CGAL
/// 5.5, sequential), but asking between points whether to go on, so that a cancel stops
/// even a large Step 0: the points are spatially sorted by index (CGAL's spatial_sort,
/// whose shuffle has a fixed seed), then inserted one by one, each located from the last
/// one inserted. The triangulation comes out as CGAL's range insertion builds it, vertex
/// for vertex and cell for cell.
#pragma once

#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <cstddef>
#include <numeric>
#include <vector>

namespace delfs {

/// Points inserted between two questions to `keep_going`: a few milliseconds of work.
inline constexpr std::size_t kPointsBetweenPolls = 1024;

/// Inserts every `points[i]` by `insert_one(point, i)` (the caller inserts it into its
/// triangulation with the hint of the point before, and sets its info to i), in
/// spatially sorted order; `SortTraits` is CGAL's Spatial_sort_traits_adapter_2 or _3 for
/// `Kernel` and a pointer property map, as the triangulation's range insertion uses.
/// `keep_going()` is asked before the first point and then every kPointsBetweenPolls
/// points; false stops the insertion there, and the result is false.
template <class SortTraits, class Kernel, class Point, class InsertOne, class KeepGoing>
bool insert_sorted(std::vector<Point>& points, InsertOne&& insert_one, KeepGoing&& keep_going) {
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  CGAL::spatial_sort(order.begin(), order.end(), SortTraits(CGAL::make_property_map(points), Kernel()));
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k % kPointsBetweenPolls == 0 && !keep_going()) return false;
    insert_one(points[order[k]], order[k]);
  }
  return true;
}

}  // namespace delfs
