// SPDX-License-Identifier: GPL-3.0-or-later
/// \file predicates.h
/// The one place where geometric decisions are made. Everything here is exact on the
/// double coordinates it is given (CGAL's filtered exact predicates, or an interval
/// filter or a certified floating-point one with an exact fallback: rationals, or CGAL::Mpzf
/// for sums and products of doubles). Code elsewhere never branches on comparing
/// two computed doubles when one of these answers the question.
#pragma once

#include <cmath>
#include <limits>
#include <utility>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/number_type_config.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Mpzf.h>

#include "delfs/plc.h"

namespace delfs {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CPoint2 = Kernel::Point_2;
using CPoint3 = Kernel::Point_3;

inline CPoint2 to_cgal(const Point2& p) { return {p.x, p.y}; }
inline CPoint3 to_cgal(const Point3& p) { return {p.x, p.y, p.z}; }
inline Point3 from_cgal(const CPoint3& p) { return {p.x(), p.y(), p.z()}; }

/// True when p lies strictly inside the diametral disk of segment ab (2D).
/// docs/ALGORITHMS.md §5.4: the boundary never counts, in every algorithm, consistently.
inline bool in_diametral_disk(const CPoint2& a, const CPoint2& b, const CPoint2& p) {
  // p is inside iff (p - a).(p - b) < 0. A certified floating-point filter first: each
  // difference is rounded once (relative error u = 2^-53), each product once more, the
  // sum once more, so the computed value is within 4u S (+ O(u^2)) of the exact one, S the
  // sum of the products' magnitudes; 1e-15 S (about 9u S) is a safe margin. Only when the
  // value is within it (or S is so small that underflow could spoil the bound) does CGAL's
  // exact predicate decide. This is the refinement's most frequent test (BENCHMARKS.md).
  const double ux = p.x() - a.x(), uy = p.y() - a.y(), vx = p.x() - b.x(), vy = p.y() - b.y();
  const double d = ux * vx + uy * vy;
  const double size = std::abs(ux * vx) + std::abs(uy * vy);
  if (size > 1e-280) {
    if (d < -1e-15 * size) return true;
    if (d > 1e-15 * size) return false;
  }
  return Kernel::Side_of_bounded_circle_2()(a, b, p) == CGAL::ON_BOUNDED_SIDE;
}

/// True when p lies strictly inside the diametral ball of segment ab (3D).
inline bool in_diametral_ball(const CPoint3& a, const CPoint3& b, const CPoint3& p) {
  // The same certified filter as in_diametral_disk, with three products (error 5u S).
  const double ux = p.x() - a.x(), uy = p.y() - a.y(), uz = p.z() - a.z();
  const double vx = p.x() - b.x(), vy = p.y() - b.y(), vz = p.z() - b.z();
  const double d = ux * vx + uy * vy + uz * vz;
  const double size = std::abs(ux * vx) + std::abs(uy * vy) + std::abs(uz * vz);
  if (size > 1e-280) {
    if (d < -1e-15 * size) return true;
    if (d > 1e-15 * size) return false;
  }
  return Kernel::Side_of_bounded_sphere_3()(a, b, p) == CGAL::ON_BOUNDED_SIDE;
}

namespace detail {

template <class NT>
NT squared_length_as(const CPoint2& a, const CPoint2& b) {
  NT dx = NT(b.x()) - NT(a.x()), dy = NT(b.y()) - NT(a.y());
  return dx * dx + dy * dy;
}
template <class NT>
NT squared_length_as(const CPoint3& a, const CPoint3& b) {
  NT dx = NT(b.x()) - NT(a.x()), dy = NT(b.y()) - NT(a.y()), dz = NT(b.z()) - NT(a.z());
  return dx * dx + dy * dy + dz * dz;
}

/// |p - q| < |a - b|, exactly (CPoint2 or CPoint3). A certified floating-point filter
/// first: each squared length is a sum of positive terms, each rounded at most four times
/// (difference, square, up to two additions), so each is within 4u (u = 2^-53, 4u < 4.5e-16)
/// of its exact value, relatively; 1e-15 of their sum is a safe margin for the difference.
/// Lengths that are equal or within the margin (a subsegment and its equally long
/// neighbour, every few tests in Step 2b) are decided exactly with CGAL::Mpzf, exact for
/// sums and products of doubles and, unlike rationals, with no allocation for numbers this
/// short.
template <class P>
bool closer_than(const P& p, const P& q, const P& a, const P& b) {
  const double d1 = squared_length_as<double>(p, q), d2 = squared_length_as<double>(a, b);
  const double size = d1 + d2;
  if (size > 1e-280 && size < 1e300) {
    if (d1 < d2 - 1e-15 * size) return true;
    if (d1 > d2 + 1e-15 * size) return false;
  }
  return squared_length_as<CGAL::Mpzf>(p, q) < squared_length_as<CGAL::Mpzf>(a, b);
}

}  // namespace detail

/// |p - q| < |a - b|, exactly (2D).
inline bool closer_than(const CPoint2& p, const CPoint2& q, const CPoint2& a, const CPoint2& b) {
  return detail::closer_than(p, q, a, b);
}
/// |p - q| < |a - b|, exactly (3D).
inline bool closer_than(const CPoint3& p, const CPoint3& q, const CPoint3& a, const CPoint3& b) {
  return detail::closer_than(p, q, a, b);
}

/// Sign of |a - b|^2 - k^2 |c - d|^2, exactly, for a small exact factor k (k*k exact).
/// Used for "|s| is more than twice the shortest segment in Spind(s)" (Algorithm 3).
template <class P>
CGAL::Sign compare_length_to_scaled(const P& a, const P& b, double k, const P& c, const P& d) {
  {
    CGAL::Protect_FPU_rounding<true> guard;
    using I = CGAL::Interval_nt<false>;
    const I kk = I(k) * I(k);
    const I diff = detail::squared_length_as<I>(a, b) - kk * detail::squared_length_as<I>(c, d);
    if (diff.inf() > 0) return CGAL::POSITIVE;
    if (diff.sup() < 0) return CGAL::NEGATIVE;
  }
  using Q = CGAL::Exact_rational;
  const Q diff = detail::squared_length_as<Q>(a, b) -
                 Q(k) * Q(k) * detail::squared_length_as<Q>(c, d);
  return CGAL::sign(diff);
}

namespace detail {

/// (2R)^2 of triangle abc as a fraction: {|ab|^2 |bc|^2 |ca|^2, |(b - a) x (c - a)|^2}.
template <class NT>
std::pair<NT, NT> squared_circumdiameter_fraction(const CPoint3& a, const CPoint3& b, const CPoint3& c) {
  const NT ab2 = squared_length_as<NT>(a, b), bc2 = squared_length_as<NT>(b, c),
           ca2 = squared_length_as<NT>(c, a);
  const NT ux = NT(b.x()) - NT(a.x()), uy = NT(b.y()) - NT(a.y()), uz = NT(b.z()) - NT(a.z());
  const NT vx = NT(c.x()) - NT(a.x()), vy = NT(c.y()) - NT(a.y()), vz = NT(c.z()) - NT(a.z());
  const NT nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  return {ab2 * bc2 * ca2, nx * nx + ny * ny + nz * nz};
}

template <class NT>
CGAL::Sign circumdiameter_sign(const CPoint3& p, const CPoint3& q, const CPoint3& a,
                               const CPoint3& b, const CPoint3& c) {
  const NT d2 = squared_length_as<NT>(p, q);
  const auto [numerator, n2] = squared_circumdiameter_fraction<NT>(a, b, c);
  return CGAL::sign(numerator - d2 * n2);
}

}  // namespace detail

/// A lower bound on |p - q|^2, rigorous (interval arithmetic on the stored coordinates).
inline double squared_distance_lower_bound(const CPoint3& p, const CPoint3& q) {
  CGAL::Protect_FPU_rounding<true> guard;
  return detail::squared_length_as<CGAL::Interval_nt<false>>(p, q).inf();
}

/// An upper bound on (2 R_t)^2 for triangle t = abc, rigorous (interval arithmetic);
/// +infinity when the triangle may be degenerate. A point p with |p - q|^2 at least this
/// bound is not closer than the circumdiameter (closer_than_circumdiameter is false).
inline double squared_circumdiameter_upper_bound(const CPoint3& a, const CPoint3& b, const CPoint3& c) {
  CGAL::Protect_FPU_rounding<true> guard;
  const auto [numerator, n2] = detail::squared_circumdiameter_fraction<CGAL::Interval_nt<false>>(a, b, c);
  if (!(n2.inf() > 0)) return std::numeric_limits<double>::infinity();
  return (numerator / n2).sup();
}

/// |p - q| < 2 R_t for triangle t = abc in 3D (R_t its circumradius), exactly. A
/// collinear triangle has an infinite circumradius, so the answer is then true.
inline bool closer_than_circumdiameter(const CPoint3& p, const CPoint3& q, const CPoint3& a,
                                       const CPoint3& b, const CPoint3& c) {
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const CGAL::Sign s = [&] {
      try {
        return detail::circumdiameter_sign<CGAL::Interval_nt<false>>(p, q, a, b, c);
      } catch (const CGAL::Uncertain_conversion_exception&) {
        return CGAL::ZERO;
      }
    }();
    if (s != CGAL::ZERO) return s == CGAL::POSITIVE;
  }
  return detail::circumdiameter_sign<CGAL::Exact_rational>(p, q, a, b, c) == CGAL::POSITIVE;
}

}  // namespace delfs
