// SPDX-License-Identifier: GPL-3.0-or-later
/// \file sizing.h
/// Mesh sizes derived from an lfs estimate: the target size written for meshers (TetGen,
/// Triangle, gmsh; ParaView's "sizing"), and a query of it at any point (SizingField).
///
/// Definitions (docs/sizing.md, "Sizing function"). Let G be the graph of the final mesh: the edges
/// of its Delaunay triangles (2D) or tetrahedra (3D), together with every subsegment and
/// every face-triangle edge (so that G is defined even when the Delaunay mesh is flat).
/// 1. The local spacing s(v) at every final vertex v:
///    - 2D: the distance from v to its nearest neighbour in G (for an input point q0 this
///      is N(q0), the estimate of Theorems 1-3);
///    - 3D: for a vertex on an input segment (inside one, or an input point that ends one)
///      the length of its shortest incident subsegment (what Theorems 4-5 bound); for any
///      other vertex its nearest-neighbour distance in G.
/// 2. The estimated lfs E(v) = k s(v), k undoing the split that Step 2a makes after the
///    estimate of Step 1: k = 1 in 2D, 4 in 3D (Step 2a in fourths), 2 (in halves).
/// 3. The target t(v) = clamp(size_scale E(v), hmin, hmax), and the size
///    h(v) = min over all vertices u of t(u) + g d(u, v), with d the shortest-path distance
///    in G (edge weight = Euclidean length) and g > 0 the gradation: the largest function
///    that is at most t and g-Lipschitz along G. h stays within [hmin, hmax].
/// 4. Anywhere else: h interpolated linearly in the final triangle or tetrahedron holding
///    the point; outside the mesh, min over vertices u of h(u) + g |u - x|.
/// Values are distances in model units, never squared.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/plc.h"

namespace delfs {

/// Gradation g of the sizing function when none is given.
inline constexpr double kDefaultGradation = 0.5;
/// The target size as a multiple of the estimated lfs when none is given.
inline constexpr double kDefaultSizeScale = 0.5;

/// The knobs of the size (definition 3 above). hmin = 0 and hmax = 0 mean no bound.
struct SizeOptions {
  double size_scale = kDefaultSizeScale;  ///< > 0
  double hmin = 0;                        ///< >= 0, model units
  double hmax = 0;                        ///< >= 0 (0: none), model units; >= hmin when set
  double gradation = kDefaultGradation;   ///< > 0
};

/// The knobs' error, or an empty string when they are usable: one sentence naming the knob.
std::string size_options_error(const SizeOptions& o);

/// k of definition 2 for a 3D result (4 after Step 2a's fourths, 2 after its halves).
double estimate_factor_3d(const Estimate3dResult& r);

/// s and h at every final vertex of one result, computed from one graph.
struct VertexSizing {
  std::vector<double> spacing;  ///< s(v), index = vertex index
  std::vector<double> sizing;   ///< h(v), index = vertex index
};

/// s and h of a 2D result. Precondition: size_options_error(o) is empty.
VertexSizing vertex_sizing_2d(const Estimate2dResult& r, const SizeOptions& o = {});
/// s and h of a 3D result (keep_tetrahedra for the full graph).
VertexSizing vertex_sizing_3d(const Estimate3dResult& r, const SizeOptions& o = {});

/// s(v) for every final vertex of a 2D result (index = vertex index).
std::vector<double> local_spacing_2d(const Estimate2dResult& r);
/// s(v) for every final vertex of a 3D result. Uses r.tetrahedra when they were kept
/// (Estimate3dOptions::keep_tetrahedra); without them, nearest neighbours off the
/// segments are taken over the face triangles and subsegments only.
std::vector<double> local_spacing_3d(const Estimate3dResult& r);

/// The g-Lipschitz extension of a sizing to a point x that is not a vertex:
/// min over vertices u of h(u) + g |u - x| (used for the bounding-box corners of the
/// TetGen and gmsh files). Linear in the number of vertices.
double sizing_at(const std::vector<Point3>& vertices, const std::vector<double>& h,
                 double gradation, const Point3& x);

/// True when the input has a face and every input segment borders two faces or more (free
/// segments and the rim of an open surface do not). The mesher files of any other input
/// put it in a box (mesher_box_corners), since TetGen's -p and gmsh's volume need a closed
/// surface.
bool plc_encloses_volume(const Plc3& plc);
/// The box of the mesher files: the bounding box of the input points grown by a tenth of
/// its diagonal on every side (a flat input: z grown by a tenth of the grown x side). The
/// eight corners, x fastest: corner k has x = hi when bit 0 of k is set, y bit 1, z bit 2.
std::array<Point3, 8> mesher_box_corners(const Plc3& plc);
/// The six sides of that box as corner indices, counter-clockwise seen from outside.
inline constexpr std::array<std::array<int, 4>, 6> kMesherBoxSides = {
    {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}}};

/// What the 3D mesher files carry as background mesh (NAME.tetgen.b.*): points, h at
/// each, and tetrahedra covering the domain the mesher fills.
struct BackgroundMesh3 {
  std::vector<Point3> points;   ///< the final vertices, then the 8 box corners when boxed
  std::vector<double> sizing;   ///< h at every point (corners: sizing_at's extension)
  std::vector<std::array<std::uint32_t, 4>> tetrahedra;  ///< indices into points
  bool boxed = false;           ///< the input does not close a volume (plc_encloses_volume)
};
/// The background mesh of a 3D result: delfs's tetrahedra (r.tetrahedra, keep_tetrahedra)
/// for an input that closes a volume (they cover the hull of the input points, which holds
/// the domain); otherwise the Delaunay tetrahedra of the vertices and the box corners.
/// Precondition: sizing has one value per final vertex.
BackgroundMesh3 background_mesh_3d(const Plc3& plc, const Estimate3dResult& r,
                                   const std::vector<double>& sizing, double gradation);

/// The number of elements a quality mesher that follows h is expected to make: the sum,
/// over the background tetrahedra inside the domain, of volume / (h^3 / (6 sqrt 2)) (the
/// volume of the regular tetrahedron of edge h), h = the mean of the four corners' sizes.
/// Inside: not reached from the hull without crossing a side whose three corners lie on
/// one input face, by their labels (what TetGen's -p keeps); every tetrahedron when the
/// input is boxed. Where a Delaunay tetrahedron crosses a face (unsafe face triangles) the
/// fill can leak: the count is then low.
double expected_elements_3d(const Plc3& plc, const Estimate3dResult& r, const BackgroundMesh3& b);
/// The same from the knobs (computes the sizing; keep_tetrahedra).
double expected_elements_3d(const Plc3& plc, const Estimate3dResult& r, const SizeOptions& o = {});
/// Which of r.triangles lie inside the domain Triangle's -p meshes: not reached from the
/// hull across a subsegment, nor from a triangle holding a hole point (exact orientation
/// tests). One flag per triangle.
std::vector<char> domain_triangles_2d(const Plc2& plc, const Estimate2dResult& r);
/// 2D: the sum over the Delaunay triangles inside the domain (domain_triangles_2d) of
/// area / ((sqrt 3 / 4) h^2), h = the mean of the three corners' sizes.
double expected_elements_2d(const Plc2& plc, const Estimate2dResult& r,
                            const std::vector<double>& sizing);
double expected_elements_2d(const Plc2& plc, const Estimate2dResult& r, const SizeOptions& o = {});

/// h anywhere (definition 4): built once from a result and the knobs, then queried.
/// Queries are const and thread-safe: any number of threads may call h() at once. The
/// first query builds a point-location structure (a Delaunay triangulation of the final
/// vertices, the same mesh as the result's) and later ones reuse it. A query point with a
/// coordinate that is NaN or infinite gives NaN. When the vertices span no triangle (2D)
/// or tetrahedron (3D), the mesh is theirs of lower dimension (collinear vertices: the
/// segments between them; coplanar ones in 3D: their triangles in the plane): h is the
/// vertices' at the vertices, interpolated on that mesh, and the rule everywhere else.
/// Errors: bad arguments throw std::invalid_argument (one sentence); any call on a
/// moved-from field throws std::logic_error.
class SizingField {
 public:
  /// Throws std::invalid_argument when size_options_error(o) is not empty or the result
  /// has no vertex.
  static SizingField from_2d(const Estimate2dResult& r, const SizeOptions& o = {});
  static SizingField from_3d(const Estimate3dResult& r, const SizeOptions& o = {});
  /// From vertices and h already computed (e.g. read back from NAME.vtu); dimension 2
  /// ignores z. Throws std::invalid_argument unless dimension is 2 or 3, there is at least
  /// one vertex, one finite size >= 0 per vertex, finite coordinates and gradation > 0.
  static SizingField from_vertices(int dimension, std::vector<Point3> vertices,
                                   std::vector<double> sizing, double gradation);
  SizingField(SizingField&&) noexcept;
  SizingField& operator=(SizingField&&) noexcept;
  ~SizingField();

  int dimension() const;
  double gradation() const;
  const std::vector<Point3>& vertices() const;
  /// h(v) at every final vertex (what the files and NAME.vtu's "sizing" hold).
  const std::vector<double>& vertex_sizing() const;
  /// h at a point (2D: z ignored).
  double h(double x, double y, double z = 0) const;
  /// h at n points given as n x dimension() coordinates, row after row, into out (n values).
  /// Throws std::invalid_argument unless xyz.size() == out.size() * dimension().
  void h(std::span<const double> xyz, std::span<double> out) const;

 private:
  struct Impl;
  explicit SizingField(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace delfs
