// SPDX-License-Identifier: GPL-3.0-or-later
/// \file report.h
/// The thin-feature report (`delfs report`, and the summary after `delfs estimate`): where a
/// model is thin and why (docs/report.md, "The thin-spot report").
///
/// Ranked by lfs (the default, ThinRanking::kLfs): a thin spot is a wall or gap, a place
/// where two disjoint input features come close; its width is lfs there. Every item (2D:
/// input point; 3D: subsegment) is a candidate, and an item's lfs is an oracle query. The
/// theorems bound lfs from below by the estimate (2D: lfs(q0) >= N(q0)/sqrt(2), Theorems
/// 1-3; 3D: lfs(s) >= 3/5 |s|, Theorem 5), so the items are queried in increasing order of
/// that bound and the search stops when the bound passes the lfs of the `top`-th spot (times
/// the grouping factor): the unqueried items cannot be thinner. A partial result (a budget
/// stop) has no such bound and every item is queried. The queried items are grouped into
/// spots: each feature of an item's pair is lifted to the faces containing it (3D), else the
/// segments containing it, else itself, and two items whose lifted pairs share a pair of
/// features and whose lfs are within kThinGroupFactor of each other are one spot (union of
/// all such). A spot is described by its smallest lfs (the width), the lifted pair shared by
/// most of its items ("between face 12 and face 40") and the box of the points attaining
/// lfs on its items (its extent: "over 3 along x"). Spots whose features are facets of one
/// smooth curve or surface (kGentleDegrees) come after the walls and gaps; the smallest lfs
/// of all is always among the spots (ThinSpot::facets).
///
/// Ranked by the estimate (ThinRanking::kEstimate, `--by estimate`): the smallest estimates
/// are taken in increasing order; items closer to an already examined item than the larger
/// of their two estimates are folded into it, and for each remaining item the oracle names
/// the pair of input features that realizes lfs there and, in 3D, fs_1 of the subsegment
/// (Definition 3). Spots where fs_1 is the smaller (the subsegment is short because of an
/// input angle, not a gap) are listed after the others, apart: thin walls and gaps first.
///
/// The finding (`find_thin_spots_*`) is in delfs::core; reading a result file back and the
/// table and JSON texts are in delfs::io.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "delfs/error.h"
#include "delfs/estimate_3d.h"
#include "delfs/oracle.h"
#include "delfs/plc.h"

namespace delfs {

/// Which feature size explains a thin spot.
enum class ThinMeasure { kLfs, kFs1 };

/// What the report ranks by.
enum class ThinRanking {
  kLfs,       ///< lfs of the items, grouped into walls and gaps (the default)
  kEstimate,  ///< the estimates, fs_1-driven spots apart
};

/// Items whose lfs differ by more than this factor are never one spot.
inline constexpr double kThinGroupFactor = 1.5;

/// A joint where a curve (2D: two segments at a point of exactly two) or a surface (3D: two
/// faces at a segment of exactly two) turns by at most this many degrees is gentle: the
/// features on its two sides are facets of one smooth curve or surface (a circle drawn as
/// a polygon, a cylinder as strips). lfs between two facets next to each other, or with
/// one between them, is the facets' size, not a wall or gap, so such spots are listed
/// after the walls and gaps (ThinSpot::facets).
inline constexpr double kGentleDegrees = 30;

/// One thin spot of a model.
struct ThinSpot {
  std::size_t item = 0;      ///< 2D: input point (PointId value); 3D: subsegment index (0-based)
  Point3 location;           ///< 2D: the input point (z = 0); 3D: the subsegment's midpoint
  double estimate = 0;       ///< N(q0) (2D) or |s| (3D), model units
  /// The smaller of lfs and fs_1 (2D: always lfs): the bound of Theorems 1-5 that holds
  /// the estimate down.
  ThinMeasure measure = ThinMeasure::kLfs;
  OracleValue reason;        ///< lfs: its value, the pair of features and the point attaining it
  OracleValue fs_1;          ///< 3D: fs_1 of the subsegment, its pair and point (2D: unset)
  SegmentId segment;         ///< 3D: the input segment the subsegment lies on
  bool end_segment = false;  ///< 3D: the subsegment has an input point as an end
  std::size_t merged = 0;    ///< other items folded into this spot
  // Ranked by lfs only (ThinRanking::kLfs):
  bool grouped = false;      ///< the fields below are set
  /// The spot's pair of features are facets of one curve or curved surface (kGentleDegrees):
  /// listed after every wall and gap, and only when there are fewer than `top` of those,
  /// but for the smallest lfs of all, which is always listed (last, one beyond `top`).
  bool facets = false;
  FeatureRef between_first;  ///< the lifted pair shared by most of the spot's items
  FeatureRef between_second;
  Point3 extent_lo;          ///< the box of the points attaining lfs on the spot's items
  Point3 extent_hi;
};

/// A subsegment as the report sees it: its ends and the input segment it lies on.
struct ThinItem3 {
  Point3 a, b;
  SegmentId segment;
  bool end_segment = false;
};

/// At most this many oracle queries (per measure) are made for `top` spots: the folding
/// by feature pair may need more than `top` candidates, but never an unbounded number.
std::size_t thin_spot_query_budget(std::size_t top);

/// How a report is made.
struct ThinOptions {
  ThinRanking ranking = ThinRanking::kLfs;
  /// The result is complete, so the theorems' bounds hold and prune the lfs queries; false
  /// for a partial result: every item is queried.
  bool complete = true;
};

/// The `top` thinnest spots of a 2D result: `estimates[i]` is N(q0) of input point i.
/// Precondition: `plc` is valid; estimates.size() <= plc.points.size().
std::vector<ThinSpot> find_thin_spots_2d(const Plc2& plc, const std::vector<double>& estimates,
                                         std::size_t top, const ThinOptions& options = {});

/// The `top` thinnest spots of a 3D result given its subsegments.
/// Precondition: `plc` is valid and its topology built.
std::vector<ThinSpot> find_thin_spots_3d(const Plc3& plc, const std::vector<ThinItem3>& items,
                                         std::size_t top, const ThinOptions& options = {});

/// The `top` smallest estimates of a result, folded by nearness as the thin spots are (an
/// item closer to a smaller one than the larger of their estimates joins its spot; in 3D a
/// spot also takes every other subsegment of its input segment), with no oracle query: no reason and no fs_1 is filled. `delfs estimate`'s summary prints
/// these, at the cost of a sort; `delfs report` explains them by their input features.
std::vector<ThinSpot> smallest_estimates_2d(const Plc2& plc, const std::vector<double>& estimates,
                                            std::size_t top);
std::vector<ThinSpot> smallest_estimates_3d(const Estimate3dResult& r, std::size_t top);

/// The subsegments of a run in memory as report items.
std::vector<ThinItem3> thin_items_3d(const Estimate3dResult& r);

// --- delfs::io ---

/// "point 3", "segment 40", "face 12": the kind and the id in the file's numbering.
std::string feature_name(const FeatureRef& feature, int first_id);

/// One sentence per spot, e.g. "face 12 and segment 40, lfs 0.0012 near (1.2, 0.4, 3)",
/// followed by "; fs_1 0.0003 (segment 40 and point 7) is smaller" when it is.
std::string thin_spot_sentence(const ThinSpot& spot, int dimension, int first_id);

/// A report read back from a result: what it was computed from, and the spots.
struct ThinReport {
  std::string json_path;     ///< the NAME.lfs.json it was computed from
  std::string input;         ///< the input PLC named in that file
  int dimension = 2;
  int first_id = 0;
  std::size_t items = 0;     ///< input points (2D) or subsegments (3D) in the result
  ThinRanking ranking = ThinRanking::kLfs;
  std::vector<ThinSpot> spots;
};

/// Reads NAME.lfs.json (as `estimate` writes it), re-reads and validates its input
/// (load_plc2/3, load.h) with the options of its "read" record (or, in files written before
/// that record, the --merge-coplanar and --weld-tolerance of its saved command line), and
/// finds the `top` thinnest
/// spots. 3D subsegment ends are the vertices of NAME.1.node beside the JSON. Errors: the JSON is missing or malformed (kCannotOpen,
/// kSyntax), or the input cannot be read, is invalid, or does not match the result.
Result<ThinReport> thin_report_from_json(const std::string& json_path, std::size_t top,
                                         ThinRanking ranking = ThinRanking::kLfs);

/// smallest_estimates_2d/3d as a table (rank, estimate, where, on which input point or
/// segment), preceded by a heading line.
std::string smallest_estimates_table(const std::vector<ThinSpot>& spots, int dimension,
                                     int first_id);

/// The spots as a table (one row per spot: rank, estimate, feature size, the pair of
/// features, where), preceded by a heading line.
std::string thin_spots_table(const std::vector<ThinSpot>& spots, int dimension, int first_id);

/// The report as JSON: {"input", "dimension", "first_id", "items", "spots": [{rank, point
/// (2D) or subsegment and segment (3D), location, estimate, measure (the smaller of lfs
/// and fs_1), feature_size (its value), lfs, first: {kind, id}, second: {kind, id} (the
/// pair realizing lfs), where, fs_1 (3D: {value, first, second, where}), merged, sentence}]}.
std::string thin_report_json(const ThinReport& report);

}  // namespace delfs
