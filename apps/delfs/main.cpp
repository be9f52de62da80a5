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
#include <string>
#include <vector>

#include "delfs/check.h"
#include "delfs/error.h"
#include "delfs/estimate_2d.h"
#include "delfs/io.h"
#include "delfs/validate.h"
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

/// Progress on stderr for runs over about a second: one updating line on a terminal,
/// a plain line every few seconds otherwise; nothing with --quiet.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}
  void operator()(const Progress& p) {
    if (quiet_) return;
    const double t = seconds_since(start_);
    if (t < 1.0 || t - last_ < (tty_ ? 0.2 : 5.0)) return;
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
  bool no_svg = false;
};

std::string stem_of(const std::string& path) { return fs::path(path).stem().string(); }

int run_estimate_2d(const EstimateArgs& args, const std::string& command_line) {
  RunInfo info;
  info.input = args.input;
  info.command_line = command_line;
  auto t = Clock::now();
  Result<Plc2> plc = read_plc2(args.input);
  if (!plc) return fail(plc.error());
  info.seconds_read = seconds_since(t);
  t = Clock::now();
  if (auto e = validate(*plc)) return fail(*e);
  info.seconds_validate = seconds_since(t);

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

  const std::string dir =
      args.out_dir.empty() ? fs::path(args.input).parent_path().string() : args.out_dir;
  std::error_code ec;
  if (!dir.empty()) fs::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "delfs: error: cannot create output folder %s: %s.\n", dir.c_str(),
                 ec.message().c_str());
    return kExitWrite;
  }
  const fs::path base = fs::path(dir.empty() ? "." : dir) / stem_of(args.input);
  t = Clock::now();
  struct Out {
    std::string suffix, content;
  };
  std::vector<Out> outs = {{".1.node", node_file_2d(*plc, *r)},
                           {".1.ele", ele_file_2d(*plc, *r)},
                           {".1.edge", edge_file_2d(*plc, *r)}};
  if (!args.no_svg) outs.push_back({".svg", svg_2d(*plc, *r)});
  info.seconds_write = seconds_since(t);
  outs.push_back({".lfs.json", lfs_json_2d(*plc, *r, info)});
  std::vector<std::string> written;
  for (const Out& o : outs) {
    const std::string path = base.string() + o.suffix;
    const std::string err = write_text_file(path, o.content);
    if (!err.empty()) {
      std::fprintf(stderr, "delfs: error: %s\n", err.c_str());
      return kExitWrite;
    }
    written.push_back(path);
  }
  if (!args.quiet) {
    double lo = r->estimates.empty() ? 0 : r->estimates[0], hi = lo;
    for (double e : r->estimates) {
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
    std::printf("%s: %zu input points, %zu segments; %s: %zu vertices (%zu inserted), %.3f s\n",
                args.input.c_str(), plc->points.size(), plc->segments.size(),
                options.algorithm == Algorithm2d::kLfs ? "Algorithm 3" : "Algorithm 1",
                r->vertices.size(), r->vertices.size() - r->input_points,
                r->seconds_triangulate + r->seconds_refine);
    std::printf("  lfs estimate N(q0): smallest %.6g, largest %.6g\n", lo, hi);
    for (const std::string& w : written) std::printf("  wrote %s\n", w.c_str());
  }
  if (r->status != RunStatus::kComplete) {
    std::fprintf(stderr, "delfs: stopped: %s; the partial result was written and is marked "
                 "partial in the JSON.\n", r->stop_message.c_str());
    return kExitBudget;
  }
  return kExitOk;
}

int run_estimate(const EstimateArgs& args, const std::string& command_line) {
  Result<InputDimension> dim = detect_dimension(args.input);
  if (!dim) return fail(dim.error());
  if (*dim == InputDimension::k3) {
    std::fprintf(stderr, "delfs: error: %s is a 3D PLC; 3D estimation (Algorithm 4) is not "
                 "available in this version.\n", args.input.c_str());
    return kExitBadInput;
  }
  return run_estimate_2d(args, command_line);
}

int run_check(const std::string& input, const std::string& node_path, bool quiet) {
  Result<InputDimension> dim = detect_dimension(input);
  if (!dim) return fail(dim.error());
  if (*dim == InputDimension::k3) {
    std::fprintf(stderr, "delfs: error: %s is a 3D PLC; checking 3D results is not available in "
                 "this version.\n", input.c_str());
    return kExitBadInput;
  }
  Result<Plc2> plc = read_plc2(input);
  if (!plc) return fail(plc.error());
  if (auto e = validate(*plc)) return fail(*e);
  Result<Plc2> out = read_triangle_node(node_path);
  if (!out) return fail(out.error());
  if (out->points.size() < plc->points.size()) {
    return fail(Error{PlcError::kTruncated, node_path, 0, {},
                      fmt::format("has {} vertices but the input has {} points; the input points "
                                  "must come first, in input order.",
                                  out->points.size(), plc->points.size())});
  }
  for (std::size_t i = 0; i < plc->points.size(); ++i) {
    const Point2 &p = plc->points[i], &q = out->points[i];
    if (p.x != q.x || p.y != q.y) {
      return fail(Error{PlcError::kSyntax, node_path,
                        out->point_lines.empty() ? 0 : out->point_lines[i],
                        {static_cast<std::int64_t>(i) + out->first_id},
                        fmt::format("vertex {} is ({:.17g}, {:.17g}) but input point {} is "
                                    "({:.17g}, {:.17g}); the input points must come first, in "
                                    "input order.",
                                    i + out->first_id, q.x, q.y, i + plc->first_id, p.x, p.y)});
    }
  }
  const CheckReport2d report = check_2d(*plc, out->points);
  if (!quiet) {
    std::printf("%s against %s: %zu input points, %zu vertices; lfs by brute force\n",
                node_path.c_str(), input.c_str(), plc->points.size(), out->points.size());
    std::printf("  %-28s %-10s %-14s %-6s %s\n", "bound", "constant", "worst ratio", "point", "");
    for (const BoundCheck& b : report.bounds) {
      std::printf("  %-28s %-10.6g %-14.6g %-6lld %s  (N = %.6g, lfs = %.6g)\n", b.name.c_str(),
                  b.bound, b.worst_ratio, static_cast<long long>(b.worst_item),
                  b.holds ? "holds" : "FAILS", b.worst_estimate, b.worst_reference);
    }
  }
  return report.all_hold() ? kExitOk : kExitCheckFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"delfs: local feature size of piecewise linear complexes by Delaunay refinement "
               "(Rand and Walkington)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "delfs 0.1.0");

  EstimateArgs est;
  auto* estimate = app.add_subcommand("estimate", "Estimate lfs of a PLC (2D: Triangle .poly/.node).");
  estimate->add_option("input", est.input, "input PLC (.poly or .node)")->required();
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
  estimate->add_flag("--no-svg", est.no_svg, "do not write the SVG picture");
  estimate->add_flag("-q,--quiet", est.quiet, "no progress and no summary");

  std::string check_input, check_node;
  bool check_quiet = false;
  auto* check = app.add_subcommand(
      "check", "Check an estimate against brute-force lfs and the theorem bounds.");
  check->add_option("input", check_input, "the input PLC")->required();
  check->add_option("output", check_node, "the result's .node file (input points first)")
      ->required();
  check->add_flag("-q,--quiet", check_quiet, "print nothing; the exit code says");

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
  if (*check) return run_check(check_input, check_node, check_quiet);
  return kExitBadInput;
}
