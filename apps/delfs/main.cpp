// SPDX-License-Identifier: GPL-3.0-or-later
// The delfs command-line tool: argument parsing, messages, exit codes. No geometry here.
//
// Exit codes: 0 success; 1 `check` found a bound that fails; 2 bad input or usage (nothing
// written); 3 a budget stopped the run (partial result written); 4 output not writable.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/clock.h"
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
#include "delfs/run_plan.h"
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

int report_partial(const std::string& message) {
  std::fprintf(stderr, "delfs: stopped: %s; the partial result was written and is marked "
               "partial in the JSON.\n", message.c_str());
  return kExitBudget;
}

/// Thin spots shown after every estimate (the full list: `delfs report`).
constexpr std::size_t kSummarySpots = 5;

bool same_point(const Point2& p, const Point2& q) { return p.x == q.x && p.y == q.y; }
bool same_point(const Point3& p, const Point3& q) { return p.x == q.x && p.y == q.y && p.z == q.z; }

/// Ctrl-C and SIGTERM: the first asks the run to stop (the run ends within a second, as a
/// budget stops it, and its partial result is written and marked "cancelled"); a second
/// one quits at once, removing the temporary files of outputs being written.
std::atomic<bool> g_cancel{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_cancel.load()) {
    remove_temporary_outputs();
    _exit(128 + sig);
  }
  g_signal = sig;
  g_cancel.store(true);
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

/// The options of `delfs estimate` that are not the plan's: where the input is, where the
/// outputs go, what is printed.
struct EstimateArgs {
  RunPlan plan;
  bool quiet = false;
};

/// Says why the overall picture was not written when the result was too large for it.
void print_picture_note(const RunManifest& m, const RunPlan& plan) {
  if (plan.outputs.html && m.count(OutputKind::kViewer) == 0 && m.write_error.empty()) {
    std::printf("  (%s.html, the viewer, is written for results of at most %zu triangles: "
                "--viewer-triangles)\n", m.base.c_str(), plan.outputs.viewer_triangles);
  }
  if (!plan.outputs.svg || m.vertices <= plan.outputs.picture_vertices) return;
  if (m.dimension == 3) {
    std::printf("  (the overall and per-step pictures are written for results and steps of at "
                "most %zu vertices: --picture-vertices)\n", plan.outputs.picture_vertices);
    return;
  }
  std::printf("  (the overall picture is written for results of at most %zu vertices: "
              "--picture-vertices)\n", plan.outputs.picture_vertices);
}

void print_summary(const RunManifest& m, const RunPlan& plan) {
  if (m.dimension == 2) {
    std::printf("%s: %zu input points, %zu segments; %s: %zu vertices (%zu inserted), %.3f s\n",
                m.input.c_str(), m.input_points, m.segments,
                plan.algorithm == Algorithm2d::kLfs ? "Algorithm 3" : "Algorithm 1", m.vertices,
                m.vertices - m.input_points, m.seconds_refine);
    std::printf("  lfs estimate N(q0): smallest %.6g, largest %.6g\n", m.smallest_estimate,
                m.largest_estimate);
    for (const WrittenOutput& w : m.files) std::printf("  wrote %s\n", w.path.c_str());
    print_picture_note(m, plan);
  } else {
    std::printf("%s: %zu input points, %zu segments, %zu faces; Algorithm 4 (Step 2a in %s): "
                "%zu vertices, %zu subsegments, %.3f s\n",
                m.input.c_str(), m.input_points, m.segments, m.faces,
                plan.step2a == Step2aSplit::kHalves ? "halves" : "fourths", m.vertices,
                m.subsegments, m.seconds_refine);
    const Planarity& planar = m.planarity;
    if (planar.faces_off_plane > 0) {
      std::printf("  %zu face(s) planar only up to rounding (tolerance %g): worst relative "
                  "deviation %.2g, face %lld (point %lld); the bounds hold up to it (docs/formats.md, "
                  "\"Faces that are planar up to rounding\")\n",
                  planar.faces_off_plane, plan.read.planarity_tolerance, planar.worst_deviation,
                  static_cast<long long>(planar.face), static_cast<long long>(planar.point));
    }
    std::printf("  vertices after each step:");
    for (const StepRecord& s : m.steps) std::printf(" %s: %zu", s.step.c_str(), s.vertices);
    std::printf("\n");
    for (const WrittenOutput& w : m.files) {
      if (w.kind != OutputKind::kFacePicture) std::printf("  wrote %s\n", w.path.c_str());
    }
    print_picture_note(m, plan);
    if (const std::size_t pictures = m.count(OutputKind::kFacePicture); pictures > 0) {
      std::printf("  wrote %zu per-face pictures %s.face-F.step-S.svg\n", pictures, m.base.c_str());
    } else if (plan.outputs.svg && m.faces > plan.outputs.picture_faces) {
      std::printf("  (per-face pictures are written for inputs of at most %zu faces: "
                  "--picture-faces)\n", plan.outputs.picture_faces);
    }
  }
  if (m.expected_elements >= 0) {
    const char* mesher = plan.outputs.sizing == "gmsh" ? "gmsh" : m.dimension == 3 ? "TetGen" : "Triangle";
    std::printf("  expected mesh with these sizes: about %.0f %s from %s (sum over the domain of "
                "the %s's measure over a regular %s of edge h)\n",
                m.expected_elements, m.dimension == 3 ? "tetrahedra" : "triangles", mesher,
                m.dimension == 3 ? "tetrahedron" : "triangle", m.dimension == 3 ? "tetrahedron" : "triangle");
  }
  if (!m.picture_spots.empty()) {
    // The spots the picture and the viewer number, as `delfs report` ranks them.
    const bool png = m.count(OutputKind::kThinPicture) > 0;
    std::printf("  thinnest spots (numbered as in %s.%s; delfs report %s.lfs.json lists more):\n",
                m.base.c_str(), png ? "png" : "html", m.base.c_str());
    for (std::size_t k = 0; k < m.picture_spots.size() && k < kSummarySpots; ++k) {
      std::printf("  %4d  %s\n", m.picture_spots[k].rank, m.picture_spots[k].sentence.c_str());
    }
  } else if (!m.thin_spots.empty()) {
    std::printf("  smallest estimates (delfs report %s.lfs.json names the features that make "
                "them thin):\n%s",
                m.base.c_str(), smallest_estimates_table(m.thin_spots, m.dimension, m.first_id).c_str());
  }
}

int run_estimate(EstimateArgs& args, const std::string& command_line) {
  RunPlan& plan = args.plan;
  plan.command_line = command_line;
  plan.summary_spots = args.quiet ? 0 : kSummarySpots;
  ProgressPrinter progress(args.quiet);
  RunHooks hooks;
  hooks.progress = [&](const Progress& p) { progress(p); };
  hooks.cancel = &g_cancel;
  hooks.warnings = print_warnings;
  if (!args.quiet) {
    hooks.notice = [](const std::string& s) { std::fprintf(stderr, "delfs: warning: %s\n", s.c_str()); };
  }
  install_stop_handlers();
  Result<RunManifest> m = execute(plan, hooks);
  progress.finish();
  if (!m) return fail(m.error());
  if (!m->write_error.empty()) {
    std::fprintf(stderr, "delfs: error: %s\n", m->write_error.c_str());
    return kExitWrite;
  }
  if (m->write_stopped) {
    std::fprintf(stderr, "delfs: stopped while writing the outputs: %zu file%s written, the "
                 "others left as they were.\n", m->files.size(), m->files.size() == 1 ? "" : "s");
    return 128 + (g_signal != 0 ? static_cast<int>(g_signal) : SIGINT);
  }
  if (!args.quiet) print_summary(*m, plan);
  if (m->status == RunStatus::kCancelled) {
    std::fprintf(stderr, "delfs: stopped: %s; the partial result was written and is marked "
                 "cancelled in the JSON.\n", m->stop_message.c_str());
    return 128 + (g_signal != 0 ? static_cast<int>(g_signal) : SIGINT);
  }
  if (m->status != RunStatus::kComplete) return report_partial(m->stop_message);
  return kExitOk;
}

/// A number option's rule as a CLI11 check whose sentence reads like the run plan's
/// ("must be 0 or more, not '-1'"), not CLI11's range with the largest double spelled out.
CLI::Validator number_rule(PlanOption::Check check) {
  const bool positive = check == PlanOption::Check::kPositive;
  return CLI::Validator(
      [positive](std::string& text) -> std::string {
        double x = 0;
        if (!CLI::detail::lexical_cast(text, x) || !std::isfinite(x)) {
          return "must be a number, not '" + text + "'";
        }
        if (positive ? !(x > 0) : !(x >= 0)) {
          return std::string(positive ? "must be positive" : "must be 0 or more") + ", not '" +
                 text + "'";
        }
        return {};
      },
      positive ? "NUMBER > 0" : "NUMBER >= 0");
}

/// Declares `delfs estimate`'s plan options from the plan's table (run_plan.h), so that the
/// command line, Python and the JSON record name and default them alike. `groups`: which
/// ones (check takes the reading options only).
void add_plan_options(CLI::App& app, RunPlan& plan, std::initializer_list<PlanOption::Group> groups) {
  for (const PlanOption& o : plan_options()) {
    if (std::find(groups.begin(), groups.end(), o.group) == groups.end()) continue;
    std::string flag = "--" + std::string(o.name);
    std::replace(flag.begin(), flag.end(), '_', '-');
    std::visit(
        [&](auto&& field) {
          using F = std::decay_t<decltype(field)>;
          if constexpr (std::is_same_v<F, PlanOption::Choice>) {
            std::vector<std::string> choices;
            for (const std::string& c : o.choices) {
              if (!c.empty()) choices.push_back(c);
            }
            app.add_option_function<std::string>(
                   flag, [&plan, set = field.set](const std::string& v) { set(plan, v); }, o.help)
                ->check(CLI::IsMember(choices));
          } else if constexpr (std::is_same_v<F, bool& (*)(RunPlan&)>) {
            if (o.cli_negated != nullptr) {
              std::string negated = "--no-" + flag.substr(2);
              app.add_flag_function(
                  negated, [&plan, field](std::int64_t) { field(plan) = false; }, o.cli_negated);
            } else {
              app.add_flag(flag, field(plan), o.help);
            }
          } else {
            CLI::Option* opt = app.add_option(flag, field(plan), o.help)->capture_default_str();
            if (o.check != PlanOption::Check::kNone) opt->check(number_rule(o.check));
          }
        },
        o.field);
  }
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

int run_check_2d(const std::string& input, const std::string& node_path, const ReadOptions& read,
                 bool quiet, const std::string& plot) {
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

int run_check_3d(const std::string& input, const std::string& node_path, const ReadOptions& read,
                 bool quiet, const std::string& plot) {
  Result<Plc3> plc = load_plc3(input, read);
  if (!plc) return fail(plc.error());
  if (!quiet) print_warnings(plc->warnings, plc->source);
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

int run_check(const std::string& input, const std::string& node_path, const ReadOptions& read,
              bool quiet, const std::string& plot) {
  Result<InputDimension> dim = detect_dimension(input);
  if (!dim) return fail(dim.error());
  if (*dim == InputDimension::k3) return run_check_3d(input, node_path, read, quiet, plot);
  return run_check_2d(input, node_path, read, quiet, plot);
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

int run_report(const std::string& json_path, std::size_t top, ThinRanking ranking,
               const std::string& out_path,
               bool quiet) {
  Result<ThinReport> report = thin_report_from_json(json_path, top, ranking);
  if (!report) return fail(report.error());
  const std::string path = out_path.empty() ? default_report_path(json_path) : out_path;
  const std::string err = write_text_file(path, thin_report_json(*report));
  if (!err.empty()) {
    std::fprintf(stderr, "delfs: error: %s\n", err.c_str());
    return kExitWrite;
  }
  if (!quiet) {
    std::printf("%s (input %s): the %zu thinnest spots by %s, of %zu %s\n%s  wrote %s\n", json_path.c_str(),
                report->input.c_str(), report->spots.size(),
                ranking == ThinRanking::kLfs ? "lfs" : "estimate", report->items,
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
    const std::string path = (dir / n).string() + ".poly";
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (const std::string err = write_text_file(path, tetgen_poly_text(*plc, n)); !err.empty()) {
      std::fprintf(stderr, "delfs: error: %s\n", err.c_str());
      return kExitWrite;
    }
    if (!quiet) std::printf("wrote %s\n", path.c_str());
  }
  return kExitOk;
}

/// `delfs size-at BACKGROUND QUERY.node`: h at a mesher's nodes, as a TetGen .mtr beside
/// them (or OUT), written atomically.
int run_size_at(std::string background, const std::string& query, std::string out,
                double gradation, bool quiet) {
  if (background.size() > 5 && background.compare(background.size() - 5, 5, ".node") == 0) {
    background.resize(background.size() - 5);
  }
  const Result<std::vector<double>> sizes = sizes_at_nodes(background, query, gradation);
  if (!sizes) return fail(sizes.error());
  if (out.empty()) out = (fs::path(query).parent_path() / fs::path(query).stem()).string() + ".mtr";
  if (const std::string err = write_text_file(out, mtr_text(*sizes)); !err.empty()) {
    std::fprintf(stderr, "delfs: error: %s\n", err.c_str());
    return kExitWrite;
  }
  if (!quiet) std::printf("wrote %s (%zu sizes)\n", out.c_str(), sizes->size());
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
  estimate->add_option("input", est.plan.input,
                       "input PLC: 2D Triangle .poly/.node; 3D TetGen .poly/.smesh, OFF, STL")
      ->required();
  estimate->add_option("-o,--output", est.plan.out_dir, "output folder (default: beside the input)");
  add_plan_options(*estimate, est.plan,
                   {PlanOption::Group::kRefine, PlanOption::Group::kOutput, PlanOption::Group::kRead});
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
  RunPlan check_plan;
  add_plan_options(*check, check_plan, {PlanOption::Group::kRead});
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
  std::string report_by = "lfs";
  report->add_option("--by", report_by,
                     "rank by lfs (walls and gaps, grouped, the default) or by the estimate "
                     "(angle-driven spots listed apart)")
      ->capture_default_str()
      ->check(CLI::IsMember({"lfs", "estimate"}));

  std::string example_name, example_dir;
  bool example_quiet = false;
  auto* example = app.add_subcommand(
      "example", "Write one of the paper's examples as a TetGen .poly file.");
  example->add_option("name", example_name, "three-squares, pyramid, wheel, nonconvex, or all")
      ->required();
  example->add_option("-o,--output", example_dir, "output folder (default: here)");
  example->add_flag("-q,--quiet", example_quiet, "print nothing");

  std::string size_background, size_query, size_out;
  double size_gradation = kDefaultGradation;
  bool size_quiet = false;
  auto* size_at = app.add_subcommand(
      "size-at", "Write h at the nodes of a mesher's mesh as a TetGen .mtr (scripts/delfs-tetgen).");
  size_at->add_option("background", size_background,
                      "the background mesh with sizes: BACKGROUND.node and BACKGROUND.mtr "
                      "(NAME.tetgen.b of --sizing tetgen)")
      ->required();
  size_at->add_option("nodes", size_query, "the mesher's nodes, a TetGen .node file")->required();
  size_at->add_option("-o,--output", size_out, "the .mtr to write (default: beside the nodes)");
  size_at->add_option("--gradation", size_gradation,
                      "gradation g of the sizing function outside the background mesh")
      ->capture_default_str();
  size_at->add_flag("-q,--quiet", size_quiet, "print nothing");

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
  if (*check) return run_check(check_input, check_node, check_plan.read, check_quiet, check_plot);
  if (*report) {
    return run_report(report_json, report_top,
                      report_by == "estimate" ? ThinRanking::kEstimate : ThinRanking::kLfs, report_out,
                      report_quiet);
  }
  if (*example) return run_example(example_name, example_dir, example_quiet);
  if (*size_at) return run_size_at(size_background, size_query, size_out, size_gradation, size_quiet);
  return kExitBadInput;
}
