// SPDX-License-Identifier: GPL-3.0-or-later
// The delfs command-line tool: argument parsing, messages, exit codes. No geometry here.
//
// Exit codes: 0 success; 1 `check` found a bound that fails; 2 bad input or usage (nothing
// written); 3 a budget stopped the run (partial result written); 4 output not writable.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "delfs/check.h"
#include "delfs/error.h"
#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/examples.h"
#include "delfs/io.h"
#include "delfs/load.h"
#include "delfs/outputs.h"
#include "delfs/sizing.h"
#include "delfs/report.h"
#include "delfs/version.h"
#include "delfs/write.h"

namespace fs = std::filesystem;
using namespace delfs;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitCheckFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitBudget = 3;
constexpr int kExitWrite = 4;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

int fail(const Error& e) {
  std::fprintf(stderr, "delfs: error: %s\n", format_error(e).c_str());
  return kExitBadInput;
}

/// What the reader accepted and did (Triangle's and TetGen's habits), one line each. They
/// are printed even with estimate's --quiet, which silences progress and the summary only:
/// a warning says the input was read other than as written. `check -q` prints nothing.
void print_warnings(const std::vector<InputWarning>& warnings, const std::string& source) {
  for (const InputWarning& w : warnings) {
    std::fprintf(stderr, "delfs: warning: %s\n", format_warning(w, source).c_str());
  }
}

/// Progress on stderr for runs over about a second: one updating line on a terminal,
/// a plain line every few seconds otherwise; nothing with --quiet.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}
  void operator()(const Progress& p) {
    if (quiet_) return;
    const double t = seconds_since(start_);
    // The first line comes after about a second on a terminal and in a log alike; later
    // ones every 0.2 s (updating in place) or every 5 s (one plain line each).
    if (t < 1.0 || (printed_ && t - last_ < (tty_ ? 0.2 : 5.0))) return;
    printed_ = true;
    const double rate = (p.vertices - last_vertices_) / std::max(t - last_, 1e-9);
    last_ = t;
    last_vertices_ = p.vertices;
    const std::string line = fmt::format("delfs: {}: {} vertices, {} queued, {:.0f} vertices/s, {:.1f} s",
                                         p.step, p.vertices, p.queued, rate, t);
    if (tty_) {
      std::fprintf(stderr, "\r%s\033[K", line.c_str());
      shown_ = true;
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
  }
  void finish() {
    if (shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }

 private:
  bool quiet_, tty_;
  bool shown_ = false;
  bool printed_ = false;
  Clock::time_point start_ = Clock::now();
  double last_ = 0;
  std::size_t last_vertices_ = 0;
};

struct EstimateArgs {
  std::string input;
  std::string out_dir;
  std::string algorithm = "lfs";
  bool force = false;
  std::size_t max_vertices = 20'000'000;
  double time_limit = 0;
  bool quiet = false;
  bool silent = false;  // check -q: not even warnings
  bool strict = false;  // refuse what Triangle and TetGen accept with a warning
  bool no_svg = false;
  // NAME.vtu and mesher sizing files
  bool no_vtu = false;
  bool tets = false;
  std::string sizing;  // "", "tetgen" or "gmsh"
  double gradation = kDefaultGradation;
  bool timings = false;  // seconds in NAME.lfs.json (off: outputs byte-identical run to run)
  // 3D
  std::string step2a = "fourths";
  bool snapshots = false;
  bool merge_coplanar = false;
  double weld_tolerance = 0;
  double planarity_tolerance = kDefaultPlanarityTolerance;
  std::size_t picture_faces = 64;

  ReadOptions read_options() const {
    ReadOptions read;
    read.merge_coplanar = merge_coplanar;
    read.stl_weld_tolerance = weld_tolerance;
    read.planarity_tolerance = planarity_tolerance;
    read.strict = strict;
    return read;
  }
  OutputOptions output_options() const {
    OutputOptions out;
    out.svg = !no_svg;
    out.vtu = !no_vtu;
    out.tets = tets;
    out.snapshots = snapshots;
    out.sizing = sizing;
    out.gradation = gradation;
    out.picture_faces = picture_faces;
    return out;
  }
};

bool same_point(const Point2& p, const Point2& q) { return p.x == q.x && p.y == q.y; }
bool same_point(const Point3& p, const Point3& q) { return p.x == q.x && p.y == q.y && p.z == q.z; }

/// Writes every file (creating the folder, outputs.h); returns an exit code (0 when all
/// went well).
int write_outputs(const std::string& base, const std::vector<OutputFile>& outs,
                  std::vector<std::string>& written) {
  WrittenFiles result = write_output_files(base, outs);
  written = std::move(result.paths);
  if (!result.error.empty()) {
    std::fprintf(stderr, "delfs: error: %s\n", result.error.c_str());
    return kExitWrite;
  }
  return kExitOk;
}

int report_partial(const std::string& message) {
  std::fprintf(stderr, "delfs: stopped: %s; the partial result was written and is marked "
               "partial in the JSON.\n", message.c_str());
  return kExitBudget;
}

/// Thin spots shown after every estimate (the full list: `delfs report`).
constexpr std::size_t kSummarySpots = 5;

void print_thin_summary(const std::vector<ThinSpot>& spots, int dimension, int first_id,
                        const std::string& json_path) {
  if (spots.empty()) return;
  std::printf("  thinnest spots (delfs report %s for more):\n%s", json_path.c_str(),
              thin_spots_table(spots, dimension, first_id).c_str());
}

int run_estimate_2d(const EstimateArgs& args, const std::string& command_line) {
  RunInfo info;
  info.input = args.input;
  info.command_line = command_line;
  info.timings = args.timings;
  info.read = args.read_options();
  LoadTimes times;
  Result<Plc2> plc = load_plc2(args.input, info.read, &times);
  if (!plc) return fail(plc.error());
  info.seconds_read = times.seconds_read;
  info.seconds_validate = times.seconds_validate;
  print_warnings(plc->warnings, plc->source);

  Estimate2dOptions options;
  options.algorithm = args.algorithm == "ruppert" ? Algorithm2d::kRuppert : Algorithm2d::kLfs;
  options.force = args.force;
  options.max_vertices = args.max_vertices;
  options.time_limit_seconds = args.time_limit;
  ProgressPrinter progress(args.quiet);
  options.progress = [&](const Progress& p) { progress(p); };
  if (options.algorithm == Algorithm2d::kRuppert && args.force && !args.quiet) {
    const SmallestAngle a = smallest_input_angle(*plc);
    if (a.degrees < 90) {
      std::fprintf(stderr,
                   "delfs: warning: the input has a %.3g degree angle at point %u; Algorithm 1 "
                   "is not guaranteed to terminate on acute input (--force).\n",
                   a.degrees, a.apex.value + plc->first_id);
    }
  }
  Result<Estimate2dResult> r = estimate_2d(*plc, options);
  progress.finish();
  if (!r) return fail(r.error());

  const std::string base = output_base(args.input, args.out_dir);
  const std::vector<OutputFile> outs = run_outputs_2d(*plc, *r, args.output_options(), info);
  std::vector<std::string> written;
  if (const int code = write_outputs(base, outs, written)) return code;
  if (!args.quiet) {
    double lo = r->nearest_distance.empty() ? 0 : r->nearest_distance[0], hi = lo;
    for (double e : r->nearest_distance) {
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
    std::printf("%s: %zu input points, %zu segments; %s: %zu vertices (%zu inserted), %.3f s\n",
                args.input.c_str(), plc->points.size(), plc->segments.size(),
                options.algorithm == Algorithm2d::kLfs ? "Algorithm 3" : "Algorithm 1",
                r->vertices.size(), r->vertices.size() - r->input_points,
                total_seconds(r->steps));
    std::printf("  lfs estimate N(q0): smallest %.6g, largest %.6g\n", lo, hi);
    for (const std::string& w : written) std::printf("  wrote %s\n", w.c_str());
    print_thin_summary(find_thin_spots_2d(*plc, r->nearest_distance, kSummarySpots), 2, plc->first_id,
                       base + ".lfs.json");
  }
  if (r->status != RunStatus::kComplete) return report_partial(r->stop_message);
  return kExitOk;
}


int run_estimate_3d(const EstimateArgs& args, const std::string& command_line) {
  RunInfo info;
  info.input = args.input;
  info.command_line = command_line;
  info.timings = args.timings;
  info.read = args.read_options();
  LoadTimes times;
  Result<Plc3> plc = load_plc3(args.input, info.read, &times);
  if (!plc) return fail(plc.error());
  print_warnings(plc->warnings, plc->source);
  info.seconds_read = times.seconds_read;
  info.seconds_validate = times.seconds_validate;
  const Planarity planar = planarity(*plc);

  Estimate3dOptions options;
  options.step2a = args.step2a == "halves" ? Step2aSplit::kHalves : Step2aSplit::kFourths;
  options.max_vertices = args.max_vertices;
  options.time_limit_seconds = args.time_limit;
  const OutputOptions outputs = args.output_options();
  const bool pictures = writes_face_pictures(*plc, outputs);
  request_output_data(*plc, outputs, options);
  ProgressPrinter progress(args.quiet);
  options.progress = [&](const Progress& p) { progress(p); };
  Result<Estimate3dResult> r = estimate_3d(*plc, options);
  progress.finish();
  if (!r) return fail(r.error());

  const std::string base = output_base(args.input, args.out_dir);
  const std::vector<OutputFile> outs = run_outputs_3d(*plc, *r, outputs, info);
  std::vector<std::string> written;
  if (const int code = write_outputs(base, outs, written)) return code;

  if (!args.quiet) {
    const double refine = total_seconds(r->steps);
    std::printf("%s: %zu input points, %zu segments, %zu faces; Algorithm 4 (Step 2a in %s): "
                "%zu vertices, %zu subsegments, %.3f s\n",
                args.input.c_str(), plc->points.size(), plc->segments.size(), plc->faces.size(),
                args.step2a.c_str(), r->vertices.size(), r->subsegments.size(), refine);
    if (planar.faces_off_plane > 0) {
      std::printf("  %zu face(s) planar only up to rounding (tolerance %g): worst relative "
                  "deviation %.2g, face %lld (point %lld); the bounds hold up to it (README, "
                  "\"Faces that are planar up to rounding\")\n",
                  planar.faces_off_plane, args.planarity_tolerance, planar.worst_deviation,
                  static_cast<long long>(planar.face), static_cast<long long>(planar.point));
    }
    std::printf("  vertices after each step:");
    for (const StepSnapshot& s : r->steps) std::printf(" %s: %zu", s.step.c_str(), s.vertices);
    std::printf("\n");
    std::size_t pictures_written = 0;
    for (const std::string& w : written) {
      if (w.size() > 4 && w.compare(w.size() - 4, 4, ".svg") == 0 && w.find(".face-") != std::string::npos) {
        ++pictures_written;
        continue;
      }
      std::printf("  wrote %s\n", w.c_str());
    }
    if (pictures_written > 0) {
      std::printf("  wrote %zu per-face pictures %s.face-F.step-S.svg\n", pictures_written,
                  base.c_str());
    } else if (!args.no_svg && !pictures) {
      std::printf("  (per-face pictures are written for inputs of at most %zu faces: "
                  "--picture-faces)\n", args.picture_faces);
    }
    print_thin_summary(find_thin_spots_3d(*plc, thin_items_3d(*r), kSummarySpots), 3,
                       plc->first_id, base + ".lfs.json");
  }
  if (r->status != RunStatus::kComplete) return report_partial(r->stop_message);
  return kExitOk;
}

int run_estimate(const EstimateArgs& args, const std::string& command_line) {
  Result<InputDimension> dim = detect_dimension(args.input);
  if (!dim) return fail(dim.error());
  if (*dim == InputDimension::k3) return run_estimate_3d(args, command_line);
  return run_estimate_2d(args, command_line);
}

/// One row of check's table. `part` marks one half of Theorem 4's two-sided minimum: shown
/// for information ("met" / "not met"), since only their minimum is the theorem's bound.
void print_bound(const BoundCheck& b, const char* item_kind, bool part = false) {
  const char* status = part ? (b.holds ? "met" : "not met") : (b.holds ? "holds" : "FAILS");
  std::printf("  %-26s %-9.6g %-13.6g %-7s %s %lld (estimate %.6g, reference %.6g)\n",
              b.name.c_str(), b.bound, b.worst_ratio, status, item_kind,
              static_cast<long long>(b.worst_item), b.worst_estimate, b.worst_reference);
}

/// The input points must be the first vertices of OUTPUT.node, in input order.
template <class PlcIn, class PlcOut>
std::optional<Error> check_input_points_first(const PlcIn& plc, const PlcOut& out,
                                              const std::string& node_path) {
  if (out.points.size() < plc.points.size()) {
    return Error{PlcError::kTruncated, node_path, 0, {},
                 fmt::format("has {} vertices but the input has {} points; the input points "
                             "must come first, in input order.",
                             out.points.size(), plc.points.size())};
  }
  for (std::size_t i = 0; i < plc.points.size(); ++i) {
    if (!same_point(plc.points[i], out.points[i])) {
      return Error{PlcError::kSyntax, node_path,
                   out.point_lines.size() > i ? out.point_lines[i] : 0,
                   {static_cast<std::int64_t>(i) + out.first_id},
                   fmt::format("vertex {} is not at input point {}; the input points must come "
                               "first, in input order.",
                               i + out.first_id, i + plc.first_id)};
    }
  }
  return std::nullopt;
}

/// `check --plot FILE.svg`: writes the ratio plot; an exit code (0 when written or not asked).
int write_ratio_plot(const std::string& path, const std::string& svg, bool quiet) {
  if (path.empty()) return kExitOk;
  const std::string err = write_text_file(path, svg);
  if (!err.empty()) {
    std::fprintf(stderr, "delfs: error: %s\n", err.c_str());
    return kExitWrite;
  }
  if (!quiet) std::printf("  wrote %s\n", path.c_str());
  return kExitOk;
}

int run_check_2d(const std::string& input, const std::string& node_path, bool quiet,
                 bool strict, const std::string& plot) {
  ReadOptions read;
  read.strict = strict;
  Result<Plc2> plc = load_plc2(input, read);
  if (!plc) return fail(plc.error());
  if (!quiet) print_warnings(plc->warnings, plc->source);
  // The result is delfs's own file: read it exactly as written (no merging).
  Read2Options exact;
  exact.strict = true;
  Result<Plc2> out = read_triangle_node(node_path, exact);
  if (!out) return fail(out.error());
  if (auto e = check_input_points_first(*plc, *out, node_path)) return fail(*e);
  const CheckReport2d report = check_2d(*plc, out->points);
  if (!quiet) {
    std::printf("%s against %s: %zu input points, %zu vertices; lfs by brute force\n",
                node_path.c_str(), input.c_str(), plc->points.size(), out->points.size());
    std::printf("  %-26s %-9s %-13s\n", "bound (Theorems 1-3)", "constant", "worst ratio");
    for (const BoundCheck& b : report.bounds) print_bound(b, "at point");
  }
  if (const int code = write_ratio_plot(plot, ratio_plot_svg_2d(report), quiet)) return code;
  return report.all_hold() ? kExitOk : kExitCheckFailed;
}

int run_check_3d(const std::string& input, const std::string& node_path, const EstimateArgs& args,
                 bool quiet, const std::string& plot) {
  Result<Plc3> plc = load_plc3(input, args.read_options());
  if (!plc) return fail(plc.error());
  if (!args.silent) print_warnings(plc->warnings, plc->source);
  Read3Options exact;  // the result is delfs's own file: read it exactly as written
  exact.strict = true;
  Result<Plc3> out = read_plc3(node_path, exact);
  if (!out) return fail(out.error());
  if (auto e = check_input_points_first(*plc, *out, node_path)) return fail(*e);
  std::string problem;
  const CheckReport3d report = check_3d(*plc, out->points, problem);
  if (!problem.empty()) return fail(Error{PlcError::kSyntax, node_path, 0, {}, problem});
  if (!quiet) {
    std::printf("%s against %s: %zu vertices, %zu subsegments on %zu input segments; lfs and "
                "fs_1 by brute force\n",
                node_path.c_str(), input.c_str(), out->points.size(), report.subsegments.size(),
                plc->segments.size());
    std::printf("  %-26s %-9s %-13s\n", "bound (Theorems 4, 5)", "constant", "worst ratio");
    std::printf("  %-26s %-9s %-13.6g %-5s subsegment %lld\n", "|s| >= min(fs_1/16, lfs/4)", "1",
                report.lower_worst_ratio, report.lower_holds ? "holds" : "FAILS",
                static_cast<long long>(report.lower_worst_item));
    for (std::size_t i = 0; i < report.bounds.size(); ++i) {
      print_bound(report.bounds[i], "subsegment", i < 2);
    }
    std::printf("  (Theorem 4 needs one of its two lower bounds per subsegment: the first line; "
                "the next two rows show each alone, met or not)\n");
  }
  if (const int code = write_ratio_plot(plot, ratio_plot_svg_3d(report), quiet)) return code;
  return report.all_hold() ? kExitOk : kExitCheckFailed;
}

int run_check(const std::string& input, const std::string& node_path, const EstimateArgs& args,
              bool quiet, const std::string& plot) {
  Result<InputDimension> dim = detect_dimension(input);
  if (!dim) return fail(dim.error());
  if (*dim == InputDimension::k3) return run_check_3d(input, node_path, args, quiet, plot);
  return run_check_2d(input, node_path, quiet, args.strict, plot);
}

/// NAME.report.json beside NAME.lfs.json (or RESULT.report.json for another name).
std::string default_report_path(const std::string& json_path) {
  const std::string suffix = ".lfs.json";
  std::string base = json_path;
  if (base.size() > suffix.size() && base.compare(base.size() - suffix.size(), suffix.size(), suffix) == 0) {
    base.resize(base.size() - suffix.size());
  } else {
    base = (fs::path(base).parent_path() / fs::path(base).stem()).string();
  }
  return base + ".report.json";
}

int run_report(const std::string& json_path, std::size_t top, const std::string& out_path,
               bool quiet) {
  Result<ThinReport> report = thin_report_from_json(json_path, top);
  if (!report) return fail(report.error());
  const std::string path = out_path.empty() ? default_report_path(json_path) : out_path;
  const std::string err = write_text_file(path, thin_report_json(*report));
  if (!err.empty()) {
    std::fprintf(stderr, "delfs: error: %s\n", err.c_str());
    return kExitWrite;
  }
  if (!quiet) {
    std::printf("%s (input %s): the %zu thinnest of %zu %s\n%s  wrote %s\n", json_path.c_str(),
                report->input.c_str(), report->spots.size(), report->items,
                report->dimension == 2 ? "input points" : "subsegments",
                thin_spots_table(report->spots, report->dimension, report->first_id).c_str(),
                path.c_str());
  }
  return kExitOk;
}

int run_example(const std::string& name, const std::string& out_dir, bool quiet) {
  const std::vector<std::string> names = paper_example_names();
  std::vector<std::string> which;
  if (name == "all") {
    which = names;
  } else {
    which.push_back(name);
  }
  for (const std::string& n : which) {
    std::optional<Plc3> plc = paper_example(n);
    if (!plc) {
      std::string list;
      for (const std::string& k : names) list += (list.empty() ? "" : ", ") + k;
      std::fprintf(stderr, "delfs: error: no example named '%s'; the examples are %s, or all.\n",
                   n.c_str(), list.c_str());
      return kExitBadInput;
    }
    const fs::path dir = out_dir.empty() ? fs::path(".") : fs::path(out_dir);
    std::vector<std::string> written;
    const std::string poly = tetgen_poly_text(*plc, n);
    const OutputFile file{".poly", OutputKind::kMesh,
                          [&poly](OutputStream& out) { out.write(poly); }};
    if (const int code = write_outputs((dir / n).string(), {file}, written)) {
      return code;
    }
    if (!quiet) std::printf("wrote %s\n", written.front().c_str());
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"delfs: local feature size of piecewise linear complexes by Delaunay refinement "
               "(Rand and Walkington)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "delfs " DELFS_VERSION_STRING);

  EstimateArgs est;
  auto* estimate = app.add_subcommand(
      "estimate", "Estimate lfs of a PLC (2D: Algorithm 1 or 3; 3D: Algorithm 4).");
  estimate->add_option("input", est.input,
                       "input PLC: 2D Triangle .poly/.node; 3D TetGen .poly/.smesh, OFF, STL")
      ->required();
  estimate->add_option("-o,--output", est.out_dir, "output folder (default: beside the input)");
  estimate->add_option("--algorithm", est.algorithm,
                       "lfs: Algorithm 3, any input angles (default); ruppert: Algorithm 1, "
                       "non-acute input only")
      ->check(CLI::IsMember({"lfs", "ruppert"}));
  estimate->add_flag("--force", est.force,
                     "run Algorithm 1 on acute input anyway (termination not guaranteed)");
  estimate->add_option("--max-vertices", est.max_vertices,
                       "stop (exit 3, partial result) at this many vertices")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  estimate->add_option("--time-limit", est.time_limit,
                       "stop (exit 3, partial result) after this many seconds of refinement")
      ->check(CLI::NonNegativeNumber);
  estimate->add_flag("--no-svg", est.no_svg, "do not write the SVG pictures");
  estimate->add_flag("--no-vtu", est.no_vtu, "do not write NAME.vtu (ParaView, meshio)");
  estimate->add_flag("--tets", est.tets, "3D: NAME.vtu also holds the Delaunay tetrahedra");
  estimate->add_option("--sizing", est.sizing,
                       "also write a sizing field for a mesher: tetgen (NAME.1.mtr with the "
                       "refined PLC, 3D: NAME.1.smesh; 2D: NAME.1.poly and NAME.1.area for "
                       "Triangle) or gmsh (NAME.geo, NAME.pos)")
      ->check(CLI::IsMember({"tetgen", "gmsh"}));
  estimate->add_option("--gradation", est.gradation,
                       "gradation g of the sizing function (its slope along the mesh)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  estimate->add_flag("--timings", est.timings,
                     "write the seconds of each phase into NAME.lfs.json (they differ from run "
                     "to run; without them the outputs are byte-identical)");
  estimate->add_option("--step2a", est.step2a,
                       "3D: Step 2a splits subsegments into fourths (the paper's proof, default) "
                       "or halves (about half the output)")
      ->check(CLI::IsMember({"fourths", "halves"}));
  estimate->add_flag("--snapshots", est.snapshots,
                     "3D: also write NAME.step-S.node/.edge/.face after every step");
  estimate->add_flag("--merge-coplanar", est.merge_coplanar,
                     "3D: merge adjacent coplanar faces (OFF, STL) into one face (coplanar "
                     "within --planarity-tolerance)");
  estimate->add_option("--planarity-tolerance", est.planarity_tolerance,
                       "3D: accept faces whose points are within this distance of their plane, "
                       "relative to the face's size (0: exactly planar only; default: TetGen's "
                       "-T default)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  estimate->add_option("--weld-tolerance", est.weld_tolerance,
                       "STL: weld vertices closer than this (model units; default 0: exact)")
      ->check(CLI::NonNegativeNumber);
  estimate->add_option("--picture-faces", est.picture_faces,
                       "3D: per-face pictures only for inputs with at most this many faces")
      ->capture_default_str();
  estimate->add_flag("--strict", est.strict,
                     "refuse what Triangle and TetGen accept with a warning (duplicate points, "
                     "marker flags other than 0/1, facets of free segments, ...)");
  estimate->add_flag("-q,--quiet", est.quiet, "no progress and no summary (warnings are still "
                     "printed)");

  std::string check_input, check_node;
  bool check_quiet = false;
  auto* check = app.add_subcommand(
      "check", "Check an estimate against brute-force lfs and the theorem bounds.");
  check->add_option("input", check_input, "the input PLC")->required();
  check->add_option("output", check_node, "the result's .node file (input points first)")
      ->required();
  check->add_flag("-q,--quiet", check_quiet, "print nothing; the exit code says");
  EstimateArgs check_args;
  check->add_flag("--merge-coplanar", check_args.merge_coplanar,
                  "3D: merge coplanar faces as estimate did");
  check->add_option("--weld-tolerance", check_args.weld_tolerance, "STL: as for estimate")
      ->check(CLI::NonNegativeNumber);
  check->add_option("--planarity-tolerance", check_args.planarity_tolerance,
                    "3D: as for estimate")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  check->add_flag("--strict", check_args.strict, "read the input as estimate --strict did");
  std::string check_plot;
  check->add_option("--plot", check_plot,
                    "write an SVG plot of estimate/reference for every item against the bounds");

  std::string report_json, report_out;
  std::size_t report_top = 10;
  bool report_quiet = false;
  auto* report = app.add_subcommand(
      "report", "List the thinnest spots of a result and the input features that make them thin.");
  report->add_option("result", report_json, "the NAME.lfs.json that estimate wrote")->required();
  report->add_option("--top", report_top, "how many spots")->capture_default_str()
      ->check(CLI::PositiveNumber);
  report->add_option("--json", report_out,
                     "write the report as JSON here (default: NAME.report.json beside the result)");
  report->add_flag("-q,--quiet", report_quiet, "print nothing; write the JSON only");

  std::string example_name, example_dir;
  bool example_quiet = false;
  auto* example = app.add_subcommand(
      "example", "Write one of the paper's examples as a TetGen .poly file.");
  example->add_option("name", example_name, "three-squares, pyramid, wheel, nonconvex, or all")
      ->required();
  example->add_option("-o,--output", example_dir, "output folder (default: here)");
  example->add_flag("-q,--quiet", example_quiet, "print nothing");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "delfs: error: %s (see delfs --help).\n", e.what());
    return kExitBadInput;
  }
  std::string command_line;
  for (int i = 1; i < argc; ++i) command_line += (i > 1 ? " " : "") + std::string(argv[i]);
  if (*estimate) return run_estimate(est, command_line);
  check_args.silent = check_quiet;
  if (*check) return run_check(check_input, check_node, check_args, check_quiet, check_plot);
  if (*report) return run_report(report_json, report_top, report_out, report_quiet);
  if (*example) return run_example(example_name, example_dir, example_quiet);
  return kExitBadInput;
}
