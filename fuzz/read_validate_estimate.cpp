// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the whole pipeline on small inputs. The first byte picks the format
// (Triangle .poly, .node, TetGen .poly, .smesh, OFF, STL); the rest is the file. A PLC that
// reads and validates is refined under a small vertex budget: every outcome must be a
// result (complete or partial) or an Error, never a crash, a hang or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/io.h"
#include "delfs/validate.h"

namespace {

// Small enough that a refinement ends in milliseconds, large enough to reach Step 2b.
constexpr std::size_t kMaxVertices = 400;
constexpr std::size_t kMaxInputPoints = 64;

void check_error(const delfs::Error& error) {
  if (error.message.empty() || error.message.back() != '.') __builtin_trap();
}

void run_2d(delfs::Result<delfs::Plc2> plc) {
  if (!plc) return check_error(plc.error());
  if (plc->points.size() > kMaxInputPoints) return;
  if (auto e = delfs::validate(*plc)) return check_error(*e);
  delfs::Estimate2dOptions options;
  options.max_vertices = kMaxVertices;
  auto r = delfs::estimate_2d(*plc, options);
  if (!r) return check_error(r.error());
  // Every input point gets an estimate, and a complete run's estimates are positive.
  if (r->nearest_distance.size() != plc->points.size()) __builtin_trap();
  if (r->status == delfs::RunStatus::kComplete) {
    for (double e : r->nearest_distance) {
      if (!(e > 0)) __builtin_trap();
    }
  }
}

void run_3d(delfs::Result<delfs::Plc3> plc) {
  if (!plc) return check_error(plc.error());
  if (plc->points.size() > kMaxInputPoints) return;
  if (auto e = delfs::validate(*plc)) return check_error(*e);
  delfs::Estimate3dOptions options;
  options.max_vertices = kMaxVertices;
  auto r = delfs::estimate_3d(*plc, options);
  if (!r) return check_error(r.error());
  if (r->status == delfs::RunStatus::kComplete && r->vertices.size() < plc->points.size())
    __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 6) {
    case 0: run_2d(delfs::parse_triangle_poly(text, "fuzz.poly")); break;
    case 1: run_2d(delfs::parse_triangle_node(text, "fuzz.node")); break;
    case 2: run_3d(delfs::parse_tetgen_poly(text, "fuzz.poly")); break;
    case 3: run_3d(delfs::parse_tetgen_smesh(text, "fuzz.smesh")); break;
    case 4: run_3d(delfs::parse_off(text, "fuzz.off")); break;
    default: run_3d(delfs::parse_stl(text, "fuzz.stl")); break;
  }
  return 0;
}
