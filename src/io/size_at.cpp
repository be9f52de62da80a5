// SPDX-License-Identifier: GPL-3.0-or-later
// h at the nodes of another mesh (sizing.h, sizes_at_nodes): the sizes of a background mesh
// (a TetGen .node with its .mtr, as `--sizing tetgen` writes NAME.tetgen.b.*) carried to
// the nodes of a mesher's own mesh, for scripts/delfs-tetgen's refinement rounds.
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "delfs/io.h"
#include "delfs/sizing.h"
#include "io/text_scanner.h"

namespace delfs {
namespace {

using io_detail::TextScanner;

Error size_error(PlcError kind, const std::string& file, std::size_t line, std::string message) {
  return Error{kind, file, line, {}, std::move(message)};
}

/// The points of a TetGen .node file, read exactly as written.
Result<std::vector<Point3>> node_points(const std::string& path) {
  Read3Options exact;
  exact.strict = true;
  Result<Plc3> nodes = read_plc3(path, exact);
  if (!nodes) return nodes.error();
  return std::move(nodes->points);
}

/// A TetGen .mtr file: "<n> 1", then one size per line.
Result<std::vector<double>> read_mtr(const std::string& path, std::size_t points,
                                     const std::string& node_path) {
  Result<std::string> text = read_file(path);
  if (!text) return text.error();
  return io_detail::catch_read_failure([&]() -> Result<std::vector<double>> {
    TextScanner in(*text, path, ReadLimits{});
    if (!in.next()) {
      return size_error(PlcError::kSyntax, path, 0, "is empty; a .mtr starts with \"<sizes> 1\".");
    }
    const std::size_t n = in.record_count(0, "sizes");
    const std::int64_t columns = in.integer_or(1, 1, [] { return std::string("the number of sizes per point"); });
    if (columns != 1) {
      in.fail_here(PlcError::kSyntax, fmt::format("gives {} sizes per point; delfs reads one (an "
                                                  "isotropic size, as TetGen's -m).", columns));
    }
    if (n != points) {
      in.fail_here(PlcError::kBadCount, fmt::format("has {} sizes for the {} points of {}.", n,
                                                    points, node_path));
    }
    std::vector<double> sizes;
    sizes.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!in.next()) {
        return size_error(PlcError::kBadCount, path, in.lines_read(),
                          fmt::format("ends after {} of its {} sizes.", i, n));
      }
      const double h = in.real(0, [i] { return fmt::format("the size of point {}", i + 1); });
      if (!(std::isfinite(h) && h > 0)) {
        in.fail_here(PlcError::kSyntax, fmt::format("gives point {} the size {}; sizes are positive "
                                                    "and finite.", i + 1, in.field(0)));
      }
      sizes.push_back(h);
    }
    return sizes;
  });
}

}  // namespace

Result<std::vector<double>> sizes_at_nodes(const std::string& background, const std::string& query,
                                           double gradation) {
  const std::string node_path = background + ".node", mtr_path = background + ".mtr";
  Result<std::vector<Point3>> vertices = node_points(node_path);
  if (!vertices) return vertices.error();
  Result<std::vector<double>> sizes = read_mtr(mtr_path, vertices->size(), node_path);
  if (!sizes) return sizes.error();
  Result<std::vector<Point3>> at = node_points(query);
  if (!at) return at.error();
  if (!(std::isfinite(gradation) && gradation > 0)) {
    return size_error(PlcError::kBadOption, "", 0,
                      fmt::format("--gradation: must be more than 0, not {}", gradation));
  }
  try {
    const SizingField field =
        SizingField::from_vertices(3, std::move(*vertices), std::move(*sizes), gradation);
    std::vector<double> xyz;
    xyz.reserve(3 * at->size());
    for (const Point3& p : *at) xyz.insert(xyz.end(), {p.x, p.y, p.z});
    std::vector<double> h(at->size());
    field.h(xyz, h);
    return h;
  } catch (const std::invalid_argument& e) {
    return size_error(PlcError::kSyntax, node_path, 0, e.what());
  }
}

std::string mtr_text(const std::vector<double>& sizes) {
  std::string out = fmt::format("{} 1\n", sizes.size());
  for (const double h : sizes) out += fmt::format("{:.17g}\n", h);
  return out;
}

}  // namespace delfs
