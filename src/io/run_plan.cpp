// SPDX-License-Identifier: GPL-3.0-or-later
// One run, one path (run_plan.h): the plan's options table, execute() and the plan's JSON
// record. The command line, Python and delfs-bench only fill a RunPlan and print or return
// the manifest; what is read, refined, kept and written is decided here once.
#include "delfs/run_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <nlohmann/json.hpp>
#include <type_traits>
#include <utility>

#include "core/clock.h"
#include "delfs/write.h"
#include "read_record.h"

namespace delfs {
namespace {

using Json = nlohmann::ordered_json;
using Group = PlanOption::Group;
using Check = PlanOption::Check;

const char* algorithm_name(Algorithm2d a) { return a == Algorithm2d::kRuppert ? "ruppert" : "lfs"; }
const char* step2a_name(Step2aSplit s) { return s == Step2aSplit::kHalves ? "halves" : "fourths"; }

// The table. Each entry's field is a captureless lambda returning a reference into a plan.
std::vector<PlanOption> make_plan_options() {
  using Choice = PlanOption::Choice;
  std::vector<PlanOption> o;
  // Refinement.
  o.push_back({"algorithm",
               "2D: lfs, Algorithm 3, any input angles (default); ruppert: Algorithm 1, "
               "non-acute input only",
               Group::kRefine, 2,
               Choice{[](const RunPlan& p) { return std::string(algorithm_name(p.algorithm)); },
                      [](RunPlan& p, const std::string& v) {
                        p.algorithm = v == "ruppert" ? Algorithm2d::kRuppert : Algorithm2d::kLfs;
                      }},
               {"lfs", "ruppert"}});
  o.push_back({"force", "2D: run Algorithm 1 on acute input anyway (termination not guaranteed)",
               Group::kRefine, 2, [](RunPlan& p) -> bool& { return p.force; }});
  o.push_back({"step2a",
               "3D: Step 2a splits subsegments into fourths (the paper's proof, default) or "
               "halves (about half the output)",
               Group::kRefine, 3,
               Choice{[](const RunPlan& p) { return std::string(step2a_name(p.step2a)); },
                      [](RunPlan& p, const std::string& v) {
                        p.step2a = v == "halves" ? Step2aSplit::kHalves : Step2aSplit::kFourths;
                      }},
               {"fourths", "halves"}});
  o.push_back({"max_vertices", "stop (exit 3, partial result) at this many vertices",
               Group::kRefine, 0, [](RunPlan& p) -> std::size_t& { return p.max_vertices; }, {},
               Check::kPositive});
  o.push_back({"time_limit", "stop (exit 3, partial result) after this many seconds of refinement",
               Group::kRefine, 0, [](RunPlan& p) -> double& { return p.time_limit_seconds; }, {},
               Check::kNonNegative});
  // Reading.
  o.push_back({"merge_coplanar",
               "3D: merge adjacent coplanar faces (OFF, STL) into one face (coplanar within "
               "--planarity-tolerance), dropping the points then left bounding nothing",
               Group::kRead, 3, [](RunPlan& p) -> bool& { return p.read.merge_coplanar; }});
  o.push_back({"planarity_tolerance",
               "3D: accept faces whose points are within this distance of their plane, relative "
               "to the face's size (0: exactly planar only; default: TetGen's -T default)",
               Group::kRead, 3, [](RunPlan& p) -> double& { return p.read.planarity_tolerance; },
               {}, Check::kNonNegative});
  o.push_back({"weld_tolerance", "STL: weld vertices closer than this (model units; 0: exact)",
               Group::kRead, 3, [](RunPlan& p) -> double& { return p.read.stl_weld_tolerance; },
               {}, Check::kNonNegative});
  o.push_back({"strict",
               "refuse what Triangle and TetGen accept with a warning (duplicate points, marker "
               "flags other than 0/1, facets of free segments, ...)",
               Group::kRead, 0, [](RunPlan& p) -> bool& { return p.read.strict; }});
  o.push_back({"max_records", "refuse files declaring more records than this (a budget)",
               Group::kRead, 0, [](RunPlan& p) -> std::size_t& { return p.read.limits.max_records; },
               {}, Check::kPositive});
  // Outputs.
  o.push_back({"svg", "write the SVG pictures", Group::kOutput, 0,
               [](RunPlan& p) -> bool& { return p.outputs.svg; }, {}, Check::kNone,
               "do not write the SVG pictures"});
  o.push_back({"png", "write NAME.png, the picture of where the part is thin", Group::kOutput, 0,
               [](RunPlan& p) -> bool& { return p.outputs.png; }, {}, Check::kNone,
               "do not write NAME.png (the picture coloured by the estimate, thin spots numbered)"});
  o.push_back({"html", "write NAME.html, the viewer of where the part is thin", Group::kOutput, 0,
               [](RunPlan& p) -> bool& { return p.outputs.html; }, {}, Check::kNone,
               "do not write NAME.html (the viewer: the result in a browser, offline)"});
  o.push_back({"vtu", "write NAME.vtu (ParaView, meshio)", Group::kOutput, 0,
               [](RunPlan& p) -> bool& { return p.outputs.vtu; }, {}, Check::kNone,
               "do not write NAME.vtu (ParaView, meshio)"});
  o.push_back({"vtu_format",
               "NAME.vtu's encoding: binary (appended raw data; ParaView and meshio read it) or "
               "ascii (the text format of delfs 0.1's NAME.vtu)",
               Group::kOutput, 0,
               Choice{[](const RunPlan& p) {
                        return std::string(p.outputs.vtu_format == VtuFormat::kAscii ? "ascii" : "binary");
                      },
                      [](RunPlan& p, const std::string& v) {
                        p.outputs.vtu_format = v == "ascii" ? VtuFormat::kAscii : VtuFormat::kBinary;
                      }},
               {"binary", "ascii"}});
  o.push_back({"tets", "3D: NAME.vtu also holds the Delaunay tetrahedra", Group::kOutput, 3,
               [](RunPlan& p) -> bool& { return p.outputs.tets; }});
  o.push_back({"sizing",
               "also write a sizing field for a mesher: 3D tetgen (NAME.tetgen.poly and its "
               "background mesh), 2D triangle (NAME.triangle.poly and its sizes; tetgen is its "
               "old name), or gmsh (NAME.geo, NAME.pos)",
               Group::kOutput, 0,
               Choice{[](const RunPlan& p) { return p.outputs.sizing; },
                      [](RunPlan& p, const std::string& v) { p.outputs.sizing = v; }},
               {"", "tetgen", "triangle", "gmsh"}});
  o.push_back({"size_scale",
               "the target mesh size as a multiple of the estimated lfs (docs/sizing.md, \"Sizing function\")",
               Group::kOutput, 0, [](RunPlan& p) -> double& { return p.outputs.size_scale; }, {},
               Check::kPositive});
  o.push_back({"hmin", "the smallest mesh size written (model units; 0: no bound)", Group::kOutput, 0,
               [](RunPlan& p) -> double& { return p.outputs.hmin; }, {}, Check::kNonNegative});
  o.push_back({"hmax", "the largest mesh size written (model units; 0: no bound)", Group::kOutput, 0,
               [](RunPlan& p) -> double& { return p.outputs.hmax; }, {}, Check::kNonNegative});
  o.push_back({"gradation", "gradation g of the sizing function (its slope along the mesh)",
               Group::kOutput, 0, [](RunPlan& p) -> double& { return p.outputs.gradation; }, {},
               Check::kPositive});
  o.push_back({"snapshots", "3D: also write NAME.step-S.node/.edge/.face after every step",
               Group::kOutput, 3, [](RunPlan& p) -> bool& { return p.outputs.snapshots; }});
  o.push_back({"picture_faces", "3D: per-face pictures only for inputs with at most this many faces",
               Group::kOutput, 3, [](RunPlan& p) -> std::size_t& { return p.outputs.picture_faces; }});
  o.push_back({"picture_vertices",
               "the overall picture (NAME.svg, NAME.overview.svg) only for results with at most "
               "this many vertices, and 3D's per-step pictures only for steps with at most this many",
               Group::kOutput, 0,
               [](RunPlan& p) -> std::size_t& { return p.outputs.picture_vertices; }});
  o.push_back({"viewer_triangles",
               "NAME.html only for results with at most this many triangles (2D: Delaunay "
               "triangles; 3D: face triangles; 32 bytes each in the page)",
               Group::kOutput, 0,
               [](RunPlan& p) -> std::size_t& { return p.outputs.viewer_triangles; }});
  o.push_back({"timings",
               "write the seconds of each phase into NAME.lfs.json (they differ from run to run; "
               "without them the outputs are byte-identical)",
               Group::kOutput, 0, [](RunPlan& p) -> bool& { return p.timings; }});
  return o;
}

/// A field's value as JSON, read from a plan (the table's references are to non-const
/// plans; reading through a copy keeps `plan` const).
Json field_json(const PlanOption& option, const RunPlan& plan) {
  RunPlan copy = plan;
  return std::visit(
      [&](auto&& f) -> Json {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, PlanOption::Choice>) {
          return f.get(plan);
        } else {
          return f(copy);
        }
      },
      option.field);
}

/// Sets a field from JSON; false when the value has the wrong type or fails its check.
bool set_field_json(const PlanOption& option, RunPlan& plan, const Json& v) {
  return std::visit(
      [&](auto&& f) -> bool {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, PlanOption::Choice>) {
          if (!v.is_string() || !check_choice(option, v.get<std::string>()).empty()) return false;
          f.set(plan, v.get<std::string>());
        } else if constexpr (std::is_same_v<F, bool& (*)(RunPlan&)>) {
          if (!v.is_boolean()) return false;
          f(plan) = v.get<bool>();
        } else if constexpr (std::is_same_v<F, std::size_t& (*)(RunPlan&)>) {
          if (!v.is_number_unsigned()) return false;
          if (option.check == Check::kPositive && v.get<std::size_t>() == 0) return false;
          f(plan) = v.get<std::size_t>();
        } else {
          if (!v.is_number() || !std::isfinite(v.get<double>())) return false;
          const double x = v.get<double>();
          if ((option.check == Check::kPositive && x <= 0) ||
              (option.check == Check::kNonNegative && x < 0)) {
            return false;
          }
          f(plan) = x;
        }
        return true;
      },
      option.field);
}

void add_warnings(RunManifest& m, const std::vector<InputWarning>& warnings,
                  const std::string& source, const RunHooks& hooks) {
  m.warnings = warnings;
  m.source = source;
  if (hooks.warnings) hooks.warnings(warnings, source);
}

template <class R>
void count_result(RunManifest& m, const R& r) {
  m.status = r.status;
  m.stop_message = r.stop_message;
  m.stopped_in_step = r.stopped_in_step;
  m.vertices = r.vertices.size();
  m.subsegments = r.subsegments.size();
  m.seconds_refine = 0;
  m.steps.clear();
  for (const auto& s : r.steps) {
    m.steps.push_back(static_cast<const StepRecord&>(s));
    m.seconds_refine += s.seconds;
  }
  if (!r.nearest_distance.empty()) {
    const auto [lo, hi] = std::minmax_element(r.nearest_distance.begin(), r.nearest_distance.end());
    m.smallest_estimate = *lo;
    m.largest_estimate = *hi;
  }
}

RunInfo run_info(const RunPlan& plan, const RunManifest& m) {
  RunInfo info;
  info.input = m.input;
  info.command_line = plan.command_line;
  info.read = plan.read;
  info.seconds_read = m.seconds_read;
  info.seconds_validate = m.seconds_validate;
  info.timings = plan.timings;
  info.plan_json = plan_json(plan);
  return info;
}

/// DIR/NAME: beside the input file, or NAME in the output folder for a PLC in memory.
std::string base_of(const RunPlan& plan) {
  const bool in_memory = plan.plc2 != nullptr || plan.plc3 != nullptr;
  if (in_memory) return output_base(plan.name + ".plc", plan.out_dir.empty() ? "." : plan.out_dir);
  return output_base(plan.input, plan.out_dir);
}

void write_files(const RunPlan& plan, std::vector<OutputFile> files, RunManifest& m,
                 const std::atomic<bool>* stop) {
  const auto t = Clock::now();
  WrittenFiles written = write_output_files(m.base, files, plan.write_threads, stop);
  m.files.clear();
  for (std::size_t i = 0; i < written.paths.size(); ++i) {
    m.files.push_back({written.paths[i], written.kinds[i]});
  }
  m.write_error = written.error;
  m.write_stopped = written.stopped;
  m.seconds_write = seconds_since(t);
}

/// The cancel flag that stops the writing of the outputs: the run's, unless it was set
/// already (the run was cancelled, and its partial result is written whole).
const std::atomic<bool>* stop_while_writing(const RunHooks& hooks) {
  return hooks.cancel != nullptr && !hooks.cancel->load() ? hooks.cancel : nullptr;
}

/// The plan's input: the PLC it gives, or the file it names read with `load` (into
/// `loaded`), and refused as plan_refusal says before its warnings are told; the manifest
/// gets its name, reading seconds, warnings and counts.
template <class Plc, class Load>
Result<const Plc*> take_input(const RunPlan& plan, const Plc* given, Load load,
                              std::optional<Plc>& loaded, RunManifest& m, const RunHooks& hooks) {
  const Plc* plc = given;
  if (plc == nullptr) {
    LoadTimes times;
    Result<Plc> r = load(plan.input, plan.read, &times);
    if (!r) return r.error();
    loaded = std::move(*r);
    plc = &*loaded;
    m.seconds_read = times.seconds_read;
    m.seconds_validate = times.seconds_validate;
    m.input = plan.input;
  } else {
    m.input = plan.name;
  }
  if (std::optional<Error> refused = plan_refusal(plan, *plc)) return *refused;
  add_warnings(m, plc->warnings, plc->source, hooks);
  m.input_points = plc->points.size();
  m.segments = plc->segments.size();
  m.first_id = plc->first_id;
  return plc;
}

Result<RunManifest> execute_2d(const RunPlan& plan, const RunHooks& hooks) {
  RunManifest m;
  m.dimension = 2;
  std::optional<Plc2> loaded;
  const Result<const Plc2*> input = take_input(plan, plan.plc2, load_plc2, loaded, m, hooks);
  if (!input) return input.error();
  const Plc2* plc = *input;

  if (plan.outputs.sizing == "tetgen" && hooks.notice) {
    hooks.notice("--sizing tetgen is the old name of --sizing triangle for a 2D input (TetGen "
                 "meshes volumes); it writes Triangle's files.");
  }
  if (plan.write && !plan.outputs.sizing.empty() && hooks.notice && !plc_bounds_region_2d(*plc)) {
    const std::string base = base_of(plan);
    hooks.notice(plan.outputs.sizing == "gmsh"
                     ? "the input's segments bound no region: " + base +
                           ".geo meshes a rectangle around the input with its points and "
                           "segments embedded."
                     : "the input's segments bound no region: Triangle's -p (scripts/delfs-triangle " +
                           base + ") meshes nothing.");
  }
  Estimate2dOptions options = estimate_options_2d(plan);
  options.progress = hooks.progress;
  options.cancel = hooks.cancel;
  if (options.algorithm == Algorithm2d::kRuppert && options.force && hooks.notice) {
    const SmallestAngle a = smallest_input_angle(*plc);
    if (a.degrees < 90) {
      hooks.notice(fmt::format("the input has a {:.3g} degree angle at point {}; Algorithm 1 is "
                               "not guaranteed to terminate on acute input (--force).",
                               a.degrees, a.apex.value + plc->first_id));
    }
  }
  Result<Estimate2dResult> r = estimate_2d(*plc, options);
  if (!r) return r.error();
  count_result(m, *r);
  m.base = base_of(plan);
  // The summary's smallest estimates (a sort, no oracle: `delfs report` explains them).
  if (plan.summary_spots > 0) {
    m.thin_spots = smallest_estimates_2d(*plc, r->nearest_distance, plan.summary_spots);
  }
  if (plan.write) write_outputs(plan, *plc, *r, m, stop_while_writing(hooks));
  if (plan.keep_result) {
    if (loaded) m.plc2 = std::move(*loaded);
    m.result_2d = std::move(*r);
  }
  return m;
}

Result<RunManifest> execute_3d(const RunPlan& plan, const RunHooks& hooks) {
  RunManifest m;
  m.dimension = 3;
  std::optional<Plc3> loaded;
  const Result<const Plc3*> input = take_input(plan, plan.plc3, load_plc3, loaded, m, hooks);
  if (!input) return input.error();
  const Plc3* plc = *input;
  m.faces = plc->faces.size();
  m.planarity = planarity(*plc);

  Estimate3dOptions options = estimate_options_3d(plan, *plc);
  options.progress = hooks.progress;
  options.cancel = hooks.cancel;
  Result<Estimate3dResult> r = estimate_3d(*plc, options);
  if (!r) return r.error();
  count_result(m, *r);
  m.base = base_of(plan);
  if (plan.summary_spots > 0) m.thin_spots = smallest_estimates_3d(*r, plan.summary_spots);
  if (plan.write) write_outputs(plan, *plc, *r, m, stop_while_writing(hooks));
  if (plan.keep_result) {
    if (loaded) m.plc3 = std::move(*loaded);
    m.result_3d = std::move(*r);
  }
  return m;
}

}  // namespace

const std::vector<PlanOption>& plan_options() {
  static const std::vector<PlanOption> options = make_plan_options();
  return options;
}

const PlanOption* find_plan_option(const std::string& name) {
  for (const PlanOption& o : plan_options()) {
    if (name == o.name) return &o;
  }
  return nullptr;
}

std::string check_choice(const PlanOption& option, const std::string& value) {
  if (std::find(option.choices.begin(), option.choices.end(), value) != option.choices.end()) {
    return "";
  }
  std::string list;
  for (const std::string& c : option.choices) {
    if (c.empty()) continue;
    list += (list.empty() ? "" : ", ") + c;
  }
  return fmt::format("{} must be one of {}, not '{}'.", option.name, list, value);
}

std::string set_plan_option(RunPlan& plan, const std::string& name, const std::string& value) {
  const PlanOption* o = find_plan_option(name);
  if (o == nullptr) return fmt::format("there is no option {}.", name);
  Json v;
  if (std::holds_alternative<bool& (*)(RunPlan&)>(o->field)) {
    if (value != "" && value != "true" && value != "false") {
      return fmt::format("{} is a flag: true or false, not '{}'.", name, value);
    }
    v = value != "false";
  } else if (std::holds_alternative<PlanOption::Choice>(o->field)) {
    if (std::string err = check_choice(*o, value); !err.empty()) return err;
    v = value;
  } else {
    const Json parsed = Json::parse(value, nullptr, false);
    if (parsed.is_discarded() || !parsed.is_number()) {
      return fmt::format("{} takes a number, not '{}'.", name, value);
    }
    v = parsed;
  }
  if (!set_field_json(*o, plan, v)) {
    const char* rule = o->check == Check::kPositive      ? "must be positive"
                       : o->check == Check::kNonNegative ? "must be 0 or more"
                                                         : "cannot be";
    return fmt::format("{} {}, not '{}'.", name, rule, value);
  }
  return "";
}

namespace {

/// A word of a command line, quoted for a POSIX shell when it needs it.
std::string shell_word(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./+=:,@%") == std::string::npos) {
    return w;
  }
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string plan_command_line(const RunPlan& plan) {
  const bool in_memory = plan.plc2 != nullptr || plan.plc3 != nullptr;
  std::string line = "estimate " + shell_word(in_memory ? plan.name : plan.input);
  if (!plan.out_dir.empty()) line += " -o " + shell_word(plan.out_dir);
  const RunPlan defaults;
  for (const PlanOption& o : plan_options()) {
    const Json value = field_json(o, plan);
    if (value == field_json(o, defaults)) continue;
    std::string flag = o.name;
    std::replace(flag.begin(), flag.end(), '_', '-');
    if (value.is_boolean()) {
      // A flag on by default is turned off by --no-NAME; one off by default is --NAME.
      line += value.get<bool>() ? " --" + flag : " --no-" + flag;
    } else if (value.is_string()) {
      line += " --" + flag + " " + value.get<std::string>();
    } else {
      line += " --" + flag + " " + value.dump();
    }
  }
  return line;
}

std::size_t RunManifest::count(OutputKind kind) const {
  return static_cast<std::size_t>(
      std::count_if(files.begin(), files.end(), [&](const WrittenOutput& f) { return f.kind == kind; }));
}

Estimate2dOptions estimate_options_2d(const RunPlan& plan) {
  Estimate2dOptions options;
  options.algorithm = plan.algorithm;
  options.force = plan.force;
  options.max_vertices = plan.max_vertices;
  options.time_limit_seconds = plan.time_limit_seconds;
  return options;
}

Estimate3dOptions estimate_options_3d(const RunPlan& plan, const Plc3& plc) {
  Estimate3dOptions options;
  options.step2a = plan.step2a;
  options.max_vertices = plan.max_vertices;
  options.time_limit_seconds = plan.time_limit_seconds;
  // What Algorithm 4 keeps follows from the outputs asked for (a result kept for a front
  // is written later with the plan's outputs).
  if (plan.write || plan.keep_result) request_output_data(plc, plan.outputs, options);
  return options;
}

Result<RunManifest> execute(const RunPlan& plan, const RunHooks& hooks) {
  if (plan.plc2 != nullptr && plan.plc3 != nullptr) {
    return Error{PlcError::kUnsupportedFormat, plan.name, 0, {},
                 "the run plan names both a 2D and a 3D PLC; give one."};
  }
  if (plan.plc2 != nullptr) return execute_2d(plan, hooks);
  if (plan.plc3 != nullptr) return execute_3d(plan, hooks);
  Result<InputDimension> dim = detect_dimension(plan.input);
  if (!dim) return dim.error();
  return *dim == InputDimension::k3 ? execute_3d(plan, hooks) : execute_2d(plan, hooks);
}

std::optional<Error> plan_refusal(const RunPlan& plan, const Plc2& plc) {
  if (std::string e = size_options_error(size_options(plan.outputs)); !e.empty()) {
    return Error{PlcError::kBadOption, plc.source, 0, {}, e};
  }
  return std::nullopt;
}

std::optional<Error> plan_refusal(const RunPlan& plan, const Plc3& plc) {
  if (std::string e = size_options_error(size_options(plan.outputs)); !e.empty()) {
    return Error{PlcError::kBadOption, plc.source, 0, {}, e};
  }
  if (plan.outputs.sizing == "triangle") {
    return Error{PlcError::kBadOption, plc.source, 0, {},
                 "--sizing triangle writes files for Triangle, a 2D mesher; for a 3D input give "
                 "--sizing tetgen or --sizing gmsh."};
  }
  if (!plan.read.strict || plan.outputs.sizing.empty()) return std::nullopt;
  return open_surface_error(plc);
}

void write_outputs(const RunPlan& plan, const Plc2& plc, const Estimate2dResult& result,
                   RunManifest& manifest, const std::atomic<bool>* stop) {
  if (manifest.base.empty()) manifest.base = base_of(plan);
  // The sizing files and the summary's expected count share one sizing computation.
  std::optional<VertexSizing> field;
  if (!plan.outputs.sizing.empty()) {
    field = vertex_sizing_2d(result, size_options(plan.outputs));
    manifest.expected_elements = expected_elements_2d(plc, result, field->sizing);
  }
  write_files(plan,
              run_outputs_2d(plc, result, plan.outputs, run_info(plan, manifest),
                             field ? &*field : nullptr, &manifest.picture_spots),
              manifest, stop);
}

void write_outputs(const RunPlan& plan, const Plc3& plc, const Estimate3dResult& result,
                   RunManifest& manifest, const std::atomic<bool>* stop) {
  if (manifest.base.empty()) manifest.base = base_of(plan);
  // The sizing files and the summary's expected count share one sizing computation and
  // one background mesh (for a boxed input, a Delaunay tetrahedralization of its own).
  std::optional<VertexSizing> field;
  std::optional<BackgroundMesh3> background;
  if (!plan.outputs.sizing.empty()) {
    field = vertex_sizing_3d(result, size_options(plan.outputs));
    background = background_mesh_3d(plc, result, field->sizing, plan.outputs.gradation);
    manifest.expected_elements = expected_elements_3d(plc, result, *background);
  }
  write_files(plan,
              run_outputs_3d(plc, result, plan.outputs, run_info(plan, manifest),
                             field ? &*field : nullptr, background ? &*background : nullptr,
                             &manifest.picture_spots),
              manifest, stop);
}

std::string plan_json(const RunPlan& plan) {
  Json j;
  for (const PlanOption& o : plan_options()) j[o.name] = field_json(o, plan);
  return j.dump();
}

Result<RunPlan> plan_from_json(const std::string& json_text, const std::string& source) {
  const Json j = Json::parse(json_text, nullptr, false);
  const auto bad = [&](const std::string& what) {
    return Error{PlcError::kSyntax, source, 0, {},
                 fmt::format("has a \"plan\" record {}; give the NAME.lfs.json that delfs "
                             "estimate wrote.",
                             what)};
  };
  if (j.is_discarded() || !j.is_object()) return bad("that is not a JSON object");
  RunPlan plan;
  for (const auto& [key, value] : j.items()) {
    const PlanOption* o = find_plan_option(key);
    if (o == nullptr) continue;  // an option of a newer delfs: its default
    if (!set_field_json(*o, plan, value)) {
      return bad(fmt::format("whose \"{}\" is not a valid value", key));
    }
  }
  return plan;
}

}  // namespace delfs
