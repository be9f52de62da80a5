// SPDX-License-Identifier: GPL-3.0-or-later
#include "delfs/check.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "core/predicates.h"

namespace delfs {

bool CheckReport2d::all_hold() const {
  for (const BoundCheck& b : bounds) {
    if (!b.holds) return false;
  }
  return true;
}

std::vector<double> nearest_neighbour_distances(const std::vector<Point2>& vertices,
                                                std::size_t count) {
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, Kernel>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb>;
  using Dt = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
  std::vector<std::pair<CPoint2, std::size_t>> batch;
  batch.reserve(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) batch.emplace_back(to_cgal(vertices[i]), i);
  Dt dt(batch.begin(), batch.end());
  std::vector<Dt::Vertex_handle> handle(vertices.size());
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    handle[v->info()] = v;
  }
  std::vector<double> out(count, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < count && i < vertices.size(); ++i) {
    if (handle[i] == Dt::Vertex_handle()) {  // a repeated point: distance 0
      out[i] = 0;
      continue;
    }
    auto c = dt.incident_vertices(handle[i]), done = c;
    if (c == nullptr) continue;
    double best = std::numeric_limits<double>::infinity();
    do {
      if (!dt.is_infinite(c)) best = std::min(best, CGAL::squared_distance(c->point(), handle[i]->point()));
    } while (++c != done);
    out[i] = std::sqrt(best);
  }
  return out;
}

namespace {

void record(BoundCheck& b, double estimate, double reference, std::int64_t item) {
  const double ratio = estimate / reference;
  const bool worse = b.worst_item < 0 || (b.is_lower ? ratio < b.worst_ratio : ratio > b.worst_ratio);
  if (worse) {
    b.worst_ratio = ratio;
    b.worst_item = item;
    b.worst_estimate = estimate;
    b.worst_reference = reference;
  }
  const bool ok = b.is_lower ? ratio >= b.bound * (1 - kCheckSlack) : ratio <= b.bound * (1 + kCheckSlack);
  if (!ok) b.holds = false;
}

}  // namespace

CheckReport2d check_2d(const Plc2& plc, const std::vector<Point2>& vertices) {
  CheckReport2d report;
  report.points = plc.points.size();
  report.estimates = nearest_neighbour_distances(vertices, plc.points.size());
  Oracle oracle(plc);
  report.lfs.resize(plc.points.size());
  BoundCheck lower{"N(q0) >= lfs(q0)/2", 0.5, true};
  BoundCheck upper{"N(q0) <= sqrt(2) lfs(q0)", std::numbers::sqrt2, false};
  for (std::uint32_t i = 0; i < plc.points.size(); ++i) {
    report.lfs[i] = oracle.lfs_at_point(PointId{i}).value;
    const std::int64_t item = static_cast<std::int64_t>(i) + plc.first_id;
    record(lower, report.estimates[i], report.lfs[i], item);
    record(upper, report.estimates[i], report.lfs[i], item);
  }
  report.bounds = {lower, upper};
  return report;
}

}  // namespace delfs
