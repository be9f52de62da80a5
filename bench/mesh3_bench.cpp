// SPDX-License-Identifier: GPL-3.0-or-later
// CGAL Mesh_3 on real parts, side by side (docs/meshers.md, "Meshing with CGAL Mesh_3"):
//   1. a constant edge_size of 1/50 of the bounding-box diagonal (what a user picks without
//      a size tool: a fraction of the part's size);
//   2. a constant equal to delfs's smallest h, h bounded below by hmin = diagonal/80 (the
//      uniform size that resolves the thinnest feature as delfs's field does);
//   3. delfs's field (delfs::CgalSizingField, default knobs and that hmin).
// facet_size and cell_size follow edge_size (kCgalFacetSizePerH, kCgalCellSizePerH), facet
// distance 1/100 of the diagonal. Usage: mesh3-bench PART.off... (coplanar triangles are
// merged for delfs's estimate; CGAL meshes the file as it is, with its sharp edges
// protected). Prints one Markdown table row per run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "delfs/error.h"
#include "delfs/estimate_3d.h"
#include "delfs/load.h"
#include "delfs/sizing.h"
#include <CGAL/Polygon_mesh_processing/bbox.h>

#include "mesh3_run.h"

namespace {

void print_row(const std::string& part, const std::string& sizing, const delfs_mesh3::Mesh3Figures& f) {
  std::printf("| %s | %s | %.2f | %zu | %zu | %zu | %.3g | %.2f-%.2f |\n", part.c_str(),
              sizing.c_str(), f.seconds, f.vertices, f.cells, f.protected_edges,
              f.shortest_protected, f.min_ratio, f.max_ratio);
  std::fflush(stdout);
}

int bench_part(const std::string& path) {
  const std::string part = std::filesystem::path(path).filename().string();
  delfs::ReadOptions ro;
  ro.merge_coplanar = true;
  const auto start = std::chrono::steady_clock::now();
  const delfs::Result<delfs::Plc3> plc = delfs::load_plc3(path, ro);
  if (!plc) {
    std::fprintf(stderr, "%s\n", delfs::format_error(plc.error()).c_str());
    return 1;
  }
  delfs::Estimate3dOptions eo;
  eo.keep_tetrahedra = true;
  const delfs::Result<delfs::Estimate3dResult> r = delfs::estimate_3d(*plc, eo);
  if (!r || r->status != delfs::RunStatus::kComplete) {
    std::fprintf(stderr, "%s: the estimate did not complete\n", part.c_str());
    return 1;
  }
  const delfs::SizingField field = delfs::SizingField::from_3d(*r);
  const double estimate_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<double>& hv = field.vertex_sizing();
  const double h_min = *std::min_element(hv.begin(), hv.end());
  const double h_max = *std::max_element(hv.begin(), hv.end());

  const auto polyhedron = delfs_mesh3::read_closed_polyhedron(path);
  if (!polyhedron) {
    std::fprintf(stderr, "%s: not a closed surface CGAL reads\n", part.c_str());
    return 1;
  }
  const auto box = CGAL::Polygon_mesh_processing::bbox(*polyhedron);
  const double diagonal = std::sqrt((box.xmax() - box.xmin()) * (box.xmax() - box.xmin()) +
                                    (box.ymax() - box.ymin()) * (box.ymax() - box.ymin()) +
                                    (box.zmax() - box.zmin()) * (box.zmax() - box.zmin()));
  std::printf("<!-- %s: delfs estimate + field %.2f s, %zu vertices; h in [%.3g, %.3g]; "
              "diagonal %.3g -->\n",
              part.c_str(), estimate_seconds, r->vertices.size(), h_min, h_max, diagonal);
  const auto domain = delfs_mesh3::featured_domain(*polyhedron);
  const double facet_distance = diagonal / 100;
  char label[64];
  std::snprintf(label, sizeof label, "constant %.3g (diagonal/50)", diagonal / 50);
  print_row(part, label, delfs_mesh3::run_mesh3_constant(*domain, diagonal / 50, facet_distance));
  // delfs's smallest h unbounded can be far below what Mesh_3 finishes with (joint.off:
  // 1e-4); the comparison bounds it by hmin = diagonal/80, as the test does, and sets the
  // uniform size to that smallest h.
  delfs::SizeOptions so;
  so.hmin = diagonal / 80;
  const delfs::SizingField bounded = delfs::SizingField::from_3d(*r, so);
  const double bounded_min = std::max(h_min, so.hmin);
  std::snprintf(label, sizeof label, "constant %.3g (delfs's smallest h)", bounded_min);
  print_row(part, label, delfs_mesh3::run_mesh3_constant(*domain, bounded_min, facet_distance));
  std::snprintf(label, sizeof label, "delfs's field, hmin %.3g", so.hmin);
  print_row(part, label, delfs_mesh3::run_mesh3_delfs(*domain, bounded, facet_distance));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: mesh3-bench PART.off...\n");
    return 2;
  }
  std::printf("| part | edge_size | Mesh_3 s | vertices | tetrahedra | protected edges | "
              "shortest protected | length / size |\n|---|---|---|---|---|---|---|---|\n");
  int rc = 0;
  for (int i = 1; i < argc; ++i) rc |= bench_part(argv[i]);
  return rc;
}
