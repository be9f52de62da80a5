// SPDX-License-Identifier: GPL-3.0-or-later
// The thin-spot report's top spot against the global minimum of lfs, on real files: for each
// input, the estimate, the report's spot 1 (ranked by lfs, find_thin_spots_2d/3d) and the
// smallest lfs over every item (2D: input point; 3D: subsegment) by the oracle, item by
// item, with no pruning. The report's search prunes by the theorems' lower bounds; this
// says, per file, whether spot 1 is the global minimum (or, when that lies between facets
// of a curve, that it is listed after the walls and gaps) and what the pruning saved.
//
// Usage: report-oracle [--merge-coplanar] FILE...   (build: cmake --build --preset release
// --target report-oracle). One line per file: name, items, spot 1's width, the global
// minimum, equal or not, and the seconds of each.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/load.h"
#include "delfs/oracle.h"
#include "delfs/report.h"

using namespace delfs;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct Row {
  std::size_t items = 0;
  double top = NAN;        ///< spot 1's width (the thinnest wall or gap, else facets)
  double listed = INFINITY;  ///< the smallest width among the spots
  double smallest = INFINITY, seconds_report = 0, seconds_all = 0;
  bool top_facets = false;
  std::string sentence;
};

void take_spots(Row& row, const std::vector<ThinSpot>& spots, int dimension, int first_id) {
  if (spots.empty()) return;
  row.top = spots[0].reason.value;
  row.top_facets = spots[0].facets;
  row.sentence = thin_spot_sentence(spots[0], dimension, first_id);
  for (const ThinSpot& s : spots) row.listed = std::min(row.listed, s.reason.value);
}

int print(const std::string& name, const Row& row) {
  std::printf("%-28s %9zu items  spot 1 %-12.6g%s global min %-12.6g %s  report %.2f s, all items %.2f s\n  %s\n",
              name.c_str(), row.items, row.top, row.top_facets ? " (facets)" : "", row.smallest,
              row.top == row.smallest ? "spot 1 = min" : row.listed == row.smallest ? "min listed (facets, last)" : "MISSING",
              row.seconds_report, row.seconds_all, row.sentence.c_str());
  return row.listed == row.smallest ? 0 : 1;
}

/// lfs of one item by the oracle (2D: an input point; 3D: a subsegment).
double item_lfs(const Oracle& oracle, PointId p) { return oracle.lfs_at_point(p).value; }
double item_lfs(const Oracle& oracle, const ThinItem3& s) { return oracle.lfs(s.a, s.b).value; }

std::vector<ThinSpot> spots_of(const Plc2& plc, const std::vector<PointId>&, const std::vector<double>& n) {
  return find_thin_spots_2d(plc, n, 10);
}
std::vector<ThinSpot> spots_of(const Plc3& plc, const std::vector<ThinItem3>& items, int) {
  return find_thin_spots_3d(plc, items, 10);
}

/// One file's row: `run(plc)` estimates it and gives its items and what the report needs
/// besides them (2D: N(q0); 3D: nothing). 1 when the global minimum is not listed.
template <class Plc, class Run>
int measure(const std::string& name, const Result<Plc>& plc, Run run) {
  if (!plc) {
    std::printf("%s: %s\n", name.c_str(), plc.error().message.c_str());
    return 0;
  }
  const auto [items, extra] = run(*plc);
  if (items.empty()) return 0;
  Row row;
  auto t = std::chrono::steady_clock::now();
  const std::vector<ThinSpot> spots = spots_of(*plc, items, extra);
  row.seconds_report = seconds_since(t);
  t = std::chrono::steady_clock::now();
  const Oracle oracle(*plc);
  for (const auto& item : items) row.smallest = std::min(row.smallest, item_lfs(oracle, item));
  row.seconds_all = seconds_since(t);
  row.items = items.size();
  take_spots(row, spots, std::is_same_v<Plc, Plc2> ? 2 : 3, plc->first_id);
  return print(name, row);
}

}  // namespace

int main(int argc, char** argv) {
  ReadOptions read;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--merge-coplanar") == 0) {
      read.merge_coplanar = true;
    } else {
      files.emplace_back(argv[i]);
    }
  }
  int differ = 0;
  for (const std::string& path : files) {
    const std::string name = std::filesystem::path(path).filename().string() +
                             (read.merge_coplanar ? " (merged)" : "");
    const std::string ext = std::filesystem::path(path).extension().string();
    const bool two_d = ext == ".node" || (ext == ".poly" && path.find("/2d/") != std::string::npos);
    const int result = two_d ? measure(name, load_plc2(path, read), [](const Plc2& plc) {
      const Result<Estimate2dResult> r = estimate_2d(plc);
      std::vector<PointId> items;
      for (std::uint32_t p = 0; p < plc.points.size(); ++p) items.push_back(PointId{p});
      return std::pair(items, r ? r->nearest_distance : std::vector<double>{});
    }) : measure(name, load_plc3(path, read), [](const Plc3& plc) {
      const Result<Estimate3dResult> r = estimate_3d(plc);
      return std::pair(r ? thin_items_3d(*r) : std::vector<ThinItem3>{}, 0);
    });
    differ += result;
    std::fflush(stdout);
  }
  return differ == 0 ? 0 : 1;
}
