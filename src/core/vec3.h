// SPDX-License-Identifier: GPL-3.0-or-later
/// \file vec3.h
/// Private: the small vector algebra on Point3 (as a point or a vector) that constructions,
/// the oracle, the checks and the writers share. Floating point, for constructed values
/// and measured distances only: every geometric decision goes through predicates.h.
/// Named functions, not operators, so that nothing clashes with CGAL's.
#pragma once

#include <cmath>

#include "delfs/plc.h"

namespace delfs::vec3 {

inline Point3 sub(const Point3& u, const Point3& v) { return {u.x - v.x, u.y - v.y, u.z - v.z}; }
inline Point3 add(const Point3& u, const Point3& v) { return {u.x + v.x, u.y + v.y, u.z + v.z}; }
/// k u.
inline Point3 scale(double k, const Point3& u) { return {k * u.x, k * u.y, k * u.z}; }
/// a + t d.
inline Point3 along(const Point3& a, const Point3& d, double t) {
  return {a.x + t * d.x, a.y + t * d.y, a.z + t * d.z};
}
inline double dot(const Point3& u, const Point3& v) { return u.x * v.x + u.y * v.y + u.z * v.z; }
inline Point3 cross(const Point3& u, const Point3& v) {
  return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
}
inline double squared_norm(const Point3& u) { return dot(u, u); }
inline double norm(const Point3& u) { return std::sqrt(dot(u, u)); }
inline double squared_distance(const Point3& p, const Point3& q) { return squared_norm(sub(p, q)); }
inline double distance(const Point3& p, const Point3& q) { return norm(sub(p, q)); }
/// Coordinate `axis` (0, 1, 2) of p.
inline double coordinate(const Point3& p, int axis) { return axis == 0 ? p.x : axis == 1 ? p.y : p.z; }
/// u / |u|, or the zero vector when |u| is zero or not finite.
inline Point3 normalized(const Point3& u) {
  const double n = norm(u);
  if (!(n > 0) || !std::isfinite(n)) return {};
  return {u.x / n, u.y / n, u.z / n};
}

}  // namespace delfs::vec3
