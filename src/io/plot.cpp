// SPDX-License-Identifier: GPL-3.0-or-later
// `delfs check --plot`: estimate / reference ratios against the theorems' bounds, on log
// axes, one marker per checked item (write.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "delfs/check.h"
#include "delfs/write.h"
#include "io/svg_common.h"

namespace delfs {
namespace {

struct PlotItem {
  double reference = 0;  ///< x: lfs(q0), fs_1(s) or lfs(s)
  double ratio = 0;      ///< y: estimate / reference
  bool fails = false;
};

struct PlotBound {
  double value = 0;
  std::string label;
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<PlotItem> items;
  std::vector<PlotBound> bounds;
};

constexpr double kPanelWidth = 560, kPanelHeight = 400;
constexpr double kLeft = 72, kRight = 24, kTop = 44, kBottom = 56;

/// A log10 range covering `values` (positive, finite ones), widened a little so markers
/// are not cut at the frame, and to at least a tenth of a decade.
std::pair<double, double> log_range(const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const double v : values) {
    if (!(v > 0) || !std::isfinite(v)) continue;
    lo = std::min(lo, std::log10(v));
    hi = std::max(hi, std::log10(v));
  }
  if (!std::isfinite(lo)) return {-1, 1};
  const double pad = std::max(0.05 * (hi - lo), 0.05);
  return {lo - pad, hi + pad};
}

/// Items with a non-positive or infinite value cannot sit on a log axis; they are pinned
/// to the frame so that every item still has its marker.
double clamp_log(double v, double lo, double hi) {
  if (!(v > 0)) return lo;
  if (!std::isfinite(v)) return hi;
  return std::clamp(std::log10(v), lo, hi);
}

std::string tick_label(int decade) {
  if (decade == 0) return "1";
  if (decade == 1) return "10";
  if (decade == -1) return "0.1";
  return fmt::format("1e{}", decade);
}

void draw_panel(TextStream& out, const Panel& panel, double left_edge) {
  std::vector<double> xs, ys;
  for (const PlotItem& it : panel.items) {
    xs.push_back(it.reference);
    ys.push_back(it.ratio);
  }
  for (const PlotBound& b : panel.bounds) ys.push_back(b.value);
  // Plain variables, not structured bindings: clang 14 (the fuzz build) cannot capture those.
  const auto x_range = log_range(xs), y_range = log_range(ys);
  const double x_lo = x_range.first, x_hi = x_range.second;
  const double y_lo = y_range.first, y_hi = y_range.second;
  const double plot_w = kPanelWidth - kLeft - kRight, plot_h = kPanelHeight - kTop - kBottom;
  const double x0 = left_edge + kLeft, y0 = kTop;
  auto px = [&](double lx) { return x0 + (lx - x_lo) / (x_hi - x_lo) * plot_w; };
  auto py = [&](double ly) { return y0 + (y_hi - ly) / (y_hi - y_lo) * plot_h; };

  out.format("<g class=\"panel\" font-family=\"sans-serif\" font-size=\"12\">\n");
  out.format("<text x=\"{:.1f}\" y=\"24\" font-size=\"14\">{}</text>\n", x0,
             svg_escape(panel.title));
  out.format("<rect class=\"frame\" x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" "
             "height=\"{:.2f}\" fill=\"none\" stroke=\"black\"/>\n",
             x0, y0, plot_w, plot_h);
  // Decade grid lines and labels on both axes.
  std::string grid;
  for (int d = static_cast<int>(std::ceil(x_lo)); d <= static_cast<int>(std::floor(x_hi)); ++d) {
    svg_append_line(grid, px(d), y0, px(d), y0 + plot_h);
    out.format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\">{}</text>\n", px(d),
               y0 + plot_h + 16, tick_label(d));
  }
  for (int d = static_cast<int>(std::ceil(y_lo)); d <= static_cast<int>(std::floor(y_hi)); ++d) {
    svg_append_line(grid, x0, py(d), x0 + plot_w, py(d));
    out.format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"end\">{}</text>\n", x0 - 6,
               py(d) + 4, tick_label(d));
  }
  if (!grid.empty()) {
    out.format("<path class=\"grid\" d=\"{}\" stroke=\"#dddddd\" fill=\"none\"/>\n", grid);
  }
  out.format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\">{}</text>\n",
             x0 + plot_w / 2, y0 + plot_h + 38, svg_escape(panel.x_label));
  out.format("<text transform=\"translate({:.2f} {:.2f}) rotate(-90)\" "
             "text-anchor=\"middle\">{}</text>\n",
             left_edge + 18, y0 + plot_h / 2, svg_escape(panel.y_label));
  for (const PlotBound& b : panel.bounds) {
    const double y = py(std::log10(b.value));
    out.format("<line class=\"bound\" x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" "
               "y2=\"{:.2f}\" stroke=\"#444444\" stroke-dasharray=\"6 3\"/>\n",
               x0, y, x0 + plot_w, y);
    out.format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"end\">{}</text>\n",
               x0 + plot_w - 4, y - 4, svg_escape(b.label));
  }
  // Passing items first, failing ones on top so that a red marker is never hidden.
  const double r = std::clamp(svg_dot_radius(panel.items.size(), plot_w), 1.0, 3.0);
  for (const bool failing : {false, true}) {
    for (const PlotItem& it : panel.items) {
      if (it.fails != failing) continue;
      out.format("<circle class=\"item{}\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" "
                 "fill=\"{}\"/>\n",
                 failing ? " fail" : "", px(clamp_log(it.reference, x_lo, x_hi)),
                 py(clamp_log(it.ratio, y_lo, y_hi)), r, failing ? "red" : "#1f5fa8");
    }
  }
  out += "</g>\n";
}

void draw(OutputStream& stream, const std::vector<Panel>& panels) {
  TextStream out(stream);
  svg_open(out, kPanelWidth * static_cast<double>(panels.size()), kPanelHeight);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    draw_panel(out, panels[k], kPanelWidth * static_cast<double>(k));
  }
  out += "</svg>\n";
}

bool outside(double ratio, double lower, double upper) {
  return ratio < lower * (1 - kCheckSlack) || ratio > upper * (1 + kCheckSlack);
}

}  // namespace

void write_ratio_plot_svg_2d(OutputStream& out, const CheckReport2d& report) {
  Panel panel;
  panel.title = "N(q0) / lfs(q0) per input point (Theorems 1-3)";
  panel.x_label = "lfs(q0)";
  panel.y_label = "N(q0) / lfs(q0)";
  panel.bounds = {{0.5, "1/2"}, {std::sqrt(2.0), "sqrt(2)"}};
  const std::size_t n = std::min(report.estimates.size(), report.lfs.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double ratio = report.estimates[i] / report.lfs[i];
    panel.items.push_back({report.lfs[i], ratio, outside(ratio, 0.5, std::sqrt(2.0))});
  }
  std::sort(panel.items.begin(), panel.items.end(),
            [](const PlotItem& p, const PlotItem& q) { return p.reference < q.reference; });
  draw(out, {panel});
}

void write_ratio_plot_svg_3d(OutputStream& out, const CheckReport3d& report) {
  Panel by_fs1, by_lfs;
  by_fs1.title = "|s| / fs_1(s) per subsegment (Theorems 4, 5)";
  by_fs1.x_label = "fs_1(s)";
  by_fs1.y_label = "|s| / fs_1(s)";
  by_fs1.bounds = {{1.0 / 16, "1/16"}, {std::sqrt(2.0), "sqrt(2)"}};
  by_lfs.title = "|s| / lfs(s) per subsegment (Theorems 4, 5)";
  by_lfs.x_label = "lfs(s)";
  by_lfs.y_label = "|s| / lfs(s)";
  by_lfs.bounds = {{0.25, "1/4"}, {5.0 / 3, "5/3"}};
  for (const CheckedSubsegment3& s : report.subsegments) {
    const double r_fs1 = s.length / s.fs_1, r_lfs = s.length / s.lfs;
    // Theorem 4 needs only one of its two lower bounds: a subsegment fails it when both
    // fail, and it is then red in both panels; an upper bound fails in its own panel.
    const bool lower_fails = r_fs1 < (1.0 / 16) * (1 - kCheckSlack) && r_lfs < 0.25 * (1 - kCheckSlack);
    by_fs1.items.push_back({s.fs_1, r_fs1, lower_fails || r_fs1 > std::sqrt(2.0) * (1 + kCheckSlack)});
    by_lfs.items.push_back({s.lfs, r_lfs, lower_fails || r_lfs > (5.0 / 3) * (1 + kCheckSlack)});
  }
  for (Panel* p : {&by_fs1, &by_lfs}) {
    std::sort(p->items.begin(), p->items.end(),
              [](const PlotItem& a, const PlotItem& b) { return a.reference < b.reference; });
  }
  draw(out, {by_fs1, by_lfs});
}

std::string ratio_plot_svg_2d(const CheckReport2d& report) {
  return collect_text([&](OutputStream& out) { write_ratio_plot_svg_2d(out, report); });
}
std::string ratio_plot_svg_3d(const CheckReport3d& report) {
  return collect_text([&](OutputStream& out) { write_ratio_plot_svg_3d(out, report); });
}

}  // namespace delfs
