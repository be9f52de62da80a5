// SPDX-License-Identifier: GPL-3.0-or-later
// The set of files a run writes (outputs.h), moved here from the command-line tool so
// that a library call writes the same files; their contents are made by write.h.
#include "delfs/outputs.h"

#include <filesystem>
#include <system_error>

#include "core/clock.h"

namespace delfs {
namespace {

namespace fs = std::filesystem;

}  // namespace

bool writes_face_pictures(const Plc3& plc, const OutputOptions& outputs) {
  return outputs.svg && plc.faces.size() <= outputs.picture_faces;
}

void request_output_data(const Plc3& plc, const OutputOptions& outputs,
                         Estimate3dOptions& options) {
  options.keep_snapshots = outputs.snapshots || writes_face_pictures(plc, outputs);
  // The sizing function's graph includes the tetrahedra's edges (sizing.h).
  options.keep_tetrahedra = outputs.tets || outputs.vtu || !outputs.sizing.empty();
}

std::vector<OutputFile> run_outputs_2d(const Plc2& plc, const Estimate2dResult& r,
                                       const OutputOptions& outputs, const RunInfo& info) {
  const auto t = Clock::now();
  std::vector<OutputFile> outs = {{".1.node", node_file_2d(plc, r)},
                                  {".1.ele", ele_file_2d(plc, r)},
                                  {".1.edge", edge_file_2d(plc, r)}};
  if (outputs.svg) outs.push_back({".svg", svg_2d(plc, r)});
  if (outputs.vtu || !outputs.sizing.empty()) {
    const std::vector<double> h = sizing_2d(r, outputs.gradation);
    if (outputs.vtu) outs.push_back({".vtu", vtu_2d(plc, r, h)});
    if (outputs.sizing == "gmsh") {
      outs.push_back({".pos", gmsh_pos_2d(r, h)});
      outs.push_back({".geo", gmsh_geo_2d(plc, r, h, outputs.gradation)});
    } else if (outputs.sizing == "tetgen") {
      // TetGen meshes volumes only; the 2D refined PLC and its sizes are for Triangle
      // (`triangle -rpqa NAME.1` reads .poly, .ele and .area) and for .mtr readers.
      outs.push_back({".1.poly", triangle_poly_2d(plc, r)});
      outs.push_back({".1.mtr", tetgen_mtr_2d(r, h)});
      outs.push_back({".1.area", triangle_area_2d(plc, r, h)});
    }
  }
  RunInfo with_write = info;
  with_write.seconds_write = seconds_since(t);
  outs.push_back({".lfs.json", lfs_json_2d(plc, r, with_write)});
  return outs;
}

std::vector<OutputFile> run_outputs_3d(const Plc3& plc, const Estimate3dResult& r,
                                       const OutputOptions& outputs, const RunInfo& info) {
  const auto t = Clock::now();
  const bool pictures = writes_face_pictures(plc, outputs);
  std::vector<OutputFile> outs = {{".1.node", node_file_3d(plc, r)},
                                  {".1.edge", edge_file_3d(plc, r.subsegments)},
                                  {".1.face", face_file_3d(plc, r.face_triangles)}};
  if (outputs.svg) outs.push_back({".overview.svg", svg_overview_3d(plc, r)});
  if (outputs.vtu || !outputs.sizing.empty()) {
    const std::vector<double> h = sizing_3d(r, outputs.gradation);
    if (outputs.vtu) outs.push_back({".vtu", vtu_3d(plc, r, h, outputs.tets)});
    if (outputs.sizing == "tetgen") {
      outs.push_back({".1.smesh", tetgen_smesh_3d(plc, r)});
      outs.push_back({".1.mtr", tetgen_mtr_3d(plc, r, h, outputs.gradation)});
    } else if (outputs.sizing == "gmsh") {
      outs.push_back({".pos", gmsh_pos_3d(r, h)});
      outs.push_back({".geo", gmsh_geo_3d(plc, r, h, outputs.gradation)});
    }
  }
  for (const StepSnapshot& step : r.steps) {
    if (outputs.snapshots) {
      outs.push_back({".step-" + step.step + ".node", node_file_3d(plc, r, step.vertices)});
      outs.push_back({".step-" + step.step + ".edge", edge_file_3d(plc, step.subsegments)});
      outs.push_back({".step-" + step.step + ".face", face_file_3d(plc, step.face_triangles)});
    }
    if (pictures) {
      outs.push_back({".step-" + step.step + ".svg", svg_faces_page_3d(plc, r, step)});
      for (std::uint32_t f = 0; f < plc.faces.size(); ++f) {
        outs.push_back({".face-" + std::to_string(f + plc.first_id) + ".step-" + step.step + ".svg",
                        svg_face_3d(plc, r, step, FaceId{f})});
      }
    }
  }
  RunInfo with_write = info;
  with_write.seconds_write = seconds_since(t);
  outs.push_back({".lfs.json", lfs_json_3d(plc, r, with_write)});
  return outs;
}

std::string output_base(const std::string& input, const std::string& out_dir) {
  const std::string dir = out_dir.empty() ? fs::path(input).parent_path().string() : out_dir;
  return (fs::path(dir.empty() ? "." : dir) / fs::path(input).stem()).string();
}

WrittenFiles write_output_files(const std::string& base, const std::vector<OutputFile>& files) {
  WrittenFiles result;
  std::error_code ec;
  const fs::path folder = fs::path(base).parent_path();
  fs::create_directories(folder, ec);
  if (ec) {
    result.error = "cannot create output folder " + folder.string() + ": " + ec.message() + ".";
    return result;
  }
  for (const OutputFile& file : files) {
    const std::string path = base + file.suffix;
    result.error = write_text_file(path, file.content);
    if (!result.error.empty()) return result;
    result.paths.push_back(path);
  }
  return result;
}

}  // namespace delfs
