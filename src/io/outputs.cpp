// SPDX-License-Identifier: GPL-3.0-or-later
// The set of files a run writes (outputs.h), moved here from the command-line tool so
// that a library call writes the same files; their contents are made by write.h, streamed
// into files written atomically (output_stream.h).
#include "delfs/outputs.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>
#include <utility>

#include "core/clock.h"

namespace delfs {
namespace {

namespace fs = std::filesystem;

/// What the files of one run share: the sizing function, computed once by the first file
/// that needs it (files may be written two at a time), and when the first file began to be
/// written, for NAME.lfs.json's seconds_write.
class SharedRun {
 public:
  explicit SharedRun(std::function<std::vector<double>()> compute_sizing)
      : compute_sizing_(std::move(compute_sizing)) {}
  const std::vector<double>& sizing() {
    std::call_once(sizing_once_, [this] { sizing_ = compute_sizing_(); });
    return sizing_;
  }
  void started() {
    std::call_once(start_once_, [this] { start_ = Clock::now(); });
  }
  double seconds_since_start() {
    started();
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

 private:
  std::function<std::vector<double>()> compute_sizing_;
  std::once_flag sizing_once_, start_once_;
  std::vector<double> sizing_;
  Clock::time_point start_;
};

/// The files of one run, as they are added.
class FileList {
 public:
  explicit FileList(std::function<std::vector<double>()> compute_sizing)
      : shared_(std::make_shared<SharedRun>(std::move(compute_sizing))) {}
  void add(std::string suffix, OutputKind kind, std::function<void(OutputStream&)> write) {
    files_.push_back(
        {std::move(suffix), kind, [shared = shared_, write = std::move(write)](OutputStream& out) {
           shared->started();
           write(out);
         }});
  }
  /// A file that needs the sizing function: write(out, sizing).
  template <class Write>
  void add_sized(std::string suffix, OutputKind kind, Write write) {
    add(std::move(suffix), kind,
        [shared = shared_.get(), write = std::move(write)](OutputStream& out) {
          write(out, shared->sizing());
        });
  }
  /// NAME.lfs.json, last: write(out, info) with info's seconds_write measured.
  template <class Write>
  std::vector<OutputFile> finish(const RunInfo& info, Write write) {
    files_.push_back({".lfs.json", OutputKind::kJson,
                      [shared = shared_, info, write = std::move(write)](OutputStream& out) {
                        RunInfo with_write = info;
                        with_write.seconds_write = shared->seconds_since_start();
                        write(out, with_write);
                      }});
    return std::move(files_);
  }

 private:
  std::shared_ptr<SharedRun> shared_;
  std::vector<OutputFile> files_;
};

}  // namespace

bool writes_overall_picture(std::size_t vertices, const OutputOptions& outputs) {
  return outputs.svg && vertices <= outputs.picture_vertices;
}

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
  const double g = outputs.gradation;
  FileList files([&r, g] { return sizing_2d(r, g); });
  files.add(".1.node", OutputKind::kMesh,
            [&](OutputStream& out) { write_node_file_2d(out, plc, r); });
  files.add(".1.ele", OutputKind::kMesh,
            [&](OutputStream& out) { write_ele_file_2d(out, plc, r); });
  files.add(".1.edge", OutputKind::kMesh,
            [&](OutputStream& out) { write_edge_file_2d(out, plc, r); });
  if (writes_overall_picture(r.vertices.size(), outputs)) {
    files.add(".svg", OutputKind::kPicture, [&](OutputStream& out) { write_svg_2d(out, plc, r); });
  }
  if (outputs.vtu) {
    files.add_sized(".vtu", OutputKind::kVtu,
                    [&plc, &r, format = outputs.vtu_format](OutputStream& out, const auto& h) {
                      write_vtu_2d(out, plc, r, h, format);
                    });
  }
  if (outputs.sizing == "gmsh") {
    files.add_sized(".pos", OutputKind::kSizing,
                    [&r](OutputStream& out, const auto& h) { write_gmsh_pos_2d(out, r, h); });
    files.add_sized(".geo", OutputKind::kSizing, [&plc, &r, g](OutputStream& out, const auto& h) {
      write_gmsh_geo_2d(out, plc, r, h, g);
    });
  } else if (outputs.sizing == "tetgen") {
    // TetGen meshes volumes only; the 2D refined PLC and its sizes are for Triangle
    // (`triangle -rpqa NAME.1` reads .poly, .ele and .area) and for .mtr readers.
    files.add(".1.poly", OutputKind::kSizing,
              [&](OutputStream& out) { write_triangle_poly_2d(out, plc, r); });
    files.add_sized(".1.mtr", OutputKind::kSizing,
                    [&r](OutputStream& out, const auto& h) { write_tetgen_mtr_2d(out, r, h); });
    files.add_sized(".1.area", OutputKind::kSizing, [&plc, &r](OutputStream& out, const auto& h) {
      write_triangle_area_2d(out, plc, r, h);
    });
  }
  return files.finish(info, [&plc, &r](OutputStream& out, const RunInfo& with_write) {
    write_lfs_json_2d(out, plc, r, with_write);
  });
}

std::vector<OutputFile> run_outputs_3d(const Plc3& plc, const Estimate3dResult& r,
                                       const OutputOptions& outputs, const RunInfo& info) {
  const double g = outputs.gradation;
  const bool pictures = writes_face_pictures(plc, outputs);
  FileList files([&r, g] { return sizing_3d(r, g); });
  files.add(".1.node", OutputKind::kMesh,
            [&](OutputStream& out) { write_node_file_3d(out, plc, r); });
  files.add(".1.edge", OutputKind::kMesh,
            [&](OutputStream& out) { write_edge_file_3d(out, plc, r.subsegments); });
  files.add(".1.face", OutputKind::kMesh,
            [&](OutputStream& out) { write_face_file_3d(out, plc, r.face_triangles); });
  if (writes_overall_picture(r.vertices.size(), outputs)) {
    files.add(".overview.svg", OutputKind::kPicture,
              [&](OutputStream& out) { write_svg_overview_3d(out, plc, r); });
  }
  if (outputs.vtu) {
    files.add_sized(
        ".vtu", OutputKind::kVtu,
        [&plc, &r, tets = outputs.tets, format = outputs.vtu_format](
            OutputStream& out, const auto& h) { write_vtu_3d(out, plc, r, h, tets, format); });
  }
  if (outputs.sizing == "tetgen") {
    files.add(".1.smesh", OutputKind::kSizing,
              [&](OutputStream& out) { write_tetgen_smesh_3d(out, plc, r); });
    files.add_sized(".1.mtr", OutputKind::kSizing, [&plc, &r, g](OutputStream& out, const auto& h) {
      write_tetgen_mtr_3d(out, plc, r, h, g);
    });
  } else if (outputs.sizing == "gmsh") {
    files.add_sized(".pos", OutputKind::kSizing,
                    [&r](OutputStream& out, const auto& h) { write_gmsh_pos_3d(out, r, h); });
    files.add_sized(".geo", OutputKind::kSizing, [&plc, &r, g](OutputStream& out, const auto& h) {
      write_gmsh_geo_3d(out, plc, r, h, g);
    });
  }
  for (const StepSnapshot& step : r.steps) {
    const std::string s = ".step-" + step.step;
    if (outputs.snapshots) {
      files.add(s + ".node", OutputKind::kSnapshot,
                [&](OutputStream& out) { write_node_file_3d(out, plc, r, step.vertices); });
      files.add(s + ".edge", OutputKind::kSnapshot,
                [&](OutputStream& out) { write_edge_file_3d(out, plc, step.subsegments); });
      files.add(s + ".face", OutputKind::kSnapshot,
                [&](OutputStream& out) { write_face_file_3d(out, plc, step.face_triangles); });
    }
    if (pictures) {
      files.add(s + ".svg", OutputKind::kStepPicture,
                [&](OutputStream& out) { write_svg_faces_page_3d(out, plc, r, step); });
      for (std::uint32_t f = 0; f < plc.faces.size(); ++f) {
        files.add(".face-" + std::to_string(f + plc.first_id) + s + ".svg",
                  OutputKind::kFacePicture, [&plc, &r, &step, f](OutputStream& out) {
                    write_svg_face_3d(out, plc, r, step, FaceId{f});
                  });
      }
    }
  }
  return files.finish(info, [&plc, &r](OutputStream& out, const RunInfo& with_write) {
    write_lfs_json_3d(out, plc, r, with_write);
  });
}

std::string output_base(const std::string& input, const std::string& out_dir) {
  const std::string dir = out_dir.empty() ? fs::path(input).parent_path().string() : out_dir;
  return (fs::path(dir.empty() ? "." : dir) / fs::path(input).stem()).string();
}

std::string write_output_file(const std::string& path,
                              const std::function<void(OutputStream&)>& write) {
  AtomicFileStream out(path);
  if (out.failed()) return out.commit();  // the temporary could not be created
  try {
    write(out);
  } catch (const std::exception& e) {
    out.abandon();
    return "cannot write " + path + ": " + e.what() + ".";
  } catch (...) {
    out.abandon();
    return "cannot write " + path + ": unknown error.";
  }
  return out.commit();
}

WrittenFiles write_output_files(const std::string& base, const std::vector<OutputFile>& files,
                                std::size_t threads) {
  WrittenFiles result;
  std::error_code ec;
  const fs::path folder = fs::path(base).parent_path();
  fs::create_directories(folder, ec);
  if (ec) {
    result.error = "cannot create output folder " + folder.string() + ": " + ec.message() + ".";
    return result;
  }
  // Two rounds: every file but NAME.lfs.json, then NAME.lfs.json, which records how long
  // the others took. In each, `threads` workers take the next file in order.
  std::vector<std::size_t> others, last;
  for (std::size_t i = 0; i < files.size(); ++i) {
    (files[i].kind == OutputKind::kJson ? last : others).push_back(i);
  }
  std::vector<std::string> errors(files.size());
  std::vector<char> written(files.size(), 0);
  std::atomic<bool> failed{false};
  auto round = [&](const std::vector<std::size_t>& order) {
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      while (!failed.load()) {
        const std::size_t k = next.fetch_add(1);
        if (k >= order.size()) return;
        const OutputFile& file = files[order[k]];
        errors[order[k]] = write_output_file(base + file.suffix, file.write);
        if (errors[order[k]].empty()) {
          written[order[k]] = 1;
        } else {
          failed.store(true);
        }
      }
    };
    std::vector<std::thread> helpers;
    for (std::size_t t = 1; t < std::min(threads, order.size()); ++t) {
      try {
        helpers.emplace_back(worker);
      } catch (const std::system_error&) {
        break;  // no more threads: the others do the work
      }
    }
    worker();
    for (std::thread& h : helpers) h.join();
  };
  round(others);
  if (!failed.load()) round(last);
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (written[i]) {
      result.paths.push_back(base + files[i].suffix);
      result.kinds.push_back(files[i].kind);
    } else if (result.error.empty() && !errors[i].empty()) {
      result.error = errors[i];
    }
  }
  return result;
}

std::string write_text_file(const std::string& path, const std::string& content) {
  return write_output_file(path, [&content](OutputStream& out) { out.write(content); });
}

}  // namespace delfs
