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

namespace delfs {
namespace {

namespace fs = std::filesystem;

/// A value computed once, by the first of the files that write from it (they may be
/// written two at a time).
template <class T>
class Once {
 public:
  template <class Make>
  const T& get(Make make) {
    std::call_once(once_, [&] { value_ = make(); });
    return value_;
  }

 private:
  std::once_flag once_;
  T value_;
};

/// What the files of one run share: the local spacing and the sizing function, computed
/// once (from one graph) by the first file that needs them.
class SharedRun {
 public:
  explicit SharedRun(std::function<VertexSizing()> compute) : compute_(std::move(compute)) {}
  const VertexSizing& field() { return field_.get(compute_); }

 private:
  std::function<VertexSizing()> compute_;
  Once<VertexSizing> field_;
};

/// The files of one run, as they are added.
class FileList {
 public:
  explicit FileList(std::function<VertexSizing()> compute)
      : shared_(std::make_shared<SharedRun>(std::move(compute))) {}
  void add(std::string suffix, OutputKind kind, std::function<void(OutputStream&)> write) {
    files_.push_back({std::move(suffix), kind, std::move(write)});
  }
  /// A file that needs the sizing function: write(out, sizing).
  template <class Write>
  void add_sized(std::string suffix, OutputKind kind, Write write) {
    add_field(std::move(suffix), kind, [write = std::move(write)](OutputStream& out, const VtuField& f) {
      write(out, f().sizing);
    });
  }
  /// A file that needs the local spacing and the sizing: write(out, field), field() giving
  /// them (computed by the first caller, or by the file's prepare on another thread).
  template <class Write>
  void add_field(std::string suffix, OutputKind kind, Write write) {
    std::shared_ptr<SharedRun> shared = shared_;
    add(std::move(suffix), kind, [shared, write = std::move(write)](OutputStream& out) {
      write(out, VtuField([&shared]() -> const VertexSizing& { return shared->field(); }));
    });
    if (!prepared_) {
      files_.back().prepare = [shared] { shared->field(); };
      prepared_ = true;
    }
  }
  /// NAME.lfs.json, last in the list.
  template <class Write>
  std::vector<OutputFile> finish(const RunInfo& info, Write write) {
    files_.push_back({".lfs.json", OutputKind::kJson,
                      [info, write = std::move(write)](OutputStream& out) { write(out, info); }});
    return std::move(files_);
  }

 private:
  std::shared_ptr<SharedRun> shared_;
  std::vector<OutputFile> files_;
  bool prepared_ = false;  // a file has the prepare that computes the field
};

/// The thin-spot picture and the viewer of a run (picture.h): NAME.png and NAME.html draw
/// one scene, built once (with the report's spots) by the first of the two written.
template <class Build>
void add_thin_spot_files(FileList& files, const OutputOptions& outputs, std::size_t triangles,
                         Build build, std::vector<PictureSpot>* spots) {
  auto scene = std::make_shared<Once<PictureScene>>();
  auto add = [&](std::string suffix, OutputKind kind, auto write) {
    files.add_field(std::move(suffix), kind, [scene, build, write, spots](OutputStream& out, const auto& f) {
      write(out, scene->get([&] {
        PictureScene made = build(f().spacing);
        if (spots != nullptr) *spots = made.spots;
        return made;
      }));
    });
  };
  if (outputs.png) {
    add(".png", OutputKind::kThinPicture,
        [](OutputStream& out, const PictureScene& scene) { write_png_picture(out, scene); });
  }
  if (writes_viewer(triangles, outputs)) {
    add(".html", OutputKind::kViewer,
        [](OutputStream& out, const PictureScene& scene) { write_html_viewer(out, scene); });
  }
}

/// The input's file name for a picture's title ("in memory" for a PLC without one).
std::string picture_title(const RunInfo& info, const std::string& source) {
  const std::string path = info.input.empty() ? source : info.input;
  const std::string name = fs::path(path).filename().string();
  return name.empty() ? std::string("PLC in memory") : name;
}

}  // namespace

bool writes_overall_picture(std::size_t vertices, const OutputOptions& outputs) {
  return outputs.svg && vertices <= outputs.picture_vertices;
}

bool writes_viewer(std::size_t triangles, const OutputOptions& outputs) {
  return outputs.html && triangles <= outputs.viewer_triangles;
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
                                       const OutputOptions& outputs, const RunInfo& info,
                                       const VertexSizing* field, std::vector<PictureSpot>* spots) {
  const double g = outputs.gradation;
  FileList files([&r, size = size_options(outputs), field] {
    return field != nullptr ? *field : vertex_sizing_2d(r, size);
  });
  files.add(".1.node", OutputKind::kMesh,
            [&](OutputStream& out) { write_node_file_2d(out, plc, r); });
  files.add(".1.ele", OutputKind::kMesh,
            [&](OutputStream& out) { write_ele_file_2d(out, plc, r); });
  files.add(".1.edge", OutputKind::kMesh,
            [&](OutputStream& out) { write_edge_file_2d(out, plc, r); });
  if (writes_overall_picture(r.vertices.size(), outputs)) {
    files.add(".svg", OutputKind::kPicture, [&](OutputStream& out) { write_svg_2d(out, plc, r); });
  }
  add_thin_spot_files(files, outputs, r.triangles.size(),
                      [&plc, &r, title = picture_title(info, plc.source)](const std::vector<double>& spacing) {
    return build_picture_scene_2d(plc, r, spacing, title);
  }, spots);
  if (outputs.vtu) {
    files.add_field(".vtu", OutputKind::kVtu,
                    [&plc, &r, format = outputs.vtu_format](OutputStream& out, const auto& f) {
                      write_vtu_2d(out, plc, r, f, format);
                    });
  }
  if (outputs.sizing == "gmsh") {
    files.add_sized(".pos", OutputKind::kSizing,
                    [&r](OutputStream& out, const auto& h) { write_gmsh_pos_2d(out, r, h); });
    files.add_sized(".geo", OutputKind::kSizing, [&plc, &r, g](OutputStream& out, const auto& h) {
      write_gmsh_geo_2d(out, plc, r, h, g);
    });
  } else if (outputs.sizing == "triangle" || outputs.sizing == "tetgen") {
    // TetGen meshes volumes only; the 2D files are for Triangle. scripts/delfs-triangle
    // takes the input PLC out of NAME.1.poly (its first vertices are the input points, its
    // segments carry their input segment's id, its holes are the input's), meshes it with
    // -pq and refines that mesh in rounds to the sizing on the background mesh NAME.1.node,
    // NAME.1.ele, NAME.1.mtr (delfs's final vertices, Delaunay triangles and h).
    // NAME.1.area is for the one-shot `triangle -rpqa NAME.1` of delfs's own mesh, which
    // neither grades well nor carves holes (docs/meshers.md, "Triangle: the runner scripts/delfs-triangle").
    files.add(".1.poly", OutputKind::kSizing,
              [&](OutputStream& out) { write_triangle_poly_2d(out, plc, r); });
    files.add_sized(".1.mtr", OutputKind::kSizing,
                    [&r](OutputStream& out, const auto& h) { write_tetgen_mtr_2d(out, r, h); });
    files.add_sized(".1.area", OutputKind::kSizing, [&plc, &r](OutputStream& out, const auto& h) {
      write_triangle_area_2d(out, plc, r, h);
    });
  }
  return files.finish(info, [&plc, &r](OutputStream& out, const RunInfo& run_info) {
    write_lfs_json_2d(out, plc, r, run_info);
  });
}

std::vector<OutputFile> run_outputs_3d(const Plc3& plc, const Estimate3dResult& r,
                                       const OutputOptions& outputs, const RunInfo& info,
                                       const VertexSizing* field, const BackgroundMesh3* given,
                                       std::vector<PictureSpot>* spots) {
  const double g = outputs.gradation;
  const bool pictures = writes_face_pictures(plc, outputs);
  FileList files([&r, size = size_options(outputs), field] {
    return field != nullptr ? *field : vertex_sizing_3d(r, size);
  });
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
  add_thin_spot_files(files, outputs, r.face_triangles.size(),
                      [&plc, &r, title = picture_title(info, plc.source)](const std::vector<double>& spacing) {
    return build_picture_scene_3d(plc, r, spacing, title);
  }, spots);
  if (outputs.vtu) {
    files.add_field(
        ".vtu", OutputKind::kVtu,
        [&plc, &r, tets = outputs.tets, format = outputs.vtu_format](
            OutputStream& out, const auto& f) { write_vtu_3d(out, plc, r, f, tets, format); });
  }
  if (outputs.sizing == "tetgen") {
    // `tetgen -pqm NAME.tetgen.poly` meshes the input with its own vertices and takes the
    // sizes from NAME.tetgen.b.*: the background mesh, the one given or made once for the
    // three files.
    files.add(".tetgen.poly", OutputKind::kSizing,
              [&plc](OutputStream& out) { write_tetgen_sizing_poly_3d(out, plc); });
    auto background = std::make_shared<Once<BackgroundMesh3>>();
    auto add_background = [&](std::string suffix, auto write) {
      files.add_sized(std::move(suffix), OutputKind::kSizing,
                      [&plc, &r, g, given, background, write](OutputStream& out, const auto& h) {
                        write(out, given != nullptr ? *given : background->get([&] {
                          return background_mesh_3d(plc, r, h, g);
                        }));
                      });
    };
    add_background(".tetgen.b.node", [](OutputStream& out, const BackgroundMesh3& b) {
      write_tetgen_background_node_3d(out, b);
    });
    add_background(".tetgen.b.ele", [](OutputStream& out, const BackgroundMesh3& b) {
      write_tetgen_background_ele_3d(out, b);
    });
    add_background(".tetgen.b.mtr", [](OutputStream& out, const BackgroundMesh3& b) {
      write_tetgen_background_mtr_3d(out, b);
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
    // A step's pictures draw every vertex of its face meshes: as the overall picture,
    // only up to picture_vertices of them.
    if (pictures && step.vertices <= outputs.picture_vertices) {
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
  return files.finish(info, [&plc, &r](OutputStream& out, const RunInfo& run_info) {
    write_lfs_json_3d(out, plc, r, run_info);
  });
}

std::string output_base(const std::string& input, const std::string& out_dir) {
  const std::string dir = out_dir.empty() ? fs::path(input).parent_path().string() : out_dir;
  return (fs::path(dir.empty() ? "." : dir) / fs::path(input).stem()).string();
}

/// What write_output_file returns for a file whose writing was stopped.
constexpr std::string_view kStopped = "stopped";

std::string write_output_file(const std::string& path,
                              const std::function<void(OutputStream&)>& write,
                              const std::atomic<bool>* stop) {
  AtomicFileStream out(path);
  if (out.failed()) return out.commit();  // the temporary could not be created
  out.stop_when(stop);
  try {
    write(out);
    if (out.failed() && out.error() == kStopped) {  // stopped in the writer's last flush
      out.abandon();
      return std::string(kStopped);
    }
  } catch (const OutputStopped&) {
    out.abandon();
    return std::string(kStopped);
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
                                std::size_t threads, const std::atomic<bool>* stop) {
  WrittenFiles result;
  std::error_code ec;
  const fs::path folder = fs::path(base).parent_path();
  fs::create_directories(folder, ec);
  if (ec) {
    result.error = "cannot create output folder " + folder.string() + ": " + ec.message() + ".";
    return result;
  }
  // `threads` workers take the next job: the files' prepares first (the sizing function),
  // then the files that do not wait for them, NAME.lfs.json first, then NAME.vtu and the
  // mesher files, which do. So one worker computes the sizing while the others write
  // everything else, and NAME.vtu (which asks for the sizing only at its last two arrays)
  // comes when the sizing is nearly there, where started first it would wait for it idle.
  std::vector<const std::function<void()>*> prepares;
  for (const OutputFile& file : files) {
    if (file.prepare) prepares.push_back(&file.prepare);
  }
  auto waits = [](const OutputFile& f) {
    return f.kind == OutputKind::kVtu || f.kind == OutputKind::kSizing;
  };
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (files[i].kind == OutputKind::kJson) order.push_back(i);
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (files[i].kind != OutputKind::kJson && !waits(files[i])) order.push_back(i);
  }
  for (const OutputKind last : {OutputKind::kVtu, OutputKind::kSizing}) {
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (files[i].kind == last) order.push_back(i);
    }
  }
  std::vector<std::string> errors(files.size());
  std::vector<char> written(files.size(), 0);
  std::atomic<bool> failed{false};
  std::atomic<std::size_t> next{0};
  auto stopped = [stop] { return stop != nullptr && stop->load(); };
  auto worker = [&] {
    while (!failed.load() && !stopped()) {
      std::size_t k = next.fetch_add(1);
      if (k < prepares.size()) {
        try {
          (*prepares[k])();
        } catch (...) {
          // The file that needs it meets the same failure when it asks, and says so.
        }
        continue;
      }
      k -= prepares.size();
      if (k >= order.size()) return;
      const OutputFile& file = files[order[k]];
      errors[order[k]] = write_output_file(base + file.suffix, file.write, stop);
      if (errors[order[k]].empty()) {
        written[order[k]] = 1;
      } else {
        failed.store(true);
      }
    }
  };
  std::vector<std::thread> helpers;
  for (std::size_t t = 1; t < std::min(threads, prepares.size() + order.size()); ++t) {
    try {
      helpers.emplace_back(worker);
    } catch (const std::system_error&) {
      break;  // no more threads: the others do the work
    }
  }
  worker();
  for (std::thread& h : helpers) h.join();
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (written[i]) {
      result.paths.push_back(base + files[i].suffix);
      result.kinds.push_back(files[i].kind);
    } else if (errors[i] == kStopped) {
      result.stopped = true;
    } else if (result.error.empty() && !errors[i].empty()) {
      result.error = errors[i];
    }
  }
  if (stopped() && result.paths.size() < files.size()) result.stopped = true;
  if (result.stopped) result.error.clear();
  return result;
}

std::string write_text_file(const std::string& path, const std::string& content) {
  return write_output_file(path, [&content](OutputStream& out) { out.write(content); });
}

}  // namespace delfs
