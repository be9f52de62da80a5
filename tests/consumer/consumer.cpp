// SPDX-License-Identifier: GPL-3.0-or-later
// A program of its own using an installed delfs through find_package (docs/cpp.md, "Using delfs
// from C++"). It builds a 2D and a 3D PLC in code, estimates lfs on them (Algorithm 3, and
// Algorithm 4 driven one step at a time), checks the theorem bounds against the brute-force oracle with delfs's own check,
// and reads a PLC back through the front door (load.h). Exit 0 when everything holds,
// 1 with a message otherwise.
#include <delfs/delfs.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace {

int failures = 0;

void expect(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  if (!ok) ++failures;
}

// A unit square with a slit from the middle of its bottom side up to (0.5, 0.9): the slit's
// tip is 0.1 from the top side, so lfs there is 0.1 (Definition 1).
delfs::Plc2 square_with_slit() {
  delfs::Plc2 plc;
  plc.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0}, {0.5, 0.9}};
  auto segment = [](std::uint32_t a, std::uint32_t b) {
    delfs::Segment s;
    s.a = delfs::PointId{a};
    s.b = delfs::PointId{b};
    return s;
  };
  plc.segments = {segment(0, 4), segment(4, 1), segment(1, 2), segment(2, 3), segment(3, 0),
                  segment(4, 5)};
  return plc;
}

// A unit square face at z = 0 and a smaller square face 0.1 above it (the paper's
// descriptive example has the same kind of gap between faces).
delfs::Plc3 two_squares() {
  delfs::Plc3 plc;
  plc.points = {{0, 0, 0},       {1, 0, 0},       {1, 1, 0},       {0, 1, 0},
                {0.25, 0.25, 0.1}, {0.75, 0.25, 0.1}, {0.75, 0.75, 0.1}, {0.25, 0.75, 0.1}};
  for (std::uint32_t base : {0u, 4u}) {
    delfs::Face3 face;
    delfs::Polygon3 square;
    for (std::uint32_t k = 0; k < 4; ++k) square.corners.push_back(delfs::PointId{base + k});
    face.polygons.push_back(square);
    plc.faces.push_back(face);
  }
  delfs::build_topology(plc);  // the segments are the squares' edges
  return plc;
}

void run_2d() {
  const delfs::Plc2 plc = square_with_slit();
  const std::optional<delfs::Error> invalid = delfs::validate(plc);
  expect(!invalid, "the 2D PLC is valid");
  if (invalid) return;
  const delfs::Result<delfs::Estimate2dResult> r = delfs::estimate_2d(plc);  // Algorithm 3
  expect(r.ok() && r->status == delfs::RunStatus::kComplete, "Algorithm 3 completes");
  if (!r) return;
  std::vector<delfs::Point2> vertices;
  for (const delfs::MeshVertex2& v : r->vertices) vertices.push_back(v.p);
  const delfs::CheckReport2d report = delfs::check_2d(plc, vertices);
  for (const delfs::BoundCheck& b : report.bounds) {
    expect(b.holds, "Theorems 2-3, " + b.name + " (worst ratio " + std::to_string(b.worst_ratio) +
                        ")");
  }
  expect(!report.bounds.empty() && report.all_hold(), "every 2D bound holds");
}

void run_3d(const std::filesystem::path& dir) {
  const delfs::Plc3 plc = two_squares();
  const std::optional<delfs::Error> invalid = delfs::validate(plc);
  expect(!invalid, "the 3D PLC is valid");
  if (invalid) return;
  // Algorithm 4 one step at a time: Step 0, 1a, 1b, 2a, 2b, looking at the mesh after each.
  delfs::Result<delfs::Algorithm4> run = delfs::Algorithm4::start(plc);
  expect(run.ok(), "Algorithm 4 starts");
  if (!run) return;
  std::string steps;
  std::size_t last = 0;
  bool growing = true;
  while (run->run_next_step()) {
    const delfs::Estimate3dResult now = run->snapshot();
    std::printf("  after Step %s: %zu vertices, %zu subsegments\n", run->current_step(),
                now.vertices.size(), now.subsegments.size());
    steps += std::string(steps.empty() ? "" : " ") + run->current_step();
    growing = growing && now.vertices.size() >= last;
    last = now.vertices.size();
  }
  std::string all;
  for (const char* name : delfs::Algorithm4::steps()) all += std::string(all.empty() ? "" : " ") + name;
  expect(steps == all && growing, "the steps run in order, each only inserting (" + steps + ")");
  const delfs::Result<delfs::Estimate3dResult> finished = run->finish();
  expect(finished.ok(), "finish() gives the result");
  if (!finished) return;
  const delfs::Estimate3dResult& stepped = *finished;
  const delfs::Result<delfs::Estimate3dResult> r = delfs::estimate_3d(plc);  // all at once
  expect(r.ok() && r->status == delfs::RunStatus::kComplete, "Algorithm 4 completes");
  if (!r) return;
  expect(stepped.vertices.size() == r->vertices.size() &&
             stepped.nearest_distance == r->nearest_distance,
         "step by step gives estimate_3d's result (" + std::to_string(r->vertices.size()) + " vertices)");
  std::vector<delfs::Point3> vertices;
  for (const delfs::MeshVertex3& v : r->vertices) vertices.push_back(v.p);
  std::vector<delfs::CheckedSubsegment3> subsegments;
  for (const delfs::Subsegment3& s : r->subsegments) {
    delfs::CheckedSubsegment3 c;
    c.a = s.a;
    c.b = s.b;
    c.segment = s.segment;
    subsegments.push_back(c);
  }
  const delfs::CheckReport3d report = delfs::check_3d(plc, vertices, subsegments);
  expect(report.lower_holds, "Theorem 4, |s| >= min(fs_1/16, lfs/4) (worst ratio " +
                                 std::to_string(report.lower_worst_ratio) + ")");
  expect(!report.subsegments.empty() && report.all_hold(), "every 3D bound holds");

  // The front door: the same PLC written as a TetGen .poly and loaded back.
  const std::string path = (dir / "two-squares.poly").string();
  expect(delfs::write_text_file(path, delfs::tetgen_poly_text(plc, "two squares")).empty(),
         "wrote " + path);
  const delfs::Result<delfs::Plc3> loaded = delfs::load_plc3(path);
  expect(loaded.ok() && loaded->faces.size() == 2 && loaded->segments.size() == 8,
         "load_plc3 reads it back: 2 faces, 8 segments");
  if (!loaded) std::printf("  %s\n", delfs::format_error(loaded.error()).c_str());
  std::filesystem::remove(path);
}

}  // namespace

// argv[1]: a folder for the file written and read back (default: the temporary folder).
int main(int argc, char** argv) {
  std::printf("delfs %s\n", delfs::kVersionString);
#ifdef DELFS_EXPECTED_VERSION
  expect(std::strcmp(DELFS_VERSION_STRING, DELFS_EXPECTED_VERSION) == 0 &&
             std::strcmp(DELFS_PACKAGE_VERSION, DELFS_EXPECTED_VERSION) == 0,
         std::string("headers and package are version ") + DELFS_EXPECTED_VERSION);
#endif
  run_2d();
  run_3d(argc > 1 ? std::filesystem::path(argv[1]) : std::filesystem::temp_directory_path());
  std::printf("%s\n", failures == 0 ? "all checks passed" : "some checks FAILED");
  return failures == 0 ? 0 : 1;
}
