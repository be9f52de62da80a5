// SPDX-License-Identifier: GPL-3.0-or-later
// delfs-bench: the measuring half of `make bench` (bench/run.py drives it and writes
// BENCHMARKS.md). Each subcommand does one thing in its own process, so that the driver
// can read that process's peak resident memory, and prints one JSON object on stdout:
//
//   generate KIND N OUT      deterministic inputs: segments2d (N pairs of nearly touching
//                            segments, one pair per cell of a grid), wheels3d (N copies of the paper's wheel on a
//                            grid), triangles3d (N random triangles, one per cell of a grid)
//   estimate INPUT [opts]    read + validate + estimate (Algorithm 3 / 1 in 2D, 4 in 3D);
//                            --dump FILE writes the final vertices for `floor`;
//                            --time-limit S and --max-vertices N stop the run after S
//                            seconds or at N vertices (partial result, status
//                            "time-budget" or "vertex-budget"); in 3D the vertices on segments and on
//                            faces (their labels) and each step's inserted vertices
//   measure INPUT [opts]     3D: estimate, then the output-size measure of issue 11 from
//                            the oracle with its BVH (check.h, check_3d): count(subsegments)
//                            / sum over s of |s| / min(sqrt 2 fs_1(s), 5/3 lfs(s)); skipped
//                            ("measured": false, with the reason) when the check would take
//                            over --measure-budget S seconds (default 120), predicted from a
//                            seeded random sample of the subsegments
//   floor DUMP               CGAL's Delaunay triangulation of those vertices from scratch
//                            (range insertion, which sorts along a Hilbert curve first)
//   oracle INPUT [--index none|bvh] [--budget S]
//                            the oracle's lfs at every input point (2D) or on every input
//                            segment (3D), in a seeded random order, stopping after S
//                            seconds and extrapolating to all of them; --index none (the
//                            default) is the brute force, every feature at every query
//   conforming INPUT         CGAL's make_conforming_Delaunay_2 on a 2D input (the peer of
//                            Algorithms 1 and 3)
//
// Timings are wall-clock seconds of the part named, measured in-process (reading the input
// is timed separately where it applies).

#include <sys/resource.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_conformer_2.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/clock.h"
#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/check.h"
#include "delfs/examples.h"
#include "delfs/io.h"
#include "delfs/load.h"
#include "delfs/oracle.h"
#include "delfs/plc.h"
#include "delfs/run_plan.h"
#include "delfs/validate.h"
#include "delfs/write.h"

namespace {

using namespace delfs;
using Json = nlohmann::ordered_json;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;


long peak_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;  // KiB on Linux
}

int usage() {
  std::fprintf(stderr,
               "usage: delfs-bench generate segments2d|wheels3d|triangles3d N OUT\n"
               "       delfs-bench estimate INPUT [--algorithm lfs|ruppert] [--merge-coplanar]\n"
               "                            [--step2a fourths|halves] [--time-limit SECONDS]\n"
               "                            [--max-vertices N] [--dump FILE]\n"
               "       delfs-bench measure INPUT3D [--merge-coplanar] [--step2a fourths|halves]\n"
               "                            [--time-limit SECONDS] [--max-vertices N] [--measure-budget SECONDS]\n"
               "       delfs-bench floor DUMP\n"
               "       delfs-bench oracle INPUT [--merge-coplanar] [--index none|bvh] [--budget SECONDS]\n"
               "       delfs-bench conforming INPUT.poly\n");
  return 2;
}

int fail(const std::string& message) {
  std::fprintf(stderr, "delfs-bench: %s\n", message.c_str());
  return 2;
}

// --- generate -------------------------------------------------------------------------

/// Uniform doubles in [0, 1) from a 64-bit Mersenne twister, by bit extraction (the same
/// on every standard library, unlike std::uniform_real_distribution).
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
};

std::string number(double x) { return fmt::format("{:.17g}", x); }

/// N cells of a ceil(sqrt N) wide grid of unit cells, each holding two segments that
/// nearly touch: segment A through the cell's centre at a random angle, and segment B
/// starting a gap g from a random point of A (g log-uniform in [1e-3, 1e-1]) and leaving
/// it at a random angle within 60 degrees of A's normal. Algorithm 3 refines each pair
/// by a graded sequence of subsegments, about log(1/g) of them, as real thin gaps need;
/// the pieces stay inside their cell, so no two cells' segments meet.
std::string segments2d(std::size_t n) {
  Uniform u(20261213);
  const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  std::string points, segments;
  constexpr double kHalf = 0.18, kLength = 0.18;
  for (std::size_t i = 0; i < n; ++i) {
    const double cx = static_cast<double>(i % side) + 0.5, cy = static_cast<double>(i / side) + 0.5;
    const double theta = 2 * M_PI * u();
    const double ux = std::cos(theta), uy = std::sin(theta);
    const double t = kHalf * (1.6 * u() - 0.8);
    const double gap = std::pow(10.0, -1 - 2 * u());
    const double phi = theta + M_PI / 2 + (M_PI / 3) * (2 * u() - 1);
    const double bx = cx + t * ux - gap * uy, by = cy + t * uy + gap * ux;  // off A's left
    const double p[4][2] = {{cx - kHalf * ux, cy - kHalf * uy},
                            {cx + kHalf * ux, cy + kHalf * uy},
                            {bx, by},
                            {bx + kLength * std::cos(phi), by + kLength * std::sin(phi)}};
    for (int k = 0; k < 4; ++k) {
      points += fmt::format("{} {} {}\n", 4 * i + k + 1, number(p[k][0]), number(p[k][1]));
    }
    segments += fmt::format("{} {} {}\n{} {} {}\n", 2 * i + 1, 4 * i + 1, 4 * i + 2, 2 * i + 2,
                            4 * i + 3, 4 * i + 4);
  }
  return fmt::format("# delfs-bench segments2d {}\n{} 2 0 0\n{}{} 0\n{}0\n", n, 4 * n, points,
                     2 * n, segments);
}

/// Appends `part` to `whole`, moved by `offset`, renumbering its points.
void append_translated(Plc3& whole, const Plc3& part, const Point3& offset) {
  const std::uint32_t base = static_cast<std::uint32_t>(whole.points.size());
  for (const Point3& p : part.points) {
    whole.points.push_back({p.x + offset.x, p.y + offset.y, p.z + offset.z});
  }
  for (const Face3& f : part.faces) {
    Face3 copy;
    for (const Polygon3& poly : f.polygons) {
      Polygon3 q;
      for (PointId c : poly.corners) q.corners.push_back(PointId{c.value + base});
      copy.polygons.push_back(q);
    }
    for (const Point3& h : f.holes) {
      copy.holes.push_back({h.x + offset.x, h.y + offset.y, h.z + offset.z});
    }
    whole.faces.push_back(copy);
  }
}

/// N copies of the paper's wheel on a ceil(sqrt N) wide square grid, one wheel diameter
/// apart (so neighbouring wheels see each other a little, as parts of a real assembly do).
std::string wheels3d(std::size_t n) {
  const std::optional<Plc3> wheel = paper_example("wheel");
  double lo = 1e300, hi = -1e300;
  for (const Point3& p : wheel->points) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
  const double pitch = 2 * (hi - lo);
  const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  Plc3 all;
  for (std::size_t i = 0; i < n; ++i) {
    append_translated(all, *wheel,
                      {pitch * static_cast<double>(i % side), pitch * static_cast<double>(i / side), 0});
  }
  return tetgen_poly_text(all, fmt::format("delfs-bench wheels3d {}", n));
}

/// N triangles, one in each cell of a ceil(cbrt N) wide grid of unit cubes, corners in the
/// middle 80% of the cell, smallest angle at least 20 degrees.
std::string triangles3d(std::size_t n) {
  Uniform u(20261214);
  const auto side = static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(n))));
  Plc3 all;
  auto angle = [](const Point3& a, const Point3& b, const Point3& c) {
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
    const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const double dot = ux * vx + uy * vy + uz * vz;
    const double nu = std::sqrt(ux * ux + uy * uy + uz * uz), nv = std::sqrt(vx * vx + vy * vy + vz * vz);
    return std::acos(std::clamp(dot / (nu * nv), -1.0, 1.0)) * 180 / M_PI;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double cx = static_cast<double>(i % side);
    const double cy = static_cast<double>((i / side) % side);
    const double cz = static_cast<double>(i / (side * side));
    Point3 t[3];
    for (;;) {
      for (Point3& p : t) p = {cx + 0.1 + 0.8 * u(), cy + 0.1 + 0.8 * u(), cz + 0.1 + 0.8 * u()};
      const double smallest =
          std::min({angle(t[0], t[1], t[2]), angle(t[1], t[2], t[0]), angle(t[2], t[0], t[1])});
      if (smallest >= 20) break;
    }
    const std::uint32_t base = static_cast<std::uint32_t>(all.points.size());
    Face3 f;
    Polygon3 poly;
    for (std::uint32_t k = 0; k < 3; ++k) {
      all.points.push_back(t[k]);
      poly.corners.push_back(PointId{base + k});
    }
    f.polygons.push_back(poly);
    all.faces.push_back(f);
  }
  return tetgen_poly_text(all, fmt::format("delfs-bench triangles3d {}", n));
}

int run_generate(const std::vector<std::string>& args) {
  if (args.size() != 3) return usage();
  const std::string& kind = args[0];
  const std::size_t n = std::stoull(args[1]);
  std::string text;
  if (kind == "segments2d") {
    text = segments2d(n);
  } else if (kind == "wheels3d") {
    text = wheels3d(n);
  } else if (kind == "triangles3d") {
    text = triangles3d(n);
  } else {
    return usage();
  }
  std::ofstream out(args[2], std::ios::binary);
  out << text;
  if (!out) return fail("cannot write " + args[2]);
  Json j{{"generated", kind}, {"n", n}, {"file", args[2]}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

// --- estimate -------------------------------------------------------------------------

/// A subcommand's options: the run plan's (run_plan.h: --merge-coplanar, --step2a,
/// --algorithm, --time-limit, --max-vertices, ... spelt as the command line spells them)
/// and the bench's own.
struct Options {
  RunPlan plan;
  std::string dump;
  double budget = 60;
  double measure_budget = 120;  ///< seconds the measure's check may take
  OracleIndex index = OracleIndex::kNone;
};

bool parse_options(const std::vector<std::string>& args, Options& o) {
  if (args.empty()) return false;
  o.plan.input = args[0];
  // The in-process estimate: no files, no summary; the result is kept for the figures,
  // with nothing the outputs would need (no snapshots, no tetrahedra).
  o.plan.write = false;
  o.plan.keep_result = true;
  o.plan.summary_spots = 0;
  o.plan.outputs.svg = false;
  o.plan.outputs.vtu = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--dump" && has_value) {
      o.dump = args[++i];
    } else if (a == "--index" && has_value) {
      const std::string v = args[++i];
      if (v != "none" && v != "bvh") return false;
      o.index = v == "bvh" ? OracleIndex::kBvh : OracleIndex::kNone;
    } else if (a == "--budget" && has_value) {
      o.budget = std::stod(args[++i]);
    } else if (a == "--measure-budget" && has_value) {
      o.measure_budget = std::stod(args[++i]);
    } else if (a.rfind("--", 0) == 0) {
      std::string name = a.substr(2);
      std::replace(name.begin(), name.end(), '-', '_');
      const PlanOption* option = find_plan_option(name);
      if (option == nullptr) return false;
      const bool flag = std::holds_alternative<bool& (*)(RunPlan&)>(option->field);
      if (!flag && !has_value) return false;
      const std::string err = set_plan_option(o.plan, name, flag ? "true" : args[++i]);
      if (!err.empty()) {
        std::fprintf(stderr, "delfs-bench: %s\n", err.c_str());
        return false;
      }
    } else {
      return false;
    }
  }
  return true;
}

/// The dump: "DLFSDUMP", dimension (uint32), count (uint64), then the coordinates.
bool write_dump(const std::string& path, std::uint32_t dim, const std::vector<double>& xyz) {
  std::ofstream out(path, std::ios::binary);
  const std::uint64_t n = xyz.size() / dim;
  out.write("DLFSDUMP", 8);
  out.write(reinterpret_cast<const char*>(&dim), sizeof dim);
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(xyz.data()),
            static_cast<std::streamsize>(xyz.size() * sizeof(double)));
  return static_cast<bool>(out);
}

/// The input through the front door (load.h), as the command line reads it; *seconds_read
/// is the whole load: reading, merging and validation.
template <class Load>
auto timed_load(Load load, const Options& o, double* seconds_read) {
  const auto t = Clock::now();
  auto plc = load(o.plan.input, o.plan.read, nullptr);
  *seconds_read = seconds_since(t);
  return plc;
}
Result<Plc3> read_valid_3d(const Options& o, double* seconds_read) {
  return timed_load(load_plc3, o, seconds_read);
}
Result<Plc2> read_valid_2d(const Options& o, double* seconds_read) {
  return timed_load(load_plc2, o, seconds_read);
}

/// The final vertices by label (docs/ALGORITHMS.md §2): input points, vertices inside
/// segments, vertices inside faces.
struct VertexSplit {
  std::size_t input_points = 0, on_segments = 0, on_faces = 0;
};

VertexSplit split_by_kind(const Estimate3dResult& r) {
  VertexSplit split;
  for (const MeshVertex3& v : r.vertices) {
    switch (v.kind) {
      case VertexKind3::kInputPoint: ++split.input_points; break;
      case VertexKind3::kSegmentInterior: ++split.on_segments; break;
      case VertexKind3::kFaceInterior: ++split.on_faces; break;
    }
  }
  return split;
}

int run_estimate(const std::vector<std::string>& args) {
  Options o;
  if (!parse_options(args, o)) return usage();
  // The run plan's own path (run_plan.h), as `delfs estimate` runs it, without the files.
  // seconds_execute is that whole library call: reading, validation, the steps and the
  // result taken from the mesh (what the users' path is compared with).
  const auto t_execute = Clock::now();
  Result<RunManifest> m = execute(o.plan);
  const double seconds_execute = seconds_since(t_execute);
  if (!m) return fail(format_error(m.error()));
  Json j{{"input", o.plan.input}, {"seconds_execute", seconds_execute}};
  std::vector<double> xyz;
  std::uint32_t d = 0;
  Json steps = Json::object();
  if (m->dimension == 3) {
    const Plc3& plc = *m->plc3;
    const Estimate3dResult& r = *m->result_3d;
    for (const StepSnapshot& s : r.steps) {
      steps[s.step] = {{"vertices", s.vertices}, {"seconds", s.seconds}, {"inserted", s.inserted}};
    }
    const VertexSplit split = split_by_kind(r);
    j["dimension"] = 3;
    j["algorithm"] = "4";
    j["points"] = plc.points.size();
    j["segments"] = plc.segments.size();
    j["faces"] = plc.faces.size();
    j["vertices"] = r.vertices.size();
    j["input_points"] = split.input_points;
    j["on_segments"] = split.on_segments;
    j["on_faces"] = split.on_faces;
    j["subsegments"] = r.subsegments.size();
    j["status"] = run_status_name(r.status);
    j["stopped_in_step"] = r.stopped_in_step;
    j["seconds_read"] = m->seconds_read + m->seconds_validate;
    j["seconds"] = m->seconds_refine;
    j["steps"] = steps;
    // Step 2b's throughput: the vertices it inserted over the seconds it ran (a stopped
    // run's partial Step 2b included).
    for (const StepSnapshot& s : r.steps) {
      if (s.step != "2b") continue;
      j["step2b_inserted"] = s.inserted;
      j["step2b_seconds"] = s.seconds;
      if (s.seconds > 0) j["step2b_rate"] = static_cast<double>(s.inserted) / s.seconds;
    }
    j["unsafe_triangles"] = r.unsafe_triangles;
    j["closed"] = plc_encloses_volume(plc);
    d = 3;
    for (const MeshVertex3& v : r.vertices) xyz.insert(xyz.end(), {v.p.x, v.p.y, v.p.z});
  } else {
    const Plc2& plc = *m->plc2;
    const Estimate2dResult& r = *m->result_2d;
    j["dimension"] = 2;
    j["algorithm"] = o.plan.algorithm == Algorithm2d::kRuppert ? "1" : "3";
    j["points"] = plc.points.size();
    j["segments"] = plc.segments.size();
    j["vertices"] = r.vertices.size();
    j["status"] = run_status_name(r.status);
    j["seconds_read"] = m->seconds_read + m->seconds_validate;
    j["seconds"] = m->seconds_refine;
    j["steps"] = {{"triangulate", step_seconds(r.steps, "0")},
                  {"refine", step_seconds(r.steps, "refine")}};
    d = 2;
    for (const MeshVertex2& v : r.vertices) xyz.insert(xyz.end(), {v.p.x, v.p.y});
  }
  if (!o.dump.empty() && !write_dump(o.dump, d, xyz)) return fail("cannot write " + o.dump);
  j["peak_rss_kib"] = peak_rss_kib();
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

// --- floor ----------------------------------------------------------------------------

int run_floor(const std::vector<std::string>& args) {
  if (args.size() != 1) return usage();
  std::ifstream in(args[0], std::ios::binary);
  char magic[8];
  std::uint32_t dim = 0;
  std::uint64_t n = 0;
  in.read(magic, 8);
  in.read(reinterpret_cast<char*>(&dim), sizeof dim);
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!in || std::string(magic, 8) != "DLFSDUMP" || (dim != 2 && dim != 3)) {
    return fail(args[0] + " is not a delfs-bench dump");
  }
  Json j{{"dump", args[0]}, {"dimension", dim}};
  if (dim == 2) {
    std::vector<K::Point_2> pts(n);
    for (auto& p : pts) {
      double c[2];
      in.read(reinterpret_cast<char*>(c), sizeof c);
      p = K::Point_2(c[0], c[1]);
    }
    const auto t = Clock::now();
    CGAL::Delaunay_triangulation_2<K> dt(pts.begin(), pts.end());
    j["seconds"] = seconds_since(t);
    j["vertices"] = dt.number_of_vertices();
  } else {
    std::vector<K::Point_3> pts(n);
    for (auto& p : pts) {
      double c[3];
      in.read(reinterpret_cast<char*>(c), sizeof c);
      p = K::Point_3(c[0], c[1], c[2]);
    }
    const auto t = Clock::now();
    CGAL::Delaunay_triangulation_3<K> dt(pts.begin(), pts.end());
    j["seconds"] = seconds_since(t);
    j["vertices"] = dt.number_of_vertices();
  }
  if (!in) return fail(args[0] + " is truncated");
  j["peak_rss_kib"] = peak_rss_kib();
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

// --- oracle ---------------------------------------------------------------------------

/// Times `query(i)` for a seeded random order of i in [0, n) until `budget` seconds have
/// passed, and extrapolates the total from the mean cost of the queries done.
template <class Query>
Json time_queries(std::size_t n, double budget, Query query) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(7));
  const auto t = Clock::now();
  std::size_t done = 0;
  double sink = 0;
  double seconds = 0;
  while (done < n) {
    sink += query(order[done++]);
    if ((done & 15) == 0 && (seconds = seconds_since(t)) > budget) break;
  }
  seconds = seconds_since(t);
  return {{"queries", n},
          {"queries_timed", done},
          {"seconds_timed", seconds},
          {"seconds", seconds * static_cast<double>(n) / static_cast<double>(done)},
          {"extrapolated", done < n},
          {"checksum", sink}};
}

int run_oracle(const std::vector<std::string>& args) {
  Options o;
  if (!parse_options(args, o)) return usage();
  Result<InputDimension> dim = detect_dimension(o.plan.input);
  if (!dim) return fail(format_error(dim.error()));
  double seconds_read = 0;
  Json j;
  if (*dim == InputDimension::k3) {
    Result<Plc3> plc = read_valid_3d(o, &seconds_read);
    if (!plc) return fail(format_error(plc.error()));
    const auto t = Clock::now();
    const Oracle oracle(*plc, o.index);
    const double build = seconds_since(t);
    j = time_queries(plc->segments.size(), o.budget, [&](std::size_t s) {
      const Segment& seg = plc->segments[s];
      return oracle.lfs(plc->points[seg.a.value], plc->points[seg.b.value]).value;
    });
    j["what"] = "lfs on every input segment";
    j["seconds_build"] = build;
  } else {
    Result<Plc2> plc = read_valid_2d(o, &seconds_read);
    if (!plc) return fail(format_error(plc.error()));
    const auto t = Clock::now();
    const Oracle oracle(*plc, o.index);
    const double build = seconds_since(t);
    j = time_queries(plc->points.size(), o.budget, [&](std::size_t p) {
      return oracle.lfs_at_point(PointId{static_cast<std::uint32_t>(p)}).value;
    });
    j["what"] = "lfs at every input point";
    j["seconds_build"] = build;
  }
  j["index"] = o.index == OracleIndex::kBvh ? "bvh" : "none";
  j["input"] = o.plan.input;
  j["peak_rss_kib"] = peak_rss_kib();
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

// --- measure ------------------------------------------------------------------------

/// Issue 11's output-size measure of a complete 3D result: the number of subsegments over
/// the sum, over subsegments s, of |s| / min(sqrt 2 fs_1(s), 5/3 lfs(s)) (Theorem 5's upper
/// bound): 1 if every subsegment sat at the bound, k if they are k times shorter on the
/// whole. fs_1 and lfs come from check_3d (the oracle with its BVH). The check's cost is
/// predicted first from a seeded random sample of the subsegments (the oracle's build
/// timed on its own, the sample's queries scaled to all of them), and the check is skipped
/// when the prediction exceeds the budget.
int run_measure(const std::vector<std::string>& args) {
  Options o;
  if (!parse_options(args, o)) return usage();
  Result<InputDimension> dim = detect_dimension(o.plan.input);
  if (!dim) return fail(format_error(dim.error()));
  if (*dim != InputDimension::k3) return fail("measure is for 3D inputs");
  Result<RunManifest> m = execute(o.plan);
  if (!m) return fail(format_error(m.error()));
  const Plc3* plc = &*m->plc3;
  const Estimate3dResult* r = &*m->result_3d;
  const double seconds_estimate = m->seconds_refine;
  const VertexSplit split = split_by_kind(*r);
  Json j{{"input", o.plan.input},
         {"points", plc->points.size()},
         {"segments", plc->segments.size()},
         {"faces", plc->faces.size()},
         {"vertices", r->vertices.size()},
         {"on_segments", split.on_segments},
         {"on_faces", split.on_faces},
         {"subsegments", r->subsegments.size()},
         {"status", run_status_name(r->status)},
         {"seconds_estimate", seconds_estimate},
         {"measure_budget", o.measure_budget}};
  auto skip = [&](const std::string& reason) {
    j["measured"] = false;
    j["reason"] = reason;
    j["peak_rss_kib"] = peak_rss_kib();
    std::printf("%s\n", j.dump().c_str());
    return 0;
  };
  if (r->status != RunStatus::kComplete) {
    return skip(fmt::format("the run stopped ({}): Theorem 5 holds only for a complete run",
                            run_status_name(r->status)));
  }
  std::vector<Point3> vertices;
  vertices.reserve(r->vertices.size());
  for (const MeshVertex3& v : r->vertices) vertices.push_back(v.p);
  std::vector<CheckedSubsegment3> all;
  all.reserve(r->subsegments.size());
  for (const Subsegment3& s : r->subsegments) all.push_back(CheckedSubsegment3{s.a, s.b, s.segment});
  const std::size_t n = all.size();
  if (n == 0) return skip("no subsegments");

  auto t_build = Clock::now();
  { const Oracle oracle(*plc); }
  const double seconds_build = seconds_since(t_build);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(7));
  const std::size_t k = std::min(n, std::max<std::size_t>(256, n / 200));
  std::vector<CheckedSubsegment3> sample;
  sample.reserve(k);
  for (std::size_t i = 0; i < k; ++i) sample.push_back(all[order[i]]);
  const auto t_sample = Clock::now();
  (void)check_3d(*plc, vertices, sample);
  const double seconds_sample = seconds_since(t_sample);
  const double predicted =
      seconds_build + std::max(0.0, seconds_sample - seconds_build) * static_cast<double>(n) /
                          static_cast<double>(k);
  j["check_predicted_seconds"] = predicted;
  j["check_sample"] = k;
  if (predicted > o.measure_budget) {
    return skip(fmt::format("the check would take about {:.0f} s (predicted from {} of {} "
                            "subsegments), over the budget of {:.0f} s",
                            predicted, k, n, o.measure_budget));
  }
  const auto t_check = Clock::now();
  const CheckReport3d report = check_3d(*plc, vertices, all);
  const double seconds_check = seconds_since(t_check);
  std::vector<double> ratios;  // |s| / Theorem 5's upper bound
  ratios.reserve(n);
  double sum = 0;
  for (const CheckedSubsegment3& s : report.subsegments) {
    const double bound = std::min(std::numbers::sqrt2 * s.fs_1, 5.0 / 3 * s.lfs);
    ratios.push_back(s.length / bound);
    sum += ratios.back();
  }
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(n / 2), ratios.end());
  j["measured"] = true;
  j["seconds_check"] = seconds_check;
  j["sum_of_ratios"] = sum;
  j["measure"] = static_cast<double>(n) / sum;
  j["median_ratio_to_upper_bound"] = ratios[n / 2];
  j["bounds_hold"] = report.all_hold();
  j["peak_rss_kib"] = peak_rss_kib();
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

// --- conforming -----------------------------------------------------------------------

int run_conforming(const std::vector<std::string>& args) {
  Options o;
  if (!parse_options(args, o)) return usage();
  double seconds_read = 0;
  Result<Plc2> plc = read_valid_2d(o, &seconds_read);
  if (!plc) return fail(format_error(plc.error()));
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K>;
  const auto t = Clock::now();
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles;
  handles.reserve(plc->points.size());
  for (const Point2& p : plc->points) handles.push_back(cdt.insert(K::Point_2(p.x, p.y)));
  for (const Segment& s : plc->segments) cdt.insert_constraint(handles[s.a.value], handles[s.b.value]);
  const double seconds_cdt = seconds_since(t);
  CGAL::make_conforming_Delaunay_2(cdt);
  const double seconds = seconds_since(t);
  Json j{{"input", o.plan.input},
         {"what", "CGAL make_conforming_Delaunay_2"},
         {"seconds_cdt", seconds_cdt},
         {"seconds", seconds},
         {"vertices", cdt.number_of_vertices()},
         {"peak_rss_kib", peak_rss_kib()}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (command == "generate") return run_generate(args);
    if (command == "estimate") return run_estimate(args);
    if (command == "measure") return run_measure(args);
    if (command == "floor") return run_floor(args);
    if (command == "oracle") return run_oracle(args);
    if (command == "conforming") return run_conforming(args);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return usage();
}
