// SPDX-License-Identifier: GPL-3.0-or-later
// The sizing function against the oracle's lfs, and the output files for other tools
// checked with the real programs: meshio reads every .vtu (the binary one as the ASCII
// one), Debian's tetgen and gmsh mesh our sizing files and the meshes they make are
// graded. And how the files are written (outputs.h): atomically, whatever stops the
// write, in order with one thread or two.
#include <gtest/gtest.h>

#include "test_data.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/vec3.h"
#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/examples.h"
#include "delfs/io.h"
#include "delfs/load.h"
#include "delfs/oracle.h"
#include "delfs/output_stream.h"
#include "delfs/outputs.h"
#include "delfs/sizing.h"
#include "delfs/validate.h"

namespace fs = std::filesystem;
using namespace delfs;

namespace {

const std::string kData = delfs_test::data_dir();

// The sizing function's constants (docs/sizing.md, "Sizing function"), for the default gradation
// g = 0.5. Upper bounds are Theorems 1-5 (h <= s); lower bounds are measured, with margin.
constexpr double kUpper2d = 1.4142135623730951 * (1 + 1e-9);  // h(q0) <= N(q0) <= sqrt(2) lfs
constexpr double kLower2d = 0.3;  // h(q0) >= 0.3 lfs(q0): measured (worst 0.3346, la.poly)
constexpr double kUpper3d = 5.0 / 3.0 * (1 + 1e-9);            // h(a) <= |s| <= 5/3 lfs(s)
// In 3D no constant bounds h below by lfs (Theorem 4's lower bound is min(fs_1/16, lfs/4),
// and fs_1 can be far below lfs, as on spike-1-10.smesh); h is bounded below by
// min(fs_1(s), lfs(s)) only as measured: worst 0.0104 on slit-1.smesh and 0.00071 at the
// 0.62-degree apex of spike-1-10.smesh, 0.02 or more elsewhere; no constant is proven.
constexpr double kLower3d = 5e-4;

// The sizing graded from the spacing itself (size_scale 1 / k: t = s), whose bounds the
// theorems give; the written sizing is that times size_scale k, clamped and graded again.
std::vector<double> safe_sizing_2d(const Estimate2dResult& r) {
  return vertex_sizing_2d(r, SizeOptions{1.0, 0, 0, kDefaultGradation}).sizing;
}
std::vector<double> safe_sizing_3d(const Estimate3dResult& r) {
  return vertex_sizing_3d(r, SizeOptions{1.0 / estimate_factor_3d(r), 0, 0, kDefaultGradation}).sizing;
}

struct Ratios {
  double lo = 1e300, hi = 0;
  double lo_lfs = 1e300;  // 3D: the smallest h / lfs alone (reported, not bounded)
  void add(double r) {
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
};

Ratios ratios_2d(const std::string& path) {
  Result<Plc2> plc = read_plc2(path);
  EXPECT_TRUE(static_cast<bool>(plc)) << path;
  Ratios out;
  if (!plc) return out;
  EXPECT_FALSE(validate(*plc).has_value()) << path;
  Result<Estimate2dResult> r = estimate_2d(*plc);
  EXPECT_TRUE(static_cast<bool>(r)) << path;
  if (!r) return out;
  const std::vector<double> h = safe_sizing_2d(*r);
  const Oracle oracle(*plc);
  for (std::uint32_t i = 0; i < plc->points.size(); ++i) {
    out.add(h[i] / oracle.lfs_at_point(PointId{i}).value);
  }
  return out;
}

Ratios ratios_3d(const Plc3& plc) {
  Estimate3dOptions options;
  options.keep_tetrahedra = true;
  Result<Estimate3dResult> r = estimate_3d(plc, options);
  EXPECT_TRUE(static_cast<bool>(r));
  Ratios out;
  if (!r) return out;
  const std::vector<double> h = safe_sizing_3d(*r);
  const Oracle oracle(plc);
  for (const Subsegment3& s : r->subsegments) {
    const Point3 &a = r->vertices[s.a].p, &b = r->vertices[s.b].p;
    const double lfs = oracle.lfs(a, b).value;
    const bool end_segment = r->vertices[s.a].kind == VertexKind3::kInputPoint ||
                             r->vertices[s.b].kind == VertexKind3::kInputPoint;
    const double fs1 = oracle.fs_1(a, b, end_segment).value;
    const double hs = std::min(h[s.a], h[s.b]);
    out.hi = std::max(out.hi, hs / lfs);
    out.lo = std::min(out.lo, hs / std::min(fs1, lfs));
    out.lo_lfs = std::min(out.lo_lfs, hs / lfs);
  }
  return out;
}

Plc3 read_3d(const std::string& name) {
  Result<Plc3> plc = read_plc3(kData + "/3d/" + name);
  EXPECT_TRUE(static_cast<bool>(plc)) << name;
  EXPECT_FALSE(validate(*plc).has_value()) << name;
  return *plc;
}

}  // namespace

TEST(Sizing, StaysWithinConstantFactorsOfLfsAtTheInputPoints2dOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  for (const char* name : {"A.poly", "box.poly", "double_hex.poly", "double_hex3.poly",
                           "face.poly", "fish-and-rectangle.poly", "la.poly", "spiral.node",
                           "square_circle_hole.poly"}) {
    const Ratios r = ratios_2d(kData + "/2d/" + name);
    std::printf("2d %-26s h/lfs in [%.4f, %.4f]\n", name, r.lo, r.hi);
    EXPECT_GE(r.lo, kLower2d) << name;
    EXPECT_LE(r.hi, kUpper2d) << name;
  }
}

TEST(Sizing, StaysWithinConstantFactorsOfLfsOnTheSubsegments3dOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  std::vector<std::pair<std::string, Plc3>> inputs;
  for (const std::string& name : paper_example_names()) inputs.push_back({name, *paper_example(name)});
  // The oracle's fs_1 on every subsegment is slow on the larger results (slit-1.smesh,
  // example.poly, step.off, cubes.off); those were measured once (docs/sizing.md) and are left out.
  for (const char* name : {"cube.off", "L.smesh", "bar2.poly", "schoenhardt.poly",
                           "spike-1-10.smesh"}) {
    inputs.push_back({name, read_3d(name)});
  }
  for (const auto& [name, plc] : inputs) {
    const Ratios r = ratios_3d(plc);
    std::printf("3d %-26s h/min(fs_1,lfs) >= %.4f, h/lfs in [%.4f, %.4f]\n", name.c_str(), r.lo,
                r.lo_lfs, r.hi);
    EXPECT_GE(r.lo, kLower3d) << name;
    EXPECT_LE(r.hi, kUpper3d) << name;
  }
}

namespace {

/// A fresh folder for one test's files.
fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("delfs_outputs_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int run(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

std::string delfs_binary() { return DELFS_BINARY; }

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The first number of the first non-comment line of a Triangle/TetGen file (its count).
long long header_count(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    return std::stoll(line);
  }
  return -1;
}

struct Element {
  Point3 centroid;
  double size = 0;     ///< mean edge length
  double measure = 0;  ///< volume (tetrahedra) or area (triangles)
};

using vec3::cross;
using vec3::norm;
using vec3::sub;

Element element(const std::vector<Point3>& p) {
  Element e;
  for (const Point3& q : p) {
    e.centroid.x += q.x / p.size();
    e.centroid.y += q.y / p.size();
    e.centroid.z += q.z / p.size();
  }
  int edges = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j, ++edges) e.size += norm(sub(p[i], p[j]));
  }
  e.size /= edges;
  const Point3 u = sub(p[1], p[0]), v = sub(p[2], p[0]);
  if (p.size() == 3) {
    e.measure = norm(cross(u, v)) / 2;
  } else {
    const Point3 w = sub(p[3], p[0]), c = cross(u, v);
    e.measure = std::abs(c.x * w.x + c.y * w.y + c.z * w.z) / 6;
  }
  return e;
}

/// TetGen's output NAME.node / NAME.ele (ids from the .node file's first id).
std::vector<Element> read_tetgen_mesh(const fs::path& node, const fs::path& ele) {
  std::vector<Point3> points;
  long long first = 0;
  {
    std::ifstream in(node);
    std::string line;
    long long n = -1;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ss(line);
      if (n < 0) {
        ss >> n;
        continue;
      }
      long long id;
      Point3 p;
      ss >> id >> p.x >> p.y >> p.z;
      if (points.empty()) first = id;
      points.push_back(p);
      if (static_cast<long long>(points.size()) == n) break;
    }
  }
  std::vector<Element> out;
  std::ifstream in(ele);
  std::string line;
  long long n = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    if (n < 0) {
      ss >> n;
      continue;
    }
    long long id, a, b, c, d;
    ss >> id >> a >> b >> c >> d;
    out.push_back(element({points[a - first], points[b - first], points[c - first], points[d - first]}));
    if (static_cast<long long>(out.size()) == n) break;
  }
  return out;
}

/// Gmsh's .msh version 2 ASCII: the triangles (dim 2) or tetrahedra (dim 3).
std::vector<Element> read_msh2(const fs::path& path, int dim) {
  std::ifstream in(path);
  std::string line;
  std::vector<Point3> points;
  std::vector<long long> tag_to_index;
  std::vector<Element> out;
  while (std::getline(in, line)) {
    if (line == "$Nodes") {
      long long n;
      in >> n;
      for (long long i = 0; i < n; ++i) {
        long long tag;
        Point3 p;
        in >> tag >> p.x >> p.y >> p.z;
        if (tag >= static_cast<long long>(tag_to_index.size())) tag_to_index.resize(tag + 1, -1);
        tag_to_index[tag] = static_cast<long long>(points.size());
        points.push_back(p);
      }
    } else if (line == "$Elements") {
      long long n;
      in >> n;
      std::getline(in, line);
      for (long long i = 0; i < n; ++i) {
        std::getline(in, line);
        std::istringstream ss(line);
        long long id, type, tags;
        ss >> id >> type >> tags;
        for (long long k = 0; k < tags; ++k) ss >> id;
        const int corners = type == 2 ? 3 : type == 4 ? 4 : 0;
        if (corners == 0 || (dim == 2) != (corners == 3)) continue;
        std::vector<Point3> p;
        for (int k = 0; k < corners; ++k) {
          long long tag;
          ss >> tag;
          p.push_back(points[tag_to_index[tag]]);
        }
        out.push_back(element(p));
      }
    }
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// The grading the issue asks for: elements within `radius` of `near` are at least 5
/// times smaller (median mean edge length) than those within `radius` of `far`, and the
/// element count is at least `fewer` times below a uniform mesh of the same domain at the
/// near size (regular simplices of that edge length).
void expect_graded(const std::vector<Element>& mesh, int dim, const Point3& near,
                   const Point3& far, double near_radius, double far_radius,
                   const std::string& what, double fewer = 10) {
  ASSERT_FALSE(mesh.empty()) << what;
  std::vector<double> near_sizes, far_sizes;
  double total = 0;
  for (const Element& e : mesh) {
    total += e.measure;
    if (norm(sub(e.centroid, near)) < near_radius) near_sizes.push_back(e.size);
    if (norm(sub(e.centroid, far)) < far_radius) far_sizes.push_back(e.size);
  }
  ASSERT_FALSE(near_sizes.empty()) << what;
  ASSERT_FALSE(far_sizes.empty()) << what;
  const double small = median(near_sizes), large = median(far_sizes);
  const double regular = dim == 3 ? small * small * small / (6 * std::sqrt(2.0))
                                  : std::sqrt(3.0) / 4 * small * small;
  const double uniform = total / regular;
  std::printf("%s: %zu elements (uniform at the near size: %.0f), near size %.4g, far %.4g\n",
              what.c_str(), mesh.size(), uniform, small, large);
  EXPECT_GE(large, 5 * small) << what;
  EXPECT_LE(fewer * static_cast<double>(mesh.size()), uniform) << what;
}

struct Case3d {
  std::string name;   ///< output NAME
  std::string input;  ///< path of the input
  Point3 near, far;
  double near_radius, far_radius;
};

std::vector<Case3d> tetgen_cases(const fs::path& dir) {
  EXPECT_EQ(run(delfs_binary() + " example three-squares -o " + dir.string()), 0);
  EXPECT_EQ(run(delfs_binary() + " example wheel -o " + dir.string()), 0);
  return {
      // The 0.2 gap between the two small squares, 0.1 above the big one; far: a box corner.
      {"three-squares", (dir / "three-squares.poly").string(), {2, 2, 0.1}, {4.4, 4.4, 0.5}, 0.3, 0.3},
      // The axis, where 20 spokes meet 0.08 above the square; far: a box corner.
      {"wheel", (dir / "wheel.poly").string(), {0, 0, 0.1}, {1.1, 1.1, -0.1}, 0.25, 0.25},
      // The slit's walls, 0.035 apart at the top; far: the cube's opposite bottom corner.
      {"slit-1", kData + "/3d/slit-1.smesh", {0.5, 0.5, 0.97}, {0.1, 0.1, 0.1}, 0.04, 0.12},
  };
}

}  // namespace

TEST(Vtu, MeshioReadsThe2dAnd3dFilesWithTheirCountsAndArraysOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path dir = temp_dir("vtu");
  ASSERT_EQ(run(delfs_binary() + " estimate " + kData + "/2d/la.poly -o " + dir.string() + " -q --no-svg"), 0);
  ASSERT_EQ(run(delfs_binary() + " example three-squares -o " + dir.string()), 0);
  ASSERT_EQ(run(delfs_binary() + " estimate " + (dir / "three-squares.poly").string() + " -o " +
                dir.string() + " -q --no-svg --tets"),
            0);
  const fs::path script = dir / "read.py";
  {
    std::ofstream py(script);
    py << "import sys, meshio\n"
          "m = meshio.read(sys.argv[1])\n"
          "counts = {}\n"
          "for block in m.cells: counts[block.type] = counts.get(block.type, 0) + len(block.data)\n"
          "print('points', len(m.points))\n"
          "for t in ('triangle', 'line', 'tetra'): print(t, counts.get(t, 0))\n"
          "print('point_data', ' '.join(sorted(m.point_data)))\n"
          "print('cell_data', ' '.join(sorted(m.cell_data)))\n";
  }
  struct Expect {
    std::string name;
    long long points, triangles, lines, tetra;
    std::string cell_data;
  };
  const std::string la = (dir / "la").string(), ts = (dir / "three-squares").string();
  const std::vector<Expect> expects = {
      {"la", header_count(la + ".1.node"), header_count(la + ".1.ele"),
       header_count(la + ".1.edge"), 0, "segment_id subsegment_length"},
      {"three-squares", header_count(ts + ".1.node"), header_count(ts + ".1.face"),
       header_count(ts + ".1.edge"), -1, "face_id segment_id subsegment_length"}};
  for (const Expect& e : expects) {
    const fs::path out = dir / (e.name + ".meshio.txt");
    // Debian's python3-meshio is installed for Debian's python, whatever python3 PATH finds.
    ASSERT_EQ(std::system(("/usr/bin/python3 " + script.string() + " " + (dir / (e.name + ".vtu")).string() +
                           " > " + out.string()).c_str()),
              0)
        << e.name;
    std::istringstream text(read_text(out));
    std::string key, line;
    long long points, triangles, lines, tetra;
    text >> key >> points >> key >> triangles >> key >> lines >> key >> tetra;
    std::getline(text, line);
    std::string point_data, cell_data;
    std::getline(text, point_data);
    std::getline(text, cell_data);
    EXPECT_GT(e.points, 0) << e.name;
    EXPECT_EQ(points, e.points) << e.name;
    EXPECT_EQ(triangles, e.triangles) << e.name;
    EXPECT_EQ(lines, e.lines) << e.name;
    if (e.tetra < 0) {
      EXPECT_GT(tetra, 0) << e.name;  // --tets
    } else {
      EXPECT_EQ(tetra, e.tetra) << e.name;
    }
    EXPECT_EQ(point_data, "point_data estimate feature_id feature_kind sizing") << e.name;
    EXPECT_EQ(cell_data, "cell_data " + e.cell_data) << e.name;
  }
}

/// The expected element count the summary of `delfs estimate` printed into `out`, or -1.
double printed_expected_count(const fs::path& out) {
  const std::string text = read_text(out);
  const std::string key = "expected mesh with these sizes: about ";
  const std::size_t at = text.find(key);
  return at == std::string::npos ? -1 : std::stod(text.substr(at + key.size()));
}

/// Runs `tetgen -pqm NAME.tetgen.poly` in `dir` (it reads the background mesh
/// NAME.tetgen.b.*) and returns its tetrahedra; TetGen's messages go to NAME.tetgen.log.
std::vector<Element> tetgen_with_our_sizes(const fs::path& dir, const std::string& name) {
  const fs::path log = dir / (name + ".tetgen.log");
  EXPECT_EQ(std::system(("cd " + dir.string() + " && tetgen -pqm " + name + ".tetgen.poly > " +
                         log.string() + " 2>&1").c_str()),
            0)
      << name;
  // A mesh point outside the background mesh gets no size from it.
  EXPECT_EQ(read_text(log).find("Failed to locate"), std::string::npos) << name;
  return read_tetgen_mesh(dir / (name + ".tetgen.1.node"), dir / (name + ".tetgen.1.ele"));
}

TEST(TetGen, MeshesOurSizingFilesGradedToTheSmallFeaturesOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path dir = temp_dir("tetgen");
  for (const Case3d& c : tetgen_cases(dir)) {
    const fs::path sub_dir = dir / c.name;
    const fs::path out = dir / (c.name + ".out");
    ASSERT_EQ(std::system((delfs_binary() + " estimate " + c.input + " -o " + sub_dir.string() +
                           " --no-svg --no-vtu --sizing tetgen > " + out.string() + " 2>&1")
                              .c_str()),
              0)
        << c.name;
    // The input PLC and the background mesh only: the refined PLC's files are gone.
    for (const char* suffix : {".tetgen.poly", ".tetgen.b.node", ".tetgen.b.ele", ".tetgen.b.mtr"}) {
      EXPECT_TRUE(fs::exists(sub_dir / (c.name + suffix))) << c.name << suffix;
    }
    EXPECT_FALSE(fs::exists(sub_dir / (c.name + ".1.smesh"))) << c.name;
    EXPECT_FALSE(fs::exists(sub_dir / (c.name + ".1.mtr"))) << c.name;
    // TetGen meshes the input with its own (quality) vertices at the sizes h: graded at
    // least 5 times below a uniform mesh at the near size (measured: 14.9, 8.1, 9.9; the
    // old refined-PLC route, which carried delfs's vertices, was held to 10).
    const std::vector<Element> mesh = tetgen_with_our_sizes(sub_dir, c.name);
    expect_graded(mesh, 3, c.near, c.far, c.near_radius, c.far_radius, "tetgen " + c.name, 5);
    // The summary's expected count is within a factor 8 of TetGen's (measured: TetGen makes
    // 1.6 to 5.5 times more: regular tetrahedra do not fill space, and -q adds points).
    const double expected = printed_expected_count(out);
    ASSERT_GT(expected, 0) << c.name;
    std::printf("tetgen %s: %zu tetrahedra, expected %.0f\n", c.name.c_str(), mesh.size(), expected);
    EXPECT_LE(static_cast<double>(mesh.size()), 8 * expected) << c.name;
    EXPECT_GE(8 * static_cast<double>(mesh.size()), expected) << c.name;
  }
}

// The 2D .geo and its gmsh meshes: the Gmsh2d tests below.
TEST(Gmsh, MeshesOurBackgroundMeshGradedIn3dOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path dir = temp_dir("gmsh");
  ASSERT_EQ(run(delfs_binary() + " example three-squares -o " + dir.string()), 0);
  const Case3d c = tetgen_cases(dir)[0];
  ASSERT_EQ(run(delfs_binary() + " estimate " + c.input + " -o " + dir.string() +
                " -q --no-svg --no-vtu --sizing gmsh"),
            0);
  ASSERT_EQ(run("gmsh -3 " + (dir / "three-squares.geo").string() + " -bgm " +
                (dir / "three-squares.pos").string() + " -format msh2 -o " +
                (dir / "three-squares.msh").string()),
            0);
  expect_graded(read_msh2(dir / "three-squares.msh", 3), 3, c.near, c.far, c.near_radius, c.far_radius,
                "gmsh three-squares");
}

// --- the 2D .geo: the domain Triangle's -p meshes, as gmsh plane surfaces ---

namespace {

/// A 2D input written as a Triangle .poly (1-based), for the shapes below.
struct Shape2d {
  std::string name;
  std::vector<Point2> points;
  std::vector<std::pair<int, int>> segments;  ///< 1-based point ids
  std::vector<Point2> holes;
  double area;        ///< the domain's, worked out by hand
  int surfaces;       ///< plane surfaces expected in NAME.geo
  int embedded;       ///< "In Surface" lines expected (dangling segments and free points)
};

fs::path write_shape(const Shape2d& s, const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path path = dir / (s.name + ".poly");
  std::ofstream out(path);
  out.precision(17);
  out << s.points.size() << " 2 0 0\n";
  for (std::size_t i = 0; i < s.points.size(); ++i) out << i + 1 << ' ' << s.points[i].x << ' ' << s.points[i].y << '\n';
  out << s.segments.size() << " 0\n";
  for (std::size_t i = 0; i < s.segments.size(); ++i) out << i + 1 << ' ' << s.segments[i].first << ' ' << s.segments[i].second << '\n';
  out << s.holes.size() << '\n';
  for (std::size_t i = 0; i < s.holes.size(); ++i) out << i + 1 << ' ' << s.holes[i].x << ' ' << s.holes[i].y << '\n';
  return path;
}

/// The closed loop first, first + 1, ..., first + n - 1 (1-based ids).
std::vector<std::pair<int, int>> loop(int first, int n) {
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < n; ++i) out.push_back({first + i, first + (i + 1) % n});
  return out;
}

std::vector<std::pair<int, int>> joined(std::vector<std::vector<std::pair<int, int>>> parts) {
  std::vector<std::pair<int, int>> out;
  for (auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

/// Runs delfs --sizing gmsh then `gmsh -2 NAME.geo -bgm NAME.pos` on `input`; returns the
/// triangles (empty if a step failed) and delfs's stderr in `err` (quiet: with -q, which
/// silences notices).
std::vector<Element> gmsh_2d(const fs::path& input, const fs::path& dir, std::string& err,
                             bool quiet = true) {
  const std::string name = input.stem().string();
  const fs::path stderr_path = dir / (name + ".stderr");
  if (std::system((delfs_binary() + " estimate " + input.string() + " -o " + dir.string() +
                   (quiet ? " -q" : "") + " --no-svg --no-vtu --sizing gmsh >/dev/null 2>" +
                   stderr_path.string()).c_str()) != 0) {
    return {};
  }
  err = read_text(stderr_path);
  const fs::path base = dir / name;
  if (run("gmsh -2 " + base.string() + ".geo -bgm " + base.string() + ".pos -format msh2 -o " +
          base.string() + ".msh") != 0) {
    return {};
  }
  return read_msh2(base.string() + ".msh", 2);
}

long long count_of(const std::string& text, const std::string& what) {
  long long n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(Gmsh2d, GeoMeshesExactlyTheDomainOfFacesHolesPinchesAndDanglingSegments) {
  const fs::path dir = temp_dir("gmsh2d_shapes");
  const std::vector<Point2> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  auto with = [&](std::vector<Point2> more) {
    std::vector<Point2> p = square;
    p.insert(p.end(), more.begin(), more.end());
    return p;
  };
  const std::vector<Point2> nested = {{0, 0}, {6, 0}, {6, 6}, {0, 6}, {1, 1}, {5, 1},
                                      {5, 5}, {1, 5}, {2, 2}, {4, 2}, {4, 4}, {2, 4}};
  const std::vector<Shape2d> shapes = {
      // Two squares across a shared segment: two faces, both domain.
      {"adjacent", with({{4, 0}, {4, 2}}), joined({loop(1, 4), {{2, 5}, {5, 6}, {6, 3}}}), {}, 8, 2, 0},
      // A triangle inside the square touching it at a corner: the face between them touches
      // itself there; the triangle is a second face.
      {"pinch", with({{1, 0.5}, {0.5, 1}}), joined({loop(1, 4), {{1, 5}, {5, 6}, {6, 1}}}), {}, 4, 2, 0},
      // A segment hanging from the boundary, a free two-segment path, a free point.
      {"dangling", with({{1, 0.5}, {0.5, 1.5}, {1.5, 1.5}, {1.5, 1}, {0.3, 0.3}}),
       joined({loop(1, 4), {{2, 5}, {6, 7}, {7, 8}}}), {}, 4, 1, 4},
      // A square hole (hole point) with a square island in it: 36 - 16 + 4.
      {"nested", nested, joined({loop(1, 4), loop(5, 4), loop(9, 4)}), {{1.5, 1.5}}, 24, 2, 0},
      // The same with a hole point in the island too, and one outside everything.
      {"nested-island-hole", nested, joined({loop(1, 4), loop(5, 4), loop(9, 4)}),
       {{1.5, 1.5}, {3, 3}, {7, 7}}, 20, 1, 0},
      // Two square holes joined by a segment (dangling in the plate): 40 - 4 - 4.
      {"dumbbell", {{0, 0}, {10, 0}, {10, 4}, {0, 4}, {1, 1}, {3, 1}, {3, 3}, {1, 3}, {6, 1}, {8, 1}, {8, 3}, {6, 3}},
       joined({loop(1, 4), loop(5, 4), loop(9, 4), {{6, 12}}}), {{2, 2}, {7, 2}}, 32, 1, 1},
      // Two triangular holes touching at a point: 16 - 1 - 1.
      {"touching-holes", {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {1, 1}, {2, 2}, {1, 3}, {3, 1}, {3, 3}},
       joined({loop(1, 4), {{5, 6}, {6, 7}, {7, 5}, {6, 8}, {8, 9}, {9, 6}}}), {{1.3, 2}, {2.7, 2}}, 14, 1, 0},
  };
  for (const Shape2d& shape : shapes) {
    std::string err;
    const std::vector<Element> mesh = gmsh_2d(write_shape(shape, dir), dir, err);
    ASSERT_FALSE(mesh.empty()) << shape.name;
    EXPECT_EQ(err, "") << shape.name;
    double area = 0;
    for (const Element& e : mesh) area += e.measure;
    EXPECT_NEAR(area, shape.area, 1e-12 * shape.area) << shape.name;
    const std::string geo = read_text(dir / (shape.name + ".geo"));
    EXPECT_EQ(count_of(geo, "Plane Surface("), shape.surfaces) << shape.name << "\n" << geo;
    EXPECT_EQ(count_of(geo, "In Surface"), shape.embedded) << shape.name << "\n" << geo;
  }
}

TEST(Gmsh2d, SlotPlateIsMeshedWithItsSlotAndHoleEmptyAndGraded) {
  const fs::path dir = temp_dir("gmsh2d_slot");
  std::string err;
  const std::vector<Element> mesh =
      gmsh_2d(std::string(DELFS_SOURCE_DIR) + "/examples/2d/slot-plate.poly", dir, err);
  ASSERT_FALSE(mesh.empty());
  EXPECT_EQ(err, "");
  // The plate minus the 0.6 x 0.05 slot and the 24-gon of radius 0.12 around (0.3, 0.7).
  const double pi = std::acos(-1.0);
  const double domain = 1 - 0.6 * 0.05 - 12 * 0.12 * 0.12 * std::sin(pi / 12);
  double area = 0;
  std::vector<double> near, far;
  for (const Element& e : mesh) {
    area += e.measure;
    const Point3& c = e.centroid;
    EXPECT_FALSE(c.x > 0.4 && c.y > 0.475 && c.y < 0.525) << "centroid in the slot: " << c.x << " " << c.y;
    EXPECT_GT(std::hypot(c.x - 0.3, c.y - 0.7), 0.12 * std::cos(pi / 24)) << "centroid in the hole";
    // Near: around the slot's closed end; far: around the plate's corner (0, 0).
    if (std::hypot(c.x - 0.4, c.y - 0.5) < 0.06) near.push_back(e.size);
    if (std::hypot(c.x, c.y) < 0.2) far.push_back(e.size);
  }
  EXPECT_NEAR(area, domain, 1e-12);
  ASSERT_FALSE(near.empty());
  ASSERT_FALSE(far.empty());
  std::printf("gmsh slot-plate: %zu triangles, near size %.4g, far %.4g\n", mesh.size(), median(near),
              median(far));
  // Two elements or more across the 0.05 slot, and coarser far from it (the ratio depends
  // on the gradation, not on the size scale).
  EXPECT_LE(median(near), 0.05 / 2 * (1 + 1e-6));
  EXPECT_GE(median(far), 4 * median(near));
}

TEST(Gmsh2d, SegmentsBoundingNoRegionKeepTheRectangleWithAWarning) {
  const fs::path dir = temp_dir("gmsh2d_polyline");
  const Shape2d polyline = {"polyline", {{0, 0}, {1, 0}, {1, 1}, {2, 1}}, {{1, 2}, {2, 3}, {3, 4}}, {}, 0, 1, 0};
  std::string err;
  const std::vector<Element> mesh = gmsh_2d(write_shape(polyline, dir), dir, err, false);
  ASSERT_FALSE(mesh.empty());
  EXPECT_NE(err.find("delfs: warning: the input's segments bound no region"), std::string::npos) << err;
  EXPECT_NE(err.find("polyline.geo meshes a rectangle"), std::string::npos) << err;
  // The bounding box [0, 2] x [0, 1] grown by a tenth of its diagonal on every side.
  const double margin = 0.1 * std::sqrt(5.0);
  double area = 0;
  for (const Element& e : mesh) area += e.measure;
  EXPECT_NEAR(area, (2 + 2 * margin) * (1 + 2 * margin), 1e-12);
}

// --- `--sizing triangle` (and its old name tetgen) on a 2D input: NAME.1.poly, NAME.1.mtr,
// NAME.1.area ---
// These check the files' content against delfs's own reader and the in-process estimate;
// Triangle itself (npm triangle-wasm, scripts/delfs-triangle) runs on them in
// tests/python/test_triangle.py.

namespace {

/// The records of a Triangle/TetGen file: every non-blank line with its comment ('#')
/// removed, split into numbers.
std::vector<std::vector<double>> number_rows(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream ss(line);
    std::vector<double> row;
    double x;
    while (ss >> x) row.push_back(x);
    if (!row.empty()) rows.push_back(std::move(row));
  }
  return rows;
}

/// The inputs: the example comb (0-based) and two real files (1-based; A.poly has a hole
/// and point attributes, la.poly regions).
const std::vector<std::pair<std::string, std::string>>& sizing_2d_inputs() {
  static const std::vector<std::pair<std::string, std::string>> inputs = {
      {"comb", std::string(DELFS_SOURCE_DIR) + "/examples/2d/comb.poly"},
      {"la", kData + "/2d/la.poly"},
      {"A", kData + "/2d/A.poly"}};
  return inputs;
}

/// Runs `delfs estimate INPUT -o DIR -q --sizing tetgen` and returns its exit code; its
/// stderr goes to DIR/stderr.txt.
int estimate_with_tetgen_sizing(const std::string& input, const fs::path& dir) {
  fs::create_directories(dir);
  const std::string command = delfs_binary() + " estimate " + input + " -o " + dir.string() +
                              " -q --no-svg --sizing tetgen >/dev/null 2>" +
                              (dir / "stderr.txt").string();
  return std::system(command.c_str());
}

/// The input's PLC and its in-process estimate (the same code the binary runs).
struct InProcess2d {
  Plc2 plc;
  Estimate2dResult r;
};
InProcess2d estimate_in_process(const std::string& input) {
  Result<Plc2> plc = read_plc2(input);
  EXPECT_TRUE(static_cast<bool>(plc)) << input;
  if (!plc) return {};
  Result<Estimate2dResult> r = estimate_2d(*plc);
  EXPECT_TRUE(static_cast<bool>(r)) << input;
  if (!r) return {};
  return {*plc, *r};
}

}  // namespace

TEST(TriangleFiles, TetgenSizingOn2dInputIsNoLongerRefusedOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path dir = temp_dir("sizing2d_accept");
  for (const auto& [name, input] : sizing_2d_inputs()) {
    const fs::path sub_dir = dir / name;
    EXPECT_EQ(estimate_with_tetgen_sizing(input, sub_dir), 0) << name;
    const std::string err = read_text(sub_dir / "stderr.txt");
    EXPECT_EQ(err.find("needs a 3D input"), std::string::npos) << name;
    EXPECT_EQ(err, "") << name;
    for (const char* ext : {".1.poly", ".1.mtr", ".1.area"}) {
      EXPECT_TRUE(fs::exists(sub_dir / (name + ext))) << name << ext;
    }
  }
}

TEST(TriangleFiles, PolyIsTheRefinedPlcNumberedAsTheNodeAndEdgeFilesOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path dir = temp_dir("sizing2d_poly");
  for (const auto& [name, input] : sizing_2d_inputs()) {
    const fs::path sub_dir = dir / name;
    ASSERT_EQ(estimate_with_tetgen_sizing(input, sub_dir), 0) << name;
    const fs::path base = sub_dir / name;
    Result<Plc2> refined = read_triangle_poly(base.string() + ".1.poly");
    ASSERT_TRUE(static_cast<bool>(refined)) << name << ": " << refined.error().message;
    EXPECT_FALSE(validate(*refined).has_value()) << name;
    Result<Plc2> plc = read_plc2(input);
    ASSERT_TRUE(static_cast<bool>(plc)) << name;
    EXPECT_EQ(refined->first_id, plc->first_id) << name;

    // Vertices: those of NAME.1.node, line for line (id, coordinates, marker).
    const auto nodes = number_rows(base.string() + ".1.node");
    ASSERT_FALSE(nodes.empty()) << name;
    ASSERT_EQ(static_cast<long long>(refined->points.size()), header_count(base.string() + ".1.node"))
        << name;
    ASSERT_EQ(nodes.size(), refined->points.size() + 1) << name;
    for (std::size_t i = 0; i < refined->points.size(); ++i) {
      const auto& row = nodes[i + 1];
      ASSERT_EQ(row.size(), 4u) << name;
      EXPECT_EQ(row[0], static_cast<double>(i + plc->first_id)) << name;
      EXPECT_EQ(refined->points[i].x, row[1]) << name << " vertex " << row[0];
      EXPECT_EQ(refined->points[i].y, row[2]) << name << " vertex " << row[0];
      ASSERT_EQ(refined->point_markers.size(), refined->points.size()) << name;
      EXPECT_EQ(refined->point_markers[i], static_cast<int>(row[3])) << name;
    }
    // The input points come first, unchanged.
    for (std::size_t i = 0; i < plc->points.size(); ++i) {
      EXPECT_EQ(refined->points[i].x, plc->points[i].x) << name;
      EXPECT_EQ(refined->points[i].y, plc->points[i].y) << name;
    }

    // Segments: those of NAME.1.edge, line for line, marked with the input segment's id.
    const auto edges = number_rows(base.string() + ".1.edge");
    ASSERT_EQ(static_cast<long long>(refined->segments.size()), header_count(base.string() + ".1.edge"))
        << name;
    ASSERT_EQ(edges.size(), refined->segments.size() + 1) << name;
    for (std::size_t i = 0; i < refined->segments.size(); ++i) {
      const Segment& s = refined->segments[i];
      EXPECT_EQ(static_cast<double>(s.a.value + plc->first_id), edges[i + 1][1]) << name;
      EXPECT_EQ(static_cast<double>(s.b.value + plc->first_id), edges[i + 1][2]) << name;
      EXPECT_EQ(static_cast<double>(s.marker), edges[i + 1][3]) << name;
    }

    // Every input segment is the union of its subsegments: they chain from its first end
    // to its last, and their lengths add up to its length (so they are collinear on it).
    std::vector<std::vector<const Segment*>> pieces(plc->segments.size());
    for (const Segment& s : refined->segments) {
      const int id = s.marker - plc->first_id;
      ASSERT_GE(id, 0) << name;
      ASSERT_LT(static_cast<std::size_t>(id), plc->segments.size()) << name;
      pieces[id].push_back(&s);
    }
    for (std::size_t k = 0; k < plc->segments.size(); ++k) {
      const Segment& input_segment = plc->segments[k];
      ASSERT_FALSE(pieces[k].empty()) << name << " segment " << k + plc->first_id;
      std::uint32_t at = input_segment.a.value;
      double sum = 0;
      for (const Segment* s : pieces[k]) {
        ASSERT_EQ(s->a.value, at) << name << " segment " << k + plc->first_id;
        const Point2 &p = refined->points[s->a.value], &q = refined->points[s->b.value];
        sum += std::hypot(q.x - p.x, q.y - p.y);
        at = s->b.value;
      }
      EXPECT_EQ(at, input_segment.b.value) << name << " segment " << k + plc->first_id;
      const Point2 &a = plc->points[input_segment.a.value], &b = plc->points[input_segment.b.value];
      const double length = std::hypot(b.x - a.x, b.y - a.y);
      EXPECT_NEAR(sum, length, 1e-12 * length) << name << " segment " << k + plc->first_id;
    }

    // The input's holes (and regions) are kept.
    ASSERT_EQ(refined->holes.size(), plc->holes.size()) << name;
    for (std::size_t i = 0; i < plc->holes.size(); ++i) {
      EXPECT_EQ(refined->holes[i].x, plc->holes[i].x) << name;
      EXPECT_EQ(refined->holes[i].y, plc->holes[i].y) << name;
    }
    EXPECT_EQ(refined->regions.size(), plc->regions.size()) << name;

    // `triangle -r` attaches a segment only to an edge of NAME.1.ele; Algorithm 3 does
    // not promise a conforming mesh, so this is checked (it holds on these inputs).
    std::vector<std::pair<long long, long long>> ele_edges;
    const auto elements = number_rows(base.string() + ".1.ele");
    for (std::size_t i = 1; i < elements.size(); ++i) {
      for (int j = 0; j < 3; ++j) {
        const auto u = static_cast<long long>(elements[i][1 + j]);
        const auto v = static_cast<long long>(elements[i][1 + (j + 1) % 3]);
        ele_edges.push_back({std::min(u, v), std::max(u, v)});
      }
    }
    std::sort(ele_edges.begin(), ele_edges.end());
    for (const Segment& s : refined->segments) {
      const long long u = s.a.value + plc->first_id, v = s.b.value + plc->first_id;
      EXPECT_TRUE(std::binary_search(ele_edges.begin(), ele_edges.end(),
                                     std::pair{std::min(u, v), std::max(u, v)}))
          << name << ": subsegment " << u << "-" << v << " is not an edge of NAME.1.ele";
    }
  }
}

TEST(TriangleFiles, MtrHoldsTheSizingFunctionAtEveryNodeOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path dir = temp_dir("sizing2d_mtr");
  for (const auto& [name, input] : sizing_2d_inputs()) {
    const fs::path sub_dir = dir / name;
    ASSERT_EQ(estimate_with_tetgen_sizing(input, sub_dir), 0) << name;
    const fs::path base = sub_dir / name;
    const InProcess2d run = estimate_in_process(input);
    const std::vector<double> h = vertex_sizing_2d(run.r).sizing;
    const auto mtr = number_rows(base.string() + ".1.mtr");
    const long long nodes = header_count(base.string() + ".1.node");
    ASSERT_EQ(static_cast<long long>(run.r.vertices.size()), nodes) << name;
    ASSERT_EQ(mtr.size(), h.size() + 1) << name;
    EXPECT_EQ(mtr[0], (std::vector<double>{static_cast<double>(nodes), 1})) << name;
    for (std::size_t i = 0; i < h.size(); ++i) {
      ASSERT_EQ(mtr[i + 1].size(), 1u) << name;
      EXPECT_GT(mtr[i + 1][0], 0) << name << " node " << i + run.plc.first_id;
      // Written with 17 significant digits: the value reads back bit for bit.
      EXPECT_EQ(mtr[i + 1][0], h[i]) << name << " node " << i + run.plc.first_id;
    }
  }
}

TEST(TriangleFiles, AreaBoundsEveryTriangleOfTheEleFileByItsSmallestCornerSizeOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path dir = temp_dir("sizing2d_area");
  for (const auto& [name, input] : sizing_2d_inputs()) {
    const fs::path sub_dir = dir / name;
    ASSERT_EQ(estimate_with_tetgen_sizing(input, sub_dir), 0) << name;
    const fs::path base = sub_dir / name;
    const auto mtr = number_rows(base.string() + ".1.mtr");
    const auto elements = number_rows(base.string() + ".1.ele");
    const auto areas = number_rows(base.string() + ".1.area");
    ASSERT_FALSE(elements.empty()) << name;
    ASSERT_GT(elements[0][0], 0) << name;
    ASSERT_EQ(areas.size(), elements.size()) << name;
    ASSERT_EQ(areas[0], (std::vector<double>{elements[0][0]})) << name;
    const double first_id = elements[1][0];
    for (std::size_t i = 1; i < elements.size(); ++i) {
      ASSERT_EQ(areas[i].size(), 2u) << name;
      EXPECT_EQ(areas[i][0], elements[i][0]) << name;
      double h = 1e300;
      for (int j = 1; j <= 3; ++j) {
        h = std::min(h, mtr[static_cast<std::size_t>(elements[i][j] - first_id) + 1][0]);
      }
      EXPECT_GT(areas[i][1], 0) << name << " triangle " << elements[i][0];
      EXPECT_DOUBLE_EQ(areas[i][1], std::sqrt(3.0) / 4 * h * h) << name << " triangle " << elements[i][0];
    }
  }
}

TEST(TriangleFiles, AreByteIdenticalRunToRunOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path dir = temp_dir("sizing2d_repeat");
  for (const auto& [name, input] : sizing_2d_inputs()) {
    ASSERT_EQ(estimate_with_tetgen_sizing(input, dir / "first" / name), 0) << name;
    ASSERT_EQ(estimate_with_tetgen_sizing(input, dir / "second" / name), 0) << name;
    for (const char* ext : {".1.poly", ".1.mtr", ".1.area"}) {
      const std::string first = read_text(dir / "first" / name / (name + ext));
      EXPECT_FALSE(first.empty()) << name << ext;
      EXPECT_EQ(first, read_text(dir / "second" / name / (name + ext))) << name << ext;
    }
  }
}

// --- writing the files: atomically, in order, one or two at a time ---

namespace {

std::vector<std::string> folder_listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

void spit(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

OutputFile text_file(const std::string& suffix, const std::string& text,
                     OutputKind kind = OutputKind::kMesh) {
  return {suffix, kind, [text](OutputStream& out) { out.write(text); }};
}

/// Runs `child` in a forked process: what it returns comes back through a pipe, with the
/// child's exit status (the child exits 0 after returning, or as it decides).
struct ChildResult {
  std::string output;
  int status = -1;
};
ChildResult in_child(const std::function<std::string()>& child) {
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    const std::string out = child();
    if (::write(fds[1], out.data(), out.size()) < 0) ::_exit(2);
    ::_exit(0);
  }
  ::close(fds[1]);
  ChildResult result;
  char buffer[4096];
  for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;) result.output.append(buffer, n);
  ::close(fds[0]);
  ::waitpid(pid, &result.status, 0);
  return result;
}

void on_interrupt(int) {
  remove_temporary_outputs();
  ::_exit(130);
}

}  // namespace

// A file size limit (RLIMIT_FSIZE, SIGXFSZ ignored: write(2) fails with EFBIG) stops the
// write of a large file midway, as a full disk would: the old file stays, whole, and no
// temporary is left; the files started before it are written (NAME.lfs.json first, then
// the others in order), those after it are not.
TEST(AtomicFiles, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  const fs::path dir = temp_dir("atomic_limit");
  const std::string base = (dir / "part").string();
  spit(base + ".svg", "the old file\n");
  const ChildResult c = in_child([&] {
    const rlimit limit{64 * 1024, 64 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::signal(SIGXFSZ, SIG_IGN);
    const WrittenFiles w = write_output_files(
        base, {text_file(".1.node", "small\n"),
               text_file(".svg", std::string(1 << 20, 'x'), OutputKind::kPicture),
               text_file(".1.face", "after\n"), text_file(".lfs.json", "{}\n", OutputKind::kJson)});
    return w.error + "|" + std::to_string(w.paths.size());
  });
  EXPECT_TRUE(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0);
  EXPECT_EQ(c.output, "cannot write " + base + ".svg: File too large.|2");
  EXPECT_EQ(read_text(base + ".svg"), "the old file\n");
  EXPECT_EQ(read_text(base + ".1.node"), "small\n");
  EXPECT_EQ(folder_listing(dir),
            (std::vector<std::string>{"part.1.node", "part.lfs.json", "part.svg"}));
}

// Ctrl-C while a file is being written: the handler removes the temporaries and exits; the
// folder holds the complete files written before and the old file under the name being
// written.
TEST(AtomicFiles, ACtrlCHandlerLeavesOnlyCompleteFiles) {
  const fs::path dir = temp_dir("atomic_interrupt");
  const std::string base = (dir / "part").string();
  spit(base + ".svg", "the old file\n");
  const ChildResult c = in_child([&] {
    ::signal(SIGINT, on_interrupt);
    const OutputFile interrupted{".svg", OutputKind::kPicture, [](OutputStream& out) {
                                   out.write(std::string(200'000, 'x'));
                                   out.flush();
                                   ::raise(SIGINT);
                                   out.write("never");
                                 }};
    write_output_files(base, {text_file(".1.node", "node\n"), interrupted,
                              text_file(".lfs.json", "{}\n", OutputKind::kJson)});
    return std::string("not interrupted");
  });
  EXPECT_TRUE(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 130) << c.status;
  EXPECT_EQ(c.output, "");
  EXPECT_EQ(folder_listing(dir),
            (std::vector<std::string>{"part.1.node", "part.lfs.json", "part.svg"}));
  EXPECT_EQ(read_text(base + ".svg"), "the old file\n");
}

TEST(AtomicFiles, RemoveTemporaryOutputsUnlinksEveryOpenTemporary) {
  const fs::path dir = temp_dir("atomic_remove");
  AtomicFileStream a((dir / "a.txt").string());
  AtomicFileStream b((dir / "b.txt").string());
  a.write("partial");
  a.flush();
  ASSERT_FALSE(a.failed()) << a.error();
  ASSERT_FALSE(a.temporary_path().empty());
  // Hidden, in the same folder (so that the rename stays on one file system), unique.
  const fs::path temporary = a.temporary_path();
  EXPECT_EQ(temporary.parent_path(), dir);
  EXPECT_EQ(
      temporary.filename().string().rfind(".a.txt.tmp-" + std::to_string(::getpid()) + "-", 0), 0u);
  EXPECT_NE(a.temporary_path(), b.temporary_path());
  EXPECT_EQ(folder_listing(dir).size(), 2u);
  remove_temporary_outputs();
  EXPECT_TRUE(folder_listing(dir).empty());
  // The stream whose temporary was removed cannot finish its file.
  EXPECT_EQ(a.commit().rfind("cannot write " + (dir / "a.txt").string() + ": ", 0), 0u);
  EXPECT_FALSE(fs::exists(dir / "a.txt"));
  b.abandon();
  EXPECT_TRUE(folder_listing(dir).empty());
}

TEST(AtomicFiles, CommitReplacesTheFileWholeAndAbandonKeepsTheOldOne) {
  const fs::path dir = temp_dir("atomic_commit");
  const std::string path = (dir / "x.txt").string();
  spit(path, "old");
  {
    AtomicFileStream out(path);
    out.write("new, not committed");
  }  // destroyed without commit
  EXPECT_EQ(read_text(path), "old");
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(write_text_file(path, "new"), "");
  EXPECT_EQ(read_text(path), "new");
  EXPECT_EQ(folder_listing(dir), (std::vector<std::string>{"x.txt"}));
  // The new file has the old one's permissions.
  EXPECT_EQ(fs::status(path).permissions(), fs::perms::owner_read | fs::perms::owner_write);
  // Through a symbolic link: the file it points to is replaced, the link stays.
  fs::create_symlink("x.txt", dir / "link.txt");
  EXPECT_EQ(write_text_file((dir / "link.txt").string(), "via link"), "");
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_EQ(read_text(path), "via link");
  // Not a regular file: written in place.
  EXPECT_EQ(write_text_file("/dev/null", "nothing"), "");
  EXPECT_EQ(
      write_text_file((dir / "missing" / "y.txt").string(), "y"),
      "cannot write " + (dir / "missing" / "y.txt").string() + ": No such file or directory.");
}

TEST(AtomicFiles, AFullDeviceIsOneSentenceNamingTheFile) {
  // /dev/full is not a regular file, so it is written in place; its write fails as a full
  // disk does.
  EXPECT_EQ(write_text_file("/dev/full", std::string(100'000, 'x')),
            "cannot write /dev/full: No space left on device.");
}

TEST(WriteOutputFiles, AWriterThatThrowsStopsTheRunAndNamesItsFile) {
  const fs::path dir = temp_dir("throwing_writer");
  const std::string base = (dir / "part").string();
  const OutputFile throwing{".svg", OutputKind::kPicture, [](OutputStream& out) {
                              out.write("<svg");
                              throw std::runtime_error("out of memory");
                            }};
  for (const std::size_t threads : {1u, 2u}) {
    const WrittenFiles w = write_output_files(base,
                                              {text_file(".1.node", "node\n"), throwing,
                                               text_file(".lfs.json", "{}\n", OutputKind::kJson)},
                                              threads);
    // NAME.lfs.json is started first, then the others in order: the node file and the JSON
    // are written, nothing after the failing file is started.
    EXPECT_EQ(w.error, "cannot write " + base + ".svg: out of memory.");
    EXPECT_EQ(w.paths, (std::vector<std::string>{base + ".1.node", base + ".lfs.json"}));
    EXPECT_EQ(w.kinds, (std::vector<OutputKind>{OutputKind::kMesh, OutputKind::kJson}));
    EXPECT_EQ(folder_listing(dir), (std::vector<std::string>{"part.1.node", "part.lfs.json"}));
  }
}

// A stop (Ctrl-C while the outputs are written) ends a file being written at its next
// piece: its temporary goes, the old file stays, no later file is started.
TEST(WriteOutputFiles, AStopEndsTheFileBeingWrittenAndLeavesTheOldOne) {
  const fs::path dir = temp_dir("stopped_writer");
  const std::string base = (dir / "part").string();
  for (const std::size_t threads : {1u, 2u}) {
    ASSERT_EQ(write_text_file(base + ".vtu", "old vtu\n"), "");
    ASSERT_EQ(write_text_file(base + ".1.node", "old node\n"), "");
    std::atomic<bool> stop{false};
    std::size_t pieces = 0;
    // 100 MB unless stopped; the stop comes after 5 MB.
    const OutputFile large{".vtu", OutputKind::kVtu,
                           [&](OutputStream& out) {
                             const std::string piece(1000, 'x');
                             for (; pieces < 100'000; ++pieces) {
                               out.write(piece);
                               if (pieces == 5000) stop.store(true);
                             }
                           }};
    const WrittenFiles w =
        write_output_files(base, {text_file(".1.node", "new node\n"), large}, threads, &stop);
    EXPECT_TRUE(w.stopped);
    EXPECT_EQ(w.error, "");
    EXPECT_LT(pieces, 5100u);  // stopped within a piece of the buffer, not at the end
    EXPECT_EQ(read_text(base + ".vtu"), "old vtu\n");
    // NAME.vtu comes after the files that do not wait for the sizing: with one thread the
    // node file is written first; with two it may have been stopped before it started.
    const std::string node = read_text(base + ".1.node");
    EXPECT_TRUE(node == "old node\n" || node == "new node\n");
    EXPECT_EQ(w.paths.size(), node == "new node\n" ? 1u : 0u);
    if (threads == 1) {
      EXPECT_EQ(node, "new node\n");
    }
    EXPECT_EQ(folder_listing(dir), (std::vector<std::string>{"part.1.node", "part.vtu"}));
  }
}

// A step's pictures draw its face meshes' every vertex: like the overall picture, they are
// written only up to picture_vertices vertices.
TEST(WriteOutputFiles, PicturesAreWrittenOnlyUpToPictureVertices) {
  const Result<Plc3> plc =
      load_plc3(std::string(DELFS_SOURCE_DIR) + "/examples/3d/three-squares.poly");
  ASSERT_TRUE(plc.ok());
  OutputOptions outputs;
  Estimate3dOptions options;
  request_output_data(*plc, outputs, options);
  const Result<Estimate3dResult> r = estimate_3d(*plc, options);
  ASSERT_TRUE(r.ok());
  ASSERT_GE(r->steps.size(), 3u);
  auto pictures = [&](std::size_t cap) {
    OutputOptions o = outputs;
    o.picture_vertices = cap;
    std::set<std::string> steps;
    bool overall = false;
    for (const OutputFile& f : run_outputs_3d(*plc, *r, o, RunInfo{})) {
      if (f.kind == OutputKind::kStepPicture || f.kind == OutputKind::kFacePicture) {
        steps.insert(f.suffix.substr(f.suffix.rfind(".step-") + 6));
      }
      overall = overall || f.kind == OutputKind::kPicture;
    }
    return std::pair{steps, overall};
  };
  const auto [all, overall] = pictures(r->vertices.size());
  EXPECT_EQ(all.size(), r->steps.size());
  EXPECT_TRUE(overall);
  // A cap between the second step's count and the last's: the first two steps only.
  const std::size_t cap = r->steps[1].vertices;
  ASSERT_LT(cap, r->vertices.size());
  const auto [some, overall_capped] = pictures(cap);
  std::set<std::string> expected;
  for (const StepSnapshot& step : r->steps) {
    if (step.vertices <= cap) expected.insert(step.step + ".svg");
  }
  EXPECT_EQ(some, expected);
  EXPECT_GE(some.size(), 2u);
  EXPECT_FALSE(overall_capped);
}

// The files are independent: two threads write the same bytes as one, and the result
// lists them in the same order, NAME.lfs.json last.
TEST(WriteOutputFiles, TwoThreadsWriteTheSameFilesAsOneInTheSameOrder) {
  const Result<Plc3> plc =
      load_plc3(std::string(DELFS_SOURCE_DIR) + "/examples/3d/three-squares.poly");
  ASSERT_TRUE(plc.ok());
  OutputOptions outputs;
  outputs.snapshots = true;
  outputs.sizing = "gmsh";
  outputs.tets = true;
  Estimate3dOptions options;
  request_output_data(*plc, outputs, options);
  const Result<Estimate3dResult> r = estimate_3d(*plc, options);
  ASSERT_TRUE(r.ok());
  RunInfo info;
  info.timings = false;
  const std::vector<OutputFile> files = run_outputs_3d(*plc, *r, outputs, info);
  const fs::path dir = temp_dir("threads");
  const WrittenFiles one = write_output_files((dir / "one" / "ts").string(), files, 1);
  const WrittenFiles two = write_output_files((dir / "two" / "ts").string(), files, 2);
  ASSERT_EQ(one.error, "");
  ASSERT_EQ(two.error, "");
  ASSERT_EQ(one.paths.size(), files.size());
  ASSERT_EQ(two.paths.size(), files.size());
  EXPECT_EQ(one.kinds, two.kinds);
  for (std::size_t i = 0; i < files.size(); ++i) {
    EXPECT_EQ(one.paths[i], (dir / "one" / "ts").string() + files[i].suffix);
    EXPECT_EQ(two.paths[i], (dir / "two" / "ts").string() + files[i].suffix);
    EXPECT_EQ(one.kinds[i], files[i].kind);
    const std::string bytes = read_text(one.paths[i]);
    EXPECT_FALSE(bytes.empty()) << files[i].suffix;
    EXPECT_TRUE(bytes == read_text(two.paths[i])) << files[i].suffix;
  }
  EXPECT_EQ(files.back().suffix, ".lfs.json");
  EXPECT_EQ(one.kinds.back(), OutputKind::kJson);
  EXPECT_GT(files.size(), 20u);  // mesh, sizing, per-step and per-face files
  // The files are the writers' bytes; NAME.vtu is binary by default.
  EXPECT_EQ(read_text(dir / "one" / "ts.1.node"), node_file_3d(*plc, *r));
  const std::vector<double> h = vertex_sizing_3d(*r, size_options(outputs)).sizing;
  EXPECT_TRUE(read_text(dir / "one" / "ts.vtu") == vtu_3d(*plc, *r, h, true, VtuFormat::kBinary));
  EXPECT_EQ(read_text(dir / "one" / "ts.lfs.json"), lfs_json_3d(*plc, *r, info));
  EXPECT_EQ(folder_listing(dir / "one").size(), files.size());  // no temporaries left
}

// meshio (Debian's python3-meshio) reads the binary NAME.vtu to exactly what it reads from
// the ASCII one: points, cell blocks, point data and cell data, doubles bit for bit.
TEST(Vtu, MeshioReadsTheBinaryFileAsTheAsciiOne) {
  const fs::path dir = temp_dir("vtu_binary");
  const fs::path script = dir / "same.py";
  spit(script,
       "import sys, meshio\n"
       "a, b = meshio.read(sys.argv[1]), meshio.read(sys.argv[2])\n"
       "def same(x, y): return x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == "
       "y.tobytes()\n"
       "ok = same(a.points, b.points) and len(a.cells) == len(b.cells)\n"
       "ok = ok and all(p.type == q.type and same(p.data, q.data) for p, q in zip(a.cells, "
       "b.cells))\n"
       "ok = ok and sorted(a.point_data) == sorted(b.point_data) and sorted(a.cell_data) == "
       "sorted(b.cell_data)\n"
       "ok = ok and all(same(a.point_data[k], b.point_data[k]) for k in a.point_data)\n"
       "ok = ok and all(len(a.cell_data[k]) == len(b.cell_data[k]) and\n"
       "                all(same(x, y) for x, y in zip(a.cell_data[k], b.cell_data[k])) for k in "
       "a.cell_data)\n"
       "print('same' if ok else 'different', len(a.points), sum(len(c.data) for c in a.cells))\n");
  auto compare = [&](const std::vector<OutputFile>& ascii_files,
                     const std::vector<OutputFile>& binary_files, const std::string& name) {
    auto vtu_of = [](const std::vector<OutputFile>& files) {
      return *std::find_if(files.begin(), files.end(),
                           [](const OutputFile& f) { return f.suffix == ".vtu"; });
    };
    ASSERT_EQ(write_output_files((dir / "ascii" / name).string(), {vtu_of(ascii_files)}).error, "");
    ASSERT_EQ(write_output_files((dir / "binary" / name).string(), {vtu_of(binary_files)}).error,
              "");
    const fs::path out = dir / (name + ".txt");
    ASSERT_EQ(std::system(("/usr/bin/python3 " + script.string() + " " +
                           (dir / "ascii" / (name + ".vtu")).string() + " " +
                           (dir / "binary" / (name + ".vtu")).string() + " > " + out.string())
                              .c_str()),
              0)
        << name;
    const std::string said = read_text(out);
    EXPECT_EQ(said.rfind("same ", 0), 0u) << name << ": " << said;
    EXPECT_EQ(said.find(" 0 "), std::string::npos) << name << ": " << said;  // not empty
  };
  OutputOptions ascii, binary;
  ascii.vtu_format = VtuFormat::kAscii;
  ascii.svg = binary.svg = false;
  EXPECT_EQ(binary.vtu_format, VtuFormat::kBinary);  // the default
  const Result<Plc2> comb = load_plc2(std::string(DELFS_SOURCE_DIR) + "/examples/2d/comb.poly");
  ASSERT_TRUE(comb.ok());
  const Result<Estimate2dResult> r2 = estimate_2d(*comb);
  ASSERT_TRUE(r2.ok());
  compare(run_outputs_2d(*comb, *r2, ascii, {}), run_outputs_2d(*comb, *r2, binary, {}), "comb");
  // Three or four points and no segment: one or two triangles, sizes at which meshio 5 read
  // a wrong array when the appended data was in the arrays' document order (vtu.cpp).
  for (const std::size_t n : {3u, 4u}) {
    Plc2 points;
    points.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    points.points.resize(n);
    const Result<Estimate2dResult> r = estimate_2d(points);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->triangles.size(), n - 2);
    compare(run_outputs_2d(points, *r, ascii, {}), run_outputs_2d(points, *r, binary, {}),
            "points-" + std::to_string(n));
  }
  const Result<Plc3> squares =
      load_plc3(std::string(DELFS_SOURCE_DIR) + "/examples/3d/three-squares.poly");
  ASSERT_TRUE(squares.ok());
  for (const bool tets : {false, true}) {
    ascii.tets = binary.tets = tets;
    Estimate3dOptions options;
    request_output_data(*squares, ascii, options);
    const Result<Estimate3dResult> r3 = estimate_3d(*squares, options);
    ASSERT_TRUE(r3.ok());
    compare(run_outputs_3d(*squares, *r3, ascii, {}), run_outputs_3d(*squares, *r3, binary, {}),
            tets ? "three-squares-tets" : "three-squares");
  }
}
